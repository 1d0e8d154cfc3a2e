# Large-deformation mechanics of the myocardium, total Lagrangian,
# displacement u: the quasi-static residual (paper eq. 2 without inertia and
# viscosity; heart inflate), below; the heart beat's residual, which adds
# inertia, viscosity and the active law, and the tangent of its time step
# (heart simulate, heart estimate), further down.
#
#   R(u; v) = int P : grad v dX
#           + sum over cavities p_c int_endo_c v . (J F^-T N) dA   (follower pressure)
#           + k_epi int_epi u . v dA                                (pericardium)
#           + int_base K_base u . v dA                              (base springs)
#
# K_base = k_base (I - n_b (x) n_b) + k_base_normal n_b (x) n_b: springs in the
# basal plane and along its normal n_b. The sliding base holds u.n_b by a
# Dirichlet condition (k_base_normal = 0), the Robin base by the normal spring.
#
# P = dW/dF + F (T_a f0 (x) f0): a passive law plus the active fibre tension
# T_a in the second Piola-Kirchhoff stress. Every law has the volumetric
# penalty kappa/2 (J - 1)^2 for near-incompressibility. The Jacobian is
# ufl.derivative of the residual. Constants are SI (Pa, Pa/m).
#
# The fibres, the active tension and the active law's state are fields of
# the material points (material_points.py: the points of the stress rule).
#
# Near-incompressibility has three formulations (FORMULATION):
# "displacement", u alone with the penalty kappa/2 (J - 1)^2 in the energy;
# and two with a pressure p of degree 1 in the perturbed Lagrangian
# W + p (J - 1) - p^2 / (2 kappa), where the stress gains p J F^-T and the
# constraint (J - 1) - p / kappa = 0 joins the residual, tested by q:
# "taylor-hood", u of degree 2 (inf-sup stable), and "p1p1-stabilised", u of
# degree 1, made stable by the Brezzi-Pitkaranta term
# - beta h^2 / mu int grad p . grad q in the constraint (h the cell's
# diameter, mu the law's shear modulus, pressure_stabilisation = beta / mu).
# With compressibility = 1/kappa = 0 the wall is incompressible, J = 1
# weakly. For homogeneous strain all three give the same stress
# (p = kappa (J - 1), grad p = 0), but the mixed ones do not lock.
#
# The build compiles this file once per displacement degree (DEGREE = 1, 2)
# and once for each mixed formulation (Taylor-Hood with DEGREE = 2,
# p1p1-stabilised with DEGREE = 1). In the beat, the previous displacement
# and velocity are fields of the displacement's space: the pressure has no
# history (the residual does not read the previous pressure).
import material_points
from boundary_tags import BASE, EPICARDIUM, LV_ENDOCARDIUM, RV_ENDOCARDIUM
from ufl import (CellDiameter, Coefficient, Constant, as_vector, FacetNormal, FiniteElement,
                 FunctionSpace, Identity, Mesh, MixedElement, TestFunction,
                 TestFunctions, TrialFunction, VectorElement, conditional,
                 derivative, det, diff, ds, dx, exp, grad, gt, inner, inv,
                 outer, split, tetrahedron, tr, variable)

DEGREE = 1
FORMULATION = "displacement"
# Quadrature degrees: the stress terms at the material points (every integral
# that reads a field of the material points must use their rule); mass,
# spring and facet terms are products of two fields of the displacement's
# degree.
STRESS_QUADRATURE = material_points.quadrature_degree(DEGREE)
QUADRATURE = 2 * DEGREE

domain = Mesh(VectorElement("Lagrange", tetrahedron, 1))
V = FunctionSpace(domain, VectorElement("Lagrange", tetrahedron, DEGREE))
Qp = FunctionSpace(domain, material_points.element(DEGREE))
Qp_vector = FunctionSpace(domain, material_points.element(DEGREE, 3))

