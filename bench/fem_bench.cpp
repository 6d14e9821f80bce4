// Description: speed-accuracy table of the plane-strain FEM filling of exercise 2
// (data/exercises/ex2_fill_fem.toml): time, Newton iterations, peak memory and wall-pressure
// error against the finest solution for mesh sizes, gravity increments and layer counts;
// Newton against KINSOL; the sparse direct solvers; the numerical cohesion.
// Sample runs:
//   build/bench/fem_bench                      # everything, writes bench/fem_bench_results.md
//   build/bench/fem_bench --quick out.md       # smaller sizes (a minute)
//   build/bench/fem_bench --single 50 200 100  # one layered run (nx ny layers), stage log on stderr
//   build/bench/fem_bench --cohesion 0 --single 20 60 20   # the same with another cohesion, Pa
//   build/bench/fem_bench --watchdog 0 --single 20 60 20   # the same with another watchdog length
//   build/bench/fem_bench --whole-system --single 50 200 100   # factorising the whole pattern
//   build/bench/fem_bench --speed              # 100 layers on 50 x 200: before against after, its
//                                              # section of bench/fem_bench_results.md
// Times are wall-clock seconds of run_fill on this machine with the threads OpenMP gives it;
// the machine load at the time is printed with the table (other jobs share the cores).
#include <malloc.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <omp.h>

#include "runners.hpp"
#include "silo/fem/fem_scene.hpp"
#include "silo/fem/silo_fill.hpp"

using namespace silo;
using namespace silo::fem;

namespace {

struct Run {
  FillResult r;
  double seconds = 0.0;
  double cpu_seconds = 0.0;
  double peak_mb = 0.0;
};

double cpu_now() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
double peak_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

Run run(const FillOptions& o) {
  Run out;
  const double c0 = cpu_now();
  const auto t0 = std::chrono::steady_clock::now();
  out.r = run_fill(o);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.cpu_seconds = cpu_now() - c0;
  out.peak_mb = peak_mb();
  return out;
}

// Right vertical-wall pressure, linearly interpolated at z.
double pressure_at(const FillResult& r, double z) {
  const auto p = wall_profile(r, 1, false);
  if (p.empty()) return 0.0;
  if (z <= p.front().z) return p.front().pressure;
  for (std::size_t k = 1; k < p.size(); ++k)
    if (z <= p[k].z) {
      const double t = (z - p[k - 1].z) / (p[k].z - p[k - 1].z);
      return (1 - t) * p[k - 1].pressure + t * p[k].pressure;
    }
  return p.back().pressure;
}

struct Errors {
  double max = 0.0, rms = 0.0, max_mid = 0.0;  // relative to max p_ref
};

// |p - p_ref| over the reference's wall nodes: max, rms, and max over the middle 80% of the
// wall (away from the base corner, where the rough base makes the pressure singular, and the top).
Errors error_vs(const FillResult& r, const FillResult& ref) {
  const auto prof = wall_profile(ref, 1, false);
  double pmax = 0.0, e2 = 0.0;
  Errors out;
  for (const auto& s : prof) pmax = std::max(pmax, s.pressure);
  const double z0 = prof.front().z, z1 = prof.back().z;
  for (const auto& s : prof) {
    const double e = std::abs(pressure_at(r, s.z) - s.pressure);
    out.max = std::max(out.max, e);
    if (s.z >= z0 + 0.1 * (z1 - z0) && s.z <= z1 - 0.1 * (z1 - z0)) out.max_mid = std::max(out.max_mid, e);
    e2 += e * e;
  }
  out.max /= pmax;
  out.max_mid /= pmax;
  out.rms = std::sqrt(e2 / static_cast<double>(std::max<std::size_t>(prof.size(), 1))) / pmax;
  return out;
}

std::string row(const std::string& label, const Run& a, const FillResult* ref) {
  std::string err = "-";
  if (ref) {
    const Errors e = error_vs(a.r, *ref);
    err = fmt::format("{:.1e} / {:.1e} / {:.1e}", e.max, e.rms, e.max_mid);
  }
  return fmt::format("| {} | {} | {} | {:.2f} | {:.2f} | {} | {} | {:.0f} | {} | {:.1e} |\n", label,
                     a.r.mesh.elements.size(), a.r.degrees_of_freedom, a.seconds, a.cpu_seconds, a.r.newton_iterations,
                     a.r.factorizations, a.peak_mb, err, a.r.equilibrium_error) +
         (a.r.converged ? "" : "|  (did not converge: " + a.r.message + ") |\n");
}

const char* kHeader =
    "| case | elements | dofs | wall s | cpu s | iterations | LU | peak MB | error vs reference: max / rms / max over "
    "middle 80% | equilibrium |\n"
    "|---|---|---|---|---|---|---|---|---|---|\n";

// --single NX NY LAYERS: one filling (layered if LAYERS > 0) for profiling (perf record) and A/B
// timings, no results file.
int run_single(const FillOptions& base, const int single[3], double cohesion, int watchdog) {
  FillOptions o = base;
  o.mesh.nx = single[0];
  o.mesh.ny = single[1];
  o.method = single[2] > 0 ? FillMethod::kLayers : FillMethod::kGravity;
  if (single[2] > 0) o.layers = single[2];
  if (cohesion >= 0.0) o.cohesion = cohesion;
  if (watchdog >= 0) o.solver.watchdog = watchdog;
  const double c0 = cpu_now();
  const auto t0 = std::chrono::steady_clock::now();
  const FillResult r = run_fill(o, &std::cerr);
  std::cout << fmt::format(
      "{} x {}, {} layers: {} iterations, {} factorisations, wall {:.2f} s, cpu {:.2f} s, "
      "equilibrium {:.1e}, converged {}\n"
      "  assembly {:.2f} s, factorisation {:.2f} s ({} symbolic analyses, {:.0f} dofs on average of {}), "
      "solves {:.2f} s\n",
      single[0], single[1], single[2], r.newton_iterations, r.factorizations,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), cpu_now() - c0, r.equilibrium_error,
      r.converged, r.assembly_seconds, r.factorization_seconds, r.symbolic_analyses, r.mean_factorized_dofs,
      r.degrees_of_freedom, r.solve_seconds);
  return r.converged ? 0 : 1;
}

