#pragma once
/// Sequential confirmation of a calibrated point: seeds are added (a few at a time) to the seed
/// mean until every target's verdict is decided or the runs or the time run out.
///
/// A target is decided (with at least 3 seeds) once the z-se interval of its seed mean lies inside the tolerance band
/// (reached: |mean - target| + z se <= tol, target_verdict.hpp) or wholly outside it (not
/// reached: |mean - target| - z se > tol). The confirmation stops as soon as every target is
/// reached, or one target is decided not reached (the point then fails whatever the other
/// targets do), or `max_seeds` seeds are in, or the next batch does not fit in the remaining
/// runs or the time limit. Repeated looks at a growing sample make each verdict slightly less
/// certain than one look at z = 2 (about 5 % instead of 2.3 % per side over ten looks:
/// Armitage, McPherson & Rowe 1969, J. R. Stat. Soc. A 132:235); the report gives z and the
/// number of seeds.
#include <cstdint>
#include <string>
#include <vector>

#include "silo/calibration/evaluation_cache.hpp"
#include "silo/calibration/forward_model.hpp"
#include "silo/calibration/seed_averaged_objective.hpp"

namespace silo::calibration {

struct SequentialConfirmationOptions {
  std::uint64_t base_seed = 1;  ///< the seeds are base_seed, base_seed + 1, ...
  int first_seeds = 3;          ///< seeds of the first look (typically the search's K, cached)
  int max_seeds = 20;           ///< at most this many seeds (typical 10-30 for a DEM lab)
  int step = 2;                 ///< seeds added per look (typical: the threads running seeds)
  int max_new_runs = 60;        ///< new (uncached) runs allowed
  /// Wall-clock seconds this confirmation may use; a look whose estimated time (seconds per new
  /// run times its new runs) would pass it is not started. 0: no limit.
  double max_seconds = 0.0;
  /// Estimate of the wall seconds of one new run until this confirmation has timed its own
  /// (e.g. the search's wall time over its runs); 0: unknown (the first added look is not checked).
  double seconds_per_run = 0.0;
};

/// Per target: +1 decided reached, -1 decided not reached, 0 undecided.
enum class Decision { kNotReached = -1, kUndecided = 0, kReached = 1 };

struct SequentialConfirmation {
  PointEvaluation point;           ///< the seed mean over `seeds` seeds
  int seeds = 0;
  std::vector<Decision> decisions;  ///< per target
  bool decided = false;            ///< every target reached, or one decided not reached
  std::string stop_reason;
  int new_runs = 0, cache_hits = 0, looks = 0;
};

/// Seeds below which nothing is decided (a standard error from 1 degree of freedom is too weak).
inline constexpr int kMinDecisionSeeds = 3;

/// The decision on one target at (mean, se) with the target's z and tolerance; undecided with
/// fewer than kMinDecisionSeeds seeds.
Decision decide_target(const MacroTarget& target, double mean, double se, int seeds);

/// Throws InputError for first_seeds < 1, max_seeds < first_seeds, step < 1, negative runs or
/// time; BudgetExhausted when even the first look does not fit in max_new_runs.
SequentialConfirmation confirm_sequentially(ForwardModel& model, EvaluationCache& cache,
                                            const std::vector<MacroTarget>& targets,
                                            const std::vector<double>& micro,
                                            const SequentialConfirmationOptions& options);

}  // namespace silo::calibration
