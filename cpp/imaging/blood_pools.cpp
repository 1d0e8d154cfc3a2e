#include "imaging/blood_pools.h"
#include "imaging/itk_images.h"
#include "imaging/median.h"
#include "imaging/slice_edges.h"
#include "io/errors.h"

#include <itkBinaryBallStructuringElement.h>
#include <itkBinaryMorphologicalOpeningImageFilter.h>
#include <itkConnectedComponentImageFilter.h>
#include <itkExpectationMaximizationMixtureModelEstimator.h>
#include <itkGaussianMixtureModelComponent.h>
#include <itkListSample.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <queue>
#include <spdlog/spdlog.h>

namespace heart
{
using namespace itk_images;

namespace
{
/// Radii (mm) around the moving centre line within which the intensities are
/// sampled for the mixture, and within which the pools are sought (the
/// strongest motion may be at the RV free wall, far from the LV's far side).
constexpr double mixture_radius_mm = 70, search_radius_mm = 110;
/// Smallest pool (mm^2) and largest LV pool, and the most elongated LV
/// section (ratio of the principal axes).
constexpr double min_pool_mm2 = 60, max_lv_mm2 = 5000, max_lv_elongation = 2.2;
/// Smallest and most elongated section (mm^2) that seeds the LV centre line.
constexpr double min_lv_seed_mm2 = 200, max_seed_elongation = 1.5;
/// Half-width (mm) of the band around the LV centre line that the LV pool
/// of a long-axis slice covers.
constexpr double axis_band_mm = 6;
/// The thickest septum (mm) between the two pools.
constexpr double max_septum_mm = 16;

std::vector<float> temporal_sd(const CineSlice& s)
{
  const std::size_t n = s.frames.front().size();
  std::vector<float> sd(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    double sum = 0, sum2 = 0;
    for (const auto& f : s.frames)
      sum += f[k], sum2 += double(f[k]) * f[k];
    const double mean = sum / s.phases();
    sd[k] = std::sqrt(std::max(0.0, sum2 / s.phases() - mean * mean));
  }
  return sd;
}

double in_plane_distance(const Vec3& a, const Vec3& b, const Vec3& axis)
{
  const Vec3 d = a - b;
  return norm(d - dot(d, axis) * axis);
}

/// The point of the first slice's plane at the median, along its row and
/// its column, of the points (one per short-axis slice).
Vec3 median_in_plane(const CineExamination& exam, const std::vector<Vec3>& points)
{
  const SliceGeometry& g0 = exam.short_axis.front().geometry;
  std::vector<double> a, b;
  for (const Vec3& x : points)
    a.push_back(dot(x - g0.origin, g0.row)), b.push_back(dot(x - g0.origin, g0.column));
  return g0.origin + median(a) * g0.row + median(b) * g0.column;
}

/// The point of strongest motion in each short-axis slice, smoothed over 8 mm;
/// their median in the plane is the centre line of the heart's moving part.
Vec3 motion_centre(const CineExamination& exam, const std::vector<std::vector<float>>& motion)
{
  std::vector<Vec3> strongest;
  for (std::size_t k = 0; k < exam.short_axis.size(); ++k)
  {
    const SliceGeometry& g = exam.short_axis[k].geometry;
    const auto sd = smoothed(g, motion[k], 8);
    const auto q = std::distance(sd.begin(), std::max_element(sd.begin(), sd.end()));
    strongest.push_back(g.point(q % g.size[0], q / g.size[0]));
  }
  return median_in_plane(exam, strongest);
}

/// Pixel (i, j) of a slice within `radius` of the line.
bool near_line(const SliceGeometry& g, const Vec3& centre, const Vec3& axis, int i, int j,
               double radius)
{
  return in_plane_distance(g.point(i, j), centre, axis) < radius;
}

double gaussian(double x, double mean, double sd)
{
  const double t = (x - mean) / sd;
  return std::exp(-0.5 * t * t) / sd;
}

/// A three-class Gaussian mixture of the intensities near the heart, by ITK's
/// expectation-maximisation estimator, started from the 20/50/90 % quantiles.
IntensityMixture fit_mixture(const CineExamination& exam, const Vec3& centre)
{
  using Measurement = itk::Vector<double, 1>;
  using Sample = itk::Statistics::ListSample<Measurement>;
  auto sample = Sample::New();
  sample->SetMeasurementVectorSize(1);
  std::vector<double> values;
  for (const CineSlice& s : exam.short_axis)
    for (int p = 0; p < s.phases(); p += 4)
      for (int j = 0; j < s.geometry.size[1]; j += 2)
        for (int i = 0; i < s.geometry.size[0]; i += 2)
          if (near_line(s.geometry, centre, exam.short_axis_normal, i, j, mixture_radius_mm))
            values.push_back(s.value(p, i, j));
  for (double v : values)
    sample->PushBack(Measurement(v));
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const double spread = sorted[sorted.size() * 9 / 10] - sorted[sorted.size() / 10];

  using Component = itk::Statistics::GaussianMixtureModelComponent<Sample>;
  auto estimator = itk::Statistics::ExpectationMaximizationMixtureModelEstimator<Sample>::New();
  estimator->SetSample(sample);
  estimator->SetMaximumIteration(300);
  itk::Array<double> proportions(3);
  proportions.Fill(1.0 / 3);
  estimator->SetInitialProportions(proportions);
  std::vector<Component::Pointer> components;
  for (double q : {0.2, 0.5, 0.9})
  {
    itk::Array<double> parameters(2);
    parameters[0] = sorted[static_cast<std::size_t>(q * (sorted.size() - 1))];
    parameters[1] = std::pow(spread / 6, 2);
    components.push_back(Component::New());
    components.back()->SetSample(sample);
    components.back()->SetParameters(parameters);
    estimator->AddComponent(components.back());
  }
  estimator->Update();
  // The classes by increasing mean.
  std::array<int, 3> order{0, 1, 2};
  const auto mean = [&components](int k) { return components[k]->GetFullParameters()[0]; };
  std::sort(order.begin(), order.end(), [&mean](int a, int b) { return mean(a) < mean(b); });
  IntensityMixture m;
  for (int k = 0; k < 3; ++k)
  {
    const auto parameters = components[order[k]]->GetFullParameters();
    m.mean[k] = parameters[0];
    m.sd[k] = std::sqrt(parameters[1]);
    m.weight[k] = estimator->GetProportions()[order[k]];
  }
  // Blood where the bright class is the more probable of the upper two.
  const std::size_t b = blood_class, t = tissue_class;
  double lo = m.mean[t], hi = m.mean[b];
  const auto excess = [&m, b, t](double x)
  { return m.weight[b] * gaussian(x, m.mean[b], m.sd[b]) - m.weight[t] * gaussian(x, m.mean[t], m.sd[t]); };
  for (int it = 0; it < 60; ++it)
  {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) > 0 ? hi : lo) = mid;
  }
  m.blood_threshold = 0.5 * (lo + hi);
  return m;
}

