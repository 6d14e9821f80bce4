// Inverse calibration drivers. References for the methods:
// - Latin hypercube: McKay, Beckman & Conover (1979), Technometrics 21(2):239-245; one point per
//   stratum of each coordinate, strata paired by independent random permutations.
// - BOBYQA: Powell (2009), "The BOBYQA algorithm for bound constrained optimization without
//   derivatives", Cambridge DAMTP report NA2009/06 (NLopt LN_BOBYQA). Nelder & Mead (1965),
//   Rowan's Subplex (1990, LN_SBPLX) and Powell's COBYLA (1994) are the alternatives offered.
// - Levenberg-Marquardt with bounds: Ceres Solver (Agarwal, Mierle et al.), trust region.
// - Common random numbers and the noise stopping rule: see seed_averaged_objective.cpp and
//   inverse_calibration.hpp.
// - Response-surface search: Box & Wilson (1951) first-order models refitted as the search
//   moves (response_surface.cpp), the step a Gauss-Newton step limited by a trust region
//   (Conn, Gould & Toint 2000, "Trust-Region Methods", ch. 6; for noisy functions, Chang, Hong
//   & Wan 2013, "STRONG: a response surface-based algorithm...", INFORMS J. Comput. 25:1-14,
//   whose stopping idea is the same: stop once the model's predicted change is not significant).
#include "silo/calibration/inverse_calibration.hpp"
#include "silo/calibration/target_verdict.hpp"

#include <ceres/ceres.h>
#include <fmt/format.h>
#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <random>
#include <sstream>

#include "silo/calibration/response_surface.hpp"
#include "silo/calibration/seed_averaged_objective.hpp"
#include "silo/calibration/sequential_confirmation.hpp"
#include "silo/core/assert.hpp"
#include "silo/core/enum_names.hpp"
#include "silo/core/error.hpp"
#include "silo/core/random.hpp"

namespace silo::calibration {
namespace {

constexpr double kBoundEps = 1e-3;  // a unit-cube coordinate this close to 0 or 1 is "at a bound"

// Knuth shuffle with our own uniform draws (silo/core/random.hpp): std::shuffle's use of the
// engine is unspecified, this one gives the same design on every standard library.
void shuffle(std::vector<int>& v, std::mt19937_64& g) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(unit_interval(g()) * static_cast<double>(i));
    std::swap(v[i - 1], v[std::min(j, i - 1)]);
  }
}

std::vector<std::vector<double>> latin_hypercube(int n, int d, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::vector<std::vector<double>> pts(static_cast<std::size_t>(n), std::vector<double>(static_cast<std::size_t>(d)));
  for (int j = 0; j < d; ++j) {
    std::vector<int> perm(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) perm[static_cast<std::size_t>(i)] = i;
    shuffle(perm, g);
    for (int i = 0; i < n; ++i)
      pts[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] =
          (perm[static_cast<std::size_t>(i)] + unit_interval(g())) / n;
  }
  return pts;
}

[[noreturn]] void bad(const std::string& what) { throw InputError("calibration: " + what); }

class Driver {
 public:
  Driver(ForwardModel& model, EvaluationCache& cache, const InverseCalibrationOptions& o)
      : o_(o), model_(model), cache_(cache) {
    validate();
    std::vector<std::uint64_t> seeds;
    for (int k = 0; k < o.seeds_per_point; ++k) seeds.push_back(o.base_seed + static_cast<std::uint64_t>(k));
    // A sequential confirmation takes what the search leaves; a fixed one reserves its runs.
    reserve_ = o.confirm_step > 0 ? 0 : std::max(0, o.confirm_seeds - o.seeds_per_point);
    objective_ = std::make_unique<SeedAveragedObjective>(model, cache, o.targets, seeds, o.max_forward_runs - reserve_);
    if (objective_->runs_per_point() + reserve_ > o.max_forward_runs)
      bad(
          fmt::format("max_forward_runs = {} (allowed: >= seeds_per_point = {} plus the {} runs "
                      "reserved for confirm_seeds)",
                      o.max_forward_runs, o.seeds_per_point, reserve_));
    for (std::size_t i = 0; i < o.parameters.size(); ++i)
      if (o.parameters[i].upper > o.parameters[i].lower) free_.push_back(i);
    report_.model = model.identity();
    report_.targets = o.targets;
    for (const auto& p : o.parameters) report_.parameter_names.push_back(p.name);
    start_ = std::chrono::steady_clock::now();
  }

  int dims() const { return static_cast<int>(free_.size()); }
  bool stopped() const { return !stop_reason_.empty(); }
  void stop(std::string why, bool converged) {
    if (stopped()) return;
    stop_reason_ = std::move(why);
    converged_ = converged;
  }
  bool can_afford_point() const { return objective_->remaining_runs() >= objective_->runs_per_point(); }

  std::vector<double> to_micro(const std::vector<double>& u) const {
    std::vector<double> x;
    for (const auto& p : o_.parameters) x.push_back(p.lower);
    for (std::size_t k = 0; k < free_.size(); ++k) {
      const auto& p = o_.parameters[free_[k]];
      x[free_[k]] = p.log_scale ? p.lower * std::pow(p.upper / p.lower, u[k]) : p.lower + u[k] * (p.upper - p.lower);
    }
    return x;
  }
  double to_unit(std::size_t i, double x) const {
    const auto& p = o_.parameters[i];
    return p.log_scale ? std::log(x / p.lower) / std::log(p.upper / p.lower) : (x - p.lower) / (p.upper - p.lower);
  }

