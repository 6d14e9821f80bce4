// Decoupled (block Gauss-Seidel) inverse calibration: nonlinear block Gauss-Seidel iteration
// (Ortega & Rheinboldt 1970, "Iterative Solution of Nonlinear Equations in Several Variables",
// sec. 7.4), each block solved by the NLopt driver of inverse_calibration.cpp.
#include "silo/calibration/decoupled_calibration.hpp"
#include "silo/calibration/target_verdict.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "silo/calibration/seed_averaged_objective.hpp"
#include "silo/calibration/sequential_confirmation.hpp"
#include "silo/core/error.hpp"

namespace silo::calibration {
namespace {

[[noreturn]] void bad(const std::string& what) { throw InputError("calibration (decoupled search): " + what); }

std::size_t index_of(const std::vector<std::string>& names, const std::string& n) {
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
}

// The value a parameter holds before its block is searched.
double start_value(const MicroParameter& p) {
  if (!std::isnan(p.initial)) return p.initial;
  return p.log_scale ? std::sqrt(p.lower * p.upper) : 0.5 * (p.lower + p.upper);
}

}  // namespace

CalibrationReport calibrate_decoupled(const std::vector<SearchBlock>& blocks, EvaluationCache& cache,
                                      const InverseCalibrationOptions& o, int max_sweeps) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> pnames, tnames;
  for (const auto& p : o.parameters) pnames.push_back(p.name);
  for (const auto& t : o.targets) tnames.push_back(t.output);
  if (blocks.empty()) bad("no block (allowed: at least one)");
  if (max_sweeps < 1) bad(fmt::format("max_sweeps = {} (allowed: >= 1)", max_sweeps));
  std::vector<int> target_block(tnames.size(), -1), param_block(pnames.size(), -1);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const auto& bl = blocks[b];
    if (!bl.model) bad(fmt::format("block {} has no model", b));
    int free = 0;
    for (const auto& n : bl.parameters) {
      const auto i = index_of(pnames, n);
      if (i == pnames.size()) bad(fmt::format("block {} names parameter '{}' (allowed: one of the [parameters])", b, n));
      if (o.parameters[i].upper > o.parameters[i].lower) {
        if (param_block[i] >= 0) bad(fmt::format("parameter '{}' is in blocks {} and {} (allowed: one)", n, param_block[i], b));
        param_block[i] = static_cast<int>(b);
        ++free;
      }
    }
    if (free == 0) bad(fmt::format("block {} has no free parameter (allowed: at least one with lower < upper)", b));
    if (bl.targets.empty()) bad(fmt::format("block {} has no target", b));
    for (const auto& n : bl.targets) {
      const auto i = index_of(tnames, n);
      if (i == tnames.size()) bad(fmt::format("block {} names target '{}' (allowed: one of the [targets])", b, n));
      if (target_block[i] >= 0) bad(fmt::format("target '{}' is in blocks {} and {} (allowed: one)", n, target_block[i], b));
      target_block[i] = static_cast<int>(b);
    }
  }
  for (std::size_t i = 0; i < tnames.size(); ++i)
    if (target_block[i] < 0) bad(fmt::format("target '{}' is in no block", tnames[i]));

  std::vector<double> x;
  for (const auto& p : o.parameters) x.push_back(p.upper > p.lower ? start_value(p) : p.lower);
  const bool sequential = o.confirm_step > 0 && o.confirm_seeds > o.seeds_per_point;
  int final_seeds = o.seeds_per_point;
  std::string confirmation;
  std::vector<std::uint64_t> seeds;
  for (int k = 0; k < std::max(o.seeds_per_point, o.confirm_seeds); ++k) seeds.push_back(o.base_seed + static_cast<std::uint64_t>(k));

  CalibrationReport rep;
  rep.parameter_names = pnames;
  rep.targets = o.targets;
  rep.converged = true;
  int runs = 0, hits = 0;
  std::vector<std::vector<std::string>> block_unreached(blocks.size());
  std::vector<double> out(tnames.size(), 0.0), out_se(tnames.size(), 0.0);
  std::vector<int> out_seeds(tnames.size(), 0);
  bool final_ok = false;
  std::string why;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    std::vector<bool> block_reached(blocks.size(), false);
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const auto& bl = blocks[b];
      InverseCalibrationOptions sub = o;
      // The response surface confirms its own point (the final check below then finds its seeds
      // cached); any other local method leaves the confirmation to the final check.
      const bool self_confirming = o.local_method == LocalMethod::kResponseSurface && sequential;
      if (!self_confirming) sub.confirm_seeds = 0;
      sub.max_forward_runs = o.max_forward_runs - runs;
      // A block that confirms itself would spend the whole budget on its own seeds: it leaves
      // each later block a plain response-surface search, (d + 3) points of K seeds (start,
      // d axis points, a step, one more), and the later blocks' final checks their cached K.
      if (self_confirming)
        for (std::size_t later = b + 1; later < blocks.size(); ++later) {
          int free_later = 0;
          for (std::size_t i = 0; i < param_block.size(); ++i)
            if (param_block[i] == static_cast<int>(later)) ++free_later;
          sub.max_forward_runs -= (free_later + 3) * o.seeds_per_point;
        }
      if (sub.max_forward_runs < o.seeds_per_point) {
        why = fmt::format("budget of {} forward runs spent before block {} of sweep {}", o.max_forward_runs, b, sweep + 1);
        rep.converged = false;
        break;
      }
      if (sweep > 0) sub.global_points = 0;  // later sweeps polish from the current point
      for (std::size_t i = 0; i < sub.parameters.size(); ++i) {
        auto& p = sub.parameters[i];
        if (param_block[i] == static_cast<int>(b)) {
          p.initial = x[i];
        } else {
          p.lower = p.upper = x[i];
          p.initial = std::numeric_limits<double>::quiet_NaN();
        }
      }
      sub.targets.clear();
      for (std::size_t i = 0; i < tnames.size(); ++i)
        if (target_block[i] == static_cast<int>(b)) sub.targets.push_back(o.targets[i]);
      auto r = calibrate_nlopt(*bl.model, cache, sub);
      const std::string stage = fmt::format("sweep {} block {} ", sweep + 1, b);
      for (auto h : r.history) {
        h.index = static_cast<int>(rep.history.size());
        h.stage = stage + h.stage;
        h.forward_runs += runs;
        // Outputs per block target, spread onto all targets (NaN: not measured by this block).
        std::vector<double> yo(tnames.size(), std::nan("")), yse(tnames.size(), std::nan(""));
        for (std::size_t j = 0; j < sub.targets.size(); ++j) {
          const auto i = index_of(tnames, sub.targets[j].output);
          yo[i] = h.outputs[j];
          yse[i] = h.outputs_se[j];
        }
        h.outputs = yo;
        h.outputs_se = yse;
        rep.history.push_back(std::move(h));
      }
      runs += r.forward_runs;
      hits += r.cache_hits;
      rep.converged = rep.converged && r.converged;
      block_reached[b] = r.reached;
      block_unreached[b] = r.unreached;
      if (!rep.method.empty()) rep.method += "; ";
      rep.method += fmt::format("block {} ({}): {}", b, fmt::join(bl.targets, ", "), r.method);
      if (!r.best_parameters.empty())
        for (std::size_t i = 0; i < x.size(); ++i)
          if (param_block[i] == static_cast<int>(b)) x[i] = r.best_parameters[i];
      why += (why.empty() ? "" : "; ") + fmt::format("block {}: {}", b, r.stop_reason);
    }
    // Every block's targets at the final point, over the confirmation seeds when asked
    // (sequentially, seeds added until decided, when confirm_step > 0).
    final_ok = true;
    final_seeds = std::numeric_limits<int>::max();
    confirmation.clear();
    bool lost = false;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      std::vector<MacroTarget> ts;
      for (std::size_t i = 0; i < tnames.size(); ++i)
        if (target_block[i] == static_cast<int>(b)) ts.push_back(o.targets[i]);
      try {
        PointEvaluation pe;
        if (sequential) {
          SequentialConfirmationOptions co;
          co.base_seed = o.base_seed;
          // First look at the seeds already run at this point (the block's own confirmation):
          // a look at fewer seeds than were seen would be a look back, not a sequential one.
          int cached = 0;
          while (cache.find(blocks[b].model->identity(), blocks[b].model->cache_parameters(x),
                            o.base_seed + static_cast<std::uint64_t>(cached)))
            ++cached;
          co.first_seeds = std::clamp(cached, o.seeds_per_point, o.confirm_seeds);
          co.max_seeds = o.confirm_seeds;
          co.step = o.confirm_step;
          co.max_new_runs = o.max_forward_runs - runs;
          const double used = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          if (o.max_wall_seconds > 0.0) co.max_seconds = std::max(1e-9, o.max_wall_seconds - used);
          if (runs > 0) co.seconds_per_run = used / runs;
          const auto c = confirm_sequentially(*blocks[b].model, cache, ts, x, co);
          pe = c.point;
          runs += c.new_runs;
          hits += c.cache_hits;
          final_seeds = std::min(final_seeds, c.seeds);
          confirmation += fmt::format("{}block {}: {}", confirmation.empty() ? "" : "; ", b, c.stop_reason);
        } else {
          SeedAveragedObjective f(*blocks[b].model, cache, ts, seeds, o.max_forward_runs - runs);
          pe = f.evaluate(x);
          runs += f.forward_runs();
          hits += f.cache_hits();
          final_seeds = static_cast<int>(seeds.size());
        }
        const int block_seeds = static_cast<int>(pe.seed_outputs.empty() ? seeds.size() : pe.seed_outputs.size());
        for (std::size_t j = 0; j < ts.size(); ++j) {
          const auto i = index_of(tnames, ts[j].output);
          out[i] = pe.mean[j];
          out_se[i] = pe.se[j];
          out_seeds[i] = block_seeds;
        }
        if (!pe.within_tolerance) {
          final_ok = false;
          lost = lost || block_reached[b];
        }
      } catch (const BudgetExhausted&) {
        final_ok = false;
        why += fmt::format("; the final check of block {} did not fit in the budget", b);
      }
    }
    if (final_ok || !lost) break;
    why += fmt::format("; sweep {}: a target reached by its block was lost at the final point", sweep + 1);
  }
  rep.best_parameters = x;
  rep.best_outputs = out;
  rep.best_outputs_se = out_se;
  rep.best_output_seeds = out_seeds;
  if (final_seeds == std::numeric_limits<int>::max()) final_seeds = o.seeds_per_point;
  rep.best_seeds = final_seeds;
  rep.confirmation = confirmation;
  rep.reached = final_ok;
  rep.stop_reason = why;
  rep.points = static_cast<int>(rep.history.size());
  rep.forward_runs = runs;
  rep.cache_hits = hits;
  for (std::size_t i = 0; i < tnames.size(); ++i) {
    const double r = (out[i] - o.targets[i].value) / o.targets[i].scale;
    rep.best_objective += r * r;
  }
  for (std::size_t i = 0; i < pnames.size(); ++i) {
    const auto& p = o.parameters[i];
    if (!(p.upper > p.lower)) continue;
    const double span = p.upper - p.lower;
    if (x[i] - p.lower < 1e-3 * span) rep.parameters_at_bounds.push_back(p.name + " at its lower bound");
    if (p.upper - x[i] < 1e-3 * span) rep.parameters_at_bounds.push_back(p.name + " at its upper bound");
  }
  // Each target is judged over the seeds its own block's mean was taken over (they differ per
  // block after a sequential confirmation), by the report's one verdict (CalibrationReport::verdict),
  // which the log text and the result file state too.
  bool all_reached = true;
  for (std::size_t i = 0; i < tnames.size(); ++i) {
    if (rep.verdict(i).reached) continue;
    all_reached = false;
    rep.unreached.push_back(rep.unreached_line(i));
  }
  rep.reached = final_ok && all_reached;
  if (!rep.unreached.empty())
    for (const auto& lines : block_unreached)
      if (!lines.empty()) rep.unreached.push_back(lines.back());  // each block's verdict
  std::vector<std::string> ids;
  for (const auto& bl : blocks) ids.push_back(bl.model->identity());
  rep.model = fmt::format("{}", fmt::join(ids, " | "));
  rep.method = "decoupled: " + rep.method;
  rep.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace silo::calibration