/// A connected bright region of one image.
struct Region
{
  std::vector<int> pixels;
  double area_mm2 = 0, elongation = 0, motion = 0;
  Vec3 centroid;
};

/// The blood of one image near the heart: brighter than `threshold`, within
/// the search radius of the centre line, opened by a disc of one pixel to
/// cut the thin bridges between pools (valves, trabeculae).
MaskImage::Pointer bright_mask(const CineSlice& s, int phase, double threshold, const Vec3& centre,
                               const Vec3& axis)
{
  const SliceGeometry& g = s.geometry;
  std::vector<unsigned char> mask(s.frames[phase].size(), 0);
  for (int j = 0; j < g.size[1]; ++j)
    for (int i = 0; i < g.size[0]; ++i)
      mask[i + j * g.size[0]]
          = s.value(phase, i, j) > threshold && near_line(g, centre, axis, i, j, search_radius_mm);
  using Ball = itk::BinaryBallStructuringElement<unsigned char, 2>;
  Ball ball;
  ball.SetRadius(1);
  ball.CreateStructuringElement();
  auto opening = itk::BinaryMorphologicalOpeningImageFilter<MaskImage, MaskImage, Ball>::New();
  opening->SetInput(make<MaskImage>(g.size, mask));
  opening->SetKernel(ball);
  opening->SetForegroundValue(1);
  opening->Update();
  return opening->GetOutput();
}

