# Volumes of the deformed cavities and of the deformed myocardium.
#
# A cavity is bounded by its endocardium and a flat cap in the basal plane
# (point base_point, unit normal base_normal). With xi = ((x - x_b).n_b) n_b,
# div xi = 1 and xi.n = 0 on the cap, so the cap needs no mesh:
#   V = int_cavity div xi = - int_endo xi . (J F^-T N) dA
# (N points out of the myocardium, i.e. into the cavity). Exact for the
# polyhedral cavity; the base must stay in its plane.
from boundary_tags import LV_ENDOCARDIUM, RV_ENDOCARDIUM
from ufl import (Coefficient, Constant, FacetNormal, FunctionSpace, Identity,
                 Mesh, SpatialCoordinate, TestFunction, VectorElement,
                 derivative, det, ds, dx, grad, inner, inv, tetrahedron)

DEGREE = 1  # of the displacement; the build compiles DEGREE = 1 and 2

domain = Mesh(VectorElement("Lagrange", tetrahedron, 1))
V = FunctionSpace(domain, VectorElement("Lagrange", tetrahedron, DEGREE))

u = Coefficient(V)  # displacement
base_point = Constant(domain, shape=(3,))
base_normal = Constant(domain, shape=(3,))

X = SpatialCoordinate(domain)
N = FacetNormal(domain)
F = Identity(3) + grad(u)
J = det(F)
height = inner(X + u - base_point, base_normal)
flux = -height * J * inner(inv(F).T * N, base_normal)

lv_cavity = flux * ds(LV_ENDOCARDIUM)
rv_cavity = flux * ds(RV_ENDOCARDIUM)
myocardium = J * dx

# dV/du, for the coupling of the cavity pressures with the circulation.
lv_cavity_derivative = derivative(lv_cavity, u, TestFunction(V))
rv_cavity_derivative = derivative(rv_cavity, u, TestFunction(V))

forms = [lv_cavity, rv_cavity, myocardium, lv_cavity_derivative, rv_cavity_derivative]
