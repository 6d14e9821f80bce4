#include "gate_stepper.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <string>

#include "fill_session.hpp"
#include "gate_active_set.hpp"

namespace silo::fem {

struct GateStepper::Attempts {
  explicit Attempts(Strategy first) : strategy(first) {}
  Strategy strategy;
  Eigen::VectorXd resume;  // the best iterate of the failed Newton attempts of this increment
  double best_failed = INFINITY;
  // The Newton variants' best residual at the last failed attempt and its increment: a cycle
  // whose residual halves with the increment (stops_on_cycle) is stopped before the cut-backs
  // run out.
  double failed_increment = 0.0, failed_residual = 0.0, failed_residual_pending = 0.0;
  int proportional = 0;  // successive halvings that halved the Newton residual
};

GateStepper::GateStepper(SolidModel& model, SparseDirectSolver& lin, const OutletGate& gate, const FillOptions& fill,
                         const DischargeOptions& o, std::ostream* log)
    : model_(model),
      lin_(lin),
      gate_(gate),
      fill_(fill),
      o_(o),
      log_(log),
      first_strategy_(fill.solver.watchdog > 0 ? Strategy::kWatchdog : Strategy::kBacktracking),
      u_fill_(model.displacement()),
      previous_(Eigen::VectorXd::Zero(model.dof_count())),
      before_last_(u_fill_) {}

Eigen::VectorXd GateStepper::velocity() const {
  return prev_step_ > 0.0 ? Eigen::VectorXd((model_.displacement() - before_last_) / prev_step_)
                          : Eigen::VectorXd::Zero(model_.dof_count());
}

// The gate moved to `target` and the start of its solve: the converged state, plus the last
// increment scaled to this one when extrapolating (the mechanism repeats itself).
Eigen::VectorXd GateStepper::start_increment(double target, bool extrapolate) {
  Eigen::VectorXd u = model_.displacement();
  if (prev_step_ > 0.0 && extrapolate)
    for (int d = 0; d < model_.dof_count(); ++d)
      if (!model_.is_held(d)) u(d) += (target - done_) / prev_step_ * previous_(d);
  for (std::size_t c = gate_.first_contact; c < model_.contacts().size(); ++c)
    model_.set_wall_offset(c, gate_.wall_offsets[c - gate_.first_contact] + target);
  if (!o_.unilateral_gate)
    for (int nd : gate_.nodes) u(2 * nd + 1) = u_fill_(2 * nd + 1) - target;
  return u;
}

// An increment the watchdog Newton does not converge is retried with backtracking at every
// iteration. Measured (bench/extremes_report.md): with the watchdog alone, the points yielding
// and unloading over the outlet edge make the full steps wander, and the base scene with a
// gate of 0.01 m, nu = 0.499 or a 10 m gate in 40 steps stopped after 6 cut-backs; backtracking
// converges them, while the watchdog is what carries the 16 x 48 hopper
// (tests/fem/silo_discharge_test.cpp). Where both cycle (plastic points flipping between
// loading and unloading at every iterate, so that halving the increment halves the cycle's
// residual but never ends it: the 5 deg hopper on 12 x 60 in 40 steps, whose residual sits at
// the hopper-wall contacts between stick and slip), the increment is retried with
// pseudo-transient continuation from the best Newton iterate (solve_step_pseudo_transient: the
// damped motion to a static state that Newton's jumps miss) before it is cut back. Tried and
// dropped: the initial-stiffness iteration under Anderson mixing, which stalls at the same
// residual as Newton there.
SolveSummary GateStepper::solve(Eigen::VectorXd& x, Strategy strategy) {
  NonlinearOptions solver = fill_.solver;
  if (strategy == Strategy::kBacktracking) solver.watchdog = 0;
  const bool pseudo_transient = strategy == Strategy::kPseudoTransient;
  const auto one = [&](Eigen::VectorXd& y) {
    return pseudo_transient ? solve_step_pseudo_transient(model_, lin_, y, solver)
                            : solve_step(model_, lin_, y, solver);
  };
  if (!o_.unilateral_gate || !o_.gate_active_set || gate_.first_contact == model_.contacts().size()) return one(x);
  return solve_with_gate_active_set(model_, gate_.first_contact, x, one);
}

bool GateStepper::is_last(Strategy strategy) const {
  return strategy == Strategy::kPseudoTransient ||
         (strategy == Strategy::kBacktracking && fill_.solver.fallback_iterations <= 0);
}

// A failed attempt that is not the last strategy: the next one takes the increment over, the
// Newton variants from its predictor, the pseudo-transient one from the best Newton iterate.
void GateStepper::fall_back(Attempts& at, const Eigen::VectorXd& u, const SolveSummary& s, double target) {
  const bool watchdog = at.strategy == Strategy::kWatchdog;
  if (log_)
    *log_ << "  gate at " << target << " m: " << (watchdog ? "watchdog Newton" : "Newton with backtracking")
          << " did not converge (" << s.message
          << "); fallback: " << (watchdog ? "Newton with backtracking" : "pseudo-transient continuation") << "\n";
  if (s.final_residual < at.best_failed) {
    at.best_failed = s.final_residual;
    at.resume = u;
  }
  at.strategy = watchdog ? Strategy::kBacktracking : Strategy::kPseudoTransient;
}

void GateStepper::accept(const Eigen::VectorXd& u, double target) {
  previous_ = u - model_.displacement();
  prev_step_ = target - done_;
  before_last_ = model_.displacement();
  model_.commit(u);
  done_ = target;
}

// Fail fast on a cycle. When the Newton iterates cycle between active sets (plastic points, or
// contacts, flipping between loading and unloading from one iterate to the next: a rate problem
// without a unique solution, as at the psi = 0 hopper's re-entrant corner), the residual they
// stall at is proportional to the increment: halving the increment halves it (measured: 5.30,
// 2.60, 1.34, 0.67, ... N/m on the psi = 0 hopper, 20 x 60), so the cut-backs reach the
// tolerance only after log2(residual / tolerance) halvings. Once every strategy failed on two
// successive halvings that each left the Newton residual at 0.3-0.7 of the previous one's, and
// the halvings needed exceed the cut-backs left, the discharge stops here and says why, instead
// of spending the remaining attempts. One such halving is not enough: measured, the psi = 0
// hopper on 16 x 48 with the compression-only gate (Newton 12.0 then 6.6 N/m) converged at the
// next halving.
bool GateStepper::stops_on_cycle(Attempts& at, const SolveSummary& s, double target, int cutbacks) {
  const double newton_best = at.failed_residual_pending;
  const double increment = target - done_;
  const double tol = fill_.solver.tolerance * s.force_scale;
  const bool halved = at.failed_increment > 0.0 &&
                      std::abs(increment - 0.5 * at.failed_increment) <= 1e-9 * at.failed_increment &&
                      newton_best >= 0.3 * at.failed_residual && newton_best <= 0.7 * at.failed_residual;
  at.proportional = halved ? at.proportional + 1 : 0;
  if (!o_.stop_on_cycle || at.proportional < 2 || !(tol > 0.0)) return false;
  const double needed = std::log2(newton_best / tol);
  if (!(needed > o_.max_cutbacks - cutbacks)) return false;
  cycle_detected_ = true;
  const std::string unit = force_unit(model_.section());
  failure_ = "gate displacement " + std::to_string(target) +
             " m: the Newton residual falls in proportion to "
             "the increment (" +
             std::to_string(at.failed_residual) + " " + unit + " at " + std::to_string(at.failed_increment) + " m, " +
             std::to_string(newton_best) + " " + unit +
             " at half of it, and so at the halving before) and the fallbacks failed too: the "
             "iterates cycle between plastic (or contact) states, a rate problem without a unique solution; "
             "the tolerance " +
             std::to_string(tol) + " " + unit + " needs about " + std::to_string(static_cast<int>(std::ceil(needed))) +
             " more halvings, more than the " + std::to_string(o_.max_cutbacks - cutbacks) +
             " cut-backs left: stopped early (a dilatancy psi > 0 during the discharge, "
             "fem.discharge.psi, restored uniqueness on the exercise hopper)";
  return true;
}

// Each failure retries the increment with the next strategy, and only the last one's failure
// cuts the increment back.
bool GateStepper::lower_to(double goal, bool extrapolate, DischargeStep& st) {
  double step = goal - done_;
  Attempts at(first_strategy_);
  while (done_ < goal - 1e-12 * goal) {
    const double target = std::min(goal, done_ + step);
    Eigen::VectorXd u = start_increment(target, extrapolate && st.cutbacks == 0);
    if (at.strategy == Strategy::kPseudoTransient && at.resume.size() == u.size()) u = at.resume;
    const SolveSummary s = solve(u, at.strategy);
    st.iterations += s.iterations;
    if (!s.converged && at.strategy == Strategy::kBacktracking)
      at.failed_residual_pending = std::min(at.best_failed, s.final_residual);
    if (!s.converged && !is_last(at.strategy)) {
      fall_back(at, u, s, target);
      continue;
    }
    if (s.converged && at.strategy != first_strategy_) {
      const bool backtracking = at.strategy == Strategy::kBacktracking;
      st.fallback = std::max(st.fallback, backtracking ? 1 : 2);
      if (log_)
        *log_ << "  gate at " << target << " m: converged by the fallback "
              << (backtracking ? "Newton with backtracking" : "pseudo-transient continuation") << " in " << s.iterations
              << " iterations\n";
    }
    at.strategy = first_strategy_;
    at.resume.resize(0);
    at.best_failed = INFINITY;
    if (s.converged) {
      at.failed_increment = 0.0;
      at.proportional = 0;
      accept(u, target);
      step = std::min(goal - done_, 2.0 * step);
    } else if (st.cutbacks < o_.max_cutbacks) {
      if (stops_on_cycle(at, s, target, st.cutbacks)) return false;
      at.failed_increment = target - done_;
      at.failed_residual = at.failed_residual_pending;
      ++st.cutbacks;
      step *= 0.5;
    } else {
      failure_ = "gate displacement " + std::to_string(target) + " m: " + s.message + " after " +
                 std::to_string(st.cutbacks) + " cut-backs";
      return false;
    }
  }
  return true;
}

namespace {

// A converged step recorded: its reaction and equilibrium error (from the supports of the
// converged state). Returns false when the held gate pulls beyond the solid's tensile strength
// and o.stop_on_gate_tension stops the discharge there.
bool record_gate_step(SolidModel& model, const OutletGate& gate, double lowered, DischargeStep st,
                      const DischargeOptions& o, DischargeResult& res, std::ostream* log) {
  FillResult cur;
  collect_state(model, cur);
  const std::string unit = force_unit(model.section());
  st.displacement = lowered;
  st.reaction = gate_reaction(model, gate);
  st.equilibrium_error = cur.equilibrium_error;
  res.steps.push_back(st);
  if (log)
    *log << "  gate lowered " << lowered << " m: reaction " << st.reaction << " " << unit << ", " << st.iterations
         << " iterations" << (st.cutbacks ? " (" + std::to_string(st.cutbacks) + " cut-backs)" : std::string())
         << ", equilibrium error " << st.equilibrium_error << "\n";
  if (!(-st.reaction > res.gate_pull_limit)) return true;
  if (!res.gate_tension_exceeded && log)
    *log << "fem discharge: WARNING: the held gate pulls the solid down by " << -st.reaction << " " << unit
         << ", more than its tensile strength c cot(phi) carries over the gate (" << res.gate_pull_limit << " " << unit
         << "); fem.discharge.stop_on_gate_tension = true stops here\n";
  res.gate_tension_exceeded = true;
  if (!o.stop_on_gate_tension) return true;
  res.message = "gate displacement " + std::to_string(lowered) + " m: the held gate pulls the solid down by " +
                std::to_string(-st.reaction) + " " + unit +
                ", more than its tensile strength c cot(phi) can carry over the gate (" +
                std::to_string(res.gate_pull_limit) + " " + unit + "): the solid would tear off the gate";
  return false;
}

}  // namespace

// Increments grow as k^2: the gate load is relieved within about the elastic settlement of the
// column above it (a millimetre), far less than the displacement that forms the mechanism, so
// the first steps must be small to follow the fall of the reaction.
bool lower_gate_in_steps(GateStepper& stepper, SolidModel& model, const OutletGate& gate, const DischargeOptions& o,
                         DischargeResult& res, std::ostream* log) {
  for (int k = 1; k <= o.steps; ++k) {
    const double goal = o.outlet_displacement * (static_cast<double>(k) * k) / (static_cast<double>(o.steps) * o.steps);
    DischargeStep st;
    const bool ok = stepper.lower_to(goal, k > 1, st);
    res.newton_iterations += st.iterations;
    if (!ok) {
      res.message = stepper.failure();
      res.cycle_detected = stepper.cycle_detected();
      return false;
    }
    if (!record_gate_step(model, gate, stepper.lowered(), st, o, res, log)) return false;
  }
  return true;
}

}  // namespace silo::fem
