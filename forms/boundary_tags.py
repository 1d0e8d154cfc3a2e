# The facet tags of the boundary, a module the forms import:
# cpp/geometry/boundary_tags.h holds the same numbers for the C++ side.
LV_ENDOCARDIUM, RV_ENDOCARDIUM, EPICARDIUM, BASE = 1, 2, 3, 4
