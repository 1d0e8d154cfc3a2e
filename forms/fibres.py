# Rule-based fibre architecture (in the manner of Bayer et al. 2012).
#
# phi_lv is 1 on the LV endocardium and 0 on the RV endocardium and the
# epicardium; phi_rv likewise for the RV. The transmural depth d runs from 0 on
# the endocardium of the cell's own ventricle to 1 on the far side of the wall:
# d = 1 - phi_lv in the LV (free wall and septum), d = 1 - phi_rv in the RV free
# wall (rv_wall = 1 there). In the septum the LV-framed angle at the RV side is
# -endo, which is the same fibre line as +endo in the RV's own frame, so the
# field is consistent through the septum.
#
# Local frame: e_t = grad d / |grad d| (transmural, endo to epi), e_l the long
# axis projected on the wall (apex to base), e_c = e_l x e_t (circumferential).
# Fibre at helix angle alpha(d) = endo + (epi - endo) d:
#   f0 = cos(alpha) e_c + sin(alpha) e_l,  s0 = e_t,  n0 = f0 x s0.
#
# The rule is evaluated at the material points of a displacement degree
# (material_points.py): those of P1 are the cells' centroids (the fibres of
# the mesh), those of P2 the points where its stress is integrated. The
# build compiles this file once per degree (DEGREE = 1, 2).
import material_points
from ufl import (Coefficient, Constant, FiniteElement, FunctionSpace, Mesh,
                 VectorElement, as_vector, conditional, cos, cross, gt, grad,
                 inner, sin, sqrt, tetrahedron)

DEGREE = 1

domain = Mesh(VectorElement("Lagrange", tetrahedron, 1))
P1 = FunctionSpace(domain, FiniteElement("Lagrange", tetrahedron, 1))
DG0 = FunctionSpace(domain, FiniteElement("Discontinuous Lagrange", tetrahedron, 0))

phi_lv = Coefficient(P1)
phi_rv = Coefficient(P1)
rv_wall = Coefficient(DG0)
endo_angle = Constant(domain)  # radians
epi_angle = Constant(domain)   # radians
long_axis = Constant(domain, shape=(3,))  # unit vector, apex to base


def normalise(v):
    return v / sqrt(inner(v, v))


depth = (1 - rv_wall) * (1 - phi_lv) + rv_wall * (1 - phi_rv)
# A cell with all its vertices on one surface (a sliver a fine mesh may hold)
# has no depth gradient: any frame is then as good as another, but a finite one.
g = grad(depth)
e_t = conditional(gt(inner(g, g), 1e-6), normalise(g), long_axis)
e_l_raw = long_axis - inner(long_axis, e_t) * e_t
# At the very apex the wall is normal to the long axis and e_l is undefined;
# any tangent direction is then as good as another.
fallback = as_vector((e_t[1], -e_t[0], 0.0))
e_l = conditional(gt(inner(e_l_raw, e_l_raw), 1e-12), normalise(e_l_raw),
                  normalise(fallback + 1e-12 * as_vector((1.0, 0.0, 0.0))))
e_c = cross(e_l, e_t)
alpha = endo_angle + (epi_angle - endo_angle) * depth
f0 = cos(alpha) * e_c + sin(alpha) * e_l
s0 = e_t
n0 = cross(f0, s0)

points = material_points.points(DEGREE)
expressions = [(f0, points), (s0, points), (n0, points), (depth, points)]