MIXED = FORMULATION != "displacement"
if MIXED:
    W_mixed = FunctionSpace(domain, MixedElement([
        VectorElement("Lagrange", tetrahedron, DEGREE), FiniteElement("Lagrange", tetrahedron, 1)]))
    w = Coefficient(W_mixed)  # (u, p)
    u, p = split(w)
    v, q = TestFunctions(W_mixed)
    dw = TrialFunction(W_mixed)
    compressibility = Constant(domain)  # 1/kappa
    pressure_stabilisation = Constant(domain)  # beta / mu (1/Pa)
    # The constraint's rows are volumes (m^3): scaled to forces (by mu per
    # mm), so that Newton's stopping test on the residual's norm sees them.
    constraint_scale = Constant(domain)
    # J is of degree 3 (DEGREE - 1) in a cell, q and p of degree 1.
    CONSTRAINT_QUADRATURE = max(3 * (DEGREE - 1) + 1, 2)
else:
    u = Coefficient(V)
    v = TestFunction(V)
du = TrialFunction(V)
f0 = Coefficient(Qp_vector)
s0 = Coefficient(Qp_vector)
n0 = Coefficient(Qp_vector)
active_tension = Coefficient(Qp)

# Mooney-Rivlin; Guccione; Holzapfel-Ogden; volumetric penalty.
c1, c2 = Constant(domain), Constant(domain)
guccione_C, bf, bt, bfs = (Constant(domain) for _ in range(4))
a, b, a_f, b_f, a_s, b_s, a_fs, b_fs = (Constant(domain) for _ in range(8))
kappa = Constant(domain)
# Loads and springs.
lv_pressure, rv_pressure = Constant(domain), Constant(domain)
epi_spring, base_spring, base_normal_spring = Constant(domain), Constant(domain), Constant(domain)
base_normal = Constant(domain, shape=(3,))

I = Identity(3)
F = variable(I + grad(u))
C = F.T * F
E = (C - I) / 2
J = det(F)


def mooney_rivlin():
    I1 = tr(C)
    I2 = (I1**2 - tr(C * C)) / 2
    return c1 * (J**(-2 / 3) * I1 - 3) + c2 * (J**(-4 / 3) * I2 - 3)


def guccione():
    Eff, Ess, Enn = inner(f0, E * f0), inner(s0, E * s0), inner(n0, E * n0)
    Efs, Efn, Esn = inner(f0, E * s0), inner(f0, E * n0), inner(s0, E * n0)
    Q = (bf * Eff**2 + bt * (Ess**2 + Enn**2 + 2 * Esn**2)
         + bfs * 2 * (Efs**2 + Efn**2))
    return guccione_C / 2 * (exp(Q) - 1)


def holzapfel_ogden():
    I1_bar = J**(-2 / 3) * tr(C)
    I4f, I4s, I8fs = inner(f0, C * f0), inner(s0, C * s0), inner(f0, C * s0)
    # Fibres and sheets bear load in tension only.
    fibre = conditional(gt(I4f, 1), a_f / (2 * b_f) * (exp(b_f * (I4f - 1)**2) - 1), 0)
    sheet = conditional(gt(I4s, 1), a_s / (2 * b_s) * (exp(b_s * (I4s - 1)**2) - 1), 0)
    return (a / (2 * b) * (exp(b * (I1_bar - 3)) - 1) + fibre + sheet
            + a_fs / (2 * b_fs) * (exp(b_fs * I8fs**2) - 1))


def volumetric():
    """The energy that holds the volume: the penalty, or the pressure's
    work on J - 1 (p is not a function of F)."""
    if MIXED:
        return p * (J - 1)
    return kappa / 2 * (J - 1)**2


def first_piola(W, fibre_stress=active_tension):
    return diff(W + volumetric(), F) + F * (fibre_stress * outer(f0, f0))


def base_stiffness(in_plane, normal):
    """Tensor of springs (or dampers) on the base: `in_plane` in the basal
    plane, `normal` along the base normal."""
    along = outer(base_normal, base_normal)
    return in_plane * (I - along) + normal * along


