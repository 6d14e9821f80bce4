#include "silo/fem/silo_discharge.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <ostream>
#include <string>

#include "discharge_checks.hpp"
#include "discharge_stage.hpp"
#include "fill_session.hpp"
#include "gate_stepper.hpp"
#include "outlet_gate.hpp"

namespace silo::fem {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Flow initiated (DischargeOptions::residual_tolerance): over the last quarter of the imposed
// displacement the reaction moved by less than the tolerance times the filled gate load
// (steps[0]). Needs three steps.
bool reaction_reached_residual(const std::vector<DischargeStep>& steps, double tolerance) {
  if (steps.size() < 3) return false;
  const double d_end = steps.back().displacement;
  double r_quarter = steps.back().reaction;
  for (const auto& st : steps)
    if (st.displacement <= 0.75 * d_end + 1e-12) r_quarter = st.reaction;
  return std::abs(r_quarter - steps.back().reaction) <= tolerance * std::abs(steps.front().reaction);
}

// The discharge of a converged filling (session): the gate opened and lowered in steps, then
// the last state and its flow read into res. Returns the time the discharge ends.
Clock::time_point discharge_filled(FillSession& session, const FillOptions& fill, const DischargeOptions& o,
                                   DischargeResult& res, std::ostream* log) {
  SolidModel& model = *session.model;
  const std::vector<int> nodes = outlet_nodes(model.mesh(), session.base_nodes, fill.mesh);
  check_outlet_resolved(model.mesh(), nodes, fill.mesh);
  res.outlet_nodes = nodes;
  res.gate_pull_limit = gate_pull_limit(fill, o);
  use_discharge_material(model, fill, o);
  // Step 0: the filled state, gate held.
  Eigen::VectorXd r_unused;
  model.evaluate(model.displacement(), r_unused, false);
  const double r0 = held_gate_reaction(model, nodes);
  res.steps.push_back({0.0, r0, res.filled.equilibrium_error, 0, 0});
  const OutletGate gate = open_outlet_gate(model, nodes, o.unilateral_gate, res.filled.normal_stiffness, fill.mesh);
  if (log)
    *log << "fem discharge: gate of " << nodes.size() << " nodes carries " << r0 << " " << force_unit(model.section())
         << "\n";
  GateStepper stepper(model, *session.lin, gate, fill, o, log);
  const bool ok = lower_gate_in_steps(stepper, model, gate, o, res, log);

  res.converged = ok;
  collect_state(model, res.discharged);
  res.discharged.converged = ok;
  res.discharged.half = res.filled.half;
  res.discharged.mesh = model.mesh();
  res.discharged.weight = model.active_weight();
  res.flow_initiated = ok && reaction_reached_residual(res.steps, o.residual_tolerance);
  classify_flow(model, stepper.velocity(), fill.mesh, o, res, log);
  return Clock::now();
}

}  // namespace

void use_discharge_material(SolidModel& model, const FillOptions& fill, const DischargeOptions& o) {
  if ((std::isnan(o.psi) && std::isnan(o.cohesion)) || fill.model == MaterialModel::kElastic) return;
  const double psi = std::isnan(o.psi) ? fill.psi : std::min(o.psi, fill.phi);
  const double c = std::isnan(o.cohesion) ? fill.cohesion : o.cohesion;
  model.set_material(fill.model == MaterialModel::kMohrCoulomb
                         ? std::shared_ptr<const Material>(make_mohr_coulomb(fill.elastic, fill.phi, psi, c))
                         : std::shared_ptr<const Material>(make_drucker_prager(fill.elastic, fill.phi, psi, c)));
}

void classify_flow(const SolidModel& model, const Eigen::VectorXd& v, const SiloMeshOptions& m,
                   const DischargeOptions& o, DischargeResult& res, std::ostream* log) {
  ElementFlow flow = element_flow(model, v, m, o.flow_threshold);
  if (o.unilateral_gate) {
    res.solid_hangs = solid_hangs_over_outlet(model.mesh(), flow.flowing, m);
    // A solid hanging over the gate lets the reaction fall to zero without any flow: a residual
    // reaction is then not a flow mechanism.
    if (res.solid_hangs) res.flow_initiated = false;
    if (res.solid_hangs && log)
      *log << "fem discharge: WARNING: the solid hangs over the outlet (no element of the bottom row, or of the "
              "second row, over the compression-only gate flows): the mesh is too coarse for the free surface over the "
              "outlet; refine "
              "fem.mesh.nx/ny or use fem.discharge.gate = \"held\"\n";
  }
  res.wall_flow = wall_flow(model, v, m, o.flow_threshold, 1);
  res.effective_transition_height = effective_transition_height(res.wall_flow);
  res.mass_flow = is_mass_flow(res.wall_flow, m);
  if (!m.half) {
    // Mass flow needs the solid to slide along both hopper walls (two slopes with an off-centre outlet).
    res.left_wall_flow = wall_flow(model, v, m, o.flow_threshold, -1);
    res.left_effective_transition_height = effective_transition_height(res.left_wall_flow);
    res.mass_flow = res.mass_flow && is_mass_flow(res.left_wall_flow, m);
  }
  res.channel_boundary = flow_channel_boundary(model.mesh(), flow, m, o.flow_threshold);
  res.flow_ratio = std::move(flow.ratio);
  res.flowing = std::move(flow.flowing);
  res.plastic_rate = std::move(flow.plastic_rate);
  res.stagnant_area = flow.stagnant_area;
}

double jenike_mass_flow_limit(double delta, double phi_w, bool plane) {
  const double cone =
      0.5 * std::numbers::pi - 0.5 * std::acos((1.0 - std::sin(delta)) / (2.0 * std::sin(delta))) - phi_w;
  return plane ? cone + 8.0 * std::numbers::pi / 180.0 : cone;
}

DischargeResult run_discharge(const FillOptions& fill_in, const DischargeOptions& o, std::ostream* log) {
  check_discharge_options(fill_in, o);
  const auto t0 = Clock::now();
  FillOptions fill = fill_in;
  fill.mesh.outlet_column = true;
  DischargeResult res;
  res.pressure_window = o.pressure_window;
  FillSession session;
  res.filled = run_fill_session(fill, log, &session);
  res.newton_iterations = res.filled.newton_iterations;
  if (!res.filled.converged) {
    res.message = "filling: " + res.filled.message;
    res.wall_time_s = seconds_between(t0, Clock::now());
    return res;
  }
  const auto t1 = Clock::now();
  const auto t2 = discharge_filled(session, fill, o, res, log);
  res.discharge_time_s = seconds_between(t1, t2);
  res.wall_time_s = seconds_between(t0, t2);
  if (log) {
    *log << "fem discharge: " << (res.converged ? "converged" : "NOT converged: " + res.message) << ", gate reaction "
         << res.steps.front().reaction << " -> " << res.steps.back().reaction << " " << force_unit(res.filled.section)
         << ", flow " << (res.flow_initiated ? "initiated" : "not initiated") << ", "
         << (res.mass_flow ? "mass flow" : "funnel flow") << ", effective transition "
         << res.effective_transition_height << " m, stagnant area " << res.stagnant_area << " m^2, "
         << res.discharge_time_s << " s\n";
  }
  return res;
}

DischargePressures discharge_pressures(const DischargeResult& r, const SiloMeshOptions& m, int side) {
  return discharge_pressures(r.filled, r.discharged, m, r.pressure_window, side);
}

}  // namespace silo::fem