  // The start of the local stage: the best global point when a global stage ran; otherwise
  // the parameters' initial values where given, else the midpoint.
  std::vector<double> start_point() const {
    std::vector<double> u(free_.size(), 0.5);
    if (have_best_) u = best_u_;
    for (std::size_t k = 0; k < free_.size(); ++k) {
      const double x0 = o_.parameters[free_[k]].initial;
      if (!std::isnan(x0) && !(o_.global_points != 0 && have_best_)) u[k] = to_unit(free_[k], x0);
    }
    return u;
  }

  // Evaluates a unit-cube point; throws BudgetExhausted (after recording the stop).
  const PointEvaluation& evaluate(const std::vector<double>& u, const std::string& stage) {
    PointEvaluation pe;
    try {
      if (extra_runs_ > 0 || extra_hits_ > 0) return evaluate_seeds(u, o_.seeds_per_point, stage);
      pe = objective_->evaluate(to_micro(u));
    } catch (const BudgetExhausted&) {
      stop(fmt::format("budget of {} forward runs spent", o_.max_forward_runs), false);
      throw;
    }
    return record(std::move(pe), u, stage);
  }

  // New runs still allowed (search and the response surface's extra seeds together).
  int remaining_runs() const { return objective_->remaining_runs() - extra_runs_; }
  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  int runs_so_far() const { return objective_->forward_runs() + extra_runs_; }

  // A point over the first n seeds (n may exceed K: the response surface's confirmation);
  // throws BudgetExhausted without recording a stop (the caller decides what it means).
  const PointEvaluation& evaluate_seeds(const std::vector<double>& u, int n, const std::string& stage) {
    std::vector<std::uint64_t> seeds;
    for (int k = 0; k < n; ++k) seeds.push_back(o_.base_seed + static_cast<std::uint64_t>(k));
    SeedAveragedObjective f(model_, cache_, o_.targets, seeds, remaining_runs());
    auto pe = f.evaluate(to_micro(u));
    extra_runs_ += f.forward_runs();
    extra_hits_ += f.cache_hits();
    return record(std::move(pe), u, stage);
  }
  const std::string& confirmation_text() const { return report_.confirmation; }
  void set_confirmation(std::string text, int seeds) {
    inline_confirmation_ = true;
    report_.confirmation = std::move(text);
    report_.best_seeds = seeds;
  }

  const PointEvaluation& record(PointEvaluation pe, const std::vector<double>& u, const std::string& stage) {
    if (!have_best_ || pe.objective < best_.objective) {
      best_ = pe;
      best_u_ = u;
      have_best_ = true;
    }
    HistoryEntry h;
    h.index = static_cast<int>(report_.history.size());
    h.stage = stage;
    h.parameters = pe.parameters;
    h.outputs = pe.mean;
    h.outputs_se = pe.se;
    h.objective = pe.objective;
    h.objective_se = pe.objective_se;
    h.best_objective = best_.objective;
    h.forward_runs = objective_->forward_runs();
    report_.history.push_back(std::move(h));
    if (stage == "local") local_best_.push_back(best_.objective);
    check_rules();
    last_ = std::move(pe);
    return last_;
  }

  CalibrationReport finish(std::string method) {
    report_.method = std::move(method);
    if (!stopped()) stop("search ended", true);
    report_.stop_reason = stop_reason_;
    report_.converged = converged_;
    report_.points = static_cast<int>(report_.history.size());
    if (!inline_confirmation_) report_.best_seeds = o_.seeds_per_point;
    if (have_best_ && !inline_confirmation_ &&
        (reserve_ > 0 || (o_.confirm_step > 0 && o_.confirm_seeds > o_.seeds_per_point)))
      confirm();
    report_.forward_runs = objective_->forward_runs() + extra_runs_ + confirm_runs_;
    report_.cache_hits = objective_->cache_hits() + extra_hits_ + confirm_hits_;
    report_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (!have_best_) return report_;
    report_.best_parameters = best_.parameters;
    report_.best_outputs = best_.mean;
    report_.best_outputs_se = best_.se;
    report_.best_objective = best_.objective;
    report_.best_objective_se = best_.objective_se;
    report_.reached = best_.within_tolerance;
    for (std::size_t k = 0; k < free_.size(); ++k) {
      const auto& p = o_.parameters[free_[k]];
      if (best_u_[k] < kBoundEps) report_.parameters_at_bounds.push_back(p.name + " at its lower bound");
      if (best_u_[k] > 1.0 - kBoundEps) report_.parameters_at_bounds.push_back(p.name + " at its upper bound");
    }
    for (std::size_t i = 0; i < o_.targets.size(); ++i)
      if (!report_.verdict(i).reached) report_.unreached.push_back(report_.unreached_line(i));
    if (!report_.unreached.empty()) {
      std::string verdict;
      if (inline_confirmation_ && report_.confirmation.rfind("decided", 0) == 0) {
        verdict = fmt::format(
            "the confirmation decided at the final point ({} seeds) that a target is not met: "
            "its whole k-se interval (z = {:.3g} per look) lies outside the tolerance",
            report_.best_seeds, o_.targets.empty() ? 2.0 : o_.targets.front().se_multiple);
        if (!report_.parameters_at_bounds.empty()) {
          verdict += "; at a bound, a sign the target lies beyond it:";
          for (const auto& b : report_.parameters_at_bounds) verdict += " " + b;
        }
      } else if (inline_confirmation_) {
        verdict = "reachability is not decided at the final point: " + report_.confirmation +
                  " (more seeds, a larger budget or larger specimens would tell)";
      } else if (noise_stop_) {
        verdict = fmt::format(
            "the search stopped at the noise level (rule 2: the seed scatter of the best "
            "point, objective se {:.3g}, hides further progress): reachability is not "
            "decided; more seeds per point or larger specimens would tell",
            best_.objective_se);
        if (!report_.parameters_at_bounds.empty()) {
          verdict += "; at a bound, a sign the target lies beyond it:";
          for (const auto& b : report_.parameters_at_bounds) verdict += " " + b;
        }
      } else if (converged_ && !report_.parameters_at_bounds.empty()) {
        verdict =
            "the target lies outside what the parameter space reaches: the search converged "
            "against the bounds (";
        for (std::size_t i = 0; i < report_.parameters_at_bounds.size(); ++i)
          verdict += (i ? ", " : "") + report_.parameters_at_bounds[i];
        verdict += "); widen them or add a parameter (e.g. rolling resistance)";
      } else if (converged_) {
        verdict =
            "the search converged inside the bounds without reaching the target: the targets "
            "are not reachable together (or a local minimum: add global points)";
      } else {
        verdict = "the budget ran out before the targets were reached: reachability is not decided";
      }
      report_.unreached.push_back(verdict);
    }
    return report_;
  }

