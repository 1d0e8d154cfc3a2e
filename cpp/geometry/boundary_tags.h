#pragma once
// Tags of the boundary facets and of the wall regions; forms/boundary_tags.py
// holds the facets' same numbers for the forms.
namespace heart::tags
{
constexpr int lv_endocardium = 1;
constexpr int rv_endocardium = 2;
constexpr int epicardium = 3;
constexpr int base = 4;

constexpr int lv_wall = 1; ///< LV free wall and septum
constexpr int rv_wall = 2; ///< RV free wall
} // namespace heart::tags
