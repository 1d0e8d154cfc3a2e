#pragma once
// The four surfaces a cardiac image shows and a fit is measured on. The
// epicardium of the mesh is one facet tag; its part on the RV free wall
// (segment 18) is the RV epicardium, the rest the LV's.
#include <array>
#include <string>

namespace heart
{
enum class HeartSurface { lv_endocardium, lv_epicardium, rv_endocardium, rv_epicardium };
inline constexpr std::array<HeartSurface, 4> heart_surfaces
    = {HeartSurface::lv_endocardium, HeartSurface::lv_epicardium, HeartSurface::rv_endocardium,
       HeartSurface::rv_epicardium};

inline std::string name(HeartSurface s)
{
  constexpr std::array<const char*, 4> names
      = {"lv_endocardium", "lv_epicardium", "rv_endocardium", "rv_epicardium"};
  return names[static_cast<int>(s)];
}
} // namespace heart
