// The reference of every configuration key (printed by `heart config`).
//
// Geometry defaults: an adult human heart at a low (unloaded) pressure, LV
// cavity 114 ml, RV cavity 118 ml, LV wall 10 mm, RV wall 4 mm (normal adult
// CMR ranges: LV end-diastolic volume about 110-180 ml, RV slightly larger,
// LV wall 6-11 mm, RV wall 3-5 mm; Kawel-Boehm et al., J Cardiovasc Magn
// Reson 17:29, 2015). The RV epicardium meets the LV epicardium 68 degrees
// either side of the septal axis at mid-ventricle.
#include "io/config.h"

namespace heart
{
const std::vector<ConfigKey>& config_schema()
{
  // mechanics.formulation's names, which fit.formulation takes too.
  const std::vector<std::string> formulations = {"displacement", "taylor-hood", "p1p1-stabilised"};
  static const std::vector<ConfigKey> schema = {
      {"geometry.kind", std::string("biv"), "",
       "generic anatomy: 'biv' (LV and RV ellipsoids) or 'lv' (LV alone)",
       {}, {}, false, {"biv", "lv"}},
      {"geometry.endo_short_mm", 25.0, "mm",
       "LV endocardium, short semi-axis (ellipsoid of revolution about z)",
       0.0, {}, true},
      {"geometry.endo_long_mm", 65.0, "mm",
       "LV endocardium, long semi-axis (apex at z = -endo_long_mm)", 0.0, {},
       true},
      {"geometry.epi_short_mm", 35.0, "mm", "LV epicardium, short semi-axis",
       0.0, {}, true},
      {"geometry.epi_long_mm", 75.0, "mm", "LV epicardium, long semi-axis",
       0.0, {}, true},
      {"geometry.base_z_mm", 15.0, "mm",
       "height of the basal cutting plane z = base_z_mm (ellipsoid centres at "
       "z = 0)"},
      {"geometry.rv_offset_mm", 30.0, "mm",
       "biv: distance of the RV ellipsoid centre from the LV axis, along +x "
       "(the septal direction)",
       0.0, {}, true},
      {"geometry.rv_endo_radial_mm", 40.0, "mm",
       "biv: RV endocardium, semi-axis along x (septum to free wall)", 0.0, {},
       true},
      {"geometry.rv_endo_tangential_mm", 34.0, "mm",
       "biv: RV endocardium, semi-axis along y (anterior-inferior)", 0.0, {},
       true},
      {"geometry.rv_endo_long_mm", 55.0, "mm",
       "biv: RV endocardium, long semi-axis along z", 0.0, {}, true},
      {"geometry.rv_epi_radial_mm", 44.0, "mm",
       "biv: RV epicardium, semi-axis along x", 0.0, {}, true},
      {"geometry.rv_epi_tangential_mm", 38.0, "mm",
       "biv: RV epicardium, semi-axis along y", 0.0, {}, true},
      {"geometry.rv_epi_long_mm", 58.0, "mm",
       "biv: RV epicardium, long semi-axis along z", 0.0, {}, true},
      {"geometry.rv_tilt_deg", 0.0, "deg",
       "biv: the RV ellipsoids' long axis turned about x through their centre, its basal end "
       "towards +y (anterior) for a positive angle: the RV leaning over the LV's anterior wall "
       "at the base and under its inferior wall at the apex",
       -60.0, 60.0},
      {"mesh.size_mm", 3.7, "mm",
       "target edge length of the tetrahedra (3.7 mm: about 5,700 nodes and "
       "20,000 cells for the default biv)",
       0.3, 50.0},
      {"fibres.endo_deg", 70.0, "deg",
       "fibre elevation (helix) angle on the endocardium", -90.0, 90.0},
      {"fibres.epi_deg", -70.0, "deg",
       "fibre elevation (helix) angle on the epicardium", -90.0, 90.0},
      {"aha.anchor_deg", 60.0, "deg",
       "lv: angle about z, from +x towards +y, of the anterior RV insertion "
       "that anchors the AHA sectors (biv computes it from the RV geometry)",
       -180.0, 180.0},
      // Mechanics (cpp/mechanics). Passive constants: Mooney-Rivlin chosen
      // so that 2 kPa inflates the default LV by about a third (114 to 150
      // ml, a normal end-diastolic volume). A softer law (c1 = 2 kPa)
      // reaches the inflation limit point of a neo-Hookean shell below 2
      // kPa. Guccione from Guccione et al., J Biomech 28 (1995);
      // Holzapfel-Ogden from Holzapfel & Ogden, Phil Trans R Soc A 367
      // (2009), table 1.
      {"mechanics.degree", std::int64_t(1), "",
       "polynomial degree of the displacement (1 or 2)", 1.0, 2.0},
      {"mechanics.formulation", std::string("p1p1-stabilised"), "",
       "the unknowns: 'displacement' (u alone, the volume held by the "
       "penalty kappa/2 (J - 1)^2; P1 locks), or u and a pressure of degree "
       "1, which do not lock: 'taylor-hood' (u of degree 2; needs "
       "mechanics.degree = 2) or 'p1p1-stabilised' (u of degree 1, "
       "Brezzi-Pitkaranta stabilised)",
       {}, {}, false, formulations},
      {"mechanics.pressure_stabilisation", 0.1, "",
       "p1p1-stabilised: beta of the pressure stabilisation - beta h^2 / mu "
       "int grad p . grad q (h the cell diameter, mu the law's shear modulus)",
       0.0, {}, true},
      {"material.law", std::string("mooney-rivlin"), "", "passive law", {}, {},
       false, {"mooney-rivlin", "guccione", "holzapfel-ogden"}},
      {"material.c1_kpa", 5.0, "kPa", "Mooney-Rivlin c1 (I1bar - 3)", 0.0, {}},
      {"material.c2_kpa", 1.0, "kPa", "Mooney-Rivlin c2 (I2bar - 3)", 0.0, {}},
      {"material.guccione_c_kpa", 0.876, "kPa", "Guccione C", 0.0, {}, true},
      {"material.guccione_bf", 18.48, "", "Guccione b_f (fibre)", 0.0, {}},
      {"material.guccione_bt", 3.58, "", "Guccione b_t (transverse)", 0.0, {}},
      {"material.guccione_bfs", 1.627, "", "Guccione b_fs (fibre-sheet shear)",
       0.0, {}},
      {"material.ho_a_kpa", 0.059, "kPa", "Holzapfel-Ogden a", 0.0, {}, true},
      {"material.ho_b", 8.023, "", "Holzapfel-Ogden b", 0.0, {}, true},
      {"material.ho_af_kpa", 18.472, "kPa", "Holzapfel-Ogden a_f", 0.0, {}},
      {"material.ho_bf", 16.026, "", "Holzapfel-Ogden b_f", 0.0, {}, true},
      {"material.ho_as_kpa", 2.481, "kPa", "Holzapfel-Ogden a_s", 0.0, {}},
      {"material.ho_bs", 11.12, "", "Holzapfel-Ogden b_s", 0.0, {}, true},
      {"material.ho_afs_kpa", 0.216, "kPa", "Holzapfel-Ogden a_fs", 0.0, {}},
      {"material.ho_bfs", 11.436, "", "Holzapfel-Ogden b_fs", 0.0, {}, true},
      {"material.kappa_kpa", 1000.0, "kPa",
       "bulk modulus of the volumetric penalty kappa/2 (J - 1)^2", 0.0, {},
       true},
      {"material.incompressible", false, "",
       "with a pressure unknown (mechanics.formulation): J = 1 exactly (the "
       "pressure a Lagrange multiplier) instead of the penalty of "
       "material.kappa_kpa"},
      {"active.tension_kpa", 0.0, "kPa",
       "uniform active fibre tension T_a (second Piola-Kirchhoff T_a f0 x f0)",
       0.0, {}},
      {"active.segment_tension_kpa", std::vector<double>{}, "kPa",
       "active fibre tension per segment (AHA 1-17, then 18 the RV free "
       "wall); when given, it replaces active.tension_kpa",
       0.0, {}, false, {}, 18},
      // The heart beat (heart simulate). Active law: paper table 1 (alpha,
      // mu, sigma_0, k_0 = sigma_0 / 2, E_s, h, U_lim, v, rho, the second
      // viscosity as eta, T).
      {"active.sigma0_kpa", 100.0, "kPa", "BCS contractility sigma_0 (uniform; meshes/healthy.toml explains the value)", 0.0, {}},
      {"active.segment_sigma0_kpa", std::vector<double>{}, "kPa",
       "sigma_0 per segment (AHA 1-17, then 18 the RV free wall); when given, it "
       "replaces active.sigma0_kpa",
       0.0, {}, false, {}, 18},
      {"active.k0_ratio", 0.5, "", "k_0 = k0_ratio sigma_0", 0.0, {}},
      {"active.alpha", 1.0, "", "BCS alpha (cross-bridge release with strain rate)", 0.0, {}},
      {"active.mu_kpa_s", 0.2, "kPa s", "BCS viscosity mu of the contractile element", 0.0, {}},
      {"active.series_modulus_kpa", 5000.0, "kPa",
       "Hill-Maxwell series element E_s; 0 removes it (e_c = fibre strain)", 0.0, {}},
      {"material.eta_kpa_s", 0.6, "kPa s", "viscosity eta of W_v = eta/2 tr(Edot^2)", 0.0, {}},
      {"material.density_kg_per_m3", 1000.0, "kg/m^3", "density rho", 0.0, {}},
      {"active.xi0", 0.0, "", "BCS xi_0: sigma_c = tau_c + mu de_c/dt + k_c xi_0", {}, {}},
      {"activation.kind", std::string("plane_wave"), "",
       "electrical input: 'plane_wave' (apex to base at activation.speed_m_per_s), "
       "'times_file' (activation times from activation.times_file) or 'input_file' "
       "(one u(t) for the whole heart from activation.input_file)",
       {}, {}, false, {"plane_wave", "times_file", "input_file"}},
      {"activation.times_file", std::string(""), "",
       "CSV with header x_mm,y_mm,z_mm,t_ms: activation times at points; each cell "
       "takes that of the nearest point"},
      {"activation.input_file", std::string(""), "",
       "CSV with header t_s,u_per_s: the electrical input u over one beat (from 0 to "
       "time.period_ms), linear between rows, the same in every cell and beat"},
      {"activation.h_per_mv_s", 0.25, "1/(mV s)", "gain h of u = h (U - U_lim)", 0.0, {}, true},
      {"activation.threshold_mv", -30.0, "mV", "U_lim", {}, {}},
      {"activation.speed_m_per_s", 3.0, "m/s", "speed v of the apex-to-base wave", 0.0, {}, true},
      {"activation.ap_duration_ms", 300.0, "ms", "action potential duration", 0.0, {}, true},
      {"time.dt_ms", 5.0, "ms", "time step", 0.0, 100.0, true},
      {"time.scheme", std::string("two-step"), "",
       "time discretisation of the beat: 'backward-euler' (first order) or 'two-step' "
       "(second order, the two-step methods from the trapezoidal rule to BDF2 by "
       "time.rho_inf; cpp/mechanics/time_scheme.h)",
       {}, {}, false, {"backward-euler", "two-step"}},
      {"time.rho_inf", 0.5, "",
       "two-step: the spectral radius at infinite stiffness (1 the trapezoidal rule, no "
       "numerical damping; 0 BDF2, the most)",
       0.0, 1.0},
      {"time.beats", std::int64_t(1), "", "heart beats to simulate (each starts from the end of the last)", 1.0, 100.0},
      {"time.preload_steps", std::int64_t(2), "",
       "quasi-static load steps of the inflation to the end-diastolic pressures before "
       "the first beat", 1.0, 10000.0},
      {"time.max_halvings", std::int64_t(4), "",
       "a step whose Newton fails is redone in two halves, at most this deep", 0.0, 20.0},
      {"output.every", std::int64_t(4), "", "time steps between frames of motion.xdmf", 1.0, {}},
      {"time.period_ms", 800.0, "ms", "length of a beat", 0.0, {}, true},
      // Circulation: typical adult lumped values (systemic R_p about 1 mmHg
      // s/ml, R_c 0.05, C 1.5 ml/mmHg; pulmonary a tenth of the resistance);
      // the paper's table gives R_p, R_c in a unit that does not survive the
      // text, and no C.
      {"circulation.mode", std::string("windkessel"), "",
       "'windkessel' (valves, Windkessel arteries, atrial pressures) or 'prescribed' "
       "(cavity pressures over one beat from circulation.pressure_file)",
       {}, {}, false, {"windkessel", "prescribed"}},
      {"circulation.pressure_file", std::string(""), "",
       "CSV with header t_s,p_lv_kpa[,p_rv_kpa]: cavity pressures over one beat (from 0 "
       "to time.period_ms), linear between rows, repeated every beat"},
      {"circulation.lv_rp_mmhg_s_per_ml", 1.0, "mmHg s/ml", "systemic peripheral resistance R_p", 0.0, {}, true},
      {"circulation.lv_rc_mmhg_s_per_ml", 0.05, "mmHg s/ml", "systemic characteristic resistance R_c", 0.0, {}},
      {"circulation.lv_c_ml_per_mmhg", 2.0, "ml/mmHg", "systemic compliance C", 0.0, {}, true},
      {"circulation.lv_psv_kpa", 1.0, "kPa", "systemic venous pressure P_sv", {}, {}},
      {"circulation.lv_pat_kpa", 1.0, "kPa", "left atrial pressure (and preload)", {}, {}},
      {"circulation.lv_par0_kpa", 9.5, "kPa", "aortic pressure at the start", {}, {}},
      {"circulation.rv_rp_mmhg_s_per_ml", 0.1, "mmHg s/ml", "pulmonary R_p", 0.0, {}, true},
      {"circulation.rv_rc_mmhg_s_per_ml", 0.02, "mmHg s/ml", "pulmonary R_c", 0.0, {}},
      {"circulation.rv_c_ml_per_mmhg", 4.0, "ml/mmHg", "pulmonary C", 0.0, {}, true},
      {"circulation.rv_psv_kpa", 0.5, "kPa", "pulmonary venous pressure", {}, {}},
      {"circulation.rv_pat_kpa", 0.5, "kPa", "right atrial pressure (and preload)", {}, {}},
      {"circulation.rv_par0_kpa", 2.0, "kPa", "pulmonary arterial pressure at the start", {}, {}},
      {"circulation.valve_conductance_ml_per_s_per_kpa", 1e4, "ml/(s kPa)",
       "conductance K of an open valve (regularised contact)", 0.0, {}, true},
      {"boundary.epi_damping_kpa_s_per_mm", 0.0, "kPa s/mm", "damping of the epicardial springs", 0.0, {}},
      {"boundary.base_damping_kpa_s_per_mm", 0.0, "kPa s/mm", "damping of the in-plane base springs", 0.0, {}},
      {"boundary.base_normal_damping_kpa_s_per_mm", 0.0, "kPa s/mm",
       "damping of the normal base springs (robin base)", 0.0, {}},
      {"load.lv_pressure_kpa", 2.0, "kPa", "LV cavity pressure (follower load)",
       {}, {}},
      {"load.rv_pressure_kpa", 0.5, "kPa", "RV cavity pressure (follower load)",
       {}, {}},
      {"load.steps", std::int64_t(10), "", "load steps from zero to the pressures",
       1.0, 10000.0},
      {"boundary.base", std::string("sliding"), "",
       "base condition: 'fixed' (no motion), 'sliding' (no motion along the "
       "base normal, which must be z; in-plane rigid motions held by "
       "boundary.base_spring_kpa_per_mm) or 'robin' (springs in all directions, "
       "any base plane: boundary.base_spring_kpa_per_mm in the plane, "
       "boundary.base_normal_spring_kpa_per_mm along the normal)",
       {}, {}, false, {"fixed", "sliding", "robin"}},
      {"boundary.base_spring_kpa_per_mm", 0.01, "kPa/mm",
       "in-plane springs on the base for the sliding and robin conditions "
       "(weak: they only remove the in-plane rigid motions)",
       0.0, {}},
      {"boundary.base_normal_spring_kpa_per_mm", 100.0, "kPa/mm",
       "springs along the base normal for the robin condition (about 10 times "
       "the wall's stiffness per area: the base moves 0.2 mm along its normal "
       "at the peak LV pressure of the coarse LV, nearly as the sliding "
       "condition holds it)",
       0.0, {}},
      {"boundary.epi_spring_kpa_per_mm", 0.0, "kPa/mm",
       "Robin springs on the epicardium (pericardium)", 0.0, {}},
      {"solver.linear", std::string("mumps"), "",
       "linear solver of Newton: 'mumps' (direct LU) or 'gamg' (GMRES with "
       "algebraic multigrid and the rigid-body near-null space; for the displacement "
       "formulation it converges for a compressible wall only, at the default kappa GMRES "
       "stalls on its near-incompressibility; for a mixed formulation a Schur-complement "
       "block preconditioner with the multigrid on the displacement block, which converges "
       "at any kappa)",
       {}, {}, false, {"mumps", "gamg"}},
      {"solver.rtol", 1e-10, "", "Newton: residual norm relative to the first",
       0.0, 1.0, true},
      {"solver.atol", 1e-8, "N", "Newton: absolute residual norm (a millionth of the nodal forces)", 0.0, {},
       true},
      {"solver.max_iterations", std::int64_t(25), "",
       "Newton iterations before a load step is halved", 1.0, 1000.0},
      {"solver.min_step_fraction", 1.0 / 64, "",
       "smallest load increment, as a fraction of one load step, before the "
       "run stops with an error",
       0.0, 1.0, true},
      // Observations of a beat (heart observe) and the estimation of sigma_0
      // per group of segments (heart estimate), paper section 6.
      {"observation.nodes", std::int64_t(18), "",
       "observed mesh nodes drawn at random (seeded) over the whole heart", 0.0, {}},
      {"observation.per_group", std::int64_t(1), "",
       "extra observed nodes drawn inside each group of estimation.groups", 0.0, {}},
      {"observation.surfaces", false, "",
       "observe every node of the LV endocardium and the epicardium instead of random nodes"},
      {"observation.every_ms", 10.0, "ms",
       "time between observations (a multiple of time.dt_ms)", 0.0, {}, true},
      {"observation.noise", 0.0, "",
       "Gaussian noise of standard deviation noise x RMS of the clean observations", 0.0, {}},
      {"observation.seed", std::int64_t(1), "", "seed of the observed nodes and of the noise", 0.0, {}},
      {"observation.volumes", false, "",
       "also observe the cavity volume curves (volumes.csv)"},
      {"observation.displacements", true, "",
       "observe the displacement of points (observations.csv)"},
      {"observation.origin", std::string("reference"), "",
       "what the observations are measured from: 'reference' (displacements of material "
       "points from the mesh as read, unloaded; cavity volumes as they are) or 'end-diastole' "
       "(displacements and volume changes from the state the beat starts from, after the "
       "preload: what images measure, as `heart fit` writes them)",
       {}, {}, false, {"reference", "end-diastole"}},
      {"observation.components", std::string("vector"), "",
       "what heart estimate compares of each observed displacement: 'vector' (its three "
       "components) or 'normal' (its component along the outward normal of the heart's surface "
       "at the point, which must lie on the surface: what edges in images measure, as "
       "`heart fit` tracks them)",
       {}, {}, false, {"vector", "normal"}},
      {"estimation.groups", std::vector<std::vector<double>>{}, "",
       "one estimated sigma_0 per group: a list of lists of segment labels (AHA 1-17, 18 "
       "the RV free wall), e.g. [[1, 2, 3], [7]]; segments in no group keep their "
       "configured sigma_0",
       1.0, 18.0},
      {"estimation.initial_kpa", std::vector<double>{51.0}, "kPa",
       "sigma_0 the estimation starts from: one value, or one per group", 0.0, {}, true},
      {"estimation.lower_kpa", 5.0, "kPa", "lower bound of sigma_0", 0.0, {}},
      {"estimation.upper_kpa", 500.0, "kPa", "upper bound of sigma_0", 0.0, {}, true},
      {"estimation.tolerance", 1e-4, "",
       "stop when |theta_n+1 - theta_n| / |theta_n| falls below it", 0.0, 1.0, true},
      {"estimation.max_iterations", std::int64_t(15), "", "Gauss-Newton iterations at most",
       1.0, 1000.0},
      {"estimation.k0_follows_sigma0", true, "",
       "k_0 = active.k0_ratio sigma_0 of the estimated value (else k_0 keeps the configured "
       "sigma_0's)"},
      {"estimation.tangent_solver", std::string("refinement"), "",
       "the tangent's solves with the exact Jacobian of each converged step, all right-hand "
       "sides in one block: 'refinement' (iterative refinement of Newton's kept factorisation, "
       "a fresh one where it contracts slowly) or 'lu' (a fresh factorisation, which Newton "
       "then keeps)",
       {}, {}, false, {"lu", "refinement"}},
      {"estimation.smoothing", 0.0, "",
       "weight lambda of a penalty on the differences of sigma_0 between the groups of "
       "neighbouring LV segments of the bull's-eye: its cost is lambda times the observations' "
       "1/2 |y|^2 when neighbours differ by active.sigma0_kpa on average (0: none)",
       0.0, {}},
      {"fit.affine_iterations", std::int64_t(0), "",
       "iterations of the affine refinement of the placement, by cross-correlation of an "
       "image rasterised from the placed model with the slices (0: none, the default: on the "
       "shared examination it moved the heart away from the analyst's contours)",
       0.0, 10000.0},
      {"fit.affine_voxel_mm", 1.5, "mm", "voxel of the model's image for the affine refinement",
       0.0, {}, true},
      {"fit.affine_band_mm", 5.0, "mm",
       "the affine refinement compares the slice pixels within this distance of the model's "
       "heart (what lies farther, the model does not know)",
       0.0, {}, true},
      {"fit.affine_smoothing_mm", 1.0, "mm",
       "Gaussian smoothing of the model's image (the affine refinement's capture range)", 0.0,
       {}, true},
      {"fit.affine_step_mm", 2.0, "mm",
       "first step of the affine refinement's gradient descent (halved at each turn back)", 0.0,
       {}, true},
      {"fit.rv_width_from_pools", true, "",
       "make the generic RV cavity as wide (its semi-axis along the generic y, across the "
       "septum) as the end-diastolic RV pools show it, before meshing (false: the generic "
       "width)"},
      {"fit.rv_orientation_from_pools", false, "",
       "fit the RV's orientation as well as its width to the end-diastolic RV pools (the "
       "distance from their edge to the model's RV): turn the generic heart about its long "
       "axis (up to 30 degrees) and tilt its RV (geometry.rv_tilt_deg, up to 45 degrees), as "
       "an RV's crescent turns round the LV from base to apex (in place of "
       "fit.rv_width_from_pools' width alone)"},
      {"fit.iterations", std::int64_t(40), "",
       "iterations of the deformable model towards the image edges (0: placement only)", 0.0,
       10000.0},
      {"fit.track_iterations", std::int64_t(15), "",
       "iterations for each later phase, from the phase before (0: the first phase only)", 0.0,
       10000.0},
      {"fit.observed_surfaces", std::string("all"), "",
       "the surfaces whose nodes' tracked motion is written as observations: 'all' (the "
       "endocardia and the epicardium) or 'lv' (the LV endocardium and the LV's part of the "
       "epicardium, where the images' RV is too thin or too faint to track)",
       {}, {}, false, {"all", "lv"}},
      {"fit.forces", std::string("images"), "",
       "what the deformable model is pulled to: 'images' (the cine's edges, the automatic fit) "
       "or 'guide-points' (the analyst's contour points of --reference, each phase's, as a "
       "guide-point fit: how near the generic heart can come to them, not a fit of the images)",
       {}, {}, false, {"images", "guide-points"}},
      {"fit.unload_iterations", std::int64_t(20), "",
       "iterations at most of the unloading: the written mesh is the heart whose preload to "
       "the atrial pressures is the fitted end-diastolic one (0: none, the fitted heart is "
       "the beat's reference)",
       0.0, 1000.0},
      {"fit.unload_tolerance_mm", 0.01, "mm",
       "the unloading stops when no preloaded node is farther than this from its fitted place",
       0.0, {}, true},
      {"fit.formulation", std::string("displacement"), "",
       "mechanics.formulation of the fitted heart's unloading and of patient.toml: the "
       "unloading does not converge with stabilised P1/P1 on the shared examination (its "
       "largest misfit stalls near 5 mm)",
       {}, {}, false, formulations},
      {"fit.iterations_per_stage", std::int64_t(10), "",
       "iterations before the deformable model's rest shape is reset to its current shape "
       "(its elasticity then resists only the further change)",
       1.0, 10000.0},
      {"fit.stiffness_kpa", 3.0, "kPa", "Young's modulus of the deformable model", 0.0, {}, true},
      {"fit.track_stiffness_kpa", 1.5, "kPa",
       "Young's modulus of the deformable model in the tracking, where each phase moves the "
       "surfaces little from the one before (softer: the fitted first phase keeps its mesh "
       "quality, and the later ones follow the wall's thickening)",
       0.0, {}, true},
      {"fit.poisson", 0.3, "", "Poisson's ratio of the deformable model", 0.0, 0.49},
      {"fit.track_poisson", 0.3, "",
       "Poisson's ratio of the deformable model in the tracking; 0.49 (nearly "
       "incompressible) keeps the tracked wall's volume over the cycle, as the myocardium "
       "keeps it",
       0.0, 0.49},
      {"fit.edge_force_kpa_per_mm", 0.03, "kPa/mm",
       "image force on the surfaces per mm between a surface node and its edge", 0.0, {}},
      {"fit.inertia_kpa_per_mm2", 0.05, "kPa/mm^2",
       "rho / dt^2 of Houbolt's scheme: how far one iteration may move", 0.0, {}, true},
      {"fit.search_mm", 8.0, "mm", "reach of the edge search either side of a surface node",
       0.0, {}, true},
      {"fit.slice_reach_mm", 3.0, "mm",
       "a surface node takes the edges of the slices within this distance of it", 0.0, {}, true},
      {"fit.smoothing_mm", 0.5, "mm", "Gaussian smoothing of the images before the edge search",
       0.0, {}, true},
      {"fit.lv_spread_mm", 8.0, "mm",
       "a node of the LV endocardium that finds no edge of its own is pulled by the mean of "
       "the pulls on the LV endocardium around it, with Gaussian weights of this standard "
       "deviation of the distance, so that the surface between the slices moves with them "
       "(0: by its own edges only)",
       0.0, {}},
      {"fit.shift_rounds", std::int64_t(8), "",
       "rounds of estimating each slice's in-plane shift (its breath-hold) from the fitted "
       "end-diastolic heart, correcting it and fitting again from the placement (0: none)",
       0.0, 50.0},
      {"fit.annulus_patch_mm", 12.0, "mm",
       "side of the image patch around each base node near a long-axis slice that is block-"
       "matched from phase to phase, the base pulled to the matches, so that the tracking "
       "follows the valve planes' descent along the walls (0: the base follows the edges only)",
       0.0, {}},
      {"fit.annulus_search_mm", 5.0, "mm",
       "reach of the base's block matching from one phase to the next along each axis of the "
       "slice",
       0.0, {}, true},
      {"fit.annulus_spread_mm", 15.0, "mm",
       "each base node moves as the matched base points near it, with Gaussian weights of "
       "this standard deviation of the distance",
       0.0, {}, true},
      {"fit.annulus_force_kpa_per_mm", 0.06, "kPa/mm",
       "pull on each base node per mm from where the matched base points move it (twice the "
       "edges' pull: the edges and the elastic wall's shortening hold the base back)",
       0.0, {}, true},
      {"fit.annulus_min_correlation", 0.6, "",
       "a base point whose best match correlates less (normalised cross-correlation) is no "
       "longer followed",
       -1.0, 1.0},
      {"fit.edge_window_mm", 2.0, "mm",
       "an edge is the steepest change of intensity within this distance of where the "
       "intensity crosses the level between two tissue classes (0: that crossing)",
       0.0, {}},
      // Synthetic MRI (`heart image`): the defaults image the shared cine
      // examination's stack (6 short-axis slices 17.7 mm apart, 6 mm thick,
      // 1.4 mm pixels).
      {"image.pixel_mm", 1.4, "mm", "pixel size (square pixels)", 0.0, {}, true},
      {"image.field_mm", 280.0, "mm", "field of view (square), centred on the LV's long axis",
       0.0, {}, true},
      {"image.slice_thickness_mm", 6.0, "mm", "slice thickness", 0.0, {}, true},
      {"image.slice_spacing_mm", 17.5, "mm", "distance between short-axis slices", 0.0, {}, true},
      {"image.short_axis_slices", std::int64_t(6), "",
       "short-axis slices, centred between the LV's basal rim and its apex", 2.0, 100.0},
      {"image.long_axis_slices", std::int64_t(3), "",
       "long-axis planes through the LV's axis, the first through the RV, turned evenly", 0.0,
       36.0},
      {"image.rotation_deg", std::vector<double>{20.0, -30.0, 40.0}, "deg",
       "the heart's rotation into the patient frame: about x, then y, then z (degrees)",
       -360.0, 360.0, false, {}, 3},
      {"image.offset_mm", std::vector<double>{-40.0, 25.0, 10.0}, "mm",
       "the heart's translation into the patient frame, after the rotation", {}, {}, false, {},
       3},
      {"image.scale", 1.0, "", "the heart's scaling into the patient frame", 0.0, {}, true},
      {"image.noise", 5.0, "",
       "standard deviation of the complex Gaussian noise (cine: blood 300, myocardium 80, "
       "other tissue 30)",
       0.0, 1000.0},
      {"image.seed", std::int64_t(1), "", "seed of the noise", 0.0, {}},
      {"image.samples", std::int64_t(3), "",
       "samples per pixel side and through the thickness (partial volumes)", 1.0, 8.0},
      {"image.breath_hold_mm", 0.0, "mm",
       "standard deviation of each slice's in-plane shift along its row and its column, as "
       "breath-holds differ (seeded by image.seed)",
       0.0, 50.0},
      {"image.tag_spacing_mm", 8.0, "mm", "spacing of the SPAMM tag grid", 0.0, {}, true},
      {"image.tag_t1_ms", 950.0, "ms",
       "T1 with which the tags fade (native myocardium at 1.5 T: about 950 ms)", 0.0, {}, true},
  };
  return schema;
}
} // namespace heart
