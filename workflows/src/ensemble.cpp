#include "ensemble.hpp"

#include "child_run.hpp"
#include "mpi_farm.hpp"
#include "run_dem_discharge.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <numeric>
#include <ostream>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "silo/core/assert.hpp"
#include "silo/core/consistency.hpp"
#include "silo/core/error.hpp"
#include "silo/core/provenance.hpp"

namespace fs = std::filesystem;

namespace silo::cli {

double quantile(std::vector<double> v, double q) { return quantile_type7(std::move(v), q); }

namespace {

// Linear interpolation of (x, y) at xi; x need not be sorted (sorted here).
std::vector<double> interpolate(std::vector<double> x, std::vector<double> y, const std::vector<double>& xi) {
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> xs(x.size()), ys(x.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    xs[i] = x[order[i]];
    ys[i] = y[order[i]];
  }
  std::vector<double> out(xi.size());
  for (std::size_t k = 0; k < xi.size(); ++k) {
    const auto it = std::lower_bound(xs.begin(), xs.end(), xi[k]);
    if (it == xs.begin()) {
      out[k] = ys.front();
    } else if (it == xs.end()) {
      out[k] = ys.back();
    } else {
      const std::size_t j = static_cast<std::size_t>(it - xs.begin());
      const double t = xs[j] == xs[j - 1] ? 0.0 : (xi[k] - xs[j - 1]) / (xs[j] - xs[j - 1]);
      out[k] = ys[j - 1] + t * (ys[j] - ys[j - 1]);
    }
  }
  return out;
}

struct Stats {
  std::vector<double> mean, std, lower, upper;
};

// Column statistics over members (rows: members, all of the same length).
Stats column_stats(const std::vector<std::vector<double>>& rows, const EnsembleBand& band) {
  Stats s;
  const std::size_t n = rows.front().size(), m = rows.size();
  s.mean.resize(n);
  s.std.resize(n);
  s.lower.resize(n);
  s.upper.resize(n);
  std::vector<double> col(m);
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t i = 0; i < m; ++i) col[i] = rows[i][j];
    const double mean = std::accumulate(col.begin(), col.end(), 0.0) / static_cast<double>(m);
    double ss = 0.0;
    for (double c : col) ss += (c - mean) * (c - mean);
    s.mean[j] = mean;
    s.std[j] = m > 1 ? std::sqrt(ss / static_cast<double>(m - 1)) : 0.0;
    s.lower[j] = quantile(col, band.lower);
    s.upper[j] = quantile(col, band.upper);
  }
  return s;
}

std::string unit_of(const ResultReader& r, const std::string& path) {
  return r.has_attribute(path, "unit") ? r.string_attribute(path, "unit") : "";
}

void collect_curve_groups(const ResultReader& r, const std::string& group, std::vector<std::string>* out) {
  for (const auto& m : r.members(group)) {
    const std::string path = group + "/" + m;
    if (!r.is_group(path)) continue;
    const auto children = r.members(path);
    const auto has = [&](const char* n) { return std::find(children.begin(), children.end(), n) != children.end(); };
    // A wall profile has z and normal (a surface profile z(x) is not one: its abscissa is x);
    // a series has t.
    const bool has_abscissa = (has("z") && has("normal")) || has("t");
    if (has_abscissa) out->push_back(path);
    collect_curve_groups(r, path, out);
  }
}

std::string band_suffix(double q) { return fmt::format("_p{:02d}", static_cast<int>(std::lround(q * 100))); }

}  // namespace