  // Re-runs the best point over confirm_seeds seeds (the first K come from the cache).
  void confirm() {
    if (o_.confirm_step > 0) {
      SequentialConfirmationOptions co;
      co.base_seed = o_.base_seed;
      co.first_seeds = o_.seeds_per_point;
      co.max_seeds = o_.confirm_seeds;
      co.step = o_.confirm_step;
      co.max_new_runs = reserve_ + remaining_runs();
      const double used = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      if (o_.max_wall_seconds > 0.0) co.max_seconds = std::max(1e-9, o_.max_wall_seconds - used);
      if (objective_->forward_runs() > 0) co.seconds_per_run = used / objective_->forward_runs();
      const auto c = confirm_sequentially(model_, cache_, o_.targets, best_.parameters, co);
      best_ = c.point;
      report_.best_seeds = c.seeds;
      report_.confirmation = c.stop_reason;
      confirm_runs_ = c.new_runs;
      confirm_hits_ = c.cache_hits;
      return;
    }
    std::vector<std::uint64_t> seeds;
    for (int k = 0; k < o_.confirm_seeds; ++k) seeds.push_back(o_.base_seed + static_cast<std::uint64_t>(k));
    SeedAveragedObjective confirm(model_, cache_, o_.targets, seeds, reserve_);
    try {
      // The same point over more seeds, as the sequential confirmation's c.point replaces it.
      best_ = confirm.evaluate(best_.parameters);
      report_.best_seeds = o_.confirm_seeds;
    } catch (const BudgetExhausted&) {
      // cannot happen: the runs were reserved; keep the search's values if it does
    }
    confirm_runs_ = confirm.forward_runs();
    confirm_hits_ = confirm.cache_hits();
  }

  // The response-surface search picks its point by the fit, not by the noisiest measure.
  void choose(const PointEvaluation& pe, const std::vector<double>& u) {
    best_ = pe;
    best_u_ = u;
    have_best_ = true;
  }
  void set_stop(std::string why, bool converged, bool noise) {
    if (stopped()) return;
    stop(std::move(why), converged);
    noise_stop_ = noise;
  }

  const InverseCalibrationOptions& options() const { return o_; }
  const PointEvaluation& best() const { return best_; }
  bool have_best() const { return have_best_; }
  const std::vector<double>& best_u() const { return best_u_; }

 private:
  void validate() const {
    const auto names = model_.parameter_names();
    if (names.size() != o_.parameters.size()) {
      std::string list;
      for (const auto& n : names) list += " " + n;
      bad(fmt::format("{} parameters given, model {} has {} (allowed: exactly{})", o_.parameters.size(),
                      model_.identity(), names.size(), list));
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      const auto& p = o_.parameters[i];
      if (p.name != names[i])
        bad(fmt::format("parameter {} is named '{}' (allowed: '{}', the model's order)", i, p.name, names[i]));
      if (!std::isfinite(p.lower) || !std::isfinite(p.upper) || !(p.upper >= p.lower))
        bad(fmt::format("parameters.{} bounds [{}, {}] (allowed: finite, lower <= upper)", p.name, p.lower, p.upper));
      if (p.log_scale && !(p.lower > 0.0))
        bad(fmt::format("parameters.{} lower bound {} with log scale (allowed: > 0)", p.name, p.lower));
      if (!std::isnan(p.initial) && !(p.initial >= p.lower && p.initial <= p.upper))
        bad(fmt::format("parameters.{} initial = {} (allowed: within [{}, {}])", p.name, p.initial, p.lower, p.upper));
    }
    if (o_.seeds_per_point < 1) bad(fmt::format("seeds_per_point = {} (allowed: >= 1)", o_.seeds_per_point));
    if (!(o_.xtol > 0.0)) bad(fmt::format("xtol = {} (allowed: > 0)", o_.xtol));
    if (!(o_.initial_step > 0.0 && o_.initial_step <= 0.5))
      bad(fmt::format("initial_step = {} (allowed: 0 < value <= 0.5)", o_.initial_step));
    if (o_.stall_points < 2) bad(fmt::format("stall_points = {} (allowed: >= 2)", o_.stall_points));
    if (o_.confirm_seeds < 0) bad(fmt::format("confirm_seeds = {} (allowed: >= 0)", o_.confirm_seeds));
    if (o_.confirm_step < 0) bad(fmt::format("confirm_step = {} (allowed: >= 0)", o_.confirm_step));
    if (!(o_.max_wall_seconds >= 0.0)) bad(fmt::format("max_wall_seconds = {} (allowed: >= 0)", o_.max_wall_seconds));
    if (o_.surface_max_points < 0)
      bad(fmt::format("surface_max_points = {} (allowed: >= 0, 0: 3 d + 2)", o_.surface_max_points));
  }

