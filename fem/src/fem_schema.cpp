#include "silo/fem/fem_schema.hpp"

namespace silo::fem {

namespace {

// Lade's (1977) constants (fem/lade.hpp): no defaults, required with fem.material.model = "lade"
// (fem_scene.cpp), refused with any other model. The elasticity is the Janbu keys' (K_ur = N).
void add_lade_schema(Schema& s) {
  s.declare({
      input_file_key("fem.material.lade_file",
                     "Lade's constants from a TOML file with a [lade] table of the fem.material.lade key names "
                     "(data/materials/table1_sand_lade.toml: the benchmark's Table 1 sand), relative to the scene; "
                     "instead of the fem.material.lade keys"),
      number_key("fem.material.lade.collapse_modulus", kDerived, "(0, 1]",
                 "C (Table 1's C_c: 0.00028) of the collapse work W_c = C p_a (f_c/p_a^2)^p"),
      number_key("fem.material.lade.collapse_exponent", kDerived, "(0, 3]",
                 "p (Table 1's C_p: 0.94) of the collapse work"),
      number_key("fem.material.lade.eta1", kDerived, "(0, 1e4]",
                 "eta_1 (Table 1: 28): failure at f_p = (I1^3/I3 - 27)(I1/p_a)^m = eta_1"),
      number_key("fem.material.lade.yield_exponent", kDerived, "[0, 1)",
                 "m (Table 1: 0.093) of the expansive yield surface"),
      number_key("fem.material.lade.potential_s", kDerived, "[0, 1)",
                 "S (Table 1: 0.430) in eta_2 = S f_p + R sqrt(sigma_3/p_a) + t of the plastic potential"),
      number_key("fem.material.lade.potential_r", kDerived, "[-100, 100]", "R (Table 1: 1.0) in eta_2"),
      number_key("fem.material.lade.potential_t", kDerived, "[-100, 100]", "t (Table 1: 0.00) in eta_2"),
      number_key("fem.material.lade.hardening_alpha", kDerived, "[1, 100]",
                 "alpha (Table 1: 3) in q = alpha + beta S of the expansive work hardening"),
      number_key("fem.material.lade.hardening_beta", kDerived, "[-100, 100]",
                 "beta (Table 1: -0.076) in q; -alpha < beta < alpha e^2"),
      number_key("fem.material.lade.peak_work_coefficient", kDerived, "(0, 1e3]",
                 "P (Table 1: 0.24) in the peak expansive work W_peak = P p_a (sigma_3/p_a)^l"),
      number_key("fem.material.lade.peak_work_exponent", kDerived, "[0, 3]", "l (Table 1: 1.25) in W_peak"),
      number_key("fem.material.lade.attraction", 0.0, Dimension::kPressure, "[0, inf)",
                 "shift of every principal stress before Lade's invariants (a tensile strength, Kim & Lade 1988); "
                 "0: Lade 1977 as published"),
  });
}

}  // namespace

// Every key of the "fem" scene kind, once. Geometry and solid keys are core's.
void add_fem_schema(Schema& s) {
  using D = Dimension;
  s.declare({
      input_file_key("fem.material_file",
                     "macro material TOML ([material] table, as silo calibrate writes), relative to the scene; "
                     "replaces solid.density, phi_i, phi_w, phi_r and the fem.material strength and Janbu keys"),
      string_key("fem.material.model", "mohr_coulomb", {"mohr_coulomb", "drucker_prager", "lade", "elastic"},
                 "plasticity: Mohr-Coulomb (benchmark Table 1), Drucker-Prager matched to it in plane "
                 "strain, Lade's (1977) double-hardening model (every fem.material.lade key required; "
                 "filling only), or none"),
      string_key("fem.material.elasticity", "janbu", {"janbu", "linear"},
                 "janbu: E = N p_a (sigma_3/p_a)^n (Table 1); linear: constant fem.material.young"),
      number_key("fem.material.young", 1e7, D::kPressure, "(0, inf)",
                 "Young's modulus of linear elasticity (typical 10 MPa)"),
      number_key(
          "fem.material.poisson", 0.3, "[0, 0.5)",
          "Poisson's ratio nu (Table 1: 0.30; 0.20 for exercise 1); below fem.material.poisson_transition_stress"),
      number_key("fem.material.poisson_transition_stress", 0.0, D::kPressure, "[0, inf)",
                 "major principal compressive stress from which nu is fem.material.poisson_loaded (a poured fill's "
                 "incremental lateral ratio falls once the weight above it exceeds what its deposition locked in: "
                 "silo calibrate's loaded fill test measures both); 0: fem.material.poisson everywhere"),
      number_key("fem.material.poisson_loaded", 0.3, "[0, 0.5)",
                 "Poisson's ratio at and above fem.material.poisson_transition_stress"),
      number_key("fem.material.deposition_ratio", 0.0, "[0, 1)",
                 "lateral ratio of the fill's deposition K_d (cross-anisotropic elasticity: uniaxial vertical strain "
                 "gives sigma_xx = K_d sigma_yy while the constrained and shear moduli stay those of E and nu; "
                 "silo calibrate's fill test measures it as k_fill); 0: isotropic"),
      number_key("fem.material.janbu_number", 960.0, "(0, inf)", "Janbu modulus number N (Table 1: 960)"),
      number_key("fem.material.janbu_exponent", 0.57, "[0, 1]", "Janbu exponent n (Table 1: 0.57)"),
      number_key("fem.material.p_atm", 1e5, D::kPressure, "(0, inf)",
                 "reference pressure p_a of the Janbu law (Table 1: 100 kPa)"),
      number_key("fem.material.sigma3_floor", 1e3, D::kPressure, "(0, inf)",
                 "smallest sigma_3 used in the Janbu modulus, keeps E > 0 at the free surface (typical 1 kPa)"),
      number_key("fem.material.psi", kDerived, D::kAngle, "[0, 90)",
                 "dilatancy angle psi; absent: psi = solid.phi_i (associated flow, Table 1)"),
      number_key("fem.material.cohesion", 0.0, D::kPressure, "[0, inf)", "cohesion c (Table 1: 0)"),
  });

  add_lade_schema(s);
  s.declare({
      string_key("fem.base.condition", "rough", {"rough", "smooth", "frictional"},
                 "rough: no slip (u = 0); smooth: u_y = 0 only; frictional: Coulomb contact with fem.base.phi"),
      number_key("fem.base.phi", kDerived, D::kAngle, "[0, 90)",
                 "base friction angle for a frictional base; absent: solid.phi_w"),

      string_key("fem.loading.method", "gravity", {"gravity", "layers"},
                 "gravity: switched on over the whole body in increments; layers: progressive filling, "
                 "each layer placed stress-free on the current surface (both allowed by the benchmark)"),
      integer_key("fem.loading.gravity_steps", 10, "[1, 10000]",
                  "gravity increments (the Janbu modulus is updated per increment)"),
      integer_key("fem.loading.layers", 20, "[1, 10000]",
                  "layers of progressive filling: the speed-accuracy knob (bench/fem_bench)"),

      integer_key("fem.mesh.nx", 20, "[1, 100000]",
                  "elements across the modelled width (the half width for a half model)"),
      integer_key("fem.mesh.ny", 60, "[1, 100000]", "elements from the bottom to the top surface"),
      number_key("fem.mesh.grading", 3.0, "[1, 100]", "widest / narrowest element column, the narrowest at the walls"),
      string_key("fem.mesh.symmetry", "auto", {"auto", "half", "full"},
                 "auto: half model about x = 0 when the scene is symmetric (a centred outlet), else full "
                 "(geometry.outlet_offset > 0, which refuses half); geometry.shape = \"axisymmetric\" models the "
                 "half-plane 0 <= r <= W/2 only (auto or half)"),
      string_key("fem.mesh.top", "repose", {"repose", "flat"},
                 "top surface: a heap at solid.phi_r with mean height solid.fill_height, or flat"),
      boolean_key("fem.mesh.bbar", true, "B-bar (mean dilatation) 4-node quads; false: plain, locks in plastic flow"),

      number_key("fem.wall.penalty_factor", 100.0, "(0, inf)",
                 "wall contact penalty k_n = factor E_ref / h_wall (typical 100; the wall yields by p / k_n)"),
      number_key("fem.wall.elastic_slip", 0.0, D::kLength, "[0, 1]",
                 "slip along the silo walls that mobilises their friction (stick stiffness mu p / slip); 0: rigid "
                 "stick (the penalty k_n)"),
      number_key("fem.loading.agitated_depth", 0.0, D::kLength, "[0, 1000]",
                 "layered filling: depth below the current surface within which the silo walls hold no friction "
                 "(the surface zone the filling stream keeps agitated); a wall node's friction starts from zero "
                 "shear once the surface is this far above it; 0: friction everywhere"),
      string_key("fem.loading.agitated_depth_from", "none", {"none", "fill_test"},
                 "fill_test: the agitated depth for which an FEM of the material file's fill test column develops "
                 "the wall friction the DEM test measured (fem/include/silo/fem/agitated_depth.hpp); none: "
                 "fem.loading.agitated_depth"),

      string_key("fem.solver.method", "newton", {"newton", "kinsol"},
                 "Newton-Raphson with line search, or SUNDIALS KINSOL on the same residual and tangent"),
      string_key("fem.solver.linear", "auto", {"auto", "klu", "umfpack", "sparse_lu"},
                 "sparse direct solver (symbolic factorisation reused): auto takes UMFPACK, else KLU, else "
                 "Eigen's SparseLU"),
      number_key("fem.solver.tolerance", 1e-9, "(0, 1e-2]",
                 "convergence: |residual| <= tolerance * |external force and reactions|"),
      integer_key("fem.solver.max_iterations", 40, "[1, 10000]", "iterations per load step"),
      integer_key("fem.solver.watchdog", 5, "[0, 100]",
                  "Newton: full steps tolerated without a decrease of the residual before backtracking from where "
                  "they began (Chamberlain et al. 1982); 0: backtracking line search at every iteration"),
      integer_key("fem.solver.fallback_iterations", 400, "[0, 100000]",
                  "discharge: iterations of the pseudo-transient continuation that retries a gate increment the "
                  "Newton variants did not converge, before it is cut back (Kelley & Keyes 1998); 0: no fallback"),

      string_key("fem.analysis", "fill", {"fill", "fill_discharge"},
                 "fill: filling only; fill_discharge: filling, then the outlet opened and flow initiated "
                 "under displacement control of the outlet gate (fem/silo_discharge.hpp)"),
      number_key("fem.discharge.outlet_displacement", 0.1, D::kLength, "(0, inf)",
                 "total downward displacement imposed on the outlet gate (typical 0.1 B)"),
      integer_key("fem.discharge.steps", 20, "[1, 100000]", "increments of the gate displacement"),
      number_key(
          "fem.discharge.flow_threshold", 0.25, "(0, 1]",
          "an element flows when its speed is at least this fraction of the continuity mean speed at its height"),
      number_key("fem.discharge.psi", 0.0, D::kAngle, "[0, 90)",
                 "dilatancy angle during the discharge (typical 0: flowing sand shears at constant volume; at most "
                 "solid.phi_i; see fem/silo_discharge.hpp for its effect)"),
      number_key("fem.discharge.cohesion", kDerived, D::kPressure, "[0, inf)",
                 "cohesion during the discharge; absent: fem.material.cohesion (changing it at the switch can make the "
                 "first increment diverge)"),
      boolean_key("fem.discharge.stop_on_gate_tension", false,
                  "stop the discharge (reported, not converged) when the held gate pulls on the solid by more than "
                  "its tensile strength c cot(phi_i) over the gate; false: warn and flag it (gate_tension_exceeded)"),
      number_key("fem.discharge.residual_tolerance", 0.02, "(0, 1]",
                 "flow initiated: the gate reaction changed by less than this fraction of the filled gate load "
                 "over the last quarter of the steps"),

      string_key("fem.discharge.gate", "held", {"held", "compression_only"},
                 "held: the gate nodes follow the lowered gate (fast; may pull on the solid, flagged by "
                 "gate_tension_exceeded); compression_only: a frictionless unilateral contact lowered with the "
                 "gate, which never pulls (on coarse meshes the solid may hang over the outlet, flagged by "
                 "discharge_solid_hangs; bench/fem_discharge_results.md compares them)"),
      number_key("fem.discharge.pressure_window", 1.0, D::kLength, "[0.05, 100]",
                 "length of the wall windows over which the discharge outputs average the wall pressure (typical "
                 "1 m, about 0.2 W: mesh-objective, where a pointwise peak next to a singularity is not; "
                 "fem/wall_windows.hpp)"),
      string_key("fem.discharge.mode", "quasi_static", {"quasi_static", "dynamic"},
                 "quasi_static: the gate lowered under displacement control to flow initiation "
                 "(fem/silo_discharge.hpp); dynamic: the gate's force released over fem.discharge.dynamic.t_open and "
                 "the solid's motion with its inertia integrated in time by HHT-alpha (fem/dynamic_discharge.hpp)"),
      number_key("fem.discharge.dynamic.dt", 0.005, D::kTime, "(0, 1]",
                 "time step of the dynamic discharge (typical 5 ms: omega dt = 0.1 on the fill's first vertical "
                 "mode on exercise 2; halved where Newton does not converge); at most end_time"),
      number_key("fem.discharge.dynamic.end_time", 2.0, D::kTime, "(0, 1000]",
                 "end of the dynamic discharge after the outlet opens at t = 0"),
      number_key("fem.discharge.dynamic.alpha", -0.05, "[-0.3333333333333333, 0]",
                 "HHT alpha: 0 the trapezoidal rule (conserves energy, but its kinetic energy ran away after 1.4 s on "
                 "exercise 2: bench/fem_dynamic_results.md), below 0 damps the modes with omega dt >> 1 while keeping "
                 "second order (Hilber, Hughes & Taylor 1977); typical -0.05"),
      number_key("fem.discharge.dynamic.t_open", 0.05, D::kTime, "[0, 1000]",
                 "opening time: the gate's force on the solid falls linearly to zero over it (0: sudden, which "
                 "excites every mode of the mesh); at most end_time"),
      number_list_key("fem.discharge.dynamic.report_times", std::vector<double>{0.0, 0.2, 1.0, 2.0, 4.0, 8.0}, D::kTime,
                      "[0, inf)",
                      "instants after the opening whose wall pressures are written (/profiles/t_<t>; the one at 1 s "
                      "also as /profiles/discharge); those after end_time are dropped"),
      number_key("fem.discharge.dynamic.profile_window", 0.1, D::kTime, "[0, 100]",
                 "an instant t > 0 is the mean of the states at the time steps in [t, t + window), as the DEM's "
                 "instants (dem.discharge.profile_window): the fill rings in its elastic modes; 0: the state at t"),
      number_key("fem.discharge.dynamic.rayleigh_mass", 0.0, "[0, inf)",
                 "Rayleigh damping a_M (1/s) of C = a_M M + b_K K_0; 0: none"),
      number_key("fem.discharge.dynamic.rayleigh_stiffness", 0.0, D::kTime, "[0, inf)",
                 "Rayleigh damping b_K of C = a_M M + b_K K_0 (K_0 the elastic stiffness of the filled state); 0: "
                 "none"),
      number_key("fem.discharge.dynamic.max_outlet_drop", 0.1, "(0, 1]",
                 "flag (dynamic_small_strain_exceeded) the first instant the outlet's mean drop exceeds this "
                 "fraction of the fill height: beyond it the small-strain answer near the outlet is no longer the "
                 "material's motion"),
      boolean_key("fem.discharge.dynamic.stop_on_large_drop", false,
                  "end the dynamic discharge at that instant (reported) instead of flagging it only"),
  });

  s.add_kind({"fem",
              {"scene", "geometry", "solid", "fem"},
              "plane-strain FEM filling of a silo (Mohr-Coulomb, Janbu, Coulomb walls; gravity or layers)"});
}

}  // namespace silo::fem
