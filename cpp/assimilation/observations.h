#pragma once
// Measurements of a beat, as `heart observe` writes them and `heart estimate`
// reads them from anyone:
//   observations.csv  t_ms,x_mm,y_mm,z_mm,ux_mm,uy_mm,uz_mm: the displacement
//                     at time t of the point x of the reference configuration;
//   volumes.csv       t_ms,v_lv_ml[,v_rv_ml]: cavity volumes at time t.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace heart
{
struct Observations
{
  struct Displacement
  {
    double t_ms;
    std::array<double, 3> x_mm, u_mm;
  };
  struct Volumes
  {
    double t_ms, lv_ml, rv_ml; ///< rv_ml NaN when the RV is not observed
  };
  std::vector<Displacement> displacements;
  std::vector<Volumes> volumes;

  /// Reads either file or both; an InputError naming the file, line and
  /// reason when one is missing or malformed.
  static Observations read(const std::optional<std::filesystem::path>& displacements,
                           const std::optional<std::filesystem::path>& volumes);
  std::string displacement_csv() const;
  std::string volume_csv() const;
};
} // namespace heart