std::vector<Region> bright_regions(const CineSlice& s, int phase, const std::vector<float>& motion,
                                   double threshold, const Vec3& centre, const Vec3& axis)
{
  const SliceGeometry& g = s.geometry;
  auto components = itk::ConnectedComponentImageFilter<MaskImage, LabelImage>::New();
  components->SetInput(bright_mask(s, phase, threshold, centre, axis));
  components->Update();
  const auto labels = pixels<unsigned int>(*components->GetOutput());
  const unsigned int count = components->GetObjectCount();
  std::vector<Region> regions(count);
  for (std::size_t k = 0; k < labels.size(); ++k)
    if (labels[k] > 0)
      regions[labels[k] - 1].pixels.push_back(static_cast<int>(k));
  std::vector<Region> kept;
  for (Region& r : regions)
  {
    r.area_mm2 = r.pixels.size() * g.pixel_area();
    if (r.area_mm2 < min_pool_mm2)
      continue;
    double si = 0, sj = 0, sii = 0, sjj = 0, sij = 0;
    for (int k : r.pixels)
    {
      const double i = k % g.size[0], j = k / g.size[0];
      si += i, sj += j, sii += i * i, sjj += j * j, sij += i * j;
      r.motion += motion[k];
    }
    const double n = r.pixels.size();
    si /= n, sj /= n;
    const double cii = sii / n - si * si, cjj = sjj / n - sj * sj, cij = sij / n - si * sj;
    const double mean = 0.5 * (cii + cjj), dev = std::sqrt(0.25 * (cii - cjj) * (cii - cjj) + cij * cij);
    r.elongation = std::sqrt((mean + dev) / std::max(mean - dev, 1e-12));
    r.motion /= n;
    r.centroid = g.point(si, sj);
    kept.push_back(std::move(r));
  }
  return kept;
}

/// The smallest distance (mm) between pixels of two regions of a slice.
double gap_mm(const SliceGeometry& g, const std::vector<int>& a, const std::vector<int>& b)
{
  double gap2 = std::numeric_limits<double>::max();
  for (int p : a)
    for (int q : b)
    {
      const double di = (p % g.size[0] - q % g.size[0]) * g.spacing[0];
      const double dj = (p / g.size[0] - q / g.size[0]) * g.spacing[1];
      gap2 = std::min(gap2, di * di + dj * dj);
    }
  return std::sqrt(gap2);
}

/// The pixels of the convex hull of a region: the endocardial contour as an
/// analyst draws it, around the papillary muscles and trabeculae.
std::vector<int> convex_hull(const SliceGeometry& g, const std::vector<int>& region)
{
  using Point = std::array<long, 2>;
  std::vector<Point> points;
  for (int k : region)
    points.push_back({k % g.size[0], k / g.size[0]});
  std::sort(points.begin(), points.end());
  const auto turn = [](const Point& o, const Point& a, const Point& b)
  { return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]); };
  // Andrew's monotone chain: lower then upper hull, counter-clockwise.
  std::vector<Point> hull(2 * points.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    while (n >= 2 && turn(hull[n - 2], hull[n - 1], points[i]) <= 0)
      --n;
    hull[n++] = points[i];
  }
  for (std::size_t i = points.size() - 1, lower = n + 1; i-- > 0;)
  {
    while (n >= lower && turn(hull[n - 2], hull[n - 1], points[i]) <= 0)
      --n;
    hull[n++] = points[i];
  }
  hull.resize(n - 1);
  std::vector<int> inside;
  const auto [lo, hi] = std::minmax_element(region.begin(), region.end());
  for (long j = *lo / g.size[0]; j <= *hi / g.size[0]; ++j)
    for (long i = 0; i < g.size[0]; ++i)
    {
      bool in = true;
      for (std::size_t e = 0; e < hull.size() && in; ++e)
        in = turn(hull[e], hull[(e + 1) % hull.size()], {i, j}) >= 0;
      if (in)
        inside.push_back(static_cast<int>(i + j * g.size[0]));
    }
  return inside;
}

/// The LV's centre line: through the median (in the plane) of the centroids
/// of the largest round bright region of each short-axis slice's first phase
/// (the LV is round where the RV is a crescent, and larger than the vessels).
Vec3 round_pool_centre(const CineExamination& exam, const std::vector<std::vector<float>>& motion,
                       const IntensityMixture& mixture, const Vec3& roi_centre)
{
  const Vec3 axis = exam.short_axis_normal;
  std::vector<Vec3> centroids;
  for (std::size_t k = 0; k < exam.short_axis.size(); ++k)
  {
    const Region* largest = nullptr;
    const auto regions = bright_regions(exam.short_axis[k], 0, motion[k], mixture.blood_threshold,
                                        roi_centre, axis);
    for (const Region& r : regions)
      if (r.area_mm2 >= min_lv_seed_mm2 && r.area_mm2 < max_lv_mm2
          && r.elongation < max_seed_elongation && (!largest || r.area_mm2 > largest->area_mm2))
        largest = &r;
    if (largest)
      centroids.push_back(largest->centroid);
  }
  if (centroids.empty())
    throw InputError("no round blood pool (an LV section) on any short-axis slice");
  return median_in_plane(exam, centroids);
}