  void check_rules() {
    if (o_.stop_when_reached && best_.within_tolerance) {
      stop("every target within its tolerance", true);
      return;
    }
    const std::size_t w = static_cast<std::size_t>(o_.stall_points);
    if (local_best_.size() > w) {
      const double improvement = local_best_[local_best_.size() - 1 - w] - local_best_.back();
      const double noise = std::max(best_.objective_se, best_.noise_floor);
      if (noise > 0.0 && improvement < noise && !stopped()) noise_stop_ = true;
      if (noise > 0.0 && improvement < noise)
        stop(fmt::format("improvement {:.3g} of the objective over the last {} points is below the "
                         "seed-scatter standard error {:.3g} of the best point",
                         improvement, w, noise),
             true);
    }
  }

  const InverseCalibrationOptions& o_;
  ForwardModel& model_;
  EvaluationCache& cache_;
  int reserve_ = 0, confirm_runs_ = 0, confirm_hits_ = 0, extra_runs_ = 0, extra_hits_ = 0;
  bool inline_confirmation_ = false;  // the response surface confirmed its point itself
  std::unique_ptr<SeedAveragedObjective> objective_;
  std::vector<std::size_t> free_;
  CalibrationReport report_;
  PointEvaluation best_, last_;
  std::vector<double> best_u_;
  bool have_best_ = false;
  std::vector<double> local_best_;
  std::string stop_reason_;
  bool converged_ = false;
  bool noise_stop_ = false;  // stopped by rule 2
  std::chrono::steady_clock::time_point start_;
};

int global_count(const Driver& d) {
  return d.options().global_points < 0 ? 2 * d.dims() + 1 : d.options().global_points;
}

// The start stage both methods share: with no free parameter, evaluate the fixed point and
// stop; otherwise the global (Latin hypercube) start set. False: the search ends here.
bool run_global(Driver& d) {
  if (d.dims() == 0) {
    try {
      d.evaluate({}, "start");
    } catch (const BudgetExhausted&) {
    }
    d.stop("no free parameter: the fixed point was evaluated", true);
    return false;
  }
  const int n = global_count(d);
  if (n == 0 || d.dims() == 0) return true;
  for (const auto& u : latin_hypercube(n, d.dims(), d.options().design_seed)) {
    if (d.stopped()) return false;
    try {
      d.evaluate(u, "global");
    } catch (const BudgetExhausted&) {
      return false;
    }
  }
  return !d.stopped();
}

double inf_norm(const std::vector<double>& a, const std::vector<double>& b) {
  double n = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) n = std::max(n, std::abs(a[k] - b[k]));
  return n;
}

// The response-surface search with its confirmation (inverse_calibration.hpp,
// local_method = "response_surface"): a linear fit over the points near the centre, a step to
// its root while the predicted correction is significant (rule a), then seeds added at the
// centre until every target's verdict is decided (sequential_confirmation.hpp's rules).
class ResponseSurfaceSearch {
 public:
  explicit ResponseSurfaceSearch(Driver& d)
      : d_(d),
        o_(d.options()),
        dim_(static_cast<std::size_t>(d.dims())),
        max_points_(o_.surface_max_points > 0 ? o_.surface_max_points : 3 * d.dims() + 2),
        max_seeds_(o_.confirm_step > 0 && o_.confirm_seeds > o_.seeds_per_point ? o_.confirm_seeds
                                                                                : o_.seeds_per_point),
        radius_(2.0 * o_.initial_step),
        n_(o_.seeds_per_point) {}

  void run() {
    if (!start()) return;
    for (;;) {
      LocalResponse lr;
      try {
        lr = fit_at(c_);
      } catch (const InputError& e) {
        d_.set_stop(std::string("response surface: ") + e.what(), false, false);
        break;
      }
      std::string search_end;
      const Move step = step_if_significant(lr, search_end);
      if (step == Move::kMoved) continue;
      if (step == Move::kStopped) break;
      if (decide_or_add_seeds(search_end) == Move::kMoved) continue;
      break;
    }
    choose_answer();
  }

 private:
  // What one stage of an iteration did: evaluated a new point or new seeds (iterate again),
  // ended the search, or held the centre where it is (the next stage decides).
  enum class Move { kMoved, kStopped, kHeld };

  // Evaluates u over the current n seeds; false when the search must end (budget, a stop rule).
  bool eval(const std::vector<double>& u) {
    try {
      const auto& pe = d_.evaluate_seeds(u, n_, "surface");
      const auto it = std::find(us_.begin(), us_.end(), u);
      if (it == us_.end()) {
        us_.push_back(u);
        pes_.push_back(pe);
        ++points_;
      } else {
        pes_[static_cast<std::size_t>(it - us_.begin())] = pe;
      }
    } catch (const BudgetExhausted&) {
      d_.set_stop(fmt::format("budget of {} forward runs spent", o_.max_forward_runs), false, false);
      return false;
    }
    return !d_.stopped();
  }

  // Whether `extra` new runs fit in the budget and the time limit (time per run so far).
  bool affordable(int extra, std::string& why) const {
    if (extra > d_.remaining_runs()) {
      why = fmt::format("the budget has {} runs left, the next look needs {}", d_.remaining_runs(), extra);
      return false;
    }
    if (o_.max_wall_seconds > 0.0 && d_.runs_so_far() > 0) {
      const double per_run = d_.elapsed() / d_.runs_so_far();
      if (d_.elapsed() + per_run * extra > o_.max_wall_seconds) {
        why = fmt::format("the next look (about {:.0f} s) would pass calibration.max_wall_seconds = {:g} s",
                          per_run * extra, o_.max_wall_seconds);
        return false;
      }
    }
    return true;
  }

