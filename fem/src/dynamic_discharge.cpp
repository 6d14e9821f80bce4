#include "silo/fem/dynamic_discharge.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ostream>
#include <string>

#include "discharge_checks.hpp"
#include "discharge_stage.hpp"
#include "dynamic_instants.hpp"
#include "fill_session.hpp"
#include "outlet_gate.hpp"
#include "silo/core/error.hpp"
#include "silo/core/units.hpp"

namespace silo::fem {
namespace {

using Clock = std::chrono::steady_clock;

std::string num(double x) { return std::to_string(x); }

void check_dynamic_options(const DynamicDischargeOptions& d) {
  if (!(d.end_time > 0.0)) throw InputError("fem.discharge.dynamic.end_time = " + num(d.end_time) + " s: must be > 0");
  if (!(d.dt > 0.0 && d.dt <= d.end_time))
    throw InputError("fem.discharge.dynamic.dt = " + num(d.dt) + " s: allowed (0, end_time = " + num(d.end_time) +
                     " s]");
  if (!(d.t_open >= 0.0 && d.t_open <= d.end_time))
    throw InputError("fem.discharge.dynamic.t_open = " + num(d.t_open) +
                     " s: allowed [0, end_time = " + num(d.end_time) + " s]");
  if (!(d.integrator.alpha >= -1.0 / 3.0 - 1e-12 && d.integrator.alpha <= 0.0))
    throw InputError("fem.discharge.dynamic.alpha = " + num(d.integrator.alpha) +
                     ": allowed [-1/3, 0] (HHT's unconditionally stable, second-order range)");
  for (double t : d.report_times)
    if (!(t >= 0.0)) throw InputError("fem.discharge.dynamic.report_times: " + num(t) + " s: every time must be >= 0");
  if (!(d.profile_window >= 0.0))
    throw InputError("fem.discharge.dynamic.profile_window = " + num(d.profile_window) + " s: must be >= 0");
  if (!(d.max_outlet_drop > 0.0 && d.max_outlet_drop <= 1.0))
    throw InputError("fem.discharge.dynamic.max_outlet_drop = " + num(d.max_outlet_drop) + ": allowed (0, 1]");
}

// The gate replaced by the forces it exerted: its supports released (u_y, and u_x off the
// symmetry axis), their reactions in the filled state kept as the force to ramp down.
struct ReleasedGate {
  std::vector<int> nodes;
  std::vector<int> dofs;
  std::vector<double> reaction;  // per released dof, N/m: what the support exerted on the solid
};

ReleasedGate release_gate(SolidModel& model, const std::vector<int>& nodes, const SiloMeshOptions& m) {
  ReleasedGate g;
  g.nodes = nodes;
  Eigen::VectorXd r;
  model.evaluate(model.displacement(), r, false);
  const double axis_tol = 1e-9 * m.width;
  for (int nd : nodes)
    for (int a = 0; a < 2; ++a) {
      const int dof = 2 * nd + a;
      const bool on_axis = m.half && a == 0 && std::abs(model.mesh().nodes[nd].x()) < axis_tol;
      if (!model.is_held(dof) || on_axis) continue;
      g.dofs.push_back(dof);
      g.reaction.push_back(model.full_residual()(dof));
    }
  for (int dof : g.dofs) model.release(dof);
  return g;
}

// The gate's force at time t: (1 - t / t_open) R_0 while it opens, then nothing.
TimeLoad gate_load(const ReleasedGate& g, double t_open) {
  return [&g, t_open](double t, Eigen::VectorXd& f) {
    f.setZero();
    const double left = t_open > 0.0 ? std::clamp(1.0 - t / t_open, 0.0, 1.0) : 0.0;
    for (std::size_t k = 0; k < g.dofs.size(); ++k) f(g.dofs[k]) = left * g.reaction[k];
  };
}

double gate_force_at(const ReleasedGate& g, double t_open, double t) {
  const double left = t_open > 0.0 ? std::clamp(1.0 - t / t_open, 0.0, 1.0) : 0.0;
  double f = 0.0;
  for (std::size_t k = 0; k < g.dofs.size(); ++k)
    if (g.dofs[k] % 2 == 1) f += left * g.reaction[k];
  return f;
}

// Mean downward displacement since the filled state and mean downward speed of the gate nodes.
std::pair<double, double> outlet_motion(const SolidModel& model, const Eigen::VectorXd& u_fill,
                                        const Eigen::VectorXd& v, const std::vector<int>& nodes) {
  double drop = 0.0, speed = 0.0;
  for (int nd : nodes) {
    drop += u_fill(2 * nd + 1) - model.displacement()(2 * nd + 1);
    speed -= v(2 * nd + 1);
  }
  const double n = static_cast<double>(nodes.size());
  return {drop / n, speed / n};
}

// Resultants of the right vertical wall's converged tractions, N/m: normal and upward shear.
std::pair<double, double> right_wall_resultants(const SolidModel& model) {
  double normal = 0.0, shear = 0.0;
  for (std::size_t c = 0; c < model.contacts().size(); ++c) {
    const WallContact& wc = model.contacts()[c];
    if (wc.kind != WallKind::kVertical || wc.side != 1) continue;
    normal += wc.weight * model.contact_states()[c].pressure;
    shear += wc.weight * model.contact_states()[c].shear;
  }
  return {normal, shear};
}

// What the run carries from step to step besides the integrator.
struct DischargeClock {
  const SolidModel& model;
  const NewmarkIntegrator& in;
  const ReleasedGate& gate;
  const Eigen::VectorXd& u_fill;
  double t_open;
  double weight;
};

void record_step(const DischargeClock& c, int iterations, DynamicSeries& s) {
  const auto [drop, speed] = outlet_motion(c.model, c.u_fill, c.in.velocity(), c.gate.nodes);
  const auto [normal, shear] = right_wall_resultants(c.model);
  const EnergyBalance& e = c.in.energy();
  double may = 0.0;
  for (int d = 1; d < c.model.dof_count(); d += 2) may += c.in.mass()(d) * c.in.acceleration()(d);
  s.time.push_back(c.in.time());
  s.gate_force.push_back(gate_force_at(c.gate, c.t_open, c.in.time()));
  s.outlet_drop.push_back(drop);
  s.outlet_speed.push_back(speed);
  s.kinetic.push_back(e.kinetic);
  s.internal_work.push_back(e.internal_work);
  s.body_work.push_back(e.body_work);
  s.gate_work.push_back(e.load_work);
  s.damping_work.push_back(e.damping_work);
  s.energy_error.push_back(e.error);
  s.energy_error_bound.push_back(e.error_bound);
  s.wall_normal_force.push_back(normal);
  s.wall_shear_force.push_back(shear);
  s.inertia_share.push_back(std::abs(may) / c.weight);
  s.iterations.push_back(iterations);
}

// The state of the model now, as a report instant reads it.
FillResult current_state(SolidModel& model, const FillResult& filled) {
  FillResult s;
  collect_state(model, s);
  s.converged = true;
  s.half = filled.half;
  s.section = filled.section;
  s.weight = model.active_weight();
  s.mesh = model.mesh();  // the profiles' mean vertical stress reads the element columns
  return s;
}

// The flow of the current state into res (the velocity per unit outlet speed, as the
// quasi-static flow is per unit gate displacement).
void read_flow(const SolidModel& model, const NewmarkIntegrator& in, const DischargeClock& c, const FillOptions& fill,
               const DischargeOptions& o, DynamicDischargeResult& res, std::ostream* log) {
  const double speed = outlet_motion(model, c.u_fill, in.velocity(), c.gate.nodes).second;
  const Eigen::VectorXd v =
      std::abs(speed) > 0.0 ? Eigen::VectorXd(in.velocity() / speed) : Eigen::VectorXd(in.velocity());
  classify_flow(model, v, fill.mesh, o, res.discharge, log);
}

void log_instant(const DynamicInstant& ins, std::ostream& log) {
  double normal = 0.0, shear = 0.0;
  for (const WallSample& w : ins.state.wall)
    if (w.kind == WallKind::kVertical && w.side == 1) {
      normal += w.pressure * w.length;
      shear += w.shear * w.length;
    }
  log << "fem dynamic discharge: t = " << ins.time << " s (mean of " << ins.samples << " steps over " << ins.window
      << " s): outlet drop " << ins.outlet_drop << " m, right wall normal force " << normal << " N/m, shear " << shear
      << " N/m\n";
}

// Flags (and with stop_on_large_drop, stops at) the first step whose outlet drop passes the limit.
bool drop_within_limit(double drop, double t, const DynamicDischargeOptions& d, DynamicDischargeResult& res,
                       std::ostream* log) {
  if (drop <= res.drop_limit || res.small_strain_exceeded) return true;
  res.small_strain_exceeded = true;
  res.small_strain_exceeded_time = t;
  if (log)
    *log << "fem dynamic discharge: WARNING: at t = " << t << " s the outlet has dropped " << drop
         << " m, more than fem.discharge.dynamic.max_outlet_drop = " << d.max_outlet_drop << " of the fill height ("
         << res.drop_limit << " m): the small-strain answer near the outlet is no longer the material's motion"
         << (d.stop_on_large_drop ? "; stopped (fem.discharge.dynamic.stop_on_large_drop)" : "") << "\n";
  return !d.stop_on_large_drop;
}

// The time loop from the filled state (session) with the gate released.
void integrate(FillSession& session, const FillOptions& fill, const DischargeOptions& o,
               const DynamicDischargeOptions& d, DynamicDischargeResult& res, std::ostream* log) {
  SolidModel& model = *session.model;
  const std::vector<int> nodes = outlet_nodes(model.mesh(), session.base_nodes, fill.mesh);
  check_outlet_resolved(model.mesh(), nodes, fill.mesh);
  res.discharge.outlet_nodes = nodes;
  use_discharge_material(model, fill, o);
  const Eigen::VectorXd u_fill = model.displacement();
  const ReleasedGate gate = release_gate(model, nodes, fill.mesh);
  const double density = fill.unit_weight / kGravity;
  NewmarkIntegrator in(model, *session.lin, density, {0.0, -fill.unit_weight}, d.integrator, gate_load(gate, d.t_open));
  const DischargeClock clock{model, in, gate, u_fill, d.t_open, model.active_weight()};
  InstantRecorder instants(d);
  const auto sample = [&] {
    const double drop = outlet_motion(model, u_fill, in.velocity(), nodes).first;
    if (instants.sample(in.time(), drop, [&] { return current_state(model, res.discharge.filled); }))
      read_flow(model, in, clock, fill, o, res, log);
  };
  record_step(clock, 0, res.series);
  res.discharge.steps.push_back({0.0, gate_force_at(gate, d.t_open, 0.0), 0.0, 0, 0});
  sample();
  bool ok = true;
  for (double stop : instants.landing_times()) {
    while (ok && !res.stopped_on_drop && in.time() < stop - 1e-12 * (1.0 + stop)) {
      const NewmarkStep st = in.advance(std::min(d.dt, stop - in.time()));
      res.discharge.newton_iterations += st.iterations;
      res.cutbacks += st.cutbacks;
      if (!st.converged) {
        ok = false;
        res.discharge.message = "t = " + num(in.time()) + " s: " + st.message;
        break;
      }
      ++res.time_steps;
      record_step(clock, st.iterations, res.series);
      res.discharge.steps.push_back({res.series.outlet_drop.back(), res.series.gate_force.back(),
                                     res.series.inertia_share.back(), st.iterations, st.cutbacks});
      sample();
      res.stopped_on_drop = !drop_within_limit(res.series.outlet_drop.back(), in.time(), d, res, log);
    }
    if (!ok || res.stopped_on_drop) break;
  }
  res.time_reached = in.time();
  res.energy = in.energy();
  res.discharge.converged = ok;
  instants.close_all(in.time());
  res.instants = std::move(instants.instants());
  if (log)
    for (const auto& ins : res.instants) log_instant(ins, *log);
  if (instants.discharge_index() >= 0) {
    res.discharge.discharged = res.instants[instants.discharge_index()].state;
    res.discharged_time = res.instants[instants.discharge_index()].time;
  } else {  // the run ended before the discharge instant: its last state stands for it
    res.discharge.discharged = current_state(model, res.discharge.filled);
    res.discharged_time = in.time();
    read_flow(model, in, clock, fill, o, res, log);
  }
  res.discharge.flow_initiated = ok && res.time_reached >= d.t_open && res.series.outlet_speed.back() > 0.0;
}

}  // namespace

DynamicDischargeResult run_dynamic_discharge(const FillOptions& fill_in, const DischargeOptions& o,
                                             const DynamicDischargeOptions& d, std::ostream* log) {
  check_discharge_options(fill_in, o);
  check_dynamic_options(d);
  const auto t0 = Clock::now();
  FillOptions fill = fill_in;
  fill.mesh.outlet_column = true;
  DynamicDischargeResult res;
  res.alpha = d.integrator.alpha;
  res.discharge.pressure_window = o.pressure_window;
  FillSession session;
  res.discharge.filled = run_fill_session(fill, log, &session);
  res.discharge.newton_iterations = res.discharge.filled.newton_iterations;
  if (!res.discharge.filled.converged) {
    res.discharge.message = "filling: " + res.discharge.filled.message;
    return res;
  }
  res.drop_limit = d.max_outlet_drop * fill.mesh.mean_fill_height;
  const auto t1 = Clock::now();
  DynamicDischargeOptions dd = d;
  dd.integrator.solver = fill.solver;
  integrate(session, fill, o, dd, res, log);
  const auto t2 = Clock::now();
  res.discharge.discharge_time_s = std::chrono::duration<double>(t2 - t1).count();
  res.discharge.wall_time_s = std::chrono::duration<double>(t2 - t0).count();
  if (log)
    *log << "fem dynamic discharge: " << (res.discharge.converged ? "reached" : "NOT converged, stopped at")
         << " t = " << res.time_reached << " s in " << res.time_steps << " steps (" << res.cutbacks << " halvings), "
         << res.discharge.newton_iterations - res.discharge.filled.newton_iterations
         << " Newton iterations, energy error " << res.energy.error << " J/m (Newton bound " << res.energy.error_bound
         << "), " << res.discharge.discharge_time_s << " s"
         << (res.discharge.converged ? std::string() : ": " + res.discharge.message) << "\n";
  return res;
}

}  // namespace silo::fem