double load_average() {
  double load = -1.0;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &load) != 1) load = -1.0;
    std::fclose(f);
  }
  return load;
}

// One row of the speed table: the time split of the solves (FillResult) and the error of the
// wall pressure against `before` (nullptr: the reference row).
std::string speed_row(const std::string& label, const Run& a, const FillResult* before) {
  std::string err = "-";
  if (before) {
    const Errors e = error_vs(a.r, *before);
    err = fmt::format("{:.1e} / {:.1e} / {:.1e}", e.max, e.rms, e.max_mid);
  }
  const double rest = a.seconds - a.r.assembly_seconds - a.r.factorization_seconds - a.r.solve_seconds;
  return fmt::format(
             "| {} | {:.2f} | {:.2f} | {} | {} | {} | {:.0f} of {} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {} | {:.1e} "
             "|\n",
             label, a.seconds, a.cpu_seconds, a.r.newton_iterations, a.r.factorizations, a.r.symbolic_analyses,
             a.r.mean_factorized_dofs, a.r.degrees_of_freedom, a.r.assembly_seconds, a.r.factorization_seconds,
             a.r.solve_seconds, rest, err, a.r.equilibrium_error) +
         (a.r.converged ? "" : "|  (did not converge: " + a.r.message + ") |\n");
}