SlicePools segment_slice(const CineSlice& s, const std::vector<float>& motion,
                         const IntensityMixture& mixture, const Vec3& roi_centre,
                         const Vec3& lv_centre, const Vec3& axis)
{
  const SliceGeometry& g = s.geometry;
  SlicePools pools;
  // The LV seed: the centre line, then the LV of the phase before.
  Vec3 seed = lv_centre + dot(g.origin - lv_centre, axis) * axis;
  for (int p = 0; p < s.phases(); ++p)
  {
    std::vector<std::uint8_t> labels(s.frames[p].size(), no_pool);
    const auto regions = bright_regions(s, p, motion, mixture.blood_threshold, roi_centre, axis);
    const Region* lv = nullptr;
    double best = 25; // mm: the LV lies on the centre line
    for (const Region& r : regions)
    {
      const double d = in_plane_distance(r.centroid, seed, axis);
      if (r.area_mm2 < max_lv_mm2 && r.elongation < max_lv_elongation && d < best)
        lv = &r, best = d;
    }
    double lv_area = 0, rv_area = 0;
    if (lv)
    {
      for (int k : convex_hull(g, lv->pixels))
        labels[k] = lv_pool;
      lv_area = std::count(labels.begin(), labels.end(), lv_pool) * g.pixel_area();
      seed = lv->centroid;
      // The RV: the most moving bright region across the septum from the LV.
      const Region* rv = nullptr;
      double score = 0;
      for (const Region& r : regions)
      {
        if (&r == lv || gap_mm(g, r.pixels, lv->pixels) > max_septum_mm)
          continue;
        if (r.motion * r.area_mm2 > score)
          rv = &r, score = r.motion * r.area_mm2;
      }
      if (rv)
      {
        for (int k : rv->pixels)
          labels[k] = rv_pool;
        rv_area = rv->area_mm2;
      }
    }
    pools.labels.push_back(std::move(labels));
    pools.lv_area_mm2.push_back(lv_area);
    pools.rv_area_mm2.push_back(rv_area);
  }
  return pools;
}
} // namespace

LongAxisPool long_axis_lv_pool(const CineSlice& slice, const BloodPools& pools, int phase)
{
  const SliceGeometry& g = slice.geometry;
  const auto regions = bright_regions(slice, phase, temporal_sd(slice),
                                      pools.mixture.blood_threshold, pools.centre, pools.axis);
  // The LV: the region with the most pixels near the centre line.
  const Region* lv = nullptr;
  std::size_t best = 0;
  for (const Region& r : regions)
  {
    std::size_t hits = 0;
    for (int k : r.pixels)
    {
      const Vec3 x = g.point(k % g.size[0], k / g.size[0]);
      hits += in_plane_distance(x, pools.centre, pools.axis) < axis_band_mm;
    }
    if (hits > best)
      lv = &r, best = hits;
  }
  LongAxisPool pool;
  if (!lv)
    return pool;
  pool.pixels = lv->pixels;
  double lowest = std::numeric_limits<double>::max(), highest = std::numeric_limits<double>::lowest();
  for (int k : lv->pixels)
  {
    const Vec3 x = g.point(k % g.size[0], k / g.size[0]);
    const double h = dot(x - pools.centre, pools.axis);
    if (h < lowest)
      lowest = h, pool.lowest_point = x;
    if (h > highest)
      highest = h, pool.highest_point = x;
  }
  return pool;
}

