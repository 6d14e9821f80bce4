// Sequential confirmation: a group-sequential reading of the equivalence test of
// target_verdict.cpp (Schuirmann 1987; repeated significance tests, Armitage, McPherson & Rowe
// 1969). Seeds are added in batches; every batch is one SeedAveragedObjective call over the
// longer seed list, so the earlier seeds come from the cache.
#include "silo/calibration/sequential_confirmation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>

#include "silo/calibration/target_verdict.hpp"
#include "silo/core/error.hpp"
#include "silo/core/random.hpp"
#include "silo/core/student_t.hpp"

namespace silo::calibration {

std::vector<int> confirmation_looks(int first_seeds, int step, int max_seeds) {
  std::vector<int> looks;
  if (first_seeds < 1 || step < 1) return looks;
  for (int n = first_seeds;; n = std::min(max_seeds, n + step)) {
    if (n >= kMinDecisionSeeds) looks.push_back(n);
    if (n >= max_seeds) break;
  }
  return looks;
}

double pocock_look_z(const std::vector<int>& looks, double z_one_look, bool student_t, int paths) {
  if (looks.empty()) throw InputError("pocock_look_z: no look (allowed: at least one seed count)");
  for (int n : looks)
    if (n < 2) throw InputError(fmt::format("pocock_look_z: a look at {} seeds (allowed: >= 2)", n));
  if (!(z_one_look > 0.0)) throw InputError(fmt::format("pocock_look_z: z = {} (allowed: > 0)", z_one_look));
  if (paths < 1000) throw InputError(fmt::format("pocock_look_z: {} paths (allowed: >= 1000)", paths));
  const int max_n = *std::max_element(looks.begin(), looks.end());
  // The t statistic (mean - edge) / se at each look of each path, for normal seed outputs whose
  // true mean sits on the band's edge: "reached" at a look is t <= -k(n) (the far edge of the
  // band is ignored: the worst case, a tolerance large against the scatter).
  std::mt19937_64 rng(20261212);  // fixed: the boundary is a property of the design, not of a run
  std::vector<double> stat(static_cast<std::size_t>(paths) * looks.size());
  for (int p = 0; p < paths; ++p) {
    double sum = 0.0, sum2 = 0.0;
    std::size_t l = 0;
    for (int n = 1; n <= max_n; ++n) {
      const double u1 = open_unit_interval(rng());
      const double x = box_muller(u1, open_unit_interval(rng()));
      sum += x;
      sum2 += x * x;
      while (l < looks.size() && n == looks[l]) {
        const double mean = sum / n, var = std::max(0.0, (sum2 - n * mean * mean) / (n - 1));
        stat[static_cast<std::size_t>(p) * looks.size() + l] = var > 0.0 ? mean / std::sqrt(var / n) : 0.0;
        ++l;
      }
    }
  }
  const double alpha = normal_cdf(-z_one_look);
  auto crossing = [&](double z) {
    std::vector<double> k;
    for (int n : looks) k.push_back(student_t ? student_t_quantile(normal_cdf(z), n - 1) : z);
    int hits = 0;
    for (int p = 0; p < paths; ++p)
      for (std::size_t l = 0; l < looks.size(); ++l)
        if (stat[static_cast<std::size_t>(p) * looks.size() + l] <= -k[l]) {
          ++hits;
          break;
        }
    return static_cast<double>(hits) / paths;
  };
  double lo = 0.5 * z_one_look, hi = z_one_look + 4.0;  // crossing(lo) > alpha > crossing(hi)
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (crossing(mid) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Decision decide_target(const MacroTarget& t, double mean, double se, int seeds) {
  const auto v = judge_target(t, mean, se, seeds);
  // Fewer than 3 seeds: the se has at most one degree of freedom (two close draws give a tiny
  // se by chance), too weak to stop a sequential test on.
  if (seeds < kMinDecisionSeeds) return Decision::kUndecided;
  if (v.reached) return Decision::kReached;
  if (std::abs(v.miss) - v.multiplier * se > t.tolerance) return Decision::kNotReached;
  return Decision::kUndecided;
}

SequentialConfirmation confirm_sequentially(ForwardModel& model, EvaluationCache& cache,
                                            const std::vector<MacroTarget>& targets, const std::vector<double>& micro,
                                            const SequentialConfirmationOptions& o) {
  if (o.first_seeds < 1) throw InputError(fmt::format("confirmation: first_seeds = {} (allowed: >= 1)", o.first_seeds));
  if (o.max_seeds < o.first_seeds)
    throw InputError(
        fmt::format("calibration.confirm_seeds = {} (allowed: >= seeds_per_point = {})", o.max_seeds, o.first_seeds));
  if (o.step < 1) throw InputError(fmt::format("calibration.confirm_step = {} (allowed: >= 1)", o.step));
  if (o.max_new_runs < 0)
    throw InputError(fmt::format("confirmation: max_new_runs = {} (allowed: >= 0)", o.max_new_runs));
  if (!(o.seconds_per_run >= 0.0))
    throw InputError(fmt::format("confirmation: seconds_per_run = {} (allowed: >= 0)", o.seconds_per_run));
  if (!(o.max_seconds >= 0.0))
    throw InputError(fmt::format("calibration.max_wall_seconds = {} (allowed: >= 0)", o.max_seconds));
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  SequentialConfirmation c;
  int n = o.first_seeds;
  for (;;) {
    std::vector<std::uint64_t> seeds;
    for (int k = 0; k < n; ++k) seeds.push_back(o.base_seed + static_cast<std::uint64_t>(k));
    SeedAveragedObjective f(model, cache, targets, seeds, o.max_new_runs - c.new_runs);
    c.point = f.evaluate(micro);  // BudgetExhausted on the first look only (later looks are checked below)
    c.new_runs += c.point.new_runs;
    c.cache_hits += c.point.cache_hits;
    c.seeds = n;
    ++c.looks;
    c.decisions.clear();
    bool all_reached = true, one_failed = false;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      c.decisions.push_back(decide_target(targets[i], c.point.mean[i], c.point.se[i], n));
      all_reached = all_reached && c.decisions.back() == Decision::kReached;
      one_failed = one_failed || c.decisions.back() == Decision::kNotReached;
    }
    if (all_reached || one_failed) {
      c.decided = true;
      c.stop_reason = fmt::format("decided after {} seeds: {}", n,
                                  all_reached ? "every target reached" : "a target is decided not reached");
      return c;
    }
    const int next = std::min(o.max_seeds, n + o.step);
    if (next == n) {
      c.stop_reason = fmt::format("undecided at the seed limit calibration.confirm_seeds = {}", o.max_seeds);
      return c;
    }
    const int extra = next - n;  // every added seed is new unless an earlier run cached it
    if (extra > o.max_new_runs - c.new_runs) {
      c.stop_reason = fmt::format("undecided after {} seeds: the budget has {} runs left, the next look needs {}", n,
                                  o.max_new_runs - c.new_runs, extra);
      return c;
    }
    const double per_run = c.new_runs > 0 ? elapsed() / c.new_runs : o.seconds_per_run;
    if (o.max_seconds > 0.0 && per_run > 0.0) {
      if (elapsed() + per_run * extra > o.max_seconds) {
        c.stop_reason = fmt::format(
            "undecided after {} seeds: the next look (about {:.0f} s) would pass the time "
            "limit calibration.max_wall_seconds = {:g} s",
            n, per_run * extra, o.max_seconds);
        return c;
      }
    }
    n = next;
  }
}

}  // namespace silo::calibration
