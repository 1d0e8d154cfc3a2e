# Laplace problem for the transmural coordinates of the fibre rule:
# -div(grad phi) = 0 with phi prescribed on the endocardia and the epicardium
# and a natural (zero-flux) condition on the base.
from ufl import (Coefficient, FiniteElement, FunctionSpace, Mesh, TestFunction,
                 TrialFunction, VectorElement, dx, grad, inner, tetrahedron)

domain = Mesh(VectorElement("Lagrange", tetrahedron, 1))
P1 = FunctionSpace(domain, FiniteElement("Lagrange", tetrahedron, 1))

phi = TrialFunction(P1)
q = TestFunction(P1)
source = Coefficient(P1)  # zero here; kept so that the right-hand side is a form

a = inner(grad(phi), grad(q)) * dx
L = inner(source, q) * dx
