#pragma once
/// Discharge of a plane silo after filling (exercises 2 and 3): the outlet is opened and flow
/// is initiated quasi-statically under displacement control of the outlet.
///
/// Method. The filled state (run_fill) carries the weight over the outlet width B on the closed
/// gate, held like the rest of the base. The gate nodes inside |x| < B/2 are then lowered by a
/// prescribed displacement delta in increments (an "active trapdoor", Terzaghi 1936; the outlet
/// edge stays with the fixed base). The gate reaction R(delta) falls as the solid above arches
/// onto the base and walls; once a plastic mechanism reaches from the outlet into the fill it
/// stays at its residual value. That state ("flow initiated") is what the benchmark compared
/// with DEM at t = 1 s. Why displacement control: releasing the gate outright (a free boundary)
/// has no static solution for a cohesionless solid (nothing holds the material over the
/// outlet), so a load-controlled quasi-static analysis cannot pass the limit state, while under
/// displacement control the limit (residual) reaction is reached with a regular tangent. The
/// flow field is the displacement increment of the last step per unit increment of the outlet
/// displacement (a velocity up to the time scale), which in steady plastic flow has no elastic
/// part. An increment that the watchdog Newton does not converge is retried with backtracking
/// at every iteration, then with pseudo-transient continuation (solve_step_pseudo_transient),
/// and only then cut back; the log names the fallback that converged it. A step that does not
/// converge after its cut-backs ends the analysis and is reported.
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "silo/fem/discharge_flow.hpp"
#include "silo/fem/discharge_pressures.hpp"
#include "silo/fem/silo_fill.hpp"