def residual(P):
    N = FacetNormal(domain)
    metadata = {"quadrature_degree": QUADRATURE}
    follower = J * inv(F).T * N
    R = (inner(P, grad(v)) * dx(metadata={"quadrature_degree": STRESS_QUADRATURE})
            + lv_pressure * inner(follower, v) * ds(LV_ENDOCARDIUM, metadata=metadata)
            + rv_pressure * inner(follower, v) * ds(RV_ENDOCARDIUM, metadata=metadata)
            + epi_spring * inner(u, v) * ds(EPICARDIUM, metadata=metadata)
            + inner(base_stiffness(base_spring, base_normal_spring) * u, v)
            * ds(BASE, metadata=metadata))
    if MIXED:
        h = CellDiameter(domain)
        R += constraint_scale * (((J - 1) - compressibility * p) * q
                                 - pressure_stabilisation * h**2 * inner(grad(p), grad(q))) * dx(
                                     metadata={"quadrature_degree": CONSTRAINT_QUADRATURE})
    return R


# Bestel-Clement-Sorine active law in a Hill-Maxwell arrangement (paper
# eq. 1), per material point. With |u|+ = max(u, 0):
#   dk_c/dt   = -(alpha |de_c/dt| + |u|) k_c   + k_0 |u|+
#   dtau_c/dt =  k_c de_c/dt - (alpha |de_c/dt| + |u|) tau_c + sigma_0 |u|+
#   sigma_c   =  tau_c + mu de_c/dt + k_c xi_0,   e_1D = f0.E f0 = e_c + e_s,
#   sigma_1D  =  E_s e_s = sigma_c.
# Backward Euler with the absolute values frozen at the previous step leaves
# relations linear in the new e_c, solved in closed form, so that sigma_1D is
# an expression of the current u, the previous state and sigma_0 (whose
# derivative UFL takes). series_compliance = 1/E_s; 0 removes the series
# element (e_c = e_1D).
activation = Coefficient(Qp)      # electrical input u (1/s)
sigma0 = Coefficient(Qp)          # contractility (Pa)
k0 = Coefficient(Qp)              # maximal active stiffness (Pa)
kc_prev, tauc_prev = Coefficient(Qp), Coefficient(Qp)
ec_prev, ec_rate_prev = Coefficient(Qp), Coefficient(Qp)
alpha, mu_active, xi0 = Constant(domain), Constant(domain), Constant(domain)
series_compliance, dt = Constant(domain), Constant(domain)


fibre_strain = inner(f0, E * f0)
# The law's inputs per point besides e_1D, in this order.
law_inputs = (kc_prev, tauc_prev, ec_prev, ec_rate_prev, sigma0, k0)


def bcs_law(e1D, kc_prev, tauc_prev, ec_prev, ec_rate_prev, sigma0, k0):
    """New (k_c, tau_c, e_c, sigma_1D) from the fibre strain e_1D of the
    current displacement and the law's inputs."""
    u_plus = conditional(gt(activation, 0), activation, 0)
    D = 1 + dt * (alpha * abs(ec_rate_prev) + abs(activation))
    kc = (kc_prev + dt * k0 * u_plus) / D
    # tau_c = (tauc_prev + kc (e_c - ec_prev) + dt sigma0 u+) / D, and
    # e_1D - e_c = series_compliance (tau_c + mu (e_c - ec_prev) / dt + kc xi0):
    rest = ((tauc_prev - kc * ec_prev + dt * sigma0 * u_plus) / D - mu_active * ec_prev / dt
            + kc * xi0)
    ec = (e1D - series_compliance * rest) / (1 + series_compliance * (kc / D + mu_active / dt))
    tauc = (tauc_prev + kc * (ec - ec_prev) + dt * sigma0 * u_plus) / D
    return kc, tauc, ec, tauc + mu_active * (ec - ec_prev) / dt + kc * xi0


kc_new, tauc_new, ec_new, sigma_1D = bcs_law(fibre_strain, *law_inputs)
# The law's new state in one evaluation.
law_update = as_vector([kc_new, tauc_new, ec_new, sigma_1D])

