#pragma once
// The LV and RV blood pools of every phase of the short-axis stack (paper
// section 4.1): bright blood against darker myocardium, told apart by a
// Gaussian mixture of intensities; the heart found by its motion over the
// cycle; each pool a connected region, the LV the largest round one (its
// centre line through the stack), followed from phase to phase, the RV the
// most moving region across a septum from it. On the long-axis slices the
// short-axis pools, where the slices cut them, split the blood between the
// two.
#include "imaging/cine_examination.h"
#include <cstdint>
#include <vector>

namespace heart
{
enum PoolLabel : std::uint8_t { no_pool = 0, lv_pool = 1, rv_pool = 2 };

/// The three intensity classes, darkest first: background and lung,
/// myocardium and other tissue, blood.
enum IntensityClass : std::size_t { dark_class = 0, tissue_class = 1, blood_class = 2 };

/// The classes' intensities (indexed by IntensityClass) and the intensity
/// above which a pixel is blood.
struct IntensityMixture
{
  std::array<double, 3> mean, sd, weight;
  double blood_threshold;

  /// Halfway between the dark class and the tissue: what is darker than
  /// the wall.
  double dark_level() const { return 0.5 * (mean[dark_class] + mean[tissue_class]); }
};

struct SlicePools
{
  std::vector<std::vector<std::uint8_t>> labels; ///< per phase, PoolLabel per pixel
  std::vector<double> lv_area_mm2, rv_area_mm2;  ///< per phase
};

struct BloodPools
{
  IntensityMixture mixture;
  /// The LV centre line: a point (the centroid of the first phase's LV
  /// pools) and the stack's normal.
  Vec3 centre, axis;
  std::vector<SlicePools> short_axis; ///< as exam.short_axis
};

BloodPools segment_blood_pools(const CineExamination& exam);

/// Whether short-axis slice `k` shows an LV pool at `phase`: the slices that
/// cut the LV cavity. The placement keeps the heart's base between the last
/// of them and the next (imaging/heart_placement), so these are the slices
/// the model's cavities reach, decided by the pools, not by the side of a
/// slice's plane on which round-off leaves the base (a slice beyond the
/// LV's base shows the RV's outflow tract, which the model does not have).
bool cuts_lv_cavity(const BloodPools& pools, std::size_t k, int phase);

/// The edge of the pixels with `label` in one image of a slice: midway
/// between each of them and each 4-neighbour outside them (patient mm).
std::vector<Vec3> pool_edge(const SliceGeometry& g, const std::vector<std::uint8_t>& labels,
                            PoolLabel label);

/// The centroid of the pixels with `label` in one image of a slice.
Vec3 pool_centroid(const SliceGeometry& g, const std::vector<std::uint8_t>& labels, PoolLabel label);

/// The extent of the LV blood pool along the centre line on a long-axis
/// slice: its lowest and highest pixels along `pools.axis`, and its pixels,
/// those of its bright region on the centre line, atria and all (the
/// placement takes its lowest point, the apex, which may lie beyond the
/// stack). Empty when the slice does not cross the LV.
struct LongAxisPool
{
  Vec3 lowest_point{}, highest_point{}; ///< pixel centres
  std::vector<int> pixels;
};
LongAxisPool long_axis_lv_pool(const CineSlice& slice, const BloodPools& pools, int phase);

/// The LV and RV blood pools of a long-axis slice of `exam` at `phase`
/// (PoolLabel per pixel). On a long-axis slice the two pools and the atria
/// touch through thin septa and open valves, so each blood pixel is the
/// pool's whose short-axis sections, where this slice's plane cuts them,
/// reach it first through blood (the shortest path), and no pool's farther
/// than one short-axis spacing from them.
std::vector<std::uint8_t> long_axis_pools(const CineExamination& exam, const CineSlice& slice,
                                          const BloodPools& pools, int phase);
} // namespace heart