void aggregate_members(const std::vector<fs::path>& members, ResultWriter& out, const EnsembleBand& band) {
  SILO_ASSERT(!members.empty(), "aggregate_members: no members");
  std::vector<std::unique_ptr<ResultReader>> readers;
  for (const auto& m : members) readers.push_back(std::make_unique<ResultReader>(m));
  const ResultReader& first = *readers.front();
  const std::string band_text = fmt::format("{:g}-{:g}% quantiles over members (linear interpolation, type 7)",
                                            band.lower * 100, band.upper * 100);
  out.set_attribute("/", "ensemble_members", static_cast<std::int64_t>(members.size()));
  out.set_attribute("/", "ensemble_band", band_text);

  for (std::size_t i = 0; i < members.size(); ++i) {
    for (const char* g : {"provenance", "scalars", "profiles", "series", "fields"})
      if (readers[i]->exists(std::string("/") + g))
        out.copy_from(members[i], std::string("/") + g, fmt::format("/members/{}/{}", i, g));
  }

  std::vector<std::string> groups;
  for (const char* top : {"/profiles", "/series"}) collect_curve_groups(first, top, &groups);
  for (const auto& g : groups) {
    const auto names = first.members(g);
    const std::string abscissa = std::find(names.begin(), names.end(), "z") != names.end() ? "z" : "t";
    std::vector<std::vector<double>> xs;
    bool present_everywhere = true;
    for (const auto& r : readers) {
      if (!r->exists(g + "/" + abscissa)) {
        present_everywhere = false;
        break;
      }
      xs.push_back(r->read_vector(g + "/" + abscissa));
    }
    if (!present_everywhere) continue;  // a curve not every member has cannot be averaged
    const bool same = std::all_of(xs.begin(), xs.end(), [&](const auto& x) { return x == xs.front(); });
    std::vector<double> grid = xs.front();
    if (!same) {
      double lo = -INFINITY, hi = INFINITY;
      std::size_t n = 0;
      for (const auto& x : xs) {
        if (x.empty()) continue;
        lo = std::max(lo, *std::min_element(x.begin(), x.end()));
        hi = std::min(hi, *std::max_element(x.begin(), x.end()));
        n = std::max(n, x.size());
      }
      if (!(hi > lo) || n < 2) continue;
      grid.resize(n);
      for (std::size_t k = 0; k < n; ++k)
        grid[k] = lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(n - 1);
    }
    out.write_vector(g + "/" + abscissa, grid, unit_of(first, g + "/" + abscissa));
    out.set_attribute(
        g, "ensemble_grid",
        same ? std::string("common to all members") : std::string("interpolated onto the range all members cover"));
    for (const auto& name : names) {
      const std::string path = g + "/" + name;
      if (name == abscissa || first.is_group(path)) continue;
      std::vector<std::vector<double>> rows;
      for (std::size_t i = 0; i < readers.size(); ++i) {
        if (!readers[i]->exists(path)) break;
        auto y = readers[i]->read_vector(path);
        if (y.size() != xs[i].size()) break;
        rows.push_back(same ? std::move(y) : interpolate(xs[i], std::move(y), grid));
      }
      if (rows.size() != readers.size() || rows.front().empty()) continue;
      const Stats s = column_stats(rows, band);
      const std::string unit = unit_of(first, path);
      out.write_vector(path, s.mean, unit);
      out.write_vector(path + "_std", s.std, unit);
      out.write_vector(path + band_suffix(band.lower), s.lower, unit);
      out.write_vector(path + band_suffix(band.upper), s.upper, unit);
    }
    if (first.has_attribute(g, "label"))
      out.set_attribute(g, "label", first.string_attribute(g, "label") + " (ensemble mean)");
  }

  std::map<std::string, std::vector<double>> values;
  std::map<std::string, Scalar> meta;
  for (const auto& r : readers) {
    for (const auto& [name, s] : r->scalars()) {
      values[name].push_back(s.value);
      meta[name] = s;
    }
  }
  for (const auto& [name, v] : values) {
    if (v.size() != readers.size()) continue;
    std::vector<std::vector<double>> rows;  // one row per member, one column
    for (double x : v) rows.push_back({x});
    const Stats st = column_stats(rows, band);
    const Scalar& m = meta[name];
    out.write_scalar(name, {st.mean[0], m.unit, m.help.empty() ? "ensemble mean" : m.help + " (ensemble mean)"});
    out.write_scalar(name + "_std", {st.std[0], m.unit, "ensemble standard deviation of " + name});
    out.write_scalar(name + band_suffix(band.lower), {st.lower[0], m.unit, "lower band edge of " + name});
    out.write_scalar(name + band_suffix(band.upper), {st.upper[0], m.unit, "upper band edge of " + name});
    out.write_vector("/ensemble/scalars/" + name, v, m.unit);
  }
}