# The heart beat: the same residual plus inertia, the viscous pseudo-potential
# W_v = eta/2 tr(Edot^2) and damped springs, with sigma_1D as the active
# fibre stress, discretised in time as a backward-Euler step
#   velocity = (u - u_prev)/dt, acceleration = (velocity - v_prev)/dt,
# where u_prev, v_prev (and the law's inputs) are the time scheme's
# histories and dt its effective step (cpp/mechanics/time_scheme.h): plain
# backward Euler, or one step of a second-order rule.
u_prev, v_prev = Coefficient(V), Coefficient(V)
rho, eta = Constant(domain), Constant(domain)
# The strain rate is sym(F_w^T grad velocity), F_w = I + grad(w u + (1 - w)
# u_prev): with w = 1/2, (E - E_prev)/dt exactly (backward Euler); with w =
# 1, the rate at the step's end (second order).
viscous_weight = Constant(domain)
epi_damping, base_damping, base_normal_damping = Constant(domain), Constant(domain), Constant(domain)


def viscous_residual():
    """The viscous stress F eta dE/dt: the only term of the beat's residual
    in which the previous displacement meets the current one."""
    F_w = I + grad(viscous_weight * u + (1 - viscous_weight) * u_prev)
    velocity_gradient = grad(u - u_prev) / dt
    E_rate = (F_w.T * velocity_gradient + velocity_gradient.T * F_w) / 2
    return inner(F * eta * E_rate, grad(v)) * dx(metadata={"quadrature_degree": STRESS_QUADRATURE})


def motion_residual():
    """Inertia and the dampers: linear in u, u_prev and v_prev, with
    constant coefficients."""
    velocity = (u - u_prev) / dt
    metadata = {"quadrature_degree": QUADRATURE}
    return (rho * inner((velocity - v_prev) / dt, v) * dx(metadata=metadata)
            + epi_damping * inner(velocity, v) * ds(EPICARDIUM, metadata=metadata)
            + inner(base_stiffness(base_damping, base_normal_damping) * velocity, v)
            * ds(BASE, metadata=metadata))


def dynamic_residual(W, fibre_stress=sigma_1D):
    return residual(first_piola(W, fibre_stress)) + viscous_residual() + motion_residual()


def pressure_load(tag):
    """dR/dp of a cavity pressure: the follower load per unit pressure."""
    return inner(J * inv(F).T * FacetNormal(domain), v) * ds(tag, metadata={"quadrature_degree": QUADRATURE})


def mechanical_energy(W):
    """Elastic (passive law, penalty, springs) plus kinetic energy of the
    displacement u moving with velocity v_state (J)."""
    metadata = {"quadrature_degree": QUADRATURE}
    return ((W + kappa / 2 * (J - 1)**2) * dx(metadata={"quadrature_degree": STRESS_QUADRATURE})
            + rho / 2 * inner(v_state, v_state) * dx(metadata=metadata)
            + epi_spring / 2 * inner(u, u) * ds(EPICARDIUM, metadata=metadata)
            + inner(base_stiffness(base_spring, base_normal_spring) * u, u) / 2
            * ds(BASE, metadata=metadata))


v_state = Coefficient(V)


# The tangent of a time step (direct differentiation, paper eq. 11-12). A
# step maps its inputs (the previous displacement and velocity, the law's
# inputs per material point) to the solution u and the law's new state.
# Linearised:
#   dR/du u' = -(dR/du_prev u_prev' + dR/dv_prev v_prev' + dR/dsigma sigma_1D')
#   sigma_1D' = dsigma_1D/dlaw law'  (u fixed),
#   state' = dstate/de_1D e_1D'(u') + dstate/dlaw law'
# with law = (k_c, tau_c, e_c, de_c/dt of the previous step, sigma_0, k_0).
# The law's inputs reach the residual only through the fibre stress of each
# point, and u reaches the law only through the fibre strain e_1D, so the
# law's linearisation is pointwise: the partial derivatives law_partials,
# evaluated at the points. dR/dsigma (one column per point) carries both
# couplings: the rule's integral of a field times the test function of a
# point is its value there times the volume the point stands for (weight
# times |det J|), and the fibre term of the stress is
# (F f0 (x) f0) : grad v sigma_1D, with e_1D'(u') = (F f0 (x) f0) : grad u',
# so that e_1D' = W^-1 dR/dsigma^T u', W the points' volumes
# (point_volumes). Each matrix is assembled once per step and shared
# by all parameters; those of the motion terms (inertia, dampers) only when
# dt changes. The passive law and the penalty depend on u alone, so the
# residual's input derivatives do not depend on the material law. With a
# pressure, the step's solution is (u, p): the matrices' rows are those of
# (v, q) (the constraint's rows of dR/dsigma and dR/du_prev are zero), the
# columns those of the previous displacement's space, and e_1D' reads the
# displacement part of (u', p') alone.
state_test = TestFunction(Qp_vector)
Rdyn_du_prev_viscous = derivative(viscous_residual(), u_prev, du)
Rdyn_du_prev_motion = derivative(motion_residual(), u_prev, du)
Rdyn_dv_prev = derivative(motion_residual(), v_prev, du)
fibre_stress_at_points = Coefficient(Qp)
Rdyn_dsigma = derivative(dynamic_residual(mooney_rivlin(), fibre_stress_at_points),
                         fibre_stress_at_points, TrialFunction(Qp))