// --speed: the target of 100 layers on 50 x 200 elements, the whole system factorised at every
// iteration with each node's own increment as predictor (the solver before) against the free
// block, then with the predictor from the surface (FillOptions::predict_from_surface), in one run;
// the section replaces the one between the markers in the results file (appended if absent).
int run_speed(const FillOptions& base, const std::filesystem::path& out_path) {
  const double load0 = load_average();
  FillOptions o = base;
  o.mesh.nx = 50;
  o.mesh.ny = 200;
  o.method = FillMethod::kLayers;
  o.layers = 100;
  o.solver.free_block_only = false;
  o.predict_from_surface = false;
  const Run before = run(o);
  std::cerr << "whole system: " << before.seconds << " s\n";
  o.solver.free_block_only = true;
  const Run block = run(o);
  std::cerr << "free block: " << block.seconds << " s\n";
  o.predict_from_surface = true;
  const Run after = run(o);
  std::cerr << "free block, predictor from the surface: " << after.seconds << " s\n";
  const double load1 = load_average();
  std::ostringstream md;
  md << "<!-- fem_bench --speed -->\n## Speed of the layered fill: 100 layers on 50 x 200 elements (issue: 15 s)\n\n";
  md << fmt::format(
      "Command: `build/bench/fem_bench --speed`, OpenMP threads {}, OMP_WAIT_POLICY={}, load average {:.2f} at the "
      "start and {:.2f} at the end (another job shared the 2 cores when above about 1: the wall times are upper "
      "bounds, the CPU times the better measure). Time split from steady-clock timers around the solver's calls "
      "(FillResult): assembly = residual and tangent (element loop with the material updates, contacts), "
      "factorisation = UMFPACK numeric (and symbolic when the free set changed), solves = triangular solves, rest = "
      "wall minus those (layer set-up, commits, the result). Error: the vertical wall's pressure against the first "
      "row, relative to its maximum (max / rms / max over the middle 80%).\n\n",
      omp_get_max_threads(), std::getenv("OMP_WAIT_POLICY") ? std::getenv("OMP_WAIT_POLICY") : "unset", load0, load1);
  md << "| case | wall s | cpu s | iterations | LU | analyses | dofs factorised (mean) | assembly s | factorisation s "
        "| "
        "solves s | rest s | error vs whole system | equilibrium |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  md << speed_row("whole system, own-node predictor (before)", before, nullptr);
  md << speed_row("free block, own-node predictor", block, &before.r);
  md << speed_row("free block, predictor from the surface (after)", after, &before.r);
  // Whether a symmetric factorisation could serve: a slipping contact's tangent has the
  // coupling mu k_n t n^T without its transpose (fem/src/wall_interface.cpp).
  int slipping = 0, touching = 0;
  for (const WallSample& w : after.r.wall)
    if (w.pressure > 0.0) {
      ++touching;
      slipping += w.slipping ? 1 : 0;
    }
  md << fmt::format(
      "\nAt the end of the fill {} of the {} wall contacts in compression slip; each adds mu k_n t n^T to the "
      "tangent without its transpose (fem/src/wall_interface.cpp), so the tangent is unsymmetric and LU stays.\n",
      slipping, touching);
  md << "<!-- /fem_bench --speed -->\n";
  std::string text;
  if (std::ifstream in(out_path); in) text.assign(std::istreambuf_iterator<char>(in), {});
  const std::string open = "<!-- fem_bench --speed -->", close = "<!-- /fem_bench --speed -->\n";
  const auto a = text.find(open), b = text.find(close);
  if (a != std::string::npos && b != std::string::npos && b > a)
    text.replace(a, b + close.size() - a, md.str());
  else
    text += "\n" + md.str();
  std::ofstream(out_path) << text;
  std::cout << md.str();
  return before.r.converged && block.r.converged && after.r.converged ? 0 : 1;
}

void write_intro(std::ostream& md, const char* command, bool quick) {
  double load[3] = {0, 0, 0};
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3) load[0] = -1;
    std::fclose(f);
  }
  md << "# FEM filling benchmark (exercise 2, Table 1 sand, Mohr-Coulomb + Janbu, rough base)\n\n";
  md << fmt::format(
      "Command: `{}{}`. OpenMP threads: {}, hardware threads: {}, load average at start: {:.2f}. "
      "Error: wall pressure on the vertical wall against the reference run, relative to its "
      "maximum. Half model. Newton with a watchdog of {} full steps (fem.solver.watchdog). "
      "OMP_WAIT_POLICY={} (passive: idle OpenMP threads sleep instead of spinning, which "
      "on a loaded machine cut the CPU time of 35 x 120 elements with 30 layers from 8.9 to 6.4 s at load 11).\n\n",
      command, quick ? " --quick" : "", omp_get_max_threads(), std::thread::hardware_concurrency(), load[0],
      NonlinearOptions{}.watchdog, std::getenv("OMP_WAIT_POLICY") ? std::getenv("OMP_WAIT_POLICY") : "unset");
}

// 1. Mesh sizes, incremented gravity (10 steps).
void mesh_size_section(std::ostream& md, const FillOptions& base, bool quick) {
  md << "## Mesh size (incremented gravity, 10 steps); reference: the finest mesh\n\n" << kHeader;
  std::vector<std::pair<int, int>> meshes = {{5, 15}, {10, 30}, {20, 60}, {35, 120}, {50, 200}};
  if (quick) meshes = {{5, 15}, {10, 30}, {20, 60}};
  std::vector<Run> runs;
  for (auto [nx, ny] : meshes) {
    FillOptions o = base;
    o.mesh.nx = nx;
    o.mesh.ny = ny;
    runs.push_back(run(o));
    std::cerr << "mesh " << nx << "x" << ny << ": " << runs.back().seconds << " s\n";
  }
  for (std::size_t k = 0; k < runs.size(); ++k)
    md << row(fmt::format("{} x {}", meshes[k].first, meshes[k].second), runs[k], &runs.back().r);
  md << "\n";
}

