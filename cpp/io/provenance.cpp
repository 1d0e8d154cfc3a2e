#include "io/provenance.h"
#include "git_commit.h"

#include <dolfinx/common/version.h>
#include <fmt/format.h>
#include <gmsh.h>
#include <petscversion.h>

namespace heart
{
namespace
{
/// The linked library's version: GMSH_API_VERSION in gmsh.h stays at the
/// API's x.y.0 across patch releases.
std::string gmsh_library_version()
{
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
  std::string version;
  gmsh::option::getString("General.Version", version);
  gmsh::finalize();
  return version;
}
} // namespace

const Provenance& provenance()
{
  static const Provenance p = {
      HEART_VERSION, HEART_GIT_COMMIT, DOLFINX_VERSION_STRING,
      fmt::format("{}.{}.{}", PETSC_VERSION_MAJOR, PETSC_VERSION_MINOR, PETSC_VERSION_SUBMINOR),
      gmsh_library_version()};
  return p;
}

nlohmann::json provenance_json()
{
  const Provenance& p = provenance();
  return {{"heart", p.heart},
          {"commit", p.commit},
          {"dolfinx", p.dolfinx},
          {"petsc", p.petsc},
          {"gmsh", p.gmsh}};
}

std::string version_text()
{
  const Provenance& p = provenance();
  return fmt::format("heart {}\ncommit {}\nDOLFINx {}\nPETSc {}\ngmsh {}", p.heart, p.commit,
                     p.dolfinx, p.petsc, p.gmsh);
}
} // namespace heart
