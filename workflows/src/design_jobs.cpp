#include "design_jobs.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <fstream>
#include <memory>
#include <ostream>
#include <thread>

#include <fmt/format.h>

#include "child_run.hpp"
#include "mpi_farm.hpp"
#include "runners.hpp"
#include "silo/core/error.hpp"
#include "stage_cache.hpp"

namespace fs = std::filesystem;

namespace silo::cli {

namespace {

std::vector<std::string> job_arguments(const DesignJob& j, const fs::path& output) {
  std::vector<std::string> args = {"run", j.scene_file.string(), "-o", output.string(), "--no-plot", "--threads", "1"};
  for (const auto& o : j.overrides) args.insert(args.end(), {"--set", o});
  return args;
}

fs::path job_log(const DesignPlan& p, const DesignJob& j) {
  return p.out / "logs" / (j.cached.stem().string() + ".log");
}

// A run that fails may still write its result (an FEM that did not converge keeps what it
// reached): out of the cache, or a rerun would take it for the run's result (as pipeline.cpp),
// into <out>/failed/. Returns where it went, empty if there was none.
fs::path forget_failed(const DesignPlan& p, const DesignJob& j) {
  std::error_code ec;
  fs::path xmf = j.cached;
  fs::remove(xmf.replace_extension(".xmf"), ec);
  if (!fs::exists(j.cached)) return {};
  const fs::path kept = p.out / "failed" / j.cached.filename();
  fs::create_directories(kept.parent_path(), ec);
  fs::rename(j.cached, kept, ec);
  return ec ? fs::path() : kept;
}

void note_done(const DesignPlan& p, std::size_t i, JobOutcome& out, int status, std::ostream& log) {
  const DesignJob& j = p.jobs[i];
  out.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!out.ok) {
    out.note = fmt::format("exit status {}: {}", WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status),
                           log_tail(job_log(p, j), 400));
    out.kept = forget_failed(p, j);
  }
  log << fmt::format("design: [{}/{}] {} {}\n", i + 1, p.jobs.size(), j.what, out.ok ? "done" : "FAILED");
}

JobsSummary run_in_children(const DesignPlan& p, int parallel, std::ostream& log) {
  JobsSummary sum;
  sum.outcomes.resize(p.jobs.size());
  // A run's lock is held while its child computes (stage_cache.hpp).
  std::vector<std::unique_ptr<StageLock>> locks(p.jobs.size());
  const StopSignals stop;  // a stopped design stops its runs first (child_run.hpp)
  const auto start = [&](std::size_t i) -> pid_t {
    const DesignJob& j = p.jobs[i];
    auto lock = std::make_unique<StageLock>(p.out / "cache" / (j.cached.stem().string() + ".lock"), j.what, log);
    if (fs::exists(j.cached)) {
      sum.outcomes[i] = {true, true, "", {}};
      return -1;
    }
    locks[i] = std::move(lock);
    return spawn_silo(job_arguments(j, j.cached), job_log(p, j), "design run " + j.what);
  };
  const auto finished = [&](std::size_t i, int status) {
    note_done(p, i, sum.outcomes[i], status, log);
    locks[i].reset();
  };
  if (const int sig = run_children(p.jobs.size(), parallel, start, finished)) throw Interrupted(sig, "design");
  return sum;
}

// One run in this process (a rank of an MPI farm), into `dir`; its failure is reported.
farm::TaskReport run_in_process(const DesignJob& j, const fs::path& dir, int rank) {
  farm::TaskReport report;
  if (fs::exists(j.cached)) {  // a shared folder: the cache is seen from every rank
    report.ok = true;
    report.numbers = {1.0};
    return report;
  }
  const fs::path output = dir / j.cached.filename(), log_file = dir / (j.cached.stem().string() + ".log");
  std::ofstream run_log(log_file);
  RunContext ctx;
  ctx.output = output;
  ctx.threads = 1;
  ctx.threads_forced = true;
  ctx.no_plot = true;
  ctx.overrides = j.overrides;
  ctx.log = &run_log;
  ctx.command = "silo";
  for (const auto& a : job_arguments(j, j.cached)) ctx.command += " " + a;
  ctx.command += fmt::format(" (in the process of MPI rank {})", rank);
  try {
    report.ok = run_scene_of_its_kind(Scene::from_file(j.scene_file, full_schema(), j.overrides), ctx) == 0;
  } catch (const std::exception& e) {
    run_log << "silo: " << e.what() << "\n";
  }
  run_log.close();
  if (!report.ok) report.note = log_tail(log_file, 400);
  report.numbers = {0.0};
  report.files = farm::files_of(dir, j.cached.stem().string());
  return report;
}

// Every run over the ranks; rank 0 gathers the files into the cache. Another rank cannot see
// rank 0's cache unless the folder is shared (then it skips what is there); without a shared
// folder it computes and rank 0 keeps the first copy.
JobsSummary run_over_ranks(const DesignPlan& p, std::ostream& log) {
  const farm::World& world = farm::join();
  const farm::RankFolder folder(world, p.out / "cache", "design.runs");
  if (world.rank == 0)
    log << fmt::format("design: {} runs over {} MPI ranks (run i on rank i mod {})\n", p.jobs.size(), world.size,
                       world.size);
  const auto reports = farm::run_tasks_over_ranks(
      p.jobs.size(), [&](std::size_t i) { return run_in_process(p.jobs[i], folder.path(), world.rank); },
      p.out / "cache", log);
  JobsSummary sum;
  sum.rank_zero = world.rank == 0;
  if (!sum.rank_zero) return sum;
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const bool cached = !reports[i].numbers.empty() && reports[i].numbers.front() == 1.0;
    sum.outcomes.push_back({reports[i].ok, cached, reports[i].note, {}});
    // Logs arrive beside the results; they belong with the others.
    const fs::path log_file = p.out / "cache" / (p.jobs[i].cached.stem().string() + ".log");
    std::error_code ec;
    if (fs::exists(log_file)) fs::rename(log_file, job_log(p, p.jobs[i]), ec);
    if (!reports[i].ok) sum.outcomes.back().kept = forget_failed(p, p.jobs[i]);
  }
  return sum;
}

}  // namespace

JobsSummary run_design_jobs(const DesignPlan& p, int parallel, bool farm_over_ranks, std::ostream& log) {
  JobsSummary sum = farm_over_ranks ? run_over_ranks(p, log) : run_in_children(p, std::max(1, parallel), log);
  for (const auto& o : sum.outcomes) {
    if (!o.ok)
      ++sum.failed;
    else if (o.cached)
      ++sum.cached;
    else
      ++sum.ran;
  }
  if (sum.rank_zero)
    log << fmt::format("design: {} runs: {} computed, {} from the cache, {} failed\n", p.jobs.size(), sum.ran,
                       sum.cached, sum.failed);
  return sum;
}

}  // namespace silo::cli
