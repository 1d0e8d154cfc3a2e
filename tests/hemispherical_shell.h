// The hemispherical LV wall of the closed-form tests: radii 30 and 40 mm, cut
// at its equator (the base at z = 0).
#pragma once

#include "geometry/heart_model.h"
#include "io/config.h"

#include <mpi.h>

inline constexpr double shell_inner_mm = 30, shell_outer_mm = 40;

/// The shell meshed at `size_mm`, its fibres by the default rule.
inline heart::HeartModel hemispherical_shell(double size_mm)
{
  const heart::Config c = heart::Config::load(
      std::nullopt, {"geometry.kind=lv", "geometry.endo_short_mm=30", "geometry.endo_long_mm=30",
                     "geometry.epi_short_mm=40", "geometry.epi_long_mm=40", "geometry.base_z_mm=0"});
  return heart::build_heart_model(MPI_COMM_WORLD, heart::GenericAnatomy::from_config(c), size_mm,
                                  70, -70);
}
