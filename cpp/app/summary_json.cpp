#include "app/summary_json.h"
#include "io/units.h"

#include <dolfinx/common/IndexMap.h>

namespace heart
{
nlohmann::json quality_json(const QualityStatistics& q)
{
  return {{"mean", q.mean}, {"std", q.std}, {"min", q.min}};
}

nlohmann::json volumes_json(const Volumes& v)
{
  using units::ml;
  return {{"lv_cavity", v.lv_cavity / ml}, {"rv_cavity", v.rv_cavity / ml},
          {"myocardium", v.myocardium / ml}};
}

nlohmann::json vector_json(const Vec3& v) { return {v[0], v[1], v[2]}; }

std::int64_t unknowns(const dolfinx::fem::FunctionSpace& V)
{
  const auto& dofmap = *V.dofmap();
  return dofmap.index_map->size_global() * dofmap.index_map_bs();
}
} // namespace heart