  // The centre and one step along each coordinate: the fewest points that fix a linear fit.
  bool start() {
    c_ = d_.start_point();
    for (double& v : c_) v = std::clamp(v, 0.0, 1.0);
    if (!eval(c_)) return false;
    for (std::size_t k = 0; k < dim_; ++k) {
      auto v = c_;
      v[k] = c_[k] + o_.initial_step <= 1.0 ? c_[k] + o_.initial_step : c_[k] - o_.initial_step;
      if (points_ >= max_points_ || !eval(v)) return false;
    }
    return true;
  }

  // The points near the centre (a linear model is local); at least d + 1 of them.
  LocalResponse fit_at(const std::vector<double>& centre) const {
    std::vector<std::size_t> order(us_.size());
    for (std::size_t p = 0; p < us_.size(); ++p) order[p] = p;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return inf_norm(us_[a], centre) < inf_norm(us_[b], centre); });
    std::vector<ResponseObservation> obs;
    for (std::size_t q = 0; q < order.size(); ++q) {
      const auto p = order[q];
      if (q > dim_ && inf_norm(us_[p], centre) > 2.0 * radius_) break;
      for (std::size_t s = 0; s < pes_[p].seed_outputs.size(); ++s)
        obs.push_back({us_[p], static_cast<int>(s), pes_[p].seed_outputs[s]});
    }
    return fit_local_response(obs, centre);
  }

  // The centre moves only to evaluated points (step_if_significant), so it is always one of them.
  const PointEvaluation& at_centre() const {
    const auto it = std::find(us_.begin(), us_.end(), c_);
    SILO_ASSERT(it != us_.end(), "the response surface's centre is not among its evaluated points");
    return pes_[static_cast<std::size_t>(it - us_.begin())];
  }

  // Rule a: a correction is worth a step when it exceeds its standard error (unknown with one
  // seed per point: then any) and half the tolerance (below, confirming here is cheaper than
  // n new seeds at a new point). Held: `search_end` says why no step was taken.
  Move step_if_significant(const LocalResponse& lr, std::string& search_end) {
    const auto& targets = o_.targets;
    bool significant = false;
    double worst = 0.0;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const double miss = std::abs(lr.value[i] - targets[i].value);
      const bool se_known = lr.dof >= 1 && std::isfinite(lr.value_se[i]);
      if (miss > 0.5 * targets[i].tolerance && (!se_known || miss > lr.value_se[i])) significant = true;
      worst = std::max(worst, se_known ? miss / std::max(lr.value_se[i], 1e-300) : 0.0);
    }
    if (!significant) {
      search_end = fmt::format(
          "predicted correction below its standard error or half the tolerance (largest "
          "|fit - target| / se = {:.2f}, {} runs, {} residual dof)",
          worst, lr.observations, lr.dof);
      return Move::kHeld;
    }
    const auto delta = response_surface_step(lr, targets, c_, radius_);
    double step = 0.0;
    for (double v : delta) step = std::max(step, std::abs(v));
    std::string why;
    if (step < o_.xtol) {
      search_end = fmt::format("step {:.3g} below xtol = {:g} (the bounds hold the fit's root)", step, o_.xtol);
      return Move::kHeld;
    }
    if (points_ >= max_points_) {
      search_end = fmt::format("{} points evaluated (calibration.surface_max_points)", points_);
      return Move::kHeld;
    }
    if (!affordable(n_, why)) {
      search_end = "no step: " + why;
      return Move::kHeld;
    }
    auto next = c_;
    for (std::size_t k = 0; k < dim_; ++k) next[k] = std::clamp(c_[k] + delta[k], 0.0, 1.0);
    const bool go_on = eval(next);
    // The centre moves only to a point that was evaluated (not when the budget refused it).
    if (std::find(us_.begin(), us_.end(), next) != us_.end()) c_ = next;
    return go_on ? Move::kMoved : Move::kStopped;
  }

  // The verdict at the centre on its measured seed mean (sequential_confirmation.hpp rules):
  // decided ends the search; undecided adds seeds there while the seed limit, the budget and
  // the time allow (they join the fit, which may then call for a step).
  Move decide_or_add_seeds(const std::string& search_end) {
    const auto& targets = o_.targets;
    const auto& pe = at_centre();
    bool all_reached = true, one_failed = false;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const auto dec = decide_target(targets[i], pe.mean[i], pe.se[i], n_);
      all_reached = all_reached && dec == Decision::kReached;
      one_failed = one_failed || dec == Decision::kNotReached;
    }
    const bool held = search_end.rfind("step ", 0) == 0 || search_end.rfind("no step", 0) == 0 ||
                      search_end.find("surface_max_points") != std::string::npos;
    if (all_reached || one_failed) {
      d_.set_confirmation(fmt::format("decided after {} seeds: {}", n_,
                                      all_reached ? "every target reached" : "a target is decided not reached"),
                          n_);
      d_.set_stop("response surface: " + search_end + "; verdict decided at the current point", true, !held);
      return Move::kStopped;
    }
    const int next = std::min(max_seeds_, n_ + std::max(1, o_.confirm_step));
    std::string why;
    if (next == n_) {
      d_.set_confirmation(fmt::format("undecided at the seed limit calibration.confirm_seeds = {}", max_seeds_), n_);
    } else if (!affordable(next - n_, why)) {
      d_.set_confirmation(fmt::format("undecided after {} seeds: {}", n_, why), n_);
    } else {
      const int before = n_;
      n_ = next;
      if (!eval(c_)) {
        if (static_cast<int>(at_centre().seed_outputs.size()) < n_) n_ = before;  // refused: keep the seeds it has
        return Move::kStopped;
      }
      return Move::kMoved;
    }
    d_.set_stop("response surface: " + search_end, !held, !held);
    return Move::kStopped;
  }

  // A point that met rule 1 on the way stays the answer; otherwise the current centre.
  void choose_answer() {
    if (us_.empty()) return;
    const bool reached_elsewhere =
        d_.have_best() && d_.best().within_tolerance && d_.best().parameters != at_centre().parameters;
    if (!reached_elsewhere) d_.choose(at_centre(), c_);
    const int seeds = static_cast<int>(d_.best().seed_outputs.size());
    if (d_.confirmation_text().empty() && d_.best().within_tolerance)
      d_.set_confirmation(fmt::format("decided after {} seeds: every target reached", seeds), seeds);
    else
      d_.set_confirmation(d_.confirmation_text(), seeds);
  }

  Driver& d_;
  const InverseCalibrationOptions& o_;
  const std::size_t dim_;
  const int max_points_;                 // calibration.surface_max_points (0: 3 d + 2)
  const int max_seeds_;                  // seeds at one point: confirm_seeds when confirming sequentially
  const double radius_;                  // the trust region, |delta|_inf
  int n_;                                // seeds per point now (grows at the centre)
  std::vector<std::vector<double>> us_;  // distinct points, in order
  std::vector<PointEvaluation> pes_;     // their latest (largest) seed evaluation
  int points_ = 0;
  std::vector<double> c_;  // the centre
};