// 2. Gravity increments at the default mesh.
void gravity_increments_section(std::ostream& md, const FillOptions& base) {
  md << "## Gravity increments (20 x 60 mesh); reference: 40 increments\n\n" << kHeader;
  std::vector<int> steps = {1, 2, 5, 10, 20, 40};
  std::vector<Run> runs;
  for (int n : steps) {
    FillOptions o = base;
    o.gravity_steps = n;
    runs.push_back(run(o));
  }
  for (std::size_t k = 0; k < runs.size(); ++k) md << row(fmt::format("{} steps", steps[k]), runs[k], &runs.back().r);
  md << "\n";
}

// 3. Layers: the count at the default mesh.
void layers_section(std::ostream& md, const FillOptions& base, bool quick) {
  md << "## Layers (20 x 60 mesh); reference: 100 layers; last row: gravity (10 steps) against the same reference\n\n"
     << kHeader;
  std::vector<int> layers = {5, 10, 20, 50, 100};
  if (quick) layers = {5, 10, 20, 40};
  std::vector<Run> runs;
  for (int n : layers) {
    FillOptions o = base;
    o.method = FillMethod::kLayers;
    o.layers = n;
    runs.push_back(run(o));
    std::cerr << "layers " << n << ": " << runs.back().seconds << " s\n";
  }
  for (std::size_t k = 0; k < runs.size(); ++k) md << row(fmt::format("{} layers", layers[k]), runs[k], &runs.back().r);
  md << row("gravity, 10 steps", run(base), &runs.back().r) << "\n";
}

// The target case at about 10 000 elements.
void target_section(std::ostream& md, const FillOptions& base) {
  md << "## Target: about 10 000 elements (50 x 200)\n\n" << kHeader;
  FillOptions o = base;
  o.mesh.nx = 50;
  o.mesh.ny = 200;
  const Run g = run(o);
  md << row("gravity, 10 steps", g, nullptr);
  o.gravity_steps = 5;
  md << row("gravity, 5 steps", run(o), &g.r);
  o.method = FillMethod::kLayers;
  o.layers = 100;
  const Run l = run(o);
  md << row("100 layers", l, nullptr);
  // Before/after: Newton with backtracking at every iteration (the solver before the watchdog).
  o.solver.watchdog = 0;
  md << row("100 layers, backtracking only", run(o), &l.r) << "\n";
}

// 4. Newton against KINSOL, and the linear solvers.
void solvers_section(std::ostream& md, const FillOptions& base) {
  md << "## Nonlinear and linear solvers (20 x 60 mesh, gravity 10 steps, and 20 layers); reference: Newton + "
        "auto\n\n"
     << kHeader;
  for (FillMethod m : {FillMethod::kGravity, FillMethod::kLayers}) {
    FillOptions o = base;
    o.method = m;
    const std::string what = m == FillMethod::kGravity ? "gravity" : "20 layers";
    const Run newton = run(o);
    md << row("Newton, " + what, newton, nullptr);
    o.solver.method = NonlinearMethod::kKinsol;
    md << row("KINSOL, " + what, run(o), &newton.r);
    o.solver.method = NonlinearMethod::kNewton;
    for (auto [lb, name] : {std::pair{LinearBackend::kKlu, "KLU"},
                            {LinearBackend::kUmfpack, "UMFPACK"},
                            {LinearBackend::kSparseLu, "Eigen SparseLU"}}) {
      o.linear = lb;
      md << row(std::string("Newton + ") + name + ", " + what, run(o), &newton.r);
    }
  }
  md << "\n";
}

// 5. The numerical cohesion (Table 1 has c = 0; the scenes use 100 Pa).
void cohesion_section(std::ostream& md, const FillOptions& base) {
  md << "## Numerical cohesion (20 x 60 mesh, gravity 10 steps); reference: c = 0\n\n" << kHeader;
  FillOptions o = base;
  o.cohesion = 0.0;
  const Run c0 = run(o);
  md << row("c = 0", c0, nullptr);
  for (double c : {100.0, 300.0, 1000.0}) {
    o.cohesion = c;
    md << row(fmt::format("c = {} Pa", c), run(o), &c0.r);
  }
  md << "\n";
}

