# The material points of a displacement degree: the quadrature points where
# the mechanics integrates its stress. The fibres and the active law's state
# live there, as fields of a Quadrature element (one value per point), so
# that the stress is integrated from the fibre and the history of each point
# and not from one value per cell.
#
# P1: the strain is constant in a cell and one point, the centroid,
# integrates the stress. P2: the degree-4 rule (14 points) of the stress
# terms. The expressions evaluated at the points use the same rule as the
# element (basix's default), so their values are the element's dofs.
import basix
from ufl import FiniteElement, VectorElement, tetrahedron


def quadrature_degree(degree):
    """The degree of the rule that integrates the stress terms."""
    return 1 if degree == 1 else 2 * degree


def element(degree, dim=None):
    """The Quadrature element of the material points: scalar, or with `dim`
    components."""
    q = quadrature_degree(degree)
    if dim is None:
        return FiniteElement("Quadrature", tetrahedron, q, quad_scheme="default")
    return VectorElement("Quadrature", tetrahedron, q, dim=dim, quad_scheme="default")


def points(degree):
    """The points on the reference tetrahedron, in the element's order."""
    return basix.make_quadrature(basix.quadrature.string_to_type("default"),
                                 basix.CellType.tetrahedron, quadrature_degree(degree))[0]
