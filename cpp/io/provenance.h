#pragma once
// What made a result: the program's version and git commit, and the versions
// of the libraries it was built with. Printed by `heart --version` and
// written into every summary, so that a result says what produced it.
#include <nlohmann/json.hpp>
#include <string>

namespace heart
{
struct Provenance
{
  std::string heart;   ///< the project's version (CMake project VERSION)
  std::string commit;  ///< git commit of the sources, "-dirty" if modified, or "unknown"
  std::string dolfinx; ///< from the DOLFINx headers
  std::string petsc;   ///< from the PETSc headers
  std::string gmsh;    ///< of the gmsh library linked (its headers carry the API version only)
};

/// The provenance of this build (computed once).
const Provenance& provenance();

/// As a JSON object with the members above.
nlohmann::json provenance_json();

/// The text of `heart --version` (lines, without the last newline).
std::string version_text();
} // namespace heart
