#pragma once
// A cine examination rendered from the generic anatomy's own ellipsoids,
// carried into patient space by a known affine map and beating by a known
// law: the exact truth a fit of the generic heart must recover. Blood is
// bright, the wall darker, everything else (lung, and the atria above the
// base) dark, with seeded Gaussian noise.
#include "geometry/affine_map.h"
#include "geometry/generic_anatomy.h"
#include "imaging/cine_contrast.h"
#include "imaging/cine_examination.h"

namespace heart
{
struct PhantomOptions
{
  AffineMap map;              ///< generic (mm) to patient (mm); rigid or with one scale
  int phases = 10;
  double contraction = 0.15;  ///< relative shortening of the cavities' semi-axes at mid-cycle
  int short_axis_slices = 8;  ///< from near the apex to near the base
  int long_axis_slices = 3;   ///< planes through the long axis, evenly turned
  double pixel_mm = 1.5;
  int pixels = 128;
  double noise = 5;           ///< standard deviation of the noise (intensity units)
  unsigned seed = 1;
};

/// The anatomy of `phase`: the cavities' semi-axes shortened by
/// contraction sin^2(pi phase / phases), the epicardia unchanged.
GenericAnatomy phantom_anatomy(const GenericAnatomy& anatomy, const PhantomOptions& options,
                               int phase);

CineExamination render_phantom(const GenericAnatomy& anatomy, const PhantomOptions& options);
} // namespace heart
