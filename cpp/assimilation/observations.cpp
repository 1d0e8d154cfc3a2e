#include "assimilation/observations.h"
#include "io/csv_table.h"

#include <cmath>
#include <fmt/format.h>
#include <sstream>

namespace heart
{
Observations Observations::read(const std::optional<std::filesystem::path>& displacements,
                                const std::optional<std::filesystem::path>& volumes)
{
  Observations o;
  if (displacements)
  {
    const CsvTable t = CsvTable::read(*displacements,
                                      {"t_ms", "x_mm", "y_mm", "z_mm", "ux_mm", "uy_mm", "uz_mm"},
                                      "--observations");
    for (std::size_t k = 0; k < t.rows(); ++k)
      o.displacements.push_back(
          {t.column("t_ms")[k],
           {t.column("x_mm")[k], t.column("y_mm")[k], t.column("z_mm")[k]},
           {t.column("ux_mm")[k], t.column("uy_mm")[k], t.column("uz_mm")[k]}});
  }
  if (volumes)
  {
    const CsvTable t = CsvTable::read(*volumes, {"t_ms", "v_lv_ml"}, "--volumes");
    for (std::size_t k = 0; k < t.rows(); ++k)
      o.volumes.push_back({t.column("t_ms")[k], t.column("v_lv_ml")[k],
                           t.has("v_rv_ml") ? t.column("v_rv_ml")[k] : NAN});
  }
  return o;
}

std::string Observations::displacement_csv() const
{
  std::ostringstream out;
  out << "t_ms,x_mm,y_mm,z_mm,ux_mm,uy_mm,uz_mm\n";
  for (const Displacement& d : displacements)
    out << fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", d.t_ms, d.x_mm[0],
                       d.x_mm[1], d.x_mm[2], d.u_mm[0], d.u_mm[1], d.u_mm[2]);
  return out.str();
}

std::string Observations::volume_csv() const
{
  const bool rv = !volumes.empty() and std::isfinite(volumes.front().rv_ml);
  std::ostringstream out;
  out << (rv ? "t_ms,v_lv_ml,v_rv_ml\n" : "t_ms,v_lv_ml\n");
  for (const Volumes& v : volumes)
    out << (rv ? fmt::format("{},{:.17g},{:.17g}\n", v.t_ms, v.lv_ml, v.rv_ml)
               : fmt::format("{},{:.17g}\n", v.t_ms, v.lv_ml));
  return out.str();
}
} // namespace heart
