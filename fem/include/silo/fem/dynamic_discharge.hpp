#pragma once
/// Dynamic discharge of a plane silo (fem.discharge.mode = "dynamic"): after the filling, the
/// outlet is opened at t = 0 and the solid moves under gravity with its inertia, integrated by
/// HHT-alpha (fem/newmark.hpp) on the filling's residual, tangent and wall interfaces.
///
/// Opening. In the filled state the closed gate (the base nodes inside |x - e_o| < B/2) carries
/// the weight over the outlet as support reactions R_0. At t = 0 those supports are replaced by
/// the nodal forces (1 - t / t_open) R_0, which fall to zero at t_open and stay there: the
/// motion starts from equilibrium, with no jump of the acceleration. u_x is released with u_y
/// (no gate, no friction), except on the symmetry axis of a half model. Why a ramp of t_open
/// (typical 0.05 s, about ten steps of 5 ms): a sudden release (t_open = 0) is a step load that
/// excites every mode of the mesh alike, so the pressures then carry the ringing of modes the
/// mesh does not resolve; a ramp much shorter than the fill's first vertical period (about
/// 0.3 s on exercise 2, 4 H / c with c the constrained wave speed) and than the benchmark's
/// first instant (0.2 s) is still an opening, not a slow lowering. A real slide gate opens in a
/// comparable fraction of a second.
///
/// What the small-strain answer means. The kinematics are those of the filling: small strains
/// on the undeformed mesh. Over the outlet the solid falls nearly freely once the arching
/// support is gone (g t^2 / 2 = 4.9 m at 1 s, 19.6 m at 2 s), while the mesh and the wall
/// contacts stay where they were: there the answer is the motion of a continuum hanging from its
/// neighbours by shear, not the outflow of the material, which leaves the silo in reality. The
/// wall pressures away from the outlet depend on how much the bulk has moved (about B / W of
/// the outlet's drop, exercise 2: a fifth), so they remain meaningful while that is small next
/// to the fill height. The run flags the first instant at which the outlet's mean drop exceeds
/// max_outlet_drop times the fill height (small_strain_exceeded, its time, in the result file);
/// stop_on_large_drop ends the run there. The material never leaves the mesh, so no flow rate
/// is predicted: compare pressures, not mass flow, with the DEM.
///
/// Outputs: the state at each report time (the benchmark's 0, 0.2, 1, 2, 4, 8 s, clipped to
/// the end time; each averaged over the time steps of a window after it, as the DEM's), with the instant at t = 1 s (the benchmark's discharge instant, as the DEM
/// result's /profiles/discharge) or else the last as `discharge.discharged`, so that the
/// quasi-static discharge's readers find the same datasets; and per time step the gate force,
/// the outlet's drop and speed, the energy terms and the wall resultants.
#include <iosfwd>
#include <limits>
#include <vector>

#include "silo/fem/newmark.hpp"
#include "silo/fem/silo_discharge.hpp"

namespace silo::fem {

struct DynamicDischargeOptions {
  double dt = 0.005;      ///< time step, s (typical 5 ms: omega dt = 0.1 on the first vertical mode of exercise 2)
  double end_time = 2.0;  ///< s
  double t_open = 0.05;   ///< the gate's reaction falls linearly to zero over this time, s (0: sudden)
  std::vector<double> report_times{0.0, 0.2, 1.0, 2.0, 4.0, 8.0};  ///< s; those beyond end_time are dropped
  /// An instant t > 0 is the mean of the states at the time steps in [t, t + window), s, as the
  /// DEM's instants (dem.discharge.profile_window, typical 0.1 s): the fill rings in its
  /// elastic modes (first vertical period about 0.3 s on exercise 2), so a single step's wall
  /// pressure depends on where in a cycle it falls (bench/fem_dynamic_results.md). 0: the
  /// state at t alone.
  double profile_window = 0.1;
  double max_outlet_drop = 0.1;     ///< flag when the outlet's mean drop exceeds this fraction of the fill height
  bool stop_on_large_drop = false;  ///< end the run there (reported), instead of flagging only
  NewmarkOptions integrator;        ///< alpha (typical -0.05), Rayleigh damping (off), cut-backs
};

/// The state at one report time.
struct DynamicInstant {
  double time = 0.0;         ///< s
  double window = 0.0;       ///< the states averaged lie in [time, time + window), s (shorter at the run's end)
  int samples = 0;           ///< how many
  double outlet_drop = 0.0;  ///< mean downward displacement of the gate nodes since the filled state, m
  FillResult state;          ///< mean wall tractions, element stresses and displacement over the window
};

/// Per converged time step (index 0: the filled state at t = 0).
struct DynamicSeries {
  std::vector<double> time;                ///< s
  std::vector<double> gate_force;          ///< upward force of the opening gate on the solid, N/m
  std::vector<double> outlet_drop;         ///< mean drop of the gate nodes, m
  std::vector<double> outlet_speed;        ///< their mean downward speed, m/s
  std::vector<double> kinetic;             ///< J/m
  std::vector<double> internal_work;       ///< J/m (EnergyBalance)
  std::vector<double> body_work;           ///< J/m, gravity
  std::vector<double> gate_work;           ///< J/m, of the gate force
  std::vector<double> damping_work;        ///< J/m, Rayleigh
  std::vector<double> energy_error;        ///< J/m (EnergyBalance::error)
  std::vector<double> energy_error_bound;  ///< J/m (what the Newton tolerance allows with alpha = 0)
  std::vector<double> wall_normal_force;   ///< resultant of the right wall's normal traction, N/m
  std::vector<double> wall_shear_force;    ///< of its friction on the solid (upward), N/m
  std::vector<double> inertia_share;       ///< |sum of m a_y| / weight: how far from static balance
  std::vector<int> iterations;             ///< Newton iterations of the step
};

struct DynamicDischargeResult {
  DischargeResult discharge;  ///< filled; discharged: the instant at 1 s or the last; flow fields of it
  double discharged_time = std::numeric_limits<double>::quiet_NaN();  ///< s, the time of `discharge.discharged`
  std::vector<DynamicInstant> instants;
  DynamicSeries series;
  double time_reached = 0.0;  ///< s
  int time_steps = 0;         ///< converged steps (halved ones counted once)
  int cutbacks = 0;
  bool small_strain_exceeded = false;  ///< the outlet's drop passed max_outlet_drop times the fill height
  double small_strain_exceeded_time = std::numeric_limits<double>::quiet_NaN();  ///< s
  double drop_limit = 0.0;                                                       ///< m
  bool stopped_on_drop = false;  ///< stop_on_large_drop ended the run before end_time
  EnergyBalance energy;          ///< at the end
  double alpha = 0.0;            ///< the HHT alpha used
};

/// Runs the filling of `fill`, then the dynamic discharge. Throws InputError for bad options
/// (those of run_discharge, and dt, end time, alpha, t_open, report times out of range); a
/// step that does not converge after its cut-backs ends the run, reported in the result.
DynamicDischargeResult run_dynamic_discharge(const FillOptions& fill, const DischargeOptions& o,
                                             const DynamicDischargeOptions& d, std::ostream* log = nullptr);

}  // namespace silo::fem
