# The fit's deformable model (paper section 4.4): the mesh as a linear elastic
# body pulled by image forces on its surfaces, advanced in pseudo-time by
# Houbolt's scheme,
#   (K + 2 c M) u_{n+1} = F_n + c M (5 u_n - 4 u_{n-1} + u_{n-2}),  c = rho / dt^2,
# so that one matrix serves every iteration.
from boundary_tags import EPICARDIUM, LV_ENDOCARDIUM, RV_ENDOCARDIUM
from ufl import (Coefficient, Constant, FacetNormal, FunctionSpace, Identity, Mesh,
                 TestFunction, TrialFunction, VectorElement, ds, dx, grad, inner, sym,
                 tetrahedron, tr)

element = VectorElement("Lagrange", tetrahedron, 1)
domain = Mesh(element)
V = FunctionSpace(domain, element)

u, v = TrialFunction(V), TestFunction(V)
force = Coefficient(V)    # image force per unit area on the surfaces (Pa)
history = Coefficient(V)  # 5 u_n - 4 u_{n-1} + u_{n-2} (m)
stiffness = Constant(domain)  # Young's modulus (Pa)
poisson = Constant(domain)
inertia = Constant(domain)    # c (Pa / m^2)

mu = stiffness / (2 * (1 + poisson))
lmbda = stiffness * poisson / ((1 + poisson) * (1 - 2 * poisson))


def strain(w):
    return sym(grad(w))


def stress(w):
    return lmbda * tr(strain(w)) * Identity(3) + 2 * mu * strain(w)


a = inner(stress(u), strain(v)) * dx + 2 * inertia * inner(u, v) * dx
L = inner(force, v) * ds + inertia * inner(history, v) * dx

# Area-weighted outward normals at the nodes of each tagged surface (LV and RV
# endocardium, epicardium), summed over ranks.
n = FacetNormal(domain)
normal_1 = inner(n, v) * ds(LV_ENDOCARDIUM)
normal_2 = inner(n, v) * ds(RV_ENDOCARDIUM)
normal_3 = inner(n, v) * ds(EPICARDIUM)

forms = [a, L, normal_1, normal_2, normal_3]
