#pragma once
// One frame of a simulated beat as geometry an image can be made of: the
// tetrahedra where they are and where their material was when the tags were
// laid, the cavities as closed surfaces, and the four surfaces a cine shows,
// in the motion's frame (mm), which carried() takes into patient space.
#include "geometry/affine_map.h"
#include "geometry/surface_triangles.h"
#include "geometry/tetrahedron.h"
#include "io/mesh_motion_file.h"

namespace heart
{
struct HeartShape
{
  std::vector<Tetrahedron> cells;    ///< current positions
  std::vector<Tetrahedron> material; ///< the same vertices at the tagging frame
  /// LV and RV: the endocardium closed at its basal rim by a fan from the
  /// rim's mean point, every triangle facing out of the blood.
  std::array<std::vector<Triangle>, 2> cavities;
  /// Per HeartSurface (the epicardium split by the RV free wall's segment).
  std::array<std::vector<Triangle>, 4> surfaces;

  double myocardium_volume() const; ///< mm^3
  double cavity_volume(int cavity) const; ///< mm^3 (0 LV, 1 RV)
};

/// The motion moved by `map`: nodes mapped, displacements turned and scaled.
MeshMotion carried(const MeshMotion& motion, const AffineMap& map);

/// The heart of `frame`, tags laid at `tagged_frame`.
HeartShape heart_shape(const MeshMotion& motion, int frame, int tagged_frame);

/// The frame of a heart mesh (mm, the motion's reference configuration):
/// the basal plane from the base facets, the LV apex (the LV endocardium's
/// point farthest below it), and the unit direction from the LV's axis to
/// the RV cavity.
struct HeartFrame
{
  Vec3 base_point, base_normal; ///< the normal points from the apex to the base
  Vec3 lv_rim_centre;           ///< the mean point of the LV endocardium's basal rim
  Vec3 apex;                    ///< of the LV endocardium
  Vec3 rv_direction;            ///< perpendicular to the long axis
};
HeartFrame heart_frame(const MeshMotion& motion);
} // namespace heart
