#include "io/paraview_view.h"

#include <algorithm>
#include <fmt/format.h>
#include <pugixml.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace heart
{
namespace
{
/// What a file of XDMFFile holds, by kind of grid.
struct SourceGrids
{
  pugi::xml_node topology, geometry; ///< of the grid "mesh"
  std::vector<pugi::xml_node> cell_attributes, facet_grids;
  /// Per function, in the file's order: its attribute at each time.
  std::vector<std::vector<std::pair<std::string, pugi::xml_node>>> functions;
};

std::string elements(pugi::xml_node topology)
{
  return topology.attribute("NumberOfElements").value();
}

SourceGrids read_grids(const pugi::xml_document& doc, const std::string& file)
{
  const pugi::xml_node domain = doc.child("Xdmf").child("Domain");
  SourceGrids grids;
  const pugi::xml_node mesh = domain.find_child_by_attribute("Grid", "Name", "mesh");
  grids.topology = mesh.child("Topology");
  grids.geometry = mesh.child("Geometry");
  if (!grids.topology or !grids.geometry)
    throw std::runtime_error(fmt::format("{}: no grid 'mesh' with a topology and a geometry", file));
  for (pugi::xml_node grid : domain.children("Grid"))
  {
    if (grid == mesh)
      continue;
    if (std::string(grid.attribute("GridType").value()) == "Collection")
    {
      auto& steps = grids.functions.emplace_back();
      for (pugi::xml_node step : grid.children("Grid"))
        steps.emplace_back(step.child("Time").attribute("Value").value(), step.child("Attribute"));
    }
    else if (elements(grid.child("Topology")) == elements(grids.topology)
             and std::string(grid.child("Topology").attribute("TopologyType").value())
                     == grids.topology.attribute("TopologyType").value())
    {
      // Tags on every cell: XDMFFile writes their cells in the mesh's own
      // order (the owned cells of each rank in turn), so the values are a
      // cell attribute of the mesh.
      grids.cell_attributes.push_back(grid.child("Attribute"));
    }
    else
      grids.facet_grids.push_back(grid);
  }
  return grids;
}

/// A new uniform grid on the mesh's topology and geometry.
pugi::xml_node add_mesh_grid(pugi::xml_node parent, const std::string& name,
                             const SourceGrids& grids)
{
  pugi::xml_node grid = parent.append_child("Grid");
  grid.append_attribute("Name") = name.c_str();
  grid.append_attribute("GridType") = "Uniform";
  grid.append_copy(grids.topology);
  grid.append_copy(grids.geometry);
  return grid;
}

pugi::xml_node new_domain(pugi::xml_document& doc)
{
  pugi::xml_node xdmf = doc.append_child("Xdmf");
  xdmf.append_attribute("Version") = "3.0";
  return xdmf.append_child("Domain");
}

void save(const pugi::xml_document& doc, const std::filesystem::path& path)
{
  if (!doc.save_file(path.c_str(), "  "))
    throw std::runtime_error("cannot write " + path.string());
}
} // namespace

void write_paraview_view(const std::filesystem::path& source, const std::filesystem::path& view,
                         const std::optional<std::filesystem::path>& facet_view)
{
  pugi::xml_document doc;
  if (const pugi::xml_parse_result r = doc.load_file(source.c_str()); !r)
    throw std::runtime_error(fmt::format("{}: {}", source.string(), r.description()));
  const SourceGrids grids = read_grids(doc, source.string());

  // Functions written once hold for the whole run; the others make the frames.
  std::vector<pugi::xml_node> fixed = grids.cell_attributes;
  std::vector<std::string> times;
  for (const auto& steps : grids.functions)
  {
    if (steps.size() == 1)
      fixed.push_back(steps.front().second);
    else
      for (const auto& step : steps)
        if (std::find(times.begin(), times.end(), step.first) == times.end())
          times.push_back(step.first);
  }
  std::sort(times.begin(), times.end(),
            [](const std::string& a, const std::string& b) { return std::stod(a) < std::stod(b); });

  const std::string name = view.stem().string();
  pugi::xml_document out;
  pugi::xml_node domain = new_domain(out);
  if (times.empty())
  {
    pugi::xml_node grid = add_mesh_grid(domain, name, grids);
    for (pugi::xml_node a : fixed)
      grid.append_copy(a);
  }
  else
  {
    pugi::xml_node series = domain.append_child("Grid");
    series.append_attribute("Name") = name.c_str();
    series.append_attribute("GridType") = "Collection";
    series.append_attribute("CollectionType") = "Temporal";
    for (const std::string& t : times)
    {
      pugi::xml_node grid = add_mesh_grid(series, name, grids);
      grid.append_child("Time").append_attribute("Value") = t.c_str();
      for (pugi::xml_node a : fixed)
        grid.append_copy(a);
      for (const auto& steps : grids.functions)
        for (const auto& [time, attribute] : steps)
          if (steps.size() > 1 and time == t)
            grid.append_copy(attribute);
    }
  }
  save(out, view);

  if (facet_view)
  {
    pugi::xml_document facets;
    pugi::xml_node facet_domain = new_domain(facets);
    for (pugi::xml_node source_grid : grids.facet_grids)
    {
      pugi::xml_node grid = facet_domain.append_child("Grid");
      grid.append_attribute("Name") = source_grid.attribute("Name").value();
      grid.append_attribute("GridType") = "Uniform";
      grid.append_copy(source_grid.child("Topology"));
      grid.append_copy(grids.geometry);
      grid.append_copy(source_grid.child("Attribute"));
    }
    save(facets, *facet_view);
  }
}
} // namespace heart
