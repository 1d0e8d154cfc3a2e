#pragma once
// The pieces of the commands' summary.json files that more than one command
// writes, in one form.
#include "geometry/cavity_volumes.h"
#include "geometry/mesh_quality.h"
#include "geometry/vec3.h"

#include <cstdint>
#include <dolfinx/fem/FunctionSpace.h>
#include <nlohmann/json.hpp>

namespace heart
{
/// {mean, std, min}.
nlohmann::json quality_json(const QualityStatistics& q);

/// {lv_cavity, rv_cavity, myocardium} in ml.
nlohmann::json volumes_json(const Volumes& v);

nlohmann::json vector_json(const Vec3& v);

/// The number of unknowns of `V` over all processes.
std::int64_t unknowns(const dolfinx::fem::FunctionSpace& V);
} // namespace heart