point_volumes = inner(as_vector([1.0, 1.0, 1.0]), state_test) * dx(
    metadata={"quadrature_degree": STRESS_QUADRATURE})
# d(k_c, tau_c, e_c, sigma_1D)/d(e_1D, law inputs), output-major.
strain_variable = variable(fibre_strain)
input_variables = [variable(x) for x in law_inputs]
law_partials = as_vector([diff(y, x) for y in bcs_law(strain_variable, *input_variables)
                          for x in (strain_variable, *input_variables)])
lv_pressure_load = pressure_load(LV_ENDOCARDIUM)
rv_pressure_load = pressure_load(RV_ENDOCARDIUM)

P_mooney_rivlin = first_piola(mooney_rivlin())
P_guccione = first_piola(guccione())
P_holzapfel_ogden = first_piola(holzapfel_ogden())

R_mooney_rivlin = residual(P_mooney_rivlin)
R_guccione = residual(P_guccione)
R_holzapfel_ogden = residual(P_holzapfel_ogden)
points = material_points.points(DEGREE)
# Newton's unknown and its direction.
unknown, direction = (w, dw) if MIXED else (u, du)
J_mooney_rivlin = derivative(R_mooney_rivlin, unknown, direction)
J_guccione = derivative(R_guccione, unknown, direction)
J_holzapfel_ogden = derivative(R_holzapfel_ogden, unknown, direction)
Rdyn_mooney_rivlin = dynamic_residual(mooney_rivlin())
Rdyn_guccione = dynamic_residual(guccione())
Rdyn_holzapfel_ogden = dynamic_residual(holzapfel_ogden())
Jdyn_mooney_rivlin = derivative(Rdyn_mooney_rivlin, unknown, direction)
Jdyn_guccione = derivative(Rdyn_guccione, unknown, direction)
Jdyn_holzapfel_ogden = derivative(Rdyn_holzapfel_ogden, unknown, direction)

forms = [R_mooney_rivlin, J_mooney_rivlin, R_guccione, J_guccione,
         R_holzapfel_ogden, J_holzapfel_ogden,
         Rdyn_mooney_rivlin, Jdyn_mooney_rivlin, Rdyn_guccione, Jdyn_guccione,
         Rdyn_holzapfel_ogden, Jdyn_holzapfel_ogden, Rdyn_du_prev_viscous, Rdyn_du_prev_motion,
         Rdyn_dv_prev, Rdyn_dsigma, point_volumes, lv_pressure_load, rv_pressure_load]
expressions = [(P_mooney_rivlin, points), (P_guccione, points), (P_holzapfel_ogden, points)]
# The energy and the law's expressions read the displacement alone: the
# mixed formulations take the law's from the displacement forms of their
# degree, and have no energy form.
if not MIXED:
    energy_mooney_rivlin = mechanical_energy(mooney_rivlin())
    energy_guccione = mechanical_energy(guccione())
    energy_holzapfel_ogden = mechanical_energy(holzapfel_ogden())
    forms += [energy_mooney_rivlin, energy_guccione, energy_holzapfel_ogden]
    expressions += [(law_update, points), (fibre_strain, points), (law_partials, points)]
