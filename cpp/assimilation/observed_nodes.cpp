#include "assimilation/observed_nodes.h"
#include "geometry/boundary_tags.h"
#include "io/all_gathered.h"

#include <algorithm>
#include <dolfinx/mesh/utils.h>
#include <fmt/format.h>
#include <numeric>
#include <random>
#include <set>

namespace heart
{
using namespace dolfinx;

namespace
{
using Point = std::array<double, 3>;

/// The geometry nodes of local entities of dimension `dim`, gathered from
/// every rank, sorted and distinct.
std::vector<Point> nodes_of(const mesh::Mesh& mesh, int dim, const std::vector<std::int32_t>& entities)
{
  const auto x = mesh.geometry().x();
  std::vector<double> local;
  for (std::int32_t node : mesh::entities_to_geometry(mesh, dim, entities, false))
    local.insert(local.end(), x.begin() + 3 * node, x.begin() + 3 * node + 3);
  const std::vector<double> all = all_gathered(local, mesh.comm());
  std::vector<Point> points;
  for (std::size_t i = 0; i < all.size(); i += 3)
    points.push_back({all[i], all[i + 1], all[i + 2]});
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  return points;
}

/// `count` of `from` not yet in `taken`, drawn without replacement.
std::vector<Point> draw(std::vector<Point> from, std::size_t count, const std::set<Point>& taken,
                        std::mt19937_64& random, const std::string& what)
{
  from.erase(std::remove_if(from.begin(), from.end(), [&](const Point& p) { return taken.count(p); }),
             from.end());
  if (from.size() < count)
    throw InputError(fmt::format("{}: {} nodes asked for, {} available", what, count, from.size()));
  for (std::size_t k = 0; k < count; ++k) // the first `count` of a Fisher-Yates shuffle
    std::swap(from[k], from[k + random() % (from.size() - k)]);
  from.resize(count);
  std::sort(from.begin(), from.end());
  return from;
}

std::vector<std::int32_t> local_entities(const mesh::MeshTags<std::int32_t>& tags,
                                         const std::vector<double>& values)
{
  std::vector<std::int32_t> e;
  for (std::size_t i = 0; i < tags.indices().size(); ++i)
    if (std::find(values.begin(), values.end(), double(tags.values()[i])) != values.end())
      e.push_back(tags.indices()[i]);
  return e;
}
} // namespace

std::vector<Point> observed_nodes(const HeartModel& model, const Config& config)
{
  const mesh::Mesh& mesh = *model.mesh;
  if (config.boolean("observation.surfaces"))
  {
    model.mesh->topology_mutable().create_connectivity(2, 3);
    return nodes_of(mesh, 2,
                    local_entities(*model.boundary, {double(tags::lv_endocardium), double(tags::epicardium)}));
  }
  std::mt19937_64 random(config.integer("observation.seed"));
  std::vector<std::int32_t> cells(mesh.topology().index_map(3)->size_local());
  std::iota(cells.begin(), cells.end(), 0);
  std::vector<Point> points = draw(nodes_of(mesh, 3, cells), config.integer("observation.nodes"),
                                   {}, random, "observation.nodes");
  const auto& groups = config.lists("estimation.groups");
  for (std::size_t j = 0; j < groups.size(); ++j)
  {
    const std::set<Point> taken(points.begin(), points.end());
    const std::vector<Point> extra
        = draw(nodes_of(mesh, 3, local_entities(*model.segment, groups[j])),
               config.integer("observation.per_group"), taken, random,
               fmt::format("observation.per_group (group {} of estimation.groups)", j + 1));
    points.insert(points.end(), extra.begin(), extra.end());
  }
  return points;
}
} // namespace heart