void run_response_surface(Driver& d) { ResponseSurfaceSearch(d).run(); }

nlopt::algorithm nlopt_algorithm(LocalMethod m, int dims) {
  switch (m) {
    case LocalMethod::kBobyqa:
      // Powell's BOBYQA builds a quadratic model from 2d+1 points; for one parameter NLopt's
      // version is not usable, so Subplex (which reduces to Nelder-Mead in 1D) takes over.
      return dims >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_SBPLX;
    case LocalMethod::kNelderMead:
      return nlopt::LN_NELDERMEAD;
    case LocalMethod::kSbplx:
      return nlopt::LN_SBPLX;
    case LocalMethod::kCobyla:
      return nlopt::LN_COBYLA;
    case LocalMethod::kResponseSurface:
      break;  // not an NLopt method (run_response_surface)
  }
  return nlopt::LN_BOBYQA;
}

}  // namespace

constexpr std::array<std::string_view, 5> kLocalMethodNames{"bobyqa", "neldermead", "sbplx", "cobyla",
                                                            "response_surface"};

std::string_view local_method_name(LocalMethod m) { return enum_name(kLocalMethodNames, m); }

LocalMethod parse_local_method(std::string_view name) {
  if (const auto m = enum_value<LocalMethod>(kLocalMethodNames, name)) return *m;
  throw InputError(
      fmt::format("calibration.local_method = \"{}\" (allowed: one of bobyqa, neldermead, sbplx, cobyla, "
                  "response_surface)",
                  name));
}

CalibrationReport calibrate_nlopt(ForwardModel& model, EvaluationCache& cache, const InverseCalibrationOptions& o) {
  if (o.local_method == LocalMethod::kResponseSurface) {
    Driver d(model, cache, o);
    const int n_global = global_count(d);
    std::string method = n_global > 0 && d.dims() > 0 ? fmt::format("LHS({}) + ", n_global) : std::string();
    method += "response surface (linear, seed blocks, trust region)";
    if (o.confirm_step > 0 && o.confirm_seeds > o.seeds_per_point)
      method +=
          fmt::format(" + sequential confirmation (+{} seeds per look, at most {})", o.confirm_step, o.confirm_seeds);
    if (run_global(d)) run_response_surface(d);
    return d.finish(method);
  }
  Driver d(model, cache, o);
  const int n_global = global_count(d);
  const auto alg = nlopt_algorithm(o.local_method, d.dims());
  std::string method = n_global > 0 && d.dims() > 0 ? fmt::format("LHS({}) + ", n_global) : std::string();
  method += std::string("NLopt ") + nlopt::algorithm_name(alg);
  if (!run_global(d)) return d.finish(method);

  nlopt::opt opt(alg, static_cast<unsigned>(d.dims()));
  opt.set_lower_bounds(std::vector<double>(static_cast<std::size_t>(d.dims()), 0.0));
  opt.set_upper_bounds(std::vector<double>(static_cast<std::size_t>(d.dims()), 1.0));
  opt.set_xtol_abs(o.xtol);
  opt.set_initial_step(o.initial_step);
  // NLopt's C++ wrapper turns any exception of the objective other than its own into a bare
  // "nlopt failure" (nlopt.hpp, myfunc): keep the exception and rethrow it after optimize so the
  // user sees which forward run failed and why.
  struct Ctx {
    Driver* d;
    nlopt::opt* opt;
    std::exception_ptr error;
  } ctx{&d, &opt, nullptr};
  opt.set_min_objective(
      [](unsigned n, const double* x, double* /*grad*/, void* data) -> double {
        auto* c = static_cast<Ctx*>(data);
        const std::vector<double> u(x, x + n);
        try {
          const double f = c->d->evaluate(u, "local").objective;
          if (c->d->stopped()) c->opt->force_stop();
          return f;
        } catch (const BudgetExhausted&) {
          c->opt->force_stop();
          return c->d->have_best() ? c->d->best().objective : std::numeric_limits<double>::max();
        } catch (...) {
          c->error = std::current_exception();
          c->opt->force_stop();
          return std::numeric_limits<double>::max();
        }
      },
      &ctx);
  std::vector<double> u = d.start_point();
  for (double& v : u) v = std::clamp(v, 0.0, 1.0);
  double f = 0.0;
  try {
    const auto res = opt.optimize(u, f);
    if (res == nlopt::XTOL_REACHED)
      d.stop(fmt::format("local search converged: step below xtol = {:g} of each range", o.xtol), true);
    else if (res == nlopt::FTOL_REACHED || res == nlopt::SUCCESS || res == nlopt::STOPVAL_REACHED)
      d.stop(fmt::format("local search converged (NLopt code {})", static_cast<int>(res)), true);
    else if (res == nlopt::MAXEVAL_REACHED || res == nlopt::MAXTIME_REACHED)
      d.stop("NLopt evaluation limit", false);
  } catch (const nlopt::forced_stop&) {
    // the driver recorded why, or ctx.error holds the forward run's failure (rethrown below)
  } catch (const nlopt::roundoff_limited&) {
    d.stop("local search stopped by round-off (converged as far as double precision allows)", true);
  } catch (const std::exception& e) {
    if (!ctx.error && !d.stopped()) throw RunError(std::string("calibration: NLopt failed: ") + e.what());
  }
  if (ctx.error) std::rethrow_exception(ctx.error);
  return d.finish(method);
}