namespace {

// What became of one member: its result file (and beside it <file>.checkpoint if it kept its
// final state) or why it failed.
struct MemberOutcome {
  std::size_t index = 0;
  std::uint64_t seed = 0;
  bool ok = false;
  std::string failure;
  fs::path file;
};

fs::path member_file(const fs::path& dir, std::size_t index) { return dir / fmt::format("member_{:04d}.h5", index); }
fs::path member_log(const fs::path& dir, std::size_t index) { return dir / fmt::format("member_{:04d}.log", index); }

// The arguments of `silo` that run one member as a process of its own: the same run as the
// member of a rank (run_member_in_process), which records them as its command.
std::vector<std::string> member_arguments(const fs::path& scene_path, const RunContext& ctx, const fs::path& file,
                                          std::uint64_t seed, int threads) {
  std::vector<std::string> args = {"run",      scene_path.string(),  "-o",        file.string(),
                                   "--seed",   std::to_string(seed), "--threads", std::to_string(threads),
                                   "--no-plot"};
  if (ctx.engine != "builtin") args.insert(args.end(), {"--engine", ctx.engine, "--ranks", std::to_string(ctx.ranks)});
  for (const auto& o : ctx.overrides) args.insert(args.end(), {"--set", o});
  return args;
}

// Members at once: a LAMMPS member runs --ranks processes of its own, so that many fewer start
// together (members x ranks <= threads, at least one member) and the cores are not oversubscribed.
int member_jobs(const RunContext& ctx) {
  const int processes_each = ctx.engine == "lammps" ? std::max(1, ctx.ranks) : 1;
  return ensemble_jobs(ctx.seeds, std::max(1, ctx.threads / processes_each));
}

// Runs every member, `jobs` at a time, each as a child `silo` into `work`. A member that fails
// is reported and the others go on. A stop signal stops the running members and throws
// Interrupted.
std::vector<MemberOutcome> run_members_in_children(const fs::path& scene_path, const RunContext& ctx,
                                                   const fs::path& work, std::uint64_t base_seed,
                                                   const WallClock& clock) {
  std::ostream& log = *ctx.log;
  const int n = ctx.seeds;
  const int jobs = member_jobs(ctx);
  const int threads_each = ensemble_threads_per_member(n, ctx.threads);
  std::vector<MemberOutcome> outcomes(static_cast<std::size_t>(n));
  std::vector<WallClock> started(static_cast<std::size_t>(n));
  int done = 0;
  const StopSignals stop;  // a stopped ensemble stops its members first (child_run.hpp)
  const auto start = [&](std::size_t i) {
    MemberOutcome& m = outcomes[i];
    m.index = i;
    m.seed = base_seed + i;
    m.file = member_file(work, i);
    started[i] = WallClock();
    return spawn_silo(member_arguments(scene_path, ctx, m.file, m.seed, threads_each), member_log(work, i),
                      fmt::format("ensemble member {}", i));
  };
  const auto finished = [&](std::size_t i, int status) {
    MemberOutcome& m = outcomes[i];
    m.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    ++done;
    log << fmt::format("ensemble: member {}/{} (seed {}) {} in {:.1f} s; elapsed {:.1f} s\n", m.index + 1, n, m.seed,
                       m.ok ? "done" : "FAILED", started[i].seconds(), clock.seconds());
    if (!m.ok)
      m.failure = fmt::format("member {} (seed {}) exited with status {}:\n{}", m.index, m.seed,
                              WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status),
                              log_tail(member_log(work, m.index)));
  };
  if (const int sig = run_children(static_cast<std::size_t>(n), jobs, start, finished))
    throw Interrupted(sig, fmt::format("ensemble ({} of {} members done)", done, n));
  return outcomes;
}

