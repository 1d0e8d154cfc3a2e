// The generic anatomy on meshes, against closed forms. Collective: the same
// tests run serially and under mpirun -np 2.
#include "geometry/aha_segments.h"
#include "geometry/boundary_tags.h"
#include "geometry/cavity_volumes.h"
#include "geometry/heart_model.h"
#include "geometry/mesh_quality.h"

#include <cmath>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/mesh/utils.h>
#include <gtest/gtest.h>
#include <numeric>
#include <set>

using namespace heart;
using Vec3 = std::array<double, 3>;

namespace
{
GenericAnatomy anatomy(const std::vector<std::string>& overrides)
{
  return GenericAnatomy::from_config(Config::load(std::nullopt, overrides));
}

HeartModel model(const GenericAnatomy& g, double size_mm)
{
  return build_heart_model(MPI_COMM_WORLD, g, size_mm, 70, -70);
}

double sum_over_ranks(double v)
{
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return v;
}

double max_over_ranks(double v)
{
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return v;
}

Vec3 cross(const Vec3& a, const Vec3& b)
{
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 unit(const Vec3& a)
{
  const double n = std::sqrt(dot(a, a));
  return {a[0] / n, a[1] / n, a[2] / n};
}

std::vector<double> owned_cell_centroids(const dolfinx::mesh::Mesh& mesh)
{
  std::vector<std::int32_t> cells(mesh.topology().index_map(3)->size_local());
  std::iota(cells.begin(), cells.end(), 0);
  return dolfinx::mesh::compute_midpoints(mesh, 3, cells);
}

Vec3 cell_vector(const dolfinx::fem::Function<double>& f, std::int32_t c)
{
  const int dof = f.function_space()->dofmap()->cell_dofs(c)[0];
  const auto x = f.x()->array();
  return {x[3 * dof], x[3 * dof + 1], x[3 * dof + 2]};
}

double cell_scalar(const dolfinx::fem::Function<double>& f, std::int32_t c)
{
  return f.x()->array()[f.function_space()->dofmap()->cell_dofs(c)[0]];
}
} // namespace

// A hemispherical shell (radii 30 and 40 mm, base z = 0): the transmural
// Laplace problem has the closed form d(r) = (1/a - 1/r) / (1/a - 1/b), since
// its gradient is radial and so has no flux through the base plane.
class SphericalShell : public ::testing::Test
{
protected:
  static constexpr double a = 30, b = 40;
  static void SetUpTestSuite()
  {
    shell = new HeartModel(model(
        anatomy({"geometry.kind=lv", "geometry.endo_short_mm=30", "geometry.endo_long_mm=30",
                 "geometry.epi_short_mm=40", "geometry.epi_long_mm=40", "geometry.base_z_mm=0"}),
        3.0));
  }
  static void TearDownTestSuite() { delete shell; }
  static double exact_depth(double r_mm) { return (1 / a - 1 / r_mm) / (1 / a - 1 / b); }
  static HeartModel* shell;
};
HeartModel* SphericalShell::shell = nullptr;

TEST_F(SphericalShell, FacetTagsCoverTheBoundaryAndNothingElse)
{
  auto& mesh = *shell->mesh;
  mesh.topology_mutable().create_connectivity(2, 3);
  const std::vector<std::int32_t> exterior = dolfinx::mesh::exterior_facet_indices(mesh.topology());
  const std::set<std::int32_t> tagged(shell->boundary->indices().begin(),
                                      shell->boundary->indices().end());
  const std::int32_t owned = mesh.topology().index_map(2)->size_local();
  double missing = 0, extra = 0, exterior_owned = 0;
  for (std::int32_t f : exterior)
    if (f < owned)
      exterior_owned += 1, missing += !tagged.count(f);
  const std::set<std::int32_t> ext(exterior.begin(), exterior.end());
  for (std::int32_t f : tagged)
    extra += f < owned and !ext.count(f);
  EXPECT_GT(sum_over_ranks(exterior_owned), 1000);
  EXPECT_EQ(sum_over_ranks(missing), 0);
  EXPECT_EQ(sum_over_ranks(extra), 0);

  // Each tag lies on its surface: facet midpoints within the chord sagitta.
  const auto& idx = shell->boundary->indices();
  const std::vector<double> mid = dolfinx::mesh::compute_midpoints(mesh, 2, idx);
  double worst = 0;
  for (std::size_t i = 0; i < idx.size(); ++i)
  {
    const Vec3 x = {mid[3 * i] * 1e3, mid[3 * i + 1] * 1e3, mid[3 * i + 2] * 1e3};
    const double r = std::sqrt(dot(x, x));
    const int tag = shell->boundary->values()[i];
    const double miss = tag == tags::base ? std::abs(x[2])
                        : tag == tags::lv_endocardium ? std::abs(r - a)
                        : tag == tags::epicardium     ? std::abs(r - b)
                                                      : 1e9;
    worst = std::max(worst, miss);
  }
  EXPECT_LT(max_over_ranks(worst), 0.3); // mm; sagitta of 3 mm chords ~ 0.04-0.1
}

TEST_F(SphericalShell, TransmuralDepthMatchesTheClosedForm)
{
  const auto centroid = owned_cell_centroids(*shell->mesh);
  double worst = 0;
  for (std::size_t c = 0; c < centroid.size() / 3; ++c)
  {
    const Vec3 x = {centroid[3 * c] * 1e3, centroid[3 * c + 1] * 1e3, centroid[3 * c + 2] * 1e3};
    worst = std::max(worst, std::abs(cell_scalar(*shell->depth, c) - exact_depth(std::sqrt(dot(x, x)))));
  }
  EXPECT_LT(max_over_ranks(worst), 0.02);
}

TEST_F(SphericalShell, FibresFollowTheHelixRuleAndFormAnOrthonormalFrame)
{
  const auto centroid = owned_cell_centroids(*shell->mesh);
  double worst_angle = 0, worst_frame = 0, sum_error = 0, n = 0;
  for (std::size_t c = 0; c < centroid.size() / 3; ++c)
  {
    const Vec3 x = {centroid[3 * c], centroid[3 * c + 1], centroid[3 * c + 2]};
    const Vec3 f = cell_vector(*shell->f0, c), s = cell_vector(*shell->s0, c),
               m = cell_vector(*shell->n0, c);
    for (double e : {std::abs(dot(f, f) - 1), std::abs(dot(s, s) - 1), std::abs(dot(m, m) - 1),
                     std::abs(dot(f, s)), std::abs(dot(f, m)), std::abs(dot(s, m))})
      worst_frame = std::isfinite(e) ? std::max(worst_frame, e) : 1e300;
    // Exact frame of the sphere: radial, circumferential, meridional.
    // Towards the apex the long axis is nearly normal to the wall and its
    // projection, hence the helix angle, is ill-conditioned: measure where the
    // summary does, on the basal and mid-ventricular levels.
    const int level = shell->level->values()[c];
    if (level != basal and level != mid_ventricular)
      continue;
    const Vec3 e_r = unit(x);
    const Vec3 e_c = unit(cross({0, 0, 1}, e_r));
    const Vec3 e_l = cross(e_r, e_c);
    double helix = std::atan2(dot(f, e_l), dot(f, e_c)) * 180 / M_PI;
    if (helix > 90)
      helix -= 180;
    if (helix <= -90)
      helix += 180;
    const double expected = 70 - 140 * exact_depth(std::sqrt(dot(x, x)) * 1e3);
    worst_angle = std::max(worst_angle, std::abs(helix - expected));
    sum_error += std::abs(helix - expected);
    n += 1;
  }
  EXPECT_LT(max_over_ranks(worst_frame), 1e-12);
  // A wrong rule or frame shows as a systematic error of tens of degrees; the
  // discretisation leaves a mean error well under a degree (measured 0.7) and,
  // per cell, a P1 gradient direction error of order h / R = 0.1 rad (6 deg;
  // measured 8).
  EXPECT_LT(sum_over_ranks(sum_error) / sum_over_ranks(n), 1.0); // mean, deg
  EXPECT_LT(max_over_ranks(worst_angle), 12.0);                  // deg
}

TEST_F(SphericalShell, VolumesMatchTheHemispheres)
{
  const Volumes v = measure_volumes(*shell);
  const double mm3 = 1e-9;
  EXPECT_NEAR(v.lv_cavity / (2.0 / 3 * M_PI * a * a * a * mm3), 1, 0.01);
  EXPECT_NEAR(v.myocardium / (2.0 / 3 * M_PI * (b * b * b - a * a * a) * mm3), 1, 0.01);
  EXPECT_EQ(v.rv_cavity, 0);
}

TEST(DefaultLv, VolumesWithinTwoPercentOfTheTruncatedEllipsoids)
{
  const GenericAnatomy g = anatomy({"geometry.kind=lv"});
  const HeartModel m = model(g, Config().real("mesh.size_mm"));
  const Volumes v = measure_volumes(m);
  EXPECT_NEAR(v.lv_cavity / (g.lv_cavity_volume() * 1e-9), 1, 0.02);
  EXPECT_NEAR(v.myocardium / (g.lv_wall_volume() * 1e-9), 1, 0.02);
  EXPECT_GE(mesh_quality(*m.mesh).min, 0.2); // no sliver
}

TEST(DefaultBiventricle, QualitySegmentsSurfacesAndVolumes)
{
  const GenericAnatomy g = anatomy({});
  const HeartModel m = model(g, Config().real("mesh.size_mm"));
  const QualityStatistics q = mesh_quality(*m.mesh);
  EXPECT_GE(q.mean, 0.67); // the paper's mesh: 0.674
  EXPECT_GE(q.min, 0.2);   // no sliver

  std::vector<double> count(19, 0);
  const std::int32_t owned = m.mesh->topology().index_map(3)->size_local();
  for (std::int32_t c = 0; c < owned; ++c)
    count[m.segment->values()[c]] += 1;
  for (int s = 1; s <= 18; ++s)
    EXPECT_GT(sum_over_ranks(count[s]), 50) << "segment " << s;
  for (int tag : {tags::lv_endocardium, tags::rv_endocardium, tags::epicardium, tags::base})
    EXPECT_GT(sum_over_ranks(m.boundary->find(tag).size()), 50) << "facet tag " << tag;

  const Volumes v = measure_volumes(m);
  EXPECT_NEAR(v.lv_cavity / (g.lv_cavity_volume() * 1e-9), 1, 0.02);
  EXPECT_NEAR(v.rv_cavity / m.reference_rv_cavity, 1, 0.02);
  EXPECT_NEAR(v.myocardium / m.reference_wall, 1, 0.02);

  // Septal cells (segments 2, 3, 8, 9) lie between the LV axis and the RV.
  const auto centroid = owned_cell_centroids(*m.mesh);
  double wrong_side = 0;
  for (std::int32_t c = 0; c < owned; ++c)
  {
    const int s = m.segment->values()[c];
    if (s == 2 or s == 3 or s == 8 or s == 9)
      wrong_side += centroid[3 * c] <= 0;
  }
  EXPECT_EQ(sum_over_ranks(wrong_side), 0);
}

// At 2.5 mm gmsh leaves a sliver with all four vertices on the endocardium,
// where the transmural depth has no gradient: the frame must stay finite.
TEST(FineLv, FibreFrameIsFiniteAndUnitInEveryCell)
{
  const HeartModel m = model(anatomy({"geometry.kind=lv"}), 2.5);
  const std::int32_t owned = m.mesh->topology().index_map(3)->size_local();
  double bad = 0;
  for (std::int32_t c = 0; c < owned; ++c)
    for (const auto* f : {m.f0.get(), m.s0.get(), m.n0.get()})
    {
      const Vec3 v = cell_vector(*f, c);
      bad += !(std::abs(dot(v, v) - 1) < 1e-12); // false for NaN too
    }
  EXPECT_EQ(sum_over_ranks(bad), 0);
}