void write_notes(std::ostream& md) {
  md << "## Notes\n"
        "\n"
        "- Progressive filling uses Newton with a watchdog (fem.solver.watchdog = 5, Chamberlain et al.\n"
        "  1982): in a new layer's first 2-3 iterations the residual grows 10-50 times (the new layer's wall\n"
        "  contacts closing, its staircase top yielding) before the quadratic phase; the backtracking line\n"
        "  search took steps of 1/8 to 1/256 there. The last row of the target table is the same run with\n"
        "  backtracking at every iteration (the solver before the watchdog).\n"
        "- Per iteration at 20 000 dofs, the UMFPACK numeric factorisation is about 60% of the CPU time (perf,\n"
        "  35 x 120 with 30 layers, OMP_WAIT_POLICY=passive), the element loop (Mohr-Coulomb returns) most of\n"
        "  the rest. The sparsity pattern holds every element from the start (inactive dofs pinned by identity\n"
        "  rows); only the free dofs' block is factorised (NonlinearOptions::free_block_only), with one\n"
        "  symbolic analysis per layer (fem_bench --speed). No Cholesky/LDLT: the tangent is unsymmetric\n"
        "  as soon as a wall contact slips (Coulomb friction), which happens in every stage of a Janssen fill.\n"
        "- With OMP_WAIT_POLICY unset, idle OpenMP threads spin: on a loaded machine that costs about a\n"
        "  quarter of the CPU time (35 x 120, 30 layers: 8.9 s against 6.4 s at load 11).\n"
        "- c = 0 with layers still fails: 20 x 60 with 20 layers stalls at layer 14 at a residual 6e-8 of\n"
        "  the force scale (points of the staircase top at the Mohr-Coulomb apex have no stiffness; command\n"
        "  `build/bench/fem_bench --cohesion 0 --single 20 60 20`). The scenes keep c = 1 kPa.\n";
}

// The results so far, to the file and to stdout: a long run leaves its finished sections.
void publish(const std::ostringstream& md, const std::filesystem::path& out_path) {
  std::filesystem::create_directories(out_path.parent_path().empty() ? "." : out_path.parent_path());
  std::ofstream(out_path) << md.str();
  std::cout << md.str() << std::flush;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::filesystem::path out_path = std::string(SILO_SOURCE_DIR) + "/bench/fem_bench_results.md";
  int single[3] = {0, 0, 0};
  double cohesion = -1.0;
  int watchdog = -1;
  bool whole_system = false;  // factorise the whole pattern (held dofs as identity rows)
  bool speed = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick")
      quick = true;
    else if (a == "--cohesion" && i + 1 < argc)
      cohesion = std::stod(argv[++i]);
    else if (a == "--watchdog" && i + 1 < argc)
      watchdog = std::stoi(argv[++i]);
    else if (a == "--whole-system")
      whole_system = true;
    else if (a == "--speed")
      speed = true;
    else if (a == "--single" && i + 3 < argc) {
      for (int k = 0; k < 3; ++k) single[k] = std::stoi(argv[++i]);
    } else if (a.rfind("-", 0) == 0) {
      // An option it does not know (or one short of its values) is not an output file name.
      std::cerr << argv[0] << ": unknown option or missing value: " << a
                << " (allowed: --quick, --cohesion PA, --watchdog N, --whole-system, --speed, --single NX NY LAYERS, "
                   "and an output file; see the header of bench/fem_bench.cpp)\n";
      return 2;
    } else
      out_path = a;
  }
  // Large allocations (the LU factors, rebuilt at every iteration) from the heap instead of
  // fresh mmap pages: page faults were a third of the time (perf, this machine).
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  const Scene scene =
      Scene::from_file(std::string(SILO_SOURCE_DIR) + "/data/exercises/ex2_fill_fem.toml", cli::full_schema());
  FillOptions base = fill_options(scene);
  base.solver.free_block_only = !whole_system;
  if (single[0] > 0) return run_single(base, single, cohesion, watchdog);
  if (speed) return run_speed(base, out_path);
  std::ostringstream md;
  write_intro(md, argv[0], quick);
  mesh_size_section(md, base, quick);
  publish(md, out_path);
  gravity_increments_section(md, base);
  publish(md, out_path);
  layers_section(md, base, quick);
  publish(md, out_path);
  if (!quick) {
    target_section(md, base);
    publish(md, out_path);
  }
  solvers_section(md, base);
  publish(md, out_path);
  cohesion_section(md, base);
  publish(md, out_path);
  write_notes(md);
  publish(md, out_path);
  std::cerr << "wrote " << out_path << "\n";
  return 0;
}