// Runs member `index` in this process (a rank of an MPI farm) into `dir`, its log beside it,
// as `silo run` would in a child with member_arguments. Its failure is reported, not thrown.
farm::TaskReport run_member_in_process(const Scene& scene, const fs::path& scene_path, const RunContext& ctx,
                                       const fs::path& dir, std::size_t index, std::uint64_t seed,
                                       const WallClock& clock, int rank) {
  const fs::path file = member_file(dir, index), log_file = member_log(dir, index);
  RunContext member = ctx;
  member.output = file;
  member.seed = seed;
  member.seeds = 1;
  member.threads_forced = true;
  member.no_plot = true;
  member.farm_over_ranks = false;
  std::string command = "silo";
  for (const auto& a : member_arguments(scene_path, ctx, file, seed, ctx.threads)) command += " " + a;
  member.command = command + fmt::format(" (in the process of MPI rank {})", rank);
  std::ofstream member_log_stream(log_file);
  member.log = &member_log_stream;
  farm::TaskReport report;
  const WallClock member_clock;
  try {
    report.ok = run_scene_of_its_kind(scene, member) == 0;
    if (!report.ok) report.note = "its runner returned a non-zero status";
  } catch (const InputError& e) {
    report.note = fmt::format("bad input: {}", e.what());
  } catch (const std::exception& e) {
    report.note = fmt::format("run failed: {}", e.what());
  }
  member_log_stream << (report.ok ? "" : "silo: " + report.note + "\n");
  member_log_stream.close();
  *ctx.log << fmt::format("ensemble: member {}/{} (seed {}) {} on rank {} in {:.1f} s; elapsed {:.1f} s\n", index + 1,
                          ctx.seeds, seed, report.ok ? "done" : "FAILED", rank, member_clock.seconds(),
                          clock.seconds());
  if (!report.ok)
    report.note = fmt::format("member {} (seed {}) failed on MPI rank {}:\n{}", index, seed, rank, log_tail(log_file));
  report.files = farm::files_of(dir, file.stem().string());
  return report;
}

// Runs every member in the processes of the MPI ranks (mpi_farm.hpp), `ctx.threads` threads
// each, one member at a time per rank: HDF5's serial build is not thread-safe. Rank 0 gathers
// the members into `work` and returns them; the other ranks return nothing.
std::vector<MemberOutcome> run_members_over_ranks(const Scene& scene, const fs::path& scene_path, const RunContext& ctx,
                                                  const fs::path& work, std::uint64_t base_seed,
                                                  const WallClock& clock) {
  const farm::World& world = farm::join();
  const auto n = static_cast<std::size_t>(ctx.seeds);
  // Rank 0 runs its members where it gathers the others; another rank in a folder of its node
  // (TMPDIR), since the members travel to rank 0 as messages.
  const farm::RankFolder folder(world, work, ctx.output.filename().string() + ".members");
  const fs::path& own = folder.path();
  if (world.rank == 0)
    *ctx.log << fmt::format(
        "ensemble: {} members over {} MPI ranks (member i on rank i mod {}), one at a time per "
        "rank with {} thread(s) each\n",
        n, world.size, world.size, ctx.threads);
  const auto reports = farm::run_tasks_over_ranks(
      n,
      [&](std::size_t i) {
        return run_member_in_process(scene, scene_path, ctx, own, i, base_seed + i, clock, world.rank);
      },
      work, *ctx.log);
  std::vector<MemberOutcome> outcomes;
  for (std::size_t i = 0; i < reports.size(); ++i)
    outcomes.push_back({i, base_seed + i, reports[i].ok, reports[i].note, member_file(work, i)});
  return outcomes;
}

