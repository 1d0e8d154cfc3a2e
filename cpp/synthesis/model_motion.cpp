#include "synthesis/model_motion.h"
#include "io/all_gathered.h"
#include "io/units.h"

#include <algorithm>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/mesh/utils.h>
#include <numeric>

namespace heart
{
MeshMotion model_motion(const HeartModel& model)
{
  const auto& mesh = *model.mesh;
  const MPI_Comm comm = mesh.comm();
  const auto& geometry = mesh.geometry();
  const std::vector<std::int64_t>& input = geometry.input_global_indices();
  const auto x = geometry.x();
  const auto& dofmap = geometry.dofmap();
  const std::int32_t cells = mesh.topology().index_map(3)->size_local();
  const std::int32_t facets = mesh.topology().index_map(2)->size_local();

  // Per owned cell: its segment and its 4 vertices' input indices; per owned
  // tagged facet: its tag and its 3 vertices'; per local node: its index
  // and position. Input indices name a node the same way on every partition.
  std::vector<std::int64_t> cell_nodes, facet_nodes, node_index;
  std::vector<int> segment, facet_tag;
  std::vector<double> node_x;
  for (std::int32_t c = 0; c < cells; ++c)
  {
    for (int v = 0; v < 4; ++v)
      cell_nodes.push_back(input[dofmap.links(c)[v]]);
    segment.push_back(model.segment->values()[c]);
  }
  const std::vector<std::int32_t>& tagged = model.boundary->indices();
  const auto facet_geometry = dolfinx::mesh::entities_to_geometry(mesh, 2, tagged, false);
  for (std::size_t f = 0; f < tagged.size(); ++f)
    if (tagged[f] < facets)
    {
      for (int v = 0; v < 3; ++v)
        facet_nodes.push_back(input[facet_geometry[3 * f + v]]);
      facet_tag.push_back(model.boundary->values()[f]);
    }
  for (std::size_t n = 0; n < input.size(); ++n)
  {
    node_index.push_back(input[n]);
    for (int k = 0; k < 3; ++k)
      node_x.push_back(x[3 * n + k] / units::mm);
  }
  const auto all_cells = all_gathered(cell_nodes, comm);
  const auto all_facets = all_gathered(facet_nodes, comm);
  const auto all_index = all_gathered(node_index, comm);
  const auto all_x = all_gathered(node_x, comm);

  // Input indices to 0..n-1 in their order (a node shared by ranks once).
  std::vector<std::int64_t> ids = all_index;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  const auto compact = [&ids](std::int64_t id)
  { return std::lower_bound(ids.begin(), ids.end(), id) - ids.begin(); };

  MeshMotion motion;
  motion.nodes.resize(ids.size());
  for (std::size_t n = 0; n < all_index.size(); ++n)
    motion.nodes[compact(all_index[n])] = {all_x[3 * n], all_x[3 * n + 1], all_x[3 * n + 2]};
  // Cells and facets in the order of their sorted nodes: the same order on
  // any partition, so that every sum over them is the same.
  for (std::size_t c = 0; c < all_cells.size() / 4; ++c)
    motion.cells.push_back({compact(all_cells[4 * c]), compact(all_cells[4 * c + 1]),
                            compact(all_cells[4 * c + 2]), compact(all_cells[4 * c + 3])});
  for (std::size_t f = 0; f < all_facets.size() / 3; ++f)
    motion.facets.push_back(
        {compact(all_facets[3 * f]), compact(all_facets[3 * f + 1]),
         compact(all_facets[3 * f + 2])});
  motion.cell_segment = all_gathered(segment, comm);
  motion.facet_tag = all_gathered(facet_tag, comm);
  const auto reorder = [](auto& items, auto& labels)
  {
    std::vector<std::size_t> order(items.size());
    std::iota(order.begin(), order.end(), 0);
    const auto key = [&items](std::size_t i)
    {
      auto k = items[i];
      std::sort(k.begin(), k.end());
      return k;
    };
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
    auto sorted_items = items;
    auto sorted_labels = labels;
    for (std::size_t i = 0; i < order.size(); ++i)
      sorted_items[i] = items[order[i]], sorted_labels[i] = labels[order[i]];
    items = std::move(sorted_items), labels = std::move(sorted_labels);
  };
  reorder(motion.cells, motion.cell_segment);
  reorder(motion.facets, motion.facet_tag);
  motion.t_ms = {0};
  motion.displacement_mm = {std::vector<Vec3>(motion.nodes.size(), Vec3{0, 0, 0})};
  return motion;
}
} // namespace heart