namespace {

// Residuals with finite-difference derivatives that never leave the unit cube: central
// differences inside, one-sided inward differences within a step of a bound (a forward model
// may be undefined outside its bounds, e.g. a negative friction). Step h = 1e-6 of each range:
// truncation error O(h^2) of the central difference (Nocedal & Wright 2006, "Numerical
// Optimization", sec. 8.1), round-off ~ eps/h.
class BoundedNumericCost : public ceres::CostFunction {
 public:
  BoundedNumericCost(Driver* d, int residuals) : d_(d) {
    set_num_residuals(residuals);
    mutable_parameter_block_sizes()->push_back(d->dims());
  }
  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    if (d_->stopped()) return false;
    const int n = d_->dims(), m = num_residuals();
    std::vector<double> u(p[0], p[0] + n);
    try {
      const auto& pe = d_->evaluate(u, "ceres");
      std::copy(pe.residuals.begin(), pe.residuals.end(), r);
      if (!jac || !jac[0]) return true;
      const std::vector<double> r0(r, r + m);
      for (int k = 0; k < n; ++k) {
        const double h = 1e-6;
        const bool central = u[k] - h >= 0.0 && u[k] + h <= 1.0;
        auto probe = u;
        probe[k] = central || u[k] - h < 0.0 ? u[k] + h : u[k] - h;
        const std::vector<double> rp = d_->evaluate(probe, "ceres").residuals;
        std::vector<double> rm = r0;
        double step = probe[k] - u[k];
        if (central) {
          probe[k] = u[k] - h;
          rm = d_->evaluate(probe, "ceres").residuals;
          step = 2.0 * h;
        }
        for (int i = 0; i < m; ++i) jac[0][i * n + k] = central ? (rp[i] - rm[i]) / step : (rp[i] - r0[i]) / step;
      }
      return true;
    } catch (const BudgetExhausted&) {
      return false;
    }
  }

 private:
  Driver* d_;
};

class StopCallback : public ceres::IterationCallback {
 public:
  explicit StopCallback(const Driver* d) : d_(d) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return d_->stopped() ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  const Driver* d_;
};

}  // namespace

CalibrationReport calibrate_ceres(ForwardModel& model, EvaluationCache& cache, const InverseCalibrationOptions& o) {
  Driver d(model, cache, o);
  const int n_global = global_count(d);
  std::string method = n_global > 0 && d.dims() > 0 ? fmt::format("LHS({}) + ", n_global) : std::string();
  method += "Ceres Levenberg-Marquardt (finite differences inside the bounds)";
  if (!run_global(d)) return d.finish(method);
  std::vector<double> u = d.start_point();
  for (double& v : u) v = std::clamp(v, 0.0, 1.0);
  auto* cost = new BoundedNumericCost(&d, static_cast<int>(o.targets.size()));
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, u.data());
  for (int k = 0; k < d.dims(); ++k) {
    problem.SetParameterLowerBound(u.data(), k, 0.0);
    problem.SetParameterUpperBound(u.data(), k, 1.0);
  }
  StopCallback cb(&d);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 200;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = o.xtol;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  so.callbacks.push_back(&cb);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!d.stopped()) {
    const bool ok = summary.termination_type == ceres::CONVERGENCE;
    d.stop("Ceres: " + summary.message, ok);
  }
  return d.finish(method);
}

int CalibrationReport::output_seeds(std::size_t i) const {
  return i < best_output_seeds.size() && best_output_seeds[i] > 0 ? best_output_seeds[i] : std::max(best_seeds, 1);
}

TargetVerdict CalibrationReport::verdict(std::size_t i) const {
  const double se = i < best_outputs_se.size() ? best_outputs_se[i] : 0.0;
  return judge_target(targets.at(i), best_outputs.at(i), se, output_seeds(i));
}

std::string CalibrationReport::unreached_line(std::size_t i) const {
  const auto& t = targets.at(i);
  const auto v = verdict(i);
  return fmt::format(
      "target {} = {:.6g} not reached: the closest point gives {:.6g} +- {:.2g} over {} seeds (off by "
      "{:+.4g}, tolerance {:.3g}, {:.3g} se added: margin {:+.3g}; confidence {:.2f})",
      t.output, t.value, best_outputs.at(i), i < best_outputs_se.size() ? best_outputs_se[i] : 0.0, output_seeds(i),
      v.miss, t.tolerance, v.multiplier, v.margin, v.confidence);
}