// The ensemble's result from the members that succeeded, the failed ones named in it
// (/ensemble/failed_seeds, /ensemble/failures/member_<i>); every member's final state kept as
// <result>.seed-<seed>.checkpoint. Throws RunError if a member failed, once the result of the
// others is written, and without writing anything if none succeeded.
void write_ensemble_result(const Scene& scene, const RunContext& ctx, const std::vector<MemberOutcome>& members,
                           std::uint64_t base_seed, const WallClock& clock, int ranks) {
  std::ostream& log = *ctx.log;
  std::vector<fs::path> kept;
  std::vector<std::int64_t> kept_seeds, failed_seeds;
  std::string failures;
  for (const auto& m : members) {
    if (m.ok) {
      kept.push_back(m.file);
      kept_seeds.push_back(static_cast<std::int64_t>(m.seed));
    } else {
      failed_seeds.push_back(static_cast<std::int64_t>(m.seed));
      failures += m.failure.substr(0, m.failure.find_last_not_of('\n') + 1) + "\n";
    }
  }
  const std::size_t n = members.size();
  if (kept.empty()) throw RunError(fmt::format("ensemble: all {} members failed; no result written:\n{}", n, failures));
  ResultWriter out(ctx.output);
  write_scene_group(out, scene);
  aggregate_members(kept, out);
  out.write_int_vector("/ensemble/member_seeds", kept_seeds);
  out.set_attribute("/", "ensemble_members_failed", static_cast<std::int64_t>(failed_seeds.size()));
  if (!failed_seeds.empty()) out.write_int_vector("/ensemble/failed_seeds", failed_seeds);
  for (const auto& m : members)
    if (!m.ok) out.write_text(fmt::format("/ensemble/failures/member_{:04d}", m.index), m.failure);
  Provenance prov = Provenance::start();
  prov.seed = base_seed;
  prov.threads = ctx.threads;
  prov.command = ctx.command;
  prov.wall_time_s = clock.seconds();
  prov.write(out);
  out.set_attribute("/provenance", "seeds", fmt::format("{}..{}", base_seed, base_seed + n - 1));
  if (ranks > 0) out.set_attribute("/provenance", "mpi_ranks", static_cast<std::int64_t>(ranks));
  // Beside the seeds, so that `silo show` names the members this result lacks.
  if (!failed_seeds.empty())
    out.set_attribute("/provenance", "failed_seeds", fmt::format("{}", fmt::join(failed_seeds, ", ")));
  out.write_scalar("ensemble_wall_time_s", {prov.wall_time_s, "s", "wall time of the whole ensemble"});
  out.commit();
  log << "wrote " << ctx.output.string() << "\n";
  // Each member's final state, so that another run (a discharge after this filling) can resume
  // the same packings: <result>.seed-<seed>.checkpoint. Moved only once the result exists.
  for (const auto& m : members) {
    const fs::path ck = m.file.string() + ".checkpoint";
    if (!m.ok || !fs::exists(ck)) continue;
    const fs::path kept_ck = ctx.output.string() + fmt::format(".seed-{}.checkpoint", m.seed);
    std::error_code ec;
    fs::rename(ck, kept_ck, ec);
    if (ec) fs::copy_file(ck, kept_ck, fs::copy_options::overwrite_existing);
  }
  // The discharge plots of the ensemble: members' mean with the band (the script reads the
  // first member's velocity fields).
  if (!ctx.no_plot && scene.kind() == "dem" && discharge_enabled(scene)) plot_discharge(ctx.output, log);
  if (!failed_seeds.empty())
    throw RunError(fmt::format("ensemble: {} of {} members failed (seeds {}); {} keeps the other {}:\n{}",
                               failed_seeds.size(), n, fmt::join(failed_seeds, ", "), ctx.output.string(), kept.size(),
                               failures));
}

}  // namespace

int run_ensemble(const fs::path& scene_path, const Scene& scene, const RunContext& ctx) {
  std::ostream& log = *ctx.log;
  const int n = ctx.seeds;
  const std::uint64_t base_seed = ctx.seed.value_or(static_cast<std::uint64_t>(scene.integer("scene.seed")));
  WallClock clock;

  const fs::path dir = ctx.output.parent_path().empty() ? fs::path(".") : ctx.output.parent_path();
  const fs::path work = dir / fmt::format(".{}.members-{}", ctx.output.filename().string(), getpid());
  const bool gathers = !ctx.farm_over_ranks || farm::join().rank == 0;
  if (gathers) fs::create_directories(work);
  struct Cleanup {
    fs::path p;
    ~Cleanup() {
      std::error_code ec;
      if (!p.empty()) fs::remove_all(p, ec);
    }
  } cleanup{gathers ? work : fs::path()};

  std::vector<MemberOutcome> members;
  if (ctx.farm_over_ranks) {
    members = run_members_over_ranks(scene, scene_path, ctx, work, base_seed, clock);
    if (!gathers) return 0;  // this rank's members are with rank 0
  } else {
    log << fmt::format("ensemble: {} members (seeds {}..{}), {} at a time with {} thread(s) each\n", n, base_seed,
                       base_seed + static_cast<std::uint64_t>(n) - 1, member_jobs(ctx),
                       ensemble_threads_per_member(n, ctx.threads));
    members = run_members_in_children(scene_path, ctx, work, base_seed, clock);
  }
  write_ensemble_result(scene, ctx, members, base_seed, clock, ctx.farm_over_ranks ? farm::join().size : 0);
  return 0;
}

}  // namespace silo::cli
