// The hemispherical LV wall of the closed-form tests: radii 30 and 40 mm, cut
// at its equator (the base at z = 0).
#pragma once

#include "geometry/heart_model.h"
#include "io/config.h"

#include <fmt/format.h>
#include <mpi.h>

inline constexpr double shell_inner_mm = 30, shell_outer_mm = 40;

/// The shell meshed at `size_mm`, its fibres by the default rule.
inline heart::HeartModel hemispherical_shell(double size_mm)
{
  std::vector<std::string> overrides = {"geometry.kind=lv", "geometry.base_z_mm=0"};
  for (const char* axis : {"short", "long"})
  {
    overrides.push_back(fmt::format("geometry.endo_{}_mm={}", axis, shell_inner_mm));
    overrides.push_back(fmt::format("geometry.epi_{}_mm={}", axis, shell_outer_mm));
  }
  const heart::Config c = heart::Config::load(std::nullopt, overrides);
  return heart::build_heart_model(MPI_COMM_WORLD, heart::GenericAnatomy::from_config(c), size_mm,
                                  70, -70);
}
