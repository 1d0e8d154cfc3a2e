// The generic anatomy on meshes, against closed forms. Collective: the same
// tests run serially and under mpirun -np 2.
#include "geometry/aha_segments.h"
#include "geometry/anatomy_volumes.h"
#include "geometry/boundary_tags.h"
#include "geometry/cavity_volumes.h"
#include "geometry/disc_volumes.h"
#include "geometry/fibres.h"
#include "geometry/heart_model.h"
#include "geometry/material_points.h"
#include "geometry/mesh_quality.h"
#include "geometry/surface_normals.h"
#include "geometry/surface_triangles.h"
#include "mechanics/mechanics_problem.h"
#include "hemispherical_shell.h"

#include <basix/quadrature.h>
#include <cmath>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/mesh/utils.h>
#include <gtest/gtest.h>
#include <algorithm>
#include <numeric>
#include <set>

using namespace heart;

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
  static constexpr double a = shell_inner_mm, b = shell_outer_mm;
  static void SetUpTestSuite() { shell = new HeartModel(hemispherical_shell(3.0)); }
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

  // Each tag lies on its surface: a base facet's midpoint on the plane z =
  // 0, a sphere's within the sagitta of its facet's circumcircle, R -
  // sqrt(R^2 - rho^2), of which a facet on the other sphere is hundreds.
  const auto& idx = shell->boundary->indices();
  const std::vector<double> mid = dolfinx::mesh::compute_midpoints(mesh, 2, idx);
  const std::vector<std::int32_t> corners
      = dolfinx::mesh::entities_to_geometry(mesh, 2, idx, false);
  const auto nodes = mesh.geometry().x();
  double worst_base = 0, worst_sphere = 0; // mm; of the sagitta, for the spheres
  for (std::size_t i = 0; i < idx.size(); ++i)
  {
    const Vec3 x = {mid[3 * i] * 1e3, mid[3 * i + 1] * 1e3, mid[3 * i + 2] * 1e3};
    const int tag = shell->boundary->values()[i];
    if (tag == tags::base)
    {
      worst_base = std::max(worst_base, std::abs(x[2]));
      continue;
    }
    ASSERT_TRUE(tag == tags::lv_endocardium or tag == tags::epicardium) << "tag " << tag;
    Triangle t; // the facet's corners
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k)
        t[v][k] = nodes[3 * corners[3 * i + v] + k] * 1e3;
    const Vec3 ab = t[1] - t[0], ac = t[2] - t[0];
    const double circumradius = std::sqrt(dot(ab, ab) * dot(ac, ac) * dot(t[2] - t[1], t[2] - t[1]))
                                / (2 * std::sqrt(dot(cross(ab, ac), cross(ab, ac))));
    const double R = tag == tags::lv_endocardium ? a : b;
    const double sagitta = R - std::sqrt(R * R - circumradius * circumradius);
    worst_sphere = std::max(worst_sphere, std::abs(std::sqrt(dot(x, x)) - R) / sagitta);
  }
  EXPECT_LT(max_over_ranks(worst_base), 1e-9);
  EXPECT_LE(max_over_ranks(worst_sphere), 1 + 1e-6); // gmsh's corners on the sphere: 1 + 2e-7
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
  double worst_tilt = 0, sum_tilt = 0; // deg: the sheet off the radius, the fibre off the wall
  const auto degrees_off = [](double cosine) { return std::acos(std::min(1.0, std::abs(cosine))) * 180 / M_PI; };
  for (std::size_t c = 0; c < centroid.size() / 3; ++c)
  {
    const Vec3 x = {centroid[3 * c], centroid[3 * c + 1], centroid[3 * c + 2]};
    const Vec3 f = cell_vector(*shell->f0, c), s = cell_vector(*shell->s0, c),
               m = cell_vector(*shell->n0, c);
    for (double e : {std::abs(dot(f, f) - 1), std::abs(dot(s, s) - 1), std::abs(dot(m, m) - 1),
                     std::abs(dot(f, s)), std::abs(dot(f, m)), std::abs(dot(s, m))})
      worst_frame = std::isfinite(e) ? std::max(worst_frame, e) : 1e300;
    // Exact frame of the sphere: radial, circumferential, meridional. The
    // sheet is across the wall, along the radius, and the fibre in the wall,
    // everywhere.
    const Vec3 e_r = normalised(x);
    for (double tilt : {degrees_off(dot(s, e_r)), 90 - degrees_off(dot(f, e_r))})
    {
      worst_tilt = std::max(worst_tilt, tilt);
      sum_tilt += tilt / 2;
    }
    // Towards the apex the long axis is nearly normal to the wall and its
    // projection, hence the helix angle, is ill-conditioned: measure where the
    // summary does, on the basal and mid-ventricular levels.
    const int level = shell->level->values()[c];
    if (level != basal and level != mid_ventricular)
      continue;
    const Vec3 e_c = normalised(cross({0, 0, 1}, e_r));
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
  const double mean_tilt = sum_over_ranks(sum_tilt) / sum_over_ranks(double(centroid.size() / 3)),
               most_tilt = max_over_ranks(worst_tilt);
  if (int r; MPI_Comm_rank(MPI_COMM_WORLD, &r) == MPI_SUCCESS and r == 0)
    std::printf("sheet and fibre off the wall's frame: %.2f deg mean, %.2f deg at most\n",
                mean_tilt, most_tilt);
  // A wrong rule or frame shows as a systematic error of tens of degrees; the
  // discretisation leaves a mean error well under a degree (measured 0.7) and,
  // per cell, a P1 gradient direction error of order h / R = 0.1 rad (6 deg;
  // measured 8).
  EXPECT_LT(sum_over_ranks(sum_error) / sum_over_ranks(n), 1.0); // mean, deg
  EXPECT_LT(max_over_ranks(worst_angle), 12.0);                  // deg
  // The sheet along the wall's tangent or the fibre across the wall would be
  // tens of degrees off on average; the P1 gradient's direction leaves 1.6
  // (mean) and 11 (at most) measured.
  EXPECT_LT(mean_tilt, 3.0);  // deg
  EXPECT_LT(most_tilt, 15.0); // deg
}