namespace silo::fem {

struct DischargeOptions {
  double outlet_displacement = 0.1;  ///< total downward displacement of the gate, m (typical 0.1 B)
  int steps = 20;                    ///< increments of the gate displacement
  /// Flowing: speed >= threshold * the continuity mean speed at that height, (B/2) v_gate /
  /// x_wall(z). Typical 0.25: on the exercise meshes the solid in the plug above moves at 0.75-
  /// 0.85 of the mean, the flat bottom's base corner at 0.02-0.2 (bench/ shows the sensitivity).
  double flow_threshold = 0.25;
  double residual_tolerance = 0.02;  ///< flow initiated: R changed by less than this fraction of the
                                     ///< filled gate load over the last quarter of the steps
  int max_cutbacks = 6;              ///< halvings of a step that does not converge
  /// Dilatancy angle during the discharge, rad; NaN keeps the filling's. Typical 0: flowing
  /// sand shears at constant volume (critical state, Schofield & Wroth 1968, ch. 5; Bolton 1986,
  /// Geotechnique 36(1):65-78). Measured (bench/fem_discharge_results.md): with associated flow
  /// (psi = phi = 35 deg) the dilatancy of the sheared zone at the outlet edge is confined, the
  /// normal stress there grows without bound and so does the pull of the held gate (no
  /// residual); psi = 5 deg already doubles the gate's pull on the coarse meshes and loses mass
  /// flow there. Known problem: with psi = 0, on the hopper from 20 x 60 elements on, the
  /// plastic points at the re-entrant corner of the transition flip between loading and
  /// unloading from one Newton iterate to the next (a cycle of about 9 iterates whose residual
  /// is proportional to the step, so no cut-back reaches the tolerance): the non-associated rate
  /// problem has no unique solution there; the pseudo-transient fallback does not pass it either
  /// (measured on 20 x 60: no convergence at 4e-6 m). Such an increment is recognised by its
  /// residual halving with the increment and the discharge stops early (cycle_detected: 8 s
  /// instead of 45 s on 20 x 60 at load 2). psi = 5 deg converges on every mesh to 24 x 72
  /// (bench/fem_discharge_results.md); the ex3 scene uses it.
  double psi = 0.0;
  /// Cohesion during the discharge, Pa; NaN (default) keeps the filling's. Setting 0 under the
  /// scenes' 1 kPa makes the top layer's tensile states inadmissible at once; measured: the
  /// first increment then diverges on the 30 x 90 hopper mesh. With the held gate the
  /// cohesion changes the residual gate reaction by under 1 kN/m (bench/).
  double cohesion = std::numeric_limits<double>::quiet_NaN();
  /// false (default): the gate nodes stay held and their u_y is prescribed, so the solid over
  /// the outlet follows the gate (a velocity-controlled outlet, as a feeder); the held gate may
  /// pull on the solid (gate_tension_exceeded). true: the gate is a frictionless unilateral
  /// contact that is lowered, which never pulls. Measured (bench/fem_discharge_results.md, load
  /// 2-3): on the coarse meshes (ex2 12 x 36, ex3 to 16 x 48) the solid separates from the gate
  /// after about 4 mm and hangs as an arch in the bottom element row (the free surface's
  /// zero-stress condition holds only weakly, at the Gauss points inside the row), so nothing
  /// flows (flagged solid_hangs); from ex2 16 x 48 and ex3 20 x 60 on it flows. Cost: on the
  /// ex3 hopper (psi = 5 deg) about the held gate's (20 x 60: 2.3 s against 1.9 s), on the
  /// flat bottom 10-25 times it (ex2 20 x 60: 35 s against 1.5 s), nearly all in one increment
  /// where the arch over the outlet collapses onto the gate (a snap-through of the quasi-static
  /// path: the reaction jumps from 1.2 to 1.9 kN/m) that only the pseudo-transient fallback
  /// passes. Hence the default stays held (ex2, whose held gate does not pull from 20 x 60 on at
  /// psi = 0), and the ex3 scene, whose held gate pulls beyond the solid's tensile strength,
  /// sets the compression-only gate. Scene key fem.discharge.gate = "compression_only".
  bool unilateral_gate = false;
  /// With unilateral_gate: solve each increment by a primal-dual active-set iteration on the
  /// gate contacts (fem/src/gate_active_set.cpp) rather than with the unilateral contacts inside Newton.
  /// Measured: slower (ex2 20 x 60: 91 s against 35 s), its passes with gate nodes fixed open
  /// meet the same collapse of the arch with a near-singular tangent; the cost is not the
  /// flipping of gate nodes. Off by default (bench: --active-set).
  bool gate_active_set = false;
  /// Stop at an increment whose Newton residual halves with the increment when more halvings
  /// are needed than cut-backs are left (fem/src/gate_stepper.cpp, cycle_detected); false: spend them all.
  bool stop_on_cycle = true;
  /// true: the discharge stops (not converged, gate_tension_exceeded) at the first step whose
  /// held gate pulls on the solid by more than its tensile strength c cot(phi) over the gate.
  /// false (default): the run goes on and the log warns, the result flags it. Default off
  /// because the held gate pulls transiently at its edge on the exercise-like meshes too
  /// (tests/fem/silo_discharge_test.cpp's 10 x 30: 3.2 kN/m, 4.5 times the limit, at 4 mm,
  /// the reaction then recovering to a positive residual); scene key fem.discharge.stop_on_gate_tension.
  bool stop_on_gate_tension = false;
  /// Length of the windows over which the wall pressures are averaged (wall_windows.hpp), m.
  /// Typical 1 m: about 0.2 W on the exercise silos (W = 5 m), EN 1991-4's patch band
  /// pi d_c / 16 (EN 5.2.1.2, docs/models.md), and the outlet width B; measured
  /// (bench/fem_discharge_results.md): the window means converge with the mesh where the
  /// pointwise peaks do not. Scene key fem.discharge.pressure_window.
  double pressure_window = 1.0;
};

/// One converged increment of the gate displacement.
struct DischargeStep {
  double displacement = 0.0;       ///< gate lowered by, m
  double reaction = 0.0;           ///< vertical force of the gate on the solid, N/m
  double equilibrium_error = 0.0;  ///< |weight - base - gate - walls| / weight
  int iterations = 0;
  int cutbacks = 0;
  /// Strongest strategy an increment of this step needed: 0 the watchdog Newton, 1 Newton
  /// with backtracking at every iteration, 2 pseudo-transient continuation
  /// (solve_step_pseudo_transient).
  int fallback = 0;
};

struct DischargeResult {
  FillResult filled;       ///< the filled state the discharge starts from
  FillResult discharged;   ///< the last converged discharge step (flow initiation when reached)
  bool converged = false;  ///< every increment converged
  bool flow_initiated =
      false;  ///< the gate reaction reached its residual (see options) and the solid does not hang over the gate
  /// The held gate pulled on the solid by more than gate_pull_limit at some step; with
  /// stop_on_gate_tension the discharge stopped there (not converged).
  bool gate_tension_exceeded = false;
  /// Largest pull of the gate on the solid, c cot(phi) times the modelled gate width (B/2 on
  /// the half model), N/m (typical 714 for c = 1 kPa, phi = 35 deg, B = 1 m); infinite for an
  /// elastic solid.
  double gate_pull_limit = std::numeric_limits<double>::infinity();
  /// The discharge stopped early (not converged) at an increment whose Newton residual halved
  /// with the increment while more halvings were needed than cut-backs were left: the iterates
  /// cycle between plastic or contact states (see fem/src/gate_stepper.cpp and the message).
  bool cycle_detected = false;
  /// Compression-only gate: no element of the bottom row, or of the second row, over the outlet
  /// flows at the end (the solid hangs as an arch over the outlet, see
  /// DischargeOptions::unilateral_gate).
  bool solid_hangs = false;
  std::string message;
  std::vector<int> outlet_nodes;     ///< gate nodes, |x - e_o| < B/2
  std::vector<DischargeStep> steps;  ///< steps[0]: the filled state (displacement 0)
  /// Per element: speed of the last increment per unit gate speed divided by the continuity
  /// mean speed (B/2) / x_wall(z) at the element's height (1 for a uniform plug; 0 stagnant).
  std::vector<double> flow_ratio;
  std::vector<char> flowing;             ///< flow_ratio >= flow_threshold
  std::vector<char> plastic_rate;        ///< a point of the element yielded in the last increment
  double stagnant_area = 0.0;            ///< area of the non-flowing elements, m^2 (modelled part)
  std::vector<WallFlow> wall_flow;       ///< right wall (vertical and hopper), by height
  std::vector<WallFlow> left_wall_flow;  ///< left wall of a full model (empty on a half model)
  /// Height where the flow channel meets the right wall, m: the lowest wall node from which
  /// the solid moves down the wall at every node upward (WallFlow::sliding; the node below it
  /// does not). 0 when it moves along the whole wall, NaN when not at the top node.
  double effective_transition_height = std::numeric_limits<double>::quiet_NaN();
  /// The same on the left wall of a full model (NaN on a half model).
  double left_effective_transition_height = std::numeric_limits<double>::quiet_NaN();
  /// The solid slides along the whole hopper wall (below the transition node); on a full model
  /// along both hopper walls.
  bool mass_flow = false;
  std::vector<Eigen::Vector2d> channel_boundary;  ///< per element row, where the flow ends (x, z), m
  double pressure_window = 1.0;                   ///< DischargeOptions::pressure_window, m
  int newton_iterations = 0;
  double wall_time_s = 0.0;       ///< filling and discharge, s
  double discharge_time_s = 0.0;  ///< discharge only, s
};

/// The wall-pressure figures of a discharge (discharge_pressures.hpp) at its filled state and
/// its last step, over windows of r.pressure_window.
DischargePressures discharge_pressures(const DischargeResult& r, const SiloMeshOptions& mesh, int side = 1);

/// Runs the filling of `fill` and then the discharge. Throws InputError for bad options (a
/// frictional base, no outlet, an element row over the gate taller than the outlet width B,
/// see fem.mesh.ny); a filling or step that does not converge is reported, and so is a gate
/// that pulls on the solid beyond its tensile strength (gate_tension_exceeded).
DischargeResult run_discharge(const FillOptions& fill, const DischargeOptions& o, std::ostream* log = nullptr);

/// Jenike's mass-flow limit of the hopper half-angle, rad, for a conical hopper,
///   theta_c = 90 deg - 0.5 arccos((1 - sin delta) / (2 sin delta)) - phi_w
/// (Arnold & McLean 1976 fit of Jenike 1964 Bulletin 123 charts [M]); a plane (wedge) hopper
/// allows a half-angle about 8-12 deg larger (docs/models.md [M]); `plane` adds 8 deg (the
/// conservative end). delta: effective angle of internal friction, phi_w: wall friction, rad.
double jenike_mass_flow_limit(double delta, double phi_w, bool plane);

}  // namespace silo::fem
