// Sequential confirmation: a group-sequential reading of the equivalence test of
// target_verdict.cpp (Schuirmann 1987; repeated significance tests, Armitage, McPherson & Rowe
// 1969). Seeds are added in batches; every batch is one SeedAveragedObjective call over the
// longer seed list, so the earlier seeds come from the cache.
#include "silo/calibration/sequential_confirmation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "silo/calibration/target_verdict.hpp"
#include "silo/core/error.hpp"

namespace silo::calibration {

Decision decide_target(const MacroTarget& t, double mean, double se, int seeds) {
  const auto v = judge_target(t, mean, se, seeds);
  // Fewer than 3 seeds: the se has at most one degree of freedom (two close draws give a tiny
  // se by chance), too weak to stop a sequential test on.
  if (seeds < kMinDecisionSeeds) return Decision::kUndecided;
  if (v.reached) return Decision::kReached;
  if (std::abs(v.miss) - t.se_multiple * se > t.tolerance) return Decision::kNotReached;
  return Decision::kUndecided;
}

SequentialConfirmation confirm_sequentially(ForwardModel& model, EvaluationCache& cache,
                                            const std::vector<MacroTarget>& targets,
                                            const std::vector<double>& micro,
                                            const SequentialConfirmationOptions& o) {
  if (o.first_seeds < 1) throw InputError(fmt::format("confirmation: first_seeds = {} (allowed: >= 1)", o.first_seeds));
  if (o.max_seeds < o.first_seeds)
    throw InputError(fmt::format("calibration.confirm_seeds = {} (allowed: >= seeds_per_point = {})", o.max_seeds,
                                 o.first_seeds));
  if (o.step < 1) throw InputError(fmt::format("calibration.confirm_step = {} (allowed: >= 1)", o.step));
  if (o.max_new_runs < 0) throw InputError(fmt::format("confirmation: max_new_runs = {} (allowed: >= 0)", o.max_new_runs));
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
        c.stop_reason = fmt::format("undecided after {} seeds: the next look (about {:.0f} s) would pass the time "
                                    "limit calibration.max_wall_seconds = {:g} s", n, per_run * extra, o.max_seconds);
        return c;
      }
    }
    n = next;
  }
}

}  // namespace silo::calibration