std::string CalibrationReport::text() const {
  std::ostringstream os;
  os << "inverse calibration: " << method << "\nmodel: " << model << "\n";
  os << fmt::format("points {}, new forward runs {}, cache hits {}, wall time {:.3g} s\n", points, forward_runs,
                    cache_hits, wall_seconds);
  os << "stopped: " << stop_reason << (converged ? " (converged)" : " (not converged)") << "\n";
  if (confirmation.empty())
    os << "best point (outputs over " << best_seeds << " seeds):";
  else
    os << "best point (outputs over the seeds of the confirmation below):";
  for (std::size_t i = 0; i < best_parameters.size(); ++i)
    os << " " << parameter_names[i] << " = " << fmt::format("{:.6g}", best_parameters[i]);
  os << "\n";
  for (std::size_t i = 0; i < targets.size() && i < best_outputs.size(); ++i) os << "  " << verdict(i).text << "\n";
  if (!confirmation.empty()) os << "confirmation: " << confirmation << "\n";
  os << fmt::format("objective {:.4g} +- {:.2g}\n", best_objective, best_objective_se);
  os << (reached ? "all targets reached\n" : "targets NOT reached\n");
  for (const auto& u : unreached) os << "  " << u << "\n";
  return os.str();
}

void write_calibration_report(ResultWriter& w, const CalibrationReport& r, const std::string& group) {
  const std::size_t n = r.history.size();
  const std::size_t d = r.parameter_names.size();
  const std::size_t m = r.targets.size();
  std::vector<double> obj, best, runs, params, outs, outs_se;
  for (const auto& h : r.history) {
    obj.push_back(h.objective);
    best.push_back(h.best_objective);
    runs.push_back(h.forward_runs);
    params.insert(params.end(), h.parameters.begin(), h.parameters.end());
    outs.insert(outs.end(), h.outputs.begin(), h.outputs.end());
    outs_se.insert(outs_se.end(), h.outputs_se.begin(), h.outputs_se.end());
  }
  w.write_vector(group + "/history/objective", obj);
  w.write_vector(group + "/history/best_objective", best);
  w.write_vector(group + "/history/forward_runs", runs);
  if (n > 0 && d > 0) w.write_matrix(group + "/history/parameters", n, d, params);
  if (n > 0 && m > 0) {
    w.write_matrix(group + "/history/outputs", n, m, outs);
    w.write_matrix(group + "/history/outputs_se", n, m, outs_se);
  }
  w.write_text(group + "/report", r.text());
  w.set_attribute(group, "method", r.method);
  w.set_attribute(group, "model", r.model);
  w.set_attribute(group, "stop_reason", r.stop_reason);
  std::string pn, tn;
  for (const auto& p : r.parameter_names) pn += (pn.empty() ? "" : ",") + p;
  for (const auto& t : r.targets) tn += (tn.empty() ? "" : ",") + t.output;
  w.set_attribute(group, "parameter_names", pn);
  w.set_attribute(group, "target_names", tn);
  if (!r.best_parameters.empty()) w.write_vector(group + "/best_parameters", r.best_parameters);
  if (!r.best_outputs.empty()) {
    w.write_vector(group + "/best_outputs", r.best_outputs);
    w.write_vector(group + "/best_outputs_se", r.best_outputs_se);
  }
  // Each target's verdict by the rule of target_verdict.hpp, so that a report reading the result
  // judges a target as the calibration did (not by |mean - target| alone).
  for (std::size_t i = 0; i < m && i < r.best_outputs.size(); ++i) {
    const auto& t = r.targets[i];
    const double se = i < r.best_outputs_se.size() ? r.best_outputs_se[i] : 0.0;
    const int seeds = r.output_seeds(i);
    const auto v = r.verdict(i);
    const std::string k = "target_" + t.output;
    w.write_scalar(k + "_reached", {v.reached ? 1.0 : 0.0, "", "1 if |mean - target| + k se <= tolerance"});
    w.write_scalar(
        k + "_mean",
        {r.best_outputs[i], "", "the mean the verdict judges (over the seeds of the confirmation, when there is one)"});
    w.write_scalar(k + "_seeds", {double(seeds), "", "seeds behind that mean"});
    w.write_scalar(k + "_se", {se, "", "standard error of the mean over the seeds at the calibrated point"});
    w.write_scalar(k + "_margin", {v.margin, "", "tolerance - (|mean - target| + k se); >= 0 when reached"});
    w.write_scalar(k + "_confidence", {v.confidence, "", "probability that the true mean lies within the tolerance"});
    w.write_scalar(k + "_z",
                   {t.se_multiple, "",
                    "the verdict's normal level z (targets.se_multiple, raised per look by a Pocock boundary)"});
    w.write_scalar(k + "_multiplier",
                   {v.multiplier, "", "k, the standard errors added to the miss (z, or its Student t equivalent)"});
  }
  w.write_scalar(
      "calibration_points",
      {double(r.points), "", "evaluations (points of K seeds; a confirmation look at more seeds counts too)"});
  w.write_scalar("calibration_forward_runs", {double(r.forward_runs), "", "new forward (DEM) runs"});
  w.write_scalar("calibration_reached", {r.reached ? 1.0 : 0.0, "", "1 if every target was reached"});
  w.write_scalar("calibration_wall_seconds", {r.wall_seconds, "s", "wall time of the calibration"});
  w.write_scalar("calibration_objective", {r.best_objective, "", "best objective"});
}

}  // namespace silo::calibration
