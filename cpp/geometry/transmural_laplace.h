#pragma once
// Transmural coordinates of the fibre rule: harmonic fields that are 1 on one
// endocardium and 0 on the other endocardium and the epicardium (zero flux
// through the base). Both problems share one matrix and one factorisation.
#include <dolfinx/fem/Function.h>
#include <dolfinx/mesh/MeshTags.h>
#include <memory>
#include <utility>

namespace heart
{
/// (phi_lv, phi_rv) on P1; phi_rv is zero where there is no RV.
std::pair<std::shared_ptr<dolfinx::fem::Function<double>>,
          std::shared_ptr<dolfinx::fem::Function<double>>>
transmural_fields(const dolfinx::mesh::MeshTags<std::int32_t>& boundary);
} // namespace heart