std::vector<std::uint8_t> long_axis_pools(const CineExamination& exam, const CineSlice& slice,
                                          const BloodPools& pools, int phase)
{
  const SliceGeometry& g = slice.geometry;
  const std::vector<unsigned char> blood = itk_images::pixels<unsigned char>(
      *bright_mask(slice, phase, pools.mixture.blood_threshold, pools.centre, pools.axis));
  const std::size_t n = blood.size();
  // Dijkstra from every seed at once: a pixel is the pool's that reaches it
  // first through blood, within one short-axis spacing of the seeds.
  std::vector<double> distance(n, std::numeric_limits<double>::infinity());
  std::vector<std::uint8_t> labels(n, no_pool);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> front;
  for (std::size_t s = 0; s < exam.short_axis.size(); ++s)
  {
    const SliceGeometry& sax = exam.short_axis[s].geometry;
    const auto& sax_labels = pools.short_axis[s].labels[phase];
    for (int k = 0; k < static_cast<int>(sax_labels.size()); ++k)
    {
      if (sax_labels[k] == no_pool)
        continue;
      const auto [i, j, off] = g.pixel(sax.point(k % sax.size[0], k / sax.size[0]));
      const long pi = std::lround(i), pj = std::lround(j);
      if (std::abs(off) >= 0.5 * sax.spacing[0] || pi < 0 || pj < 0 || pi >= g.size[0]
          || pj >= g.size[1])
        continue;
      const int p = static_cast<int>(pi + pj * g.size[0]);
      if (blood[p] && distance[p] > 0)
        distance[p] = 0, labels[p] = sax_labels[k], front.push({0.0, p});
    }
  }
  // A stack has two slices at least (arrange_examination).
  const double reach = std::abs(dot(exam.short_axis[1].geometry.origin
                                        - exam.short_axis[0].geometry.origin,
                                    exam.short_axis_normal));
  while (!front.empty())
  {
    const auto [d, p] = front.top();
    front.pop();
    if (d > distance[p])
      continue;
    const int i = p % g.size[0], j = p / g.size[0];
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di)
      {
        const int a = i + di, b = j + dj;
        if ((di == 0 && dj == 0) || a < 0 || b < 0 || a >= g.size[0] || b >= g.size[1])
          continue;
        const int q = a + b * g.size[0];
        const double step = std::hypot(di * g.spacing[0], dj * g.spacing[1]);
        if (blood[q] && d + step < distance[q] && d + step <= reach)
          distance[q] = d + step, labels[q] = labels[p], front.push({d + step, q});
      }
  }
  return labels;
}

BloodPools segment_blood_pools(const CineExamination& exam)
{
  std::vector<std::vector<float>> motion;
  for (const CineSlice& s : exam.short_axis)
    motion.push_back(temporal_sd(s));
  BloodPools pools;
  pools.axis = exam.short_axis_normal;
  pools.centre = motion_centre(exam, motion);
  pools.mixture = fit_mixture(exam, pools.centre);
  const IntensityMixture& m = pools.mixture;
  spdlog::info("intensity classes: {:.0f} +- {:.0f} ({:.0f} %), {:.0f} +- {:.0f} ({:.0f} %), "
               "{:.0f} +- {:.0f} ({:.0f} %); blood above {:.0f}",
               m.mean[0], m.sd[0], 100 * m.weight[0], m.mean[1], m.sd[1], 100 * m.weight[1],
               m.mean[2], m.sd[2], 100 * m.weight[2], m.blood_threshold);
  const Vec3 lv_centre = round_pool_centre(exam, motion, m, pools.centre);
  for (std::size_t k = 0; k < exam.short_axis.size(); ++k)
    pools.short_axis.push_back(
        segment_slice(exam.short_axis[k], motion[k], m, pools.centre, lv_centre, pools.axis));
  // The LV centre line: through the area-weighted centroid of the first
  // phase's LV pools.
  Vec3 sum{0, 0, 0};
  double area = 0;
  for (std::size_t k = 0; k < exam.short_axis.size(); ++k)
    if (const double a = pools.short_axis[k].lv_area_mm2.front(); a > 0)
    {
      sum = sum + a * pool_centroid(exam.short_axis[k].geometry, pools.short_axis[k].labels.front(), lv_pool);
      area += a;
    }
  if (area == 0)
    throw InputError("no LV blood pool found on any short-axis slice");
  pools.centre = (1 / area) * sum;
  return pools;
}

std::vector<Vec3> pool_edge(const SliceGeometry& g, const std::vector<std::uint8_t>& labels,
                            PoolLabel label)
{
  const auto in = [&](int i, int j)
  { return i >= 0 && j >= 0 && i < g.size[0] && j < g.size[1] && labels[i + j * g.size[0]] == label; };
  std::vector<Vec3> edge;
  for (int j = 0; j < g.size[1]; ++j)
    for (int i = 0; i < g.size[0]; ++i)
      if (in(i, j))
        for (const auto& [ni, nj] : {std::pair{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}})
          if (!in(ni, nj))
            edge.push_back(g.point(0.5 * (i + ni), 0.5 * (j + nj)));
  return edge;
}

bool cuts_lv_cavity(const BloodPools& pools, std::size_t k, int phase)
{
  return pools.short_axis[k].lv_area_mm2[phase] > 0;
}

Vec3 pool_centroid(const SliceGeometry& g, const std::vector<std::uint8_t>& labels, PoolLabel label)
{
  double si = 0, sj = 0, n = 0;
  for (std::size_t k = 0; k < labels.size(); ++k)
    if (labels[k] == label)
      si += k % g.size[0], sj += k / g.size[0], n += 1;
  return g.point(si / n, sj / n);
}
} // namespace heart
