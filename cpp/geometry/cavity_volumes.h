#pragma once
// Cavity and wall volumes of the (deformed) heart, from forms/cavity_volume.py.
#include "geometry/heart_model.h"
#include <dolfinx/fem/Form.h>

namespace heart
{
struct Volumes
{
  double lv_cavity, rv_cavity, myocardium; ///< m^3
};

/// The volume functionals bound to one displacement, for repeated measures.
class CavityVolumes
{
public:
  /// `u` P1 or P2; a null `u` measures the reference configuration.
  CavityVolumes(const HeartModel& model,
                std::shared_ptr<const dolfinx::fem::Function<double>> u = nullptr);
  /// Collective.
  Volumes measure() const;

private:
  std::vector<std::shared_ptr<dolfinx::fem::Form<double>>> _forms;
};

/// Volumes in the configuration deformed by the P1 or P2 displacement `u`; a null
/// `u` measures the reference configuration.
Volumes measure_volumes(const HeartModel& model,
                        std::shared_ptr<const dolfinx::fem::Function<double>> u
                        = nullptr);
} // namespace heart