TEST_F(SphericalShell, VolumesMatchTheHemispheres)
{
  const Volumes v = measure_volumes(*shell);
  const double mm3 = 1e-9;
  EXPECT_NEAR(v.lv_cavity / (2.0 / 3 * M_PI * a * a * a * mm3), 1, 0.01);
  EXPECT_NEAR(v.myocardium / (2.0 / 3 * M_PI * (b * b * b - a * a * a) * mm3), 1, 0.01);
  EXPECT_EQ(v.rv_cavity, 0);
}

// Deformed by u = (F - I) X with F's last row (0, 0, F_zz), the base stays
// in its plane z = 0 and the polyhedral cavity and wall, mapped affinely,
// scale by det F exactly: the cap-free flux of the cavity's volume and the
// wall's int J, through Nanson's J F^-T N, for a P1 and a P2 displacement
// (the affine field is in both).
TEST_F(SphericalShell, AffinelyDeformedVolumesScaleByTheDeterminant)
{
  const double F[3][3] = {{1.2, 0.1, 0.3}, {0.05, 0.9, -0.2}, {0, 0, 1.1}};
  const double det = F[2][2] * (F[0][0] * F[1][1] - F[0][1] * F[1][0]);
  const Volumes before = measure_volumes(*shell);
  for (const int degree : {1, 2})
  {
    auto u = std::make_shared<dolfinx::fem::Function<double>>(displacement_space(*shell, degree));
    u->interpolate(
        [&](auto&& x) -> xt::xarray<double>
        {
          xt::xarray<double> v = xt::zeros<double>({std::size_t(3), x.shape(1)});
          for (std::size_t p = 0; p < x.shape(1); ++p)
            for (int i = 0; i < 3; ++i)
              for (int j = 0; j < 3; ++j)
                v(i, p) += (F[i][j] - (i == j)) * x(j, p);
          return v;
        });
    const Volumes after = measure_volumes(*shell, u);
    EXPECT_NEAR(after.lv_cavity / before.lv_cavity, det, 1e-12) << "P" << degree;
    EXPECT_NEAR(after.myocardium / before.myocardium, det, 1e-12) << "P" << degree;
  }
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

// The outward normal of the wall at its surface nodes against the
// ellipsoids' (into the cavity on the endocardium): the interpolated
// area-weighted normals approach them as the mesh is refined. A point off
// the surface is refused.
TEST(DefaultLv, SurfaceNormalsApproachTheEllipsoidsNormals)
{
  const GenericAnatomy g = anatomy({"geometry.kind=lv"});
  const auto ellipsoid_normal = [](const Ellipsoid& e, const Vec3& p, double sign)
  {
    Vec3 n;
    for (int i = 0; i < 3; ++i)
      n[i] = sign * (p[i] - e.centre[i]) / (e.semi_axes[i] * e.semi_axes[i]);
    return normalised(n);
  };
  std::vector<double> mean_degrees;
  for (double size_mm : {8.0, 4.0})
  {
    const HeartModel m = model(g, size_mm);
    const auto x = m.mesh->geometry().x();
    double sum = 0, count = 0;
    for (const auto& [surface, e, sign] : {std::tuple{HeartSurface::lv_endocardium, &g.lv_endo, -1.0},
                                           std::tuple{HeartSurface::lv_epicardium, &g.lv_epi, 1.0}})
    {
      std::vector<Vec3> points;
      for (std::int32_t n : surface_nodes(m, surface))
        points.push_back({x[3 * n] * 1e3, x[3 * n + 1] * 1e3, x[3 * n + 2] * 1e3});
      const std::vector<Vec3> normals = surface_normals(m, points, 1e-9);
      for (std::size_t i = 0; i < points.size(); ++i)
      {
        const double cosine = std::min(1.0, dot(normals[i], ellipsoid_normal(*e, points[i], sign)));
        sum += std::acos(cosine) * 180 / M_PI, ++count;
      }
    }
    mean_degrees.push_back(sum_over_ranks(sum) / sum_over_ranks(count));
    if (size_mm == 8.0)
    {
      // Half the wall's thickness inside it: off the surface.
      const Vec3 inside = {0.5 * (g.lv_endo.semi_axes[0] + g.lv_epi.semi_axes[0]), 0, 0};
      EXPECT_THROW(surface_normals(m, {inside}, 0.01), InputError);
    }
  }
  // First order at least: half the size, half the error (or less).
  EXPECT_LT(mean_degrees[0], 1.0);
  EXPECT_LT(mean_degrees[1], 0.6 * mean_degrees[0]) << mean_degrees[0] << " then " << mean_degrees[1];
}

// The LV endocardium's sections by planes across its axis against the
// ellipse's area, pi a^2 (1 - z^2 / c^2): the mesh's polygons lie inside the
// ellipsoid by the chords' sag, which falls as the square of the cell size.
// A plane that cuts the base meets the surface's open edge: no closed
// section, and no disc.
TEST(DefaultLv, SectionsAcrossTheAxisEncloseTheEllipsesAreaToSecondOrder)
{
  const GenericAnatomy g = anatomy({"geometry.kind=lv"});
  const double a = g.lv_endo.semi_axes[0], c = g.lv_endo.semi_axes[2];
  const std::vector<double> heights = {-50, -30, -10, 10};
  std::vector<Plane> planes;
  double exact = 0;
  for (double z : heights)
  {
    planes.push_back({{0, 0, z}, {0, 0, 1}});
    exact += M_PI * a * a * (1 - z * z / (c * c));
  }
  std::vector<double> errors;
  for (double size_mm : {6.0, 3.0})
  {
    const HeartModel m = model(g, size_mm);
    const auto endo = surface_triangles(m, HeartSurface::lv_endocardium);
    double area = 0;
    for (const Plane& p : planes)
    {
      const auto section = closed_section_area(endo, p);
      ASSERT_TRUE(section.has_value()) << "at z = " << p.point[2];
      area += *section;
    }
    errors.push_back(std::abs(area / exact - 1));
    EXPECT_NEAR(disc_volume(endo, planes), 20 * area, 1e-9 * area); // 20 mm apart
    const Plane across_base = {{0, 0, g.base_z}, normalised({0.3, 0, 1})};
    EXPECT_FALSE(closed_section_area(endo, across_base).has_value());
  }
  EXPECT_LT(errors[1], 0.01);
  EXPECT_GT(errors[0] / errors[1], 3.0) << errors[0] << " then " << errors[1];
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
  const AnatomyVolumes reference = anatomy_volumes(g);
  EXPECT_NEAR(v.rv_cavity / (reference.rv_cavity * 1e-9), 1, 0.02);
  EXPECT_NEAR(v.myocardium / (reference.wall * 1e-9), 1, 0.02);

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

// The nodes of each of the four surfaces an image shows lie on its
// ellipsoids (the RV endocardium's septal part on the LV epicardium's), and
// the LV's and RV's parts of the epicardium make all of it.
void expect_surfaces_on_their_ellipsoids(const GenericAnatomy& g)
{
  const HeartModel m = model(g, 6);
  const auto x = m.mesh->geometry().x();
  const std::vector<std::pair<HeartSurface, std::vector<const Ellipsoid*>>> surfaces
      = {{HeartSurface::lv_endocardium, {&g.lv_endo}},
         {HeartSurface::lv_epicardium, {&g.lv_epi}},
         {HeartSurface::rv_endocardium, {&*g.rv_endo, &g.lv_epi}},
         {HeartSurface::rv_epicardium, {&*g.rv_epi}}};
  std::set<std::int32_t> epicardium_parts;
  for (const auto& [surface, ellipsoids] : surfaces)
  {
    const std::vector<std::int32_t> nodes = surface_nodes(m, surface);
    double off = 0;
    for (std::int32_t n : nodes)
    {
      double nearest = 1e300;
      for (const Ellipsoid* e : ellipsoids)
        nearest = std::min(nearest, std::abs(e->rho({x[3 * n] * 1e3, x[3 * n + 1] * 1e3, x[3 * n + 2] * 1e3}) - 1));
      off = std::max(off, nearest);
    }
    EXPECT_GT(sum_over_ranks(nodes.size()), 50) << name(surface);
    EXPECT_LT(max_over_ranks(off), 1e-6) << name(surface);
    if (surface == HeartSurface::lv_epicardium or surface == HeartSurface::rv_epicardium)
      epicardium_parts.insert(nodes.begin(), nodes.end());
  }
  const std::int32_t owned = m.mesh->geometry().index_map()->size_local();
  std::set<std::int32_t> epicardium;
  for (std::int32_t n : mesh::entities_to_geometry(*m.mesh, 2, m.boundary->find(tags::epicardium), false))
    if (n < owned)
      epicardium.insert(n);
  EXPECT_EQ(sum_over_ranks(epicardium_parts.size()), sum_over_ranks(epicardium.size()));
  EXPECT_TRUE(std::includes(epicardium.begin(), epicardium.end(), epicardium_parts.begin(),
                            epicardium_parts.end()));

  // Scored against a contour, the LV epicardium is the LV wall's whole outer
  // boundary: the boundary facets on the LV epicardium's ellipsoid, the
  // septum's (tagged RV endocardium) among them, and no other.
  const auto on_lv_epi = [&](const Vec3& p_mm) { return std::abs(g.lv_epi.rho(p_mm) - 1) < 1e-6; };
  const std::vector<Triangle> scored = scored_triangles(m, HeartSurface::lv_epicardium);
  double off_ellipsoid = 0; // counted, not asserted, on each rank: the sums below are collective
  for (const Triangle& t : scored)
    for (const Vec3& p : t)
      off_ellipsoid += !on_lv_epi(p);
  EXPECT_EQ(sum_over_ranks(off_ellipsoid), 0.0);
  double on_ellipsoid = 0;
  const std::int32_t owned_facets = m.mesh->topology().index_map(2)->size_local();
  for (int tag : {tags::lv_endocardium, tags::rv_endocardium, tags::epicardium, tags::base})
  {
    std::vector<std::int32_t> facets;
    for (std::int32_t f : m.boundary->find(tag))
      if (f < owned_facets)
        facets.push_back(f);
    const auto nodes = mesh::entities_to_geometry(*m.mesh, 2, facets, false);
    for (std::size_t f = 0; f < facets.size(); ++f)
    {
      bool all = true;
      for (int v = 0; v < 3; ++v)
      {
        const std::int32_t n = nodes[3 * f + v];
        all = all and on_lv_epi({x[3 * n] * 1e3, x[3 * n + 1] * 1e3, x[3 * n + 2] * 1e3});
      }
      on_ellipsoid += all;
    }
  }
  EXPECT_EQ(sum_over_ranks(on_ellipsoid), static_cast<double>(scored.size()));
}

TEST(DefaultBiventricle, SurfaceNodesLieOnTheirEllipsoids)
{
  expect_surfaces_on_their_ellipsoids(anatomy({}));
}

// Tilted, the RV's surfaces are meshed where Ellipsoid::rho puts them (gmsh
// turns the CAD solids the same way), and the surfaces are told apart.
TEST(TiltedRv, SurfaceNodesLieOnTheirEllipsoids)
{
  const GenericAnatomy g = anatomy({"geometry.rv_tilt_deg=25"});
  ASSERT_EQ(g.rv_endo->tilt_deg, 25);
  // The tilt leans the RV's top towards +y: its endocardium's highest point
  // below the base is anterior.
  EXPECT_LT(g.rv_endo->rho({30, 10, 14}), g.rv_endo->rho({30, -10, 14}));
  expect_surfaces_on_their_ellipsoids(g);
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

// A hemispherical shell only 1.5 cells thick (radii 30 and 40 mm, 6.7 mm
// cells), fibres from +70 to -70 deg: at the 14 material points of P2 the
// fibre is the rule at the point's own transmural depth, the P1 Laplace
// field interpolated there from the cell's vertices (the reference points of
// basix's degree-4 rule, as the forms use), in the frame of the point's
// depth gradient: to round-off. So the points reach across the wall's range
// of angles, which the cells' centroids do not.
TEST(ThinShell, FibresAtTheMaterialPointsFollowTheRuleAtTheirDepth)
{
  const HeartModel shell = model(
      anatomy({"geometry.kind=lv", "geometry.endo_short_mm=30", "geometry.endo_long_mm=30",
               "geometry.epi_short_mm=40", "geometry.epi_long_mm=40", "geometry.base_z_mm=0"}),
      10.0 / 1.5);
  const MaterialPoints points(shell.mesh, 2);
  const PointFibres fibres = fibres_at(shell, points);
  const auto [X, weights] = basix::quadrature::make_quadrature(
      basix::quadrature::type::Default, basix::cell::type::tetrahedron, 4);
  const std::size_t n = weights.size();
  ASSERT_EQ(int(n), points.per_cell());

  const auto phi = shell.fibre_rule->phi_lv->x()->array();
  const auto& phi_dofs = *shell.fibre_rule->phi_lv->function_space()->dofmap();
  const auto dofs = points.point_dofs(*fibres.f0->function_space());
  const auto f_all = fibres.f0->x()->array(), s_all = fibres.s0->x()->array(),
             n_all = fibres.n0->x()->array();
  const auto centroid = owned_cell_centroids(*shell.mesh);
  double worst_angle = 0, worst_frame = 0;
  double point_range[2] = {90, -90}, centroid_range[2] = {90, -90};
  for (std::size_t c = 0; c < centroid.size() / 3; ++c)
  {
    const int level = shell.level->values()[c];
    if (level != basal and level != mid_ventricular) // where the helix angle is defined
      continue;
    const auto vertex = phi_dofs.cell_dofs(c);
    for (std::size_t q = 0; q < n; ++q)
    {
      const double* x = &X[3 * q];
      const double barycentric[4] = {1 - x[0] - x[1] - x[2], x[0], x[1], x[2]};
      double depth = 1;
      for (int i = 0; i < 4; ++i)
        depth -= barycentric[i] * phi[vertex[i]];
      const std::int32_t dof = dofs[c * n + q];
      const auto at = [&](std::span<const double> a) -> Vec3
      { return {a[3 * dof], a[3 * dof + 1], a[3 * dof + 2]}; };
      const Vec3 f = at(f_all), s = at(s_all), m = at(n_all);
      for (double e : {std::abs(dot(f, f) - 1), std::abs(dot(s, s) - 1), std::abs(dot(m, m) - 1),
                       std::abs(dot(f, s)), std::abs(dot(f, m)), std::abs(dot(s, m))})
        worst_frame = std::isfinite(e) ? std::max(worst_frame, e) : 1e300;
      const double along = dot({0, 0, 1}, s);
      const Vec3 e_l = normalised({-along * s[0], -along * s[1], 1 - along * s[2]});
      const Vec3 e_c = cross(e_l, s);
      const double helix = std::atan2(dot(f, e_l), dot(f, e_c)) * 180 / M_PI;
      worst_angle = std::max(worst_angle, std::abs(helix - (70 - 140 * depth)));
      point_range[0] = std::min(point_range[0], helix);
      point_range[1] = std::max(point_range[1], helix);
    }
    const double at_centroid = 70 - 140 * cell_scalar(*shell.depth, c);
    centroid_range[0] = std::min(centroid_range[0], at_centroid);
    centroid_range[1] = std::max(centroid_range[1], at_centroid);
  }
  EXPECT_LT(max_over_ranks(worst_frame), 1e-12);
  EXPECT_LT(max_over_ranks(worst_angle), 1e-9); // deg
  const double point_span = max_over_ranks(point_range[1]) + max_over_ranks(-point_range[0]);
  const double centroid_span = max_over_ranks(centroid_range[1]) + max_over_ranks(-centroid_range[0]);
  std::cout << "helix angles across the wall: " << point_span << " deg at the points, "
            << centroid_span << " deg at the centroids\n";
  EXPECT_GT(point_span, 0.8 * 140);
  EXPECT_GT(point_span, centroid_span + 20);
}
