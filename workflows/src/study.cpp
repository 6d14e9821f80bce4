#include "study.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <ostream>

#include <fmt/format.h>

#include "child_run.hpp"
#include "mpi_farm.hpp"
#include "runners.hpp"
#include "silo/core/error.hpp"
#include "silo/core/provenance.hpp"
#include "silo/core/result_store.hpp"
#include "silo/embedded.hpp"

namespace fs = std::filesystem;

namespace silo::cli {

Knob parse_knob(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
    throw InputError(
        fmt::format("--sweep {}: expected KEY=V1,V2,... (cheapest first), e.g. --sweep fem.mesh.ny=15,30,60", spec));
  Knob k;
  k.key = spec.substr(0, eq);
  std::string rest = spec.substr(eq + 1);
  std::size_t start = 0;
  for (;;) {
    const auto comma = rest.find(',', start);
    k.values.push_back(rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (k.values.size() < 2) throw InputError(fmt::format("--sweep {}: give at least two values", spec));
  return k;
}

std::vector<Knob> default_knobs(const std::string& kind) {
  if (kind == "fem") return {{"fem.mesh.ny", {"15", "30", "60", "120"}}, {"fem.mesh.nx", {"5", "10", "20", "40"}}};
  if (kind == "dem") return {{"dem.time_step.fraction", {"0.3", "0.2", "0.1", "0.05"}}};
  return {};
}

double relative_rms_difference(const std::vector<double>& z, const std::vector<double>& p,
                               const std::vector<double>& zr, const std::vector<double>& pr) {
  const auto sorted = [](const std::vector<double>& x, const std::vector<double>& y) {
    std::vector<std::size_t> o(x.size());
    std::iota(o.begin(), o.end(), 0);
    std::sort(o.begin(), o.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
    std::vector<double> xs, ys;
    for (auto i : o) {
      xs.push_back(x[i]);
      ys.push_back(y[i]);
    }
    return std::pair{xs, ys};
  };
  const auto [a, pa] = sorted(z, p);
  const auto [b, pb] = sorted(zr, pr);
  if (a.size() < 2 || b.size() < 2) return NAN;
  const double lo = std::max(a.front(), b.front()), hi = std::min(a.back(), b.back());
  if (!(hi > lo)) return NAN;
  const auto interp = [](const std::vector<double>& x, const std::vector<double>& y, double v) {
    const auto it = std::lower_bound(x.begin(), x.end(), v);
    if (it == x.begin()) return y.front();
    if (it == x.end()) return y.back();
    const std::size_t j = static_cast<std::size_t>(it - x.begin());
    const double t = x[j] == x[j - 1] ? 0.0 : (v - x[j - 1]) / (x[j] - x[j - 1]);
    return y[j - 1] + t * (y[j] - y[j - 1]);
  };
  const int n = 400;
  double num = 0.0, den = 0.0;
  for (int i = 0; i < n; ++i) {
    const double v = lo + (hi - lo) * (i + 0.5) / n;
    const double d = interp(a, pa, v) - interp(b, pb, v), r = interp(b, pb, v);
    num += d * d;
    den += r * r;
  }
  return den > 0 ? std::sqrt(num / den) : NAN;
}

std::vector<std::size_t> pareto_front(const std::vector<double>& cost, const std::vector<double>& error) {
  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < cost.size(); ++i) {
    if (!std::isfinite(error[i])) continue;
    bool dominated = false;
    for (std::size_t j = 0; j < cost.size() && !dominated; ++j) {
      if (j == i || !std::isfinite(error[j])) continue;
      dominated = cost[j] <= cost[i] && error[j] <= error[i] && (cost[j] < cost[i] || error[j] < error[i]);
    }
    if (!dominated) front.push_back(i);
  }
  return front;
}

namespace {

struct Point {
  std::string label;
  std::vector<std::string> settings;
  fs::path result;
  double cost = NAN, error = NAN;
  bool ok = false;
  std::string note;
};

std::string choose_profile(const ResultReader& r, const std::string& wanted) {
  if (!wanted.empty()) return wanted;
  const auto groups = r.members("/profiles/filled");
  for (const auto& g : groups)
    if (g.find("mean") != std::string::npos && g.find("janssen") == std::string::npos) return "/profiles/filled/" + g;
  for (const auto& g : groups)
    if (g.find("janssen") == std::string::npos) return "/profiles/filled/" + g;
  return "";
}

fs::path run_result(const fs::path& dir, std::size_t i) { return dir / fmt::format("run_{:03d}.h5", i); }
fs::path run_log(const fs::path& dir, std::size_t i) { return dir / fmt::format("run_{:03d}.log", i); }

void log_point(const std::vector<Point>& points, std::size_t i, std::ostream& log) {
  const Point& p = points[i];
  log << fmt::format("[{}/{}] {:<40} {}\n", i + 1, points.size(), p.label,
                     p.ok ? fmt::format("{:.2f} s", p.cost) : std::string("FAILED"));
}

// The arguments of `silo` for one run of a point, as a child or as the command a rank records.
std::vector<std::string> point_arguments(const StudyOptions& opt, const Point& p) {
  std::vector<std::string> args = {"run",       opt.scene.string(),         "-o", p.result.string(), "--no-plot",
                                   "--threads", std::to_string(opt.threads)};
  for (const auto& o : opt.overrides) args.insert(args.end(), {"--set", o});
  for (const auto& s : p.settings) args.insert(args.end(), {"--set", s});
  return args;
}

double wall_time_of(const fs::path& result) {
  const ResultReader r(result);
  return r.scalars().count("wall_time_s") ? r.scalars().at("wall_time_s").value : NAN;
}

// The point's runs (opt.repeats), each a child `silo` into p.result; sets ok, cost and note.
void run_point_in_children(const StudyOptions& opt, Point& p, const fs::path& log_file) {
  for (int rep = 0; rep < std::max(1, opt.repeats); ++rep) {
    const pid_t pid = spawn_silo(point_arguments(opt, p), log_file, "study run " + p.label);
    int status = 0;
    waitpid(pid, &status, 0);
    p.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!p.ok) {
      p.note = "run failed: " + log_tail(log_file, 300);
      return;
    }
    const double t = wall_time_of(p.result);
    p.cost = std::isnan(p.cost) ? t : std::min(p.cost, t);
  }
}

// The point's runs in this process (a rank of an MPI farm), as run_point_in_children would run
// them in children; reports the cost as its one number, the result and the log as its files.
farm::TaskReport run_point_in_process(const StudyOptions& opt, const Point& p, const fs::path& log_file, int rank) {
  std::vector<std::string> overrides = opt.overrides;
  overrides.insert(overrides.end(), p.settings.begin(), p.settings.end());
  std::ofstream run_log_stream(log_file);
  RunContext ctx;
  ctx.output = p.result;
  ctx.threads = opt.threads;
  ctx.threads_forced = true;
  ctx.no_plot = true;
  ctx.overrides = overrides;
  ctx.log = &run_log_stream;
  ctx.command = "silo";
  for (const auto& a : point_arguments(opt, p)) ctx.command += " " + a;
  ctx.command += fmt::format(" (in the process of MPI rank {})", rank);
  farm::TaskReport report;
  double cost = NAN;
  try {
    const Scene scene = Scene::from_file(opt.scene, full_schema(), overrides);
    for (int rep = 0; rep < std::max(1, opt.repeats); ++rep) {
      run_scene_of_its_kind(scene, ctx);
      const double t = wall_time_of(p.result);
      cost = std::isnan(cost) ? t : std::min(cost, t);
    }
    report.ok = true;
  } catch (const std::exception& e) {
    run_log_stream << "silo: " << e.what() << "\n";
  }
  run_log_stream.close();
  if (!report.ok) report.note = "run failed: " + log_tail(log_file, 300);
  report.numbers = {cost};
  report.files = farm::files_of(log_file.parent_path(), log_file.stem().string());
  return report;
}

// Runs the points over the MPI ranks (mpi_farm.hpp), each rank's into a folder of its node
// (TMPDIR) but rank 0's into `runs`, where rank 0 gathers them all and fills in the points.
// Returns false on the other ranks.
bool run_points_over_ranks(const StudyOptions& opt, std::vector<Point>& points, const fs::path& runs,
                           std::ostream& log) {
  const farm::World& world = farm::join();
  const farm::RankFolder folder(world, runs, "study.runs");
  const fs::path& own = folder.path();
  if (world.rank == 0)
    log << fmt::format("study: {} points over {} MPI ranks (point i on rank i mod {}), {} thread(s) each\n",
                       points.size(), world.size, world.size, opt.threads);
  const auto reports = farm::run_tasks_over_ranks(
      points.size(),
      [&](std::size_t i) {
        Point p = points[i];
        p.result = run_result(own, i);
        const auto report = run_point_in_process(opt, p, run_log(own, i), world.rank);
        log << fmt::format("study: point {}/{} ({}) {} on rank {}\n", i + 1, points.size(), p.label,
                           report.ok ? "done" : "FAILED", world.rank);
        return report;
      },
      runs, log);
  if (world.rank != 0) return false;
  for (std::size_t i = 0; i < points.size(); ++i) {
    Point& p = points[i];
    p.result = run_result(runs, i);
    p.ok = reports[i].ok;
    p.note = reports[i].note;
    p.cost = reports[i].numbers.empty() ? NAN : reports[i].numbers.front();
    log_point(points, i, log);
  }
  return true;
}

}  // namespace

int run_study(const StudyOptions& opt, std::ostream& log) {
  const Scene scene = Scene::from_file(opt.scene, full_schema(), opt.overrides);
  std::vector<Knob> knobs = opt.knobs.empty() ? default_knobs(scene.kind()) : opt.knobs;
  if (knobs.empty())
    throw InputError(fmt::format("{}: no --sweep given and scenes of kind '{}' have no default knobs",
                                 opt.scene.string(), scene.kind()));
  // Validate every value before running anything.
  for (const auto& k : knobs)
    for (const auto& v : k.values) {
      auto o = opt.overrides;
      o.push_back(k.key + "=" + v);
      Scene::from_file(opt.scene, full_schema(), o);
    }
  fs::path out =
      opt.output_dir.empty() ? fs::path("results") / (scene.string("scene.name") + "_study") : opt.output_dir;
  // Only the rank that writes the table makes its folder (a farm's other ranks may be on other nodes).
  if (!opt.farm_over_ranks || farm::join().rank == 0) fs::create_directories(out / "runs");

  std::vector<Point> points;
  Point ref;
  ref.label = "reference";
  for (const auto& k : knobs) ref.settings.push_back(k.key + "=" + k.values.back());
  points.push_back(ref);
  for (const auto& k : knobs)
    for (std::size_t i = 0; i + 1 < k.values.size(); ++i) {
      Point p;
      p.label = k.key + "=" + k.values[i];
      for (const auto& other : knobs)
        p.settings.push_back(other.key + "=" + (other.key == k.key ? k.values[i] : other.values.back()));
      points.push_back(p);
    }

  if (opt.farm_over_ranks) {
    if (!run_points_over_ranks(opt, points, out / "runs", log)) return 0;  // this rank's runs are with rank 0
  } else {
    for (std::size_t i = 0; i < points.size(); ++i) {
      points[i].result = run_result(out / "runs", i);
      run_point_in_children(opt, points[i], run_log(out / "runs", i));
      log_point(points, i, log);
    }
  }
  if (!points.front().ok) throw RunError("study: the reference run failed:\n" + points.front().note);

  const ResultReader ref_reader(points.front().result);
  const std::string profile = choose_profile(ref_reader, opt.profile);
  if (profile.empty() || !ref_reader.exists(profile + "/z"))
    throw InputError(fmt::format("study: the reference result has no wall profile {} (use --profile)", profile));
  const auto zr = ref_reader.read_vector(profile + "/z"), pr = ref_reader.read_vector(profile + "/normal");
  for (auto& p : points) {
    if (!p.ok) continue;
    const ResultReader r(p.result);
    if (!r.exists(profile + "/z")) {
      p.note = "no profile " + profile;
      continue;
    }
    p.error = relative_rms_difference(r.read_vector(profile + "/z"), r.read_vector(profile + "/normal"), zr, pr);
  }
  std::vector<double> cost, error;
  for (const auto& p : points) {
    cost.push_back(p.cost);
    error.push_back(p.error);
  }
  const auto front = pareto_front(cost, error);

  const std::string md_path = (out / "study.md").string(), csv_path = (out / "study.csv").string();
  {
    std::ofstream md(md_path + ".partial"), csv(csv_path + ".partial");
    md << fmt::format(
        "# Speed-accuracy study of {}\n\nsilo {} ({}); error: relative RMS difference of {} normal "
        "pressure from the reference (every knob at its most accurate value); cost: wall time "
        "(fastest of {} run(s)) on {} thread(s).\n\n",
        opt.scene.string(), silo_version(), silo_git_commit(), profile, std::max(1, opt.repeats), opt.threads);
    md << "| run | settings | wall time (s) | error | Pareto |\n|---|---|---|---|---|\n";
    csv << "label,wall_time_s,relative_error,pareto\n";
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto& p = points[i];
      const bool on = std::find(front.begin(), front.end(), i) != front.end();
      std::string settings;
      for (const auto& s : p.settings) settings += (settings.empty() ? "" : " ") + ("`" + s + "`");
      md << fmt::format("| {} | {} | {} | {} | {} |\n", p.label, settings,
                        p.ok ? fmt::format("{:.3f}", p.cost) : "failed",
                        std::isfinite(p.error) ? fmt::format("{:.2e}", p.error) : p.note, on ? "yes" : "");
      csv << fmt::format("\"{}\",{},{},{}\n", p.label, p.cost, p.error, on ? 1 : 0);
    }
  }
  fs::rename(md_path + ".partial", md_path);
  fs::rename(csv_path + ".partial", csv_path);
  const fs::path script = out / "runs" / "study_plot.py";
  {
    std::ofstream f(script);
    f << embedded::study_plot_py;
  }
  const std::string cmd = fmt::format("MPLBACKEND=Agg '{}' '{}' '{}' '{}' > '{}' 2>&1", SILO_PYTHON, script.string(),
                                      csv_path, (out / "study.png").string(), (out / "runs" / "plot.log").string());
  if (std::system(cmd.c_str()) != 0)
    log << "study: plot skipped (see " << (out / "runs" / "plot.log").string() << ")\n";
  log << "wrote " << md_path << ", " << csv_path << " and " << (out / "study.png").string() << "\n";
  return 0;
}

}  // namespace silo::cli
