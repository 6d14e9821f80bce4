// Description: time and mesh convergence of the FEM discharge (flow initiation) of exercises 2
// and 3 (data/exercises/ex2_discharge_fem.toml, ex3_discharge_fem.toml): for a sequence of
// half meshes, the filled gate load, the residual gate reaction, the effective transition,
// the stagnant area, the largest rise of the wall pressure and, for the hopper, the transition
// peak and the pressure near the outlet; the sensitivity to the flow threshold.
// Sample runs:
//   build/bench/fem_discharge_bench                   # writes bench/fem_discharge_results.md
//   build/bench/fem_discharge_bench --quick out.md    # the two coarsest meshes
//   build/bench/fem_discharge_bench --convergence out.md   # the two scenes' mesh-convergence tables only
//   build/bench/fem_discharge_bench --single ex3_discharge_fem.toml 20 60   # one run, log on stderr
//   build/bench/fem_discharge_bench --unilateral --single ex2_discharge_fem.toml 20 60   # compression-only gate
//   build/bench/fem_discharge_bench --held --single ex3_discharge_fem.toml 20 60   # held gate (the ex3 scene's is compression-only)
//   build/bench/fem_discharge_bench --psi 0 --single ex3_discharge_fem.toml 20 60   # another dilatancy angle
// Times are wall-clock seconds on this machine (shared cores; the load is printed).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "silo/core/scene.hpp"
#include "silo/fem/fem_scene.hpp"
#include "silo/fem/fem_schema.hpp"
#include "silo/fem/silo_discharge.hpp"

using namespace silo;
using namespace silo::fem;

namespace {

// --window L: the wall-window length of every run (m); NaN keeps the scene's.
double g_window = std::nan("");
// --psi DEG: the dilatancy angle of a --single run; NaN keeps the scene's.
double g_psi = std::nan("");
// --active-set: the unilateral gate by the active-set iteration (DischargeOptions::gate_active_set).
bool g_active_set = false;
// --no-cycle-stop: spend every cut-back on a cycling increment (DischargeOptions::stop_on_cycle off).
bool g_no_cycle_stop = false;

std::string load() {
  std::ifstream f("/proc/loadavg");
  std::string a;
  f >> a;
  return a;
}

// Observed order p of a quantity f(h) from three meshes h1 > h2 > h3 (not a constant ratio):
// the root of (f1 - f2) / (f2 - f3) = (h1^p - h2^p) / (h2^p - h3^p) for f = f0 + C h^p (Roache
// 1998, Verification and Validation in Computational Science and Engineering, ch. 5), by
// bisection on p in (0.05, 6); NaN where the differences change sign (no clean order) or no
// root lies in the range.
double observed_order(double h1, double h2, double h3, double f1, double f2, double f3) {
  const double d12 = f1 - f2, d23 = f2 - f3;
  if (d12 == 0.0 || d23 == 0.0 || (d12 > 0.0) != (d23 > 0.0)) return std::nan("");
  const double q = d12 / d23;
  auto g = [&](double p) { return (std::pow(h1, p) - std::pow(h2, p)) / (std::pow(h2, p) - std::pow(h3, p)) - q; };
  double a = 0.05, b = 6.0;
  if (g(a) * g(b) > 0.0) return std::nan("");
  for (int it = 0; it < 80; ++it) {
    const double m = 0.5 * (a + b);
    (g(a) * g(m) <= 0.0 ? b : a) = m;
  }
  return 0.5 * (a + b);
}

// One quantity of the convergence table: its value on each mesh.
struct Series {
  std::string name;
  std::vector<double> v;
};

// Convergence of the window means, the resultants and (labelled) the pointwise peaks over the
// meshes of a table: the value per mesh, the change of the last refinement, the observed order
// from the last three meshes and the Richardson estimate f3 + (f3 - f2) / ((h2/h3)^p - 1) where
// that order is clean (0.5 <= p <= 4, from both triples of the last four meshes within 50%).
void convergence_table(std::ostream& md, const std::vector<std::pair<int, int>>& meshes,
                       const std::vector<Series>& qs) {
  if (meshes.size() < 3) return;
  md << "\n| quantity |";
  for (const auto& [nx, ny] : meshes) md << fmt::format(" {} x {} |", nx, ny);
  md << " last change % | order p (last 3) | order p (previous 3) | Richardson |\n|---|";
  for (std::size_t k = 0; k < meshes.size(); ++k) md << "---|";
  md << "---|---|---|---|\n";
  const std::size_t n = meshes.size();
  auto h = [&](std::size_t k) { return 1.0 / meshes[k].first; };  // element size ~ 1/nx (ny = 3 nx)
  for (const auto& q : qs) {
    if (q.v.size() != n) continue;
    md << "| " << q.name << " |";
    for (double x : q.v) md << fmt::format(" {:.4g} |", x);
    const double last = q.v[n - 1] - q.v[n - 2];
    const double p = observed_order(h(n - 3), h(n - 2), h(n - 1), q.v[n - 3], q.v[n - 2], q.v[n - 1]);
    const double p_prev =
        n >= 4 ? observed_order(h(n - 4), h(n - 3), h(n - 2), q.v[n - 4], q.v[n - 3], q.v[n - 2]) : std::nan("");
    const bool clean = std::isfinite(p) && std::isfinite(p_prev) && p >= 0.5 && p <= 4.0 &&
                       std::abs(p - p_prev) <= 0.5 * std::max(p, p_prev);
    std::string rich = "-";
    if (clean) {
      const double f_inf = q.v[n - 1] + (q.v[n - 1] - q.v[n - 2]) / (std::pow(h(n - 2) / h(n - 1), p) - 1.0);
      rich = fmt::format("{:.4g}", f_inf);
    }
    const std::string pct =
        std::abs(q.v[n - 1]) > 1e-9 ? fmt::format("{:+.1f}", 100.0 * last / std::abs(q.v[n - 1])) : "-";
    md << fmt::format(" {} | {} | {} | {} |\n", pct, std::isfinite(p) ? fmt::format("{:.2f}", p) : "-",
                      std::isfinite(p_prev) ? fmt::format("{:.2f}", p_prev) : "-", rich);
  }
}

// The quantities of the convergence table of one run (kPa, kN/m); `hopper` adds the transition
// and outlet windows.
std::vector<std::pair<std::string, double>> window_quantities(const DischargeResult& r, const DischargePressures& p,
                                                              bool hopper) {
  std::vector<std::pair<std::string, double>> q;
  const std::string w = fmt::format("{:g} m", p.window);
  q.emplace_back("max window rise kPa (" + w + ", vertical wall)", p.window_change_max / 1e3);
  q.emplace_back("its window: lower end z m", p.window_change_z0);
  // The first windows of the vertical wall, filled and discharge.
  int shown = 0;
  for (std::size_t k = 0; k < p.windows_discharge.size() && shown < 4; ++k) {
    const WallWindow& a = p.windows_filled[k];
    const WallWindow& b = p.windows_discharge[k];
    if (b.kind != WallKind::kVertical) continue;
    q.emplace_back(fmt::format("window {:.1f}-{:.1f} m: filled kPa", b.z0, b.z1), a.pressure() / 1e3);
    q.emplace_back(fmt::format("window {:.1f}-{:.1f} m: discharge kPa", b.z0, b.z1), b.pressure() / 1e3);
    ++shown;
  }
  if (hopper) {
    q.emplace_back("transition, vertical-side window: discharge kPa", p.transition_vertical_discharge / 1e3);
    q.emplace_back("transition, hopper-side window: filled kPa", p.transition_hopper_filled / 1e3);
    q.emplace_back("transition, hopper-side window: discharge kPa", p.transition_hopper_discharge / 1e3);
    q.emplace_back("outlet window: filled kPa", p.outlet_window_filled / 1e3);
    q.emplace_back("outlet window: discharge kPa", p.outlet_window_discharge / 1e3);
  }
  for (std::size_t k = 0; k < p.resultants_discharge.size(); ++k) {
    const char* part = p.resultants_discharge[k].kind == WallKind::kHopper ? "hopper" : "vertical";
    q.emplace_back(fmt::format("{} wall normal force: filled kN/m", part), p.resultants_filled[k].normal_force / 1e3);
    q.emplace_back(fmt::format("{} wall normal force: discharge kN/m", part),
                   p.resultants_discharge[k].normal_force / 1e3);
    q.emplace_back(fmt::format("{} wall vertical support: discharge kN/m", part),
                   p.resultants_discharge[k].vertical_force / 1e3);
  }
  q.emplace_back("gate reaction R_end kN/m", r.steps.back().reaction / 1e3);
  // The done-when "falls monotonically to a residual": how far the reaction climbs back after its
  // minimum, as a share of the filled load; 0 for a monotonic fall.
  double reaction_min = r.steps.front().reaction;
  for (const auto& s : r.steps) reaction_min = std::min(reaction_min, s.reaction);
  q.emplace_back("gate reaction rebound (R_end - R_min) / R0 %",
                 100.0 * (r.steps.back().reaction - reaction_min) / r.steps.front().reaction);
  q.emplace_back("SINGULAR pointwise: max p rise kPa", p.change_max / 1e3);
  if (hopper) {
    q.emplace_back("SINGULAR pointwise: transition peak filled kPa", p.transition_peak_filled / 1e3);
    q.emplace_back("SINGULAR pointwise: transition peak discharge kPa", p.transition_peak_discharge / 1e3);
  }
  return q;
}

const std::string kExercises = std::string(SILO_SOURCE_DIR) + "/data/exercises/";

Scene read_fem_scene(const std::string& path) {
  Schema schema;
  add_core_schema(schema);
  add_fem_schema(schema);
  return Scene::from_file(path, schema);
}

// The gate reaction's smallest value over the discharge (negative: the gate pulls).
double min_reaction(const DischargeResult& r) {
  double rmin = r.steps.front().reaction;
  for (const auto& st : r.steps) rmin = std::min(rmin, st.reaction);
  return rmin;
}

// psi_deg: dilatancy angle of the discharge; NaN keeps the scene's. `thresholds`: also rerun the
// coarsest mesh with other flow thresholds.
// gate: -1 the scene's, 0 held, 1 compression-only.
void table(std::ostream& md, const std::string& scene_file, const std::vector<std::pair<int, int>>& meshes, bool hopper,
           double psi_deg = std::nan(""), bool thresholds = true, int gate = -1) {
  const Scene scene = read_fem_scene(scene_file);
  const FillOptions base = fill_options(scene);
  DischargeOptions d = discharge_options(scene);
  if (!std::isnan(psi_deg)) d.psi = psi_deg * 3.14159265358979323846 / 180.0;
  if (!std::isnan(g_window)) d.pressure_window = g_window;
  if (gate >= 0) d.unilateral_gate = gate == 1;
  md << fmt::format("\n### {}, psi = {:g} deg, {} gate (machine load {})\n\n",
                    std::filesystem::path(scene_file).filename().string(), d.psi * 180.0 / 3.14159265358979323846,
                    d.unilateral_gate ? "compression-only" : "held", load());
  md << "| nx x ny | elements | converged | fill s | discharge s | iterations | fallback steps (bt / ptc) | R0 N/m | "
        "R_end N/m | R_min N/m |"
        " z_eff m | stagnant m^2 | mass flow | max p rise kPa (z m) | max p ratio (z m) |";
  if (hopper) md << " peak filled kPa | peak discharge kPa | outlet p filled kPa | outlet p discharge kPa |";
  md << "\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|";
  if (hopper) md << "---|---|---|---|";
  md << "\n";
  std::vector<Series> conv;
  std::vector<std::pair<int, int>> conv_meshes;
  for (const auto& [nx, ny] : meshes) {
    FillOptions o = base;
    o.mesh.nx = nx;
    o.mesh.ny = ny;
    const DischargeResult r = run_discharge(o, d, nullptr);
    const double rmin = min_reaction(r);
    const DischargePressures p = discharge_pressures(r, o.mesh);
    int backtracking = 0, pseudo_transient = 0;
    for (const auto& s : r.steps) {
      backtracking += s.fallback == 1;
      pseudo_transient += s.fallback == 2;
    }
    md << fmt::format(
        "| {} x {} | {} | {} | {:.2f} | {:.2f} | {} | {} / {} | {:.0f} | {:.0f} | {:.0f} | {:.2f} | {:.2f} | {} | "
        "{:.1f} ({:.2f}) | {:.2f} ({:.2f}) |",
        nx, ny, r.filled.mesh.elements.size(),
        (r.converged ? std::string("yes") : "NO: " + r.message.substr(0, 40)) + (r.solid_hangs ? " (solid hangs)" : ""),
        r.wall_time_s - r.discharge_time_s, r.discharge_time_s, r.newton_iterations - r.filled.newton_iterations,
        backtracking, pseudo_transient, r.steps.front().reaction, r.steps.back().reaction, rmin,
        r.effective_transition_height, r.stagnant_area, r.mass_flow ? "yes" : "no", p.change_max / 1e3, p.change_max_z,
        p.ratio_max, p.ratio_max_z);
    if (hopper)
      md << fmt::format(" {:.1f} | {:.1f} | {:.1f} | {:.1f} |", p.transition_peak_filled / 1e3,
                        p.transition_peak_discharge / 1e3, p.outlet_pressure_filled / 1e3,
                        p.outlet_pressure_discharge / 1e3);
    md << "\n";
    std::cerr << "done " << scene_file << " " << nx << "x" << ny << "\n";
    md.flush();
    if (r.converged && !r.solid_hangs) {
      const auto q = window_quantities(r, p, hopper);
      if (conv.empty())
        for (const auto& [name, v] : q) conv.push_back({name, {}});
      if (q.size() == conv.size()) {
        for (std::size_t k = 0; k < q.size(); ++k) conv[k].v.push_back(q[k].second);
        conv_meshes.emplace_back(nx, ny);
      }
    }
  }
  if (conv_meshes.size() >= 3) {
    md << "\nMesh convergence (converged meshes where the solid does not hang; h ~ 1/nx; SINGULAR: nodal values\n"
          "next to a singularity, kept for comparison):\n";
    convergence_table(md, conv_meshes, conv);
  }
  if (!thresholds) return;
  // Flow-threshold sensitivity on the coarsest mesh (post-processing only, but rerun).
  md << "\nFlow threshold (coarsest mesh): ";
  for (double th : {0.1, 0.25, 0.5}) {
    FillOptions o = base;
    o.mesh.nx = meshes.front().first;
    o.mesh.ny = meshes.front().second;
    DischargeOptions dd = d;
    dd.flow_threshold = th;
    const DischargeResult r = run_discharge(o, dd, nullptr);
    md << fmt::format("{}: z_eff {:.2f} m, stagnant {:.2f} m^2, mass flow {}; ", th, r.effective_transition_height,
                      r.stagnant_area, r.mass_flow ? "yes" : "no");
  }
  md << "\n";
}

// One discharge of a scene on an nx x ny mesh, its discharge options adjusted by `adjust`.
template <class Adjust>
DischargeResult discharge_on_mesh(const Scene& scene, int nx, int ny, Adjust adjust, std::ostream* log = nullptr) {
  FillOptions o = fill_options(scene);
  o.mesh.nx = nx;
  o.mesh.ny = ny;
  DischargeOptions d = discharge_options(scene);
  adjust(d);
  return run_discharge(o, d, log);
}

void print_help() {
  std::cout << "fem_discharge_bench [OUT.md] [options]: discharge of the ex2 and ex3 scenes on a mesh sequence;\n"
               "writes OUT.md (default bench/fem_discharge_results.md) when the whole run has finished.\n"
               "  --quick               the two coarsest meshes only\n"
               "  --convergence OUT.md  the mesh-convergence tables only\n"
               "  --window W            window length of the averaged wall pressures, m (default 1)\n"
               "  --psi DEG             dilatancy angle of the discharge (default: the scene's)\n"
               "  --single SCENE NX NY  one discharge, log on stderr, no file (with --held, --unilateral,\n"
               "                        --active-set, --no-cycle-stop, --psi)\n";
}

// --single SCENE NX NY: one discharge for profiling and A/B timings, no results file.
int run_single(const std::string& scene_name, int nx, int ny, bool unilateral, bool held) {
  const Scene scene = read_fem_scene(kExercises + scene_name);
  const DischargeResult r = discharge_on_mesh(
      scene, nx, ny,
      [&](DischargeOptions& d) {
        if (unilateral) d.unilateral_gate = true;
        if (held) d.unilateral_gate = false;
        d.gate_active_set = g_active_set;
        d.stop_on_cycle = !g_no_cycle_stop;
        if (!std::isnan(g_psi)) d.psi = g_psi * 3.14159265358979323846 / 180.0;
      },
      &std::cerr);
  std::cout << fmt::format(
      "{} {} x {}: converged {}, R0 {:.0f}, R_end {:.0f}, R_min {:.0f} N/m, z_eff {:.2f} m, "
      "mass flow {}, discharge {:.2f} s\n",
      scene_name, nx, ny, r.converged, r.steps.front().reaction, r.steps.back().reaction, min_reaction(r),
      r.effective_transition_height, r.mass_flow, r.discharge_time_s);
  return r.converged ? 0 : 1;
}

// --convergence OUT.md: the mesh-convergence tables of the two scenes only (their section of
// the results file).
int write_convergence_tables(const std::string& path) {
  std::ofstream md(path);
  const std::vector<std::pair<int, int>> meshes = {{10, 30}, {12, 36}, {16, 48}, {20, 60}, {24, 72}};
  table(md, kExercises + "ex2_discharge_fem.toml", meshes, false, std::nan(""), false);
  table(md, kExercises + "ex3_discharge_fem.toml", meshes, true, std::nan(""), false);
  table(md, kExercises + "ex3_discharge_fem.toml", meshes, true, std::nan(""), false, 0);
  std::cout << "wrote " << path << "\n";
  return 0;
}

void write_header(std::ostream& md) {
  md << "# FEM discharge: time and mesh convergence\n\n"
        "Written by bench/fem_discharge_bench.cpp. Half models of the shipped scenes with nx x ny elements\n"
        "(a quarter of the columns across the outlet); gate lowered 0.1 m in 20 increments growing as k^2;\n"
        "psi of the scene during the discharge (ex2: 0, ex3: 5 deg; c = 1 kPa kept). Newton with the watchdog\n"
        "(fem.solver.watchdog = 5); an increment it does not converge is retried with backtracking at every\n"
        "iteration, then with pseudo-transient continuation (fem/nonlinear_solver.hpp), before it is cut back;\n"
        "fallback steps: gate steps that needed each (bt: backtracking, ptc: pseudo-transient).\n"
        "R0: filled gate load, R_end: reaction at the last step,\n"
        "R_min: its minimum (a negative value: the held gate pulls). z_eff: effective transition (where the\n"
        "solid starts to move down the wall at >= 0.25 of the continuity mean speed). Pressures on the right\n"
        "wall; p rise = p_discharge - p_filled. Times in s, wall clock. A run that does not converge is\n"
        "reported with the state of its last converged step.\n"
        "Window means: the right wall's pressure averaged over windows of fem.discharge.pressure_window (1 m;\n"
        "fem/wall_windows.hpp), the vertical wall's windows from its foot upward, the hopper wall's from the\n"
        "transition down to the outlet; resultants: the normal force and the vertical support of each wall part.\n"
        "The convergence tables give each quantity per mesh, the change of the last refinement, the observed\n"
        "order p from the last three and from the previous three meshes (h ~ 1/nx; '-' where the differences\n"
        "change sign or no order in 0.05-6 fits) and a Richardson estimate where both orders agree within 50%\n"
        "and lie in 0.5-4. SINGULAR rows: nodal values next to a singularity, kept for comparison.\n"
        "Command: `build/bench/fem_discharge_bench` (this file: 285 s CPU user+sys, 286 s wall at load 1.7-2.2); the "
        "convergence\n"
        "tables alone: `build/bench/fem_discharge_bench --convergence out.md` (add `--window 2` for 2 m windows).\n"
        "Machine: 2 cores shared with other jobs (load averages in the section titles); wall-clock times are\n"
        "distorted by that load.\n";
}

// Dilatancy during the discharge: a modelling choice the results depend on.
void dilatancy_table(std::ostream& md) {
  md << "\n### Dilatancy angle during the discharge (machine load " << load()
     << ")\n\n"
        "| scene | nx x ny | psi deg | converged | discharge s | R_end N/m | R_min N/m | z_eff m | stagnant m^2 | mass "
        "flow |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const char* name : {"ex2_discharge_fem.toml", "ex3_discharge_fem.toml"}) {
    const Scene scene = read_fem_scene(kExercises + name);
    for (const auto& [nx, ny] : std::vector<std::pair<int, int>>{{12, 36}, {20, 60}})
      for (double psi : {0.0, 5.0, 10.0}) {
        const DischargeResult r = discharge_on_mesh(
            scene, nx, ny, [&](DischargeOptions& d) { d.psi = psi * 3.14159265358979323846 / 180.0; });
        md << fmt::format("| {} | {} x {} | {:g} | {} | {:.2f} | {:.0f} | {:.0f} | {:.2f} | {:.2f} | {} |\n", name, nx,
                          ny, psi, r.converged ? "yes" : "NO", r.discharge_time_s, r.steps.back().reaction,
                          min_reaction(r), r.effective_transition_height, r.stagnant_area, r.mass_flow ? "yes" : "no");
        md.flush();
      }
  }
}

// The held gate against the compression-only gate (fem.discharge.gate) on both scenes, at each
// scene's psi: cost, the reaction's sign and the flow pattern.
void gate_table(std::ostream& md, const std::vector<std::pair<int, int>>& meshes) {
  md << "\n### Held against compression-only gate (machine load " << load()
     << ")\n\n"
        "| scene | nx x ny | gate | converged | discharge s | iterations | R_end N/m | R_min N/m | z_eff m | stagnant "
        "m^2 | mass flow | solid hangs |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const char* name : {"ex2_discharge_fem.toml", "ex3_discharge_fem.toml"}) {
    const Scene scene = read_fem_scene(kExercises + name);
    for (const auto& [nx, ny] : meshes)
      for (bool compression_only : {false, true}) {
        const DischargeResult r =
            discharge_on_mesh(scene, nx, ny, [&](DischargeOptions& d) { d.unilateral_gate = compression_only; });
        md << fmt::format("| {} | {} x {} | {} | {} | {:.2f} | {} | {:.0f} | {:.0f} | {:.2f} | {:.2f} | {} | {} |\n",
                          name, nx, ny, compression_only ? "compression-only" : "held", r.converged ? "yes" : "NO",
                          r.discharge_time_s, r.newton_iterations - r.filled.newton_iterations, r.steps.back().reaction,
                          min_reaction(r), r.effective_transition_height, r.stagnant_area, r.mass_flow ? "yes" : "no",
                          r.solid_hangs ? "yes" : "no");
        md.flush();
      }
  }
}

// What the tables of this machine's last full run show, and the decisions taken by them.
void write_reading_of_the_tables(std::ostream& md) {
  md << "\n## Reading the tables\n\n"
        "- Mesh-objective outputs (issue 7, done-when \"results converge with mesh refinement\"). Pointwise\n"
        "  wall pressures next to a singularity do not converge and are kept only as SINGULAR rows: the\n"
        "  hopper's filled transition peak (the re-entrant corner node) grows 410 -> 652 kPa from 10 x 30\n"
        "  to 24 x 72 (707 on 28 x 84), the flat bottom's largest pointwise rise 42 -> 55 kPa. Averaged over\n"
        "  windows of fixed length (fem.discharge.pressure_window, 1 m by default; fem/wall_windows.hpp)\n"
        "  and summed per wall part, the wall loads converge where the field does:\n"
        "  - filled state: every 1 m window of ex2 changes by at most 0.2% in the last refinement; on ex3\n"
        "    the vertical-wall windows from 10 m up by at most 0.1%; the hopper-side transition window\n"
        "    (the metre of hopper wall below the corner) 193 -> 166 kPa at an observed order of about 1\n"
        "    (-2.3% in the last step) while the corner node's value grows without limit. Resultants: ex2\n"
        "    vertical wall 727 -> 740 kN/m, order 1.1, Richardson 748 kN/m; ex3 hopper wall 728 -> 751\n"
        "    kN/m, order 1.5-1.8, Richardson 759 kN/m.\n"
        "  - hopper at flow initiation (ex3, psi = 5 deg): with the held gate the transition window is\n"
        "    256, 248, 249.4, 249.1, 249.1 kPa (converged to 0.1% from 16 x 48 on, where the pointwise\n"
        "    discharge peak keeps growing, 483 -> 549 kPa); the outlet window 26.3, 22.6, 22.7, 24.3, 23.9\n"
        "    kPa (filled 57-68 kPa: a drop of about 60%); the hopper wall's normal force 808 -> 822 kN/m\n"
        "    (+0.2% last). With the scene's compression-only gate, on the meshes where the solid flows\n"
        "    (20 x 60, 24 x 72, 28 x 84): transition window 234.7, 236.2, 236.4 kPa, outlet window 22.7,\n"
        "    22.7, 21.5 kPa, hopper wall normal force 821.0, 822.5, 823.4 kN/m: the two gates differ by 6%\n"
        "    on the transition window and by 0.1% on the hopper wall's force.\n"
        "  - flat bottom at flow initiation (ex2, psi = 0): the windows away from where the flow channel\n"
        "    meets the wall move by about 1% per refinement (0-1 m: 89.4 -> 87.0 kPa), those at 1-4 m do not: the\n"
        "    1 m window's largest rise is 36.4, 36.3, 40.8, 39.9, 44.5 kPa (+10% last), the 3-4 m window\n"
        "    jumps from 72 to 85 kPa at 20 x 60. The likely cause (not checked element by element): the\n"
        "    shear band along the flow channel's boundary, which reaches the wall there, localises to the\n"
        "    element size; a rate-independent Mohr-Coulomb solid with psi = 0 has no internal length to fix\n"
        "    its width, so the band and the pressure rise where it meets the wall follow the mesh (de Borst,\n"
        "    Sluys, Muehlhaus & Pamin 1993, Eng. Comput.\n"
        "    10:99-121). The vertical wall's discharge force 804 -> 843 kN/m (+1.1% per step, order 0.45)\n"
        "    moves with it. Over 2 m windows (0.4 W) the largest rise is 29.2, 28.7, 30.7, 30.7, 31.5 kPa:\n"
        "    within 5% over the whole sequence (+2.7% last, no clean order), usable as a design figure with\n"
        "    that uncertainty; the 1 m rise of the flat bottom is not mesh-converged at 24 x 72. A\n"
        "    regularised model (an internal length: Cosserat or nonlocal plasticity) would be needed to\n"
        "    converge it; not done.\n"
        "  The window means, their changes and the resultants are in the result store\n"
        "  (/profiles/<state>/fem_right_windows, /profiles/discharge/fem_right_windows_change, scalars\n"
        "  discharge_window_pressure_change_max and wall_resultant_*) and the report's discharge table.\n"
        "- Gate (last table; machine load about 3). The held gate pulls on the solid at the end wherever the\n"
        "  discharge dilates (ex2 at psi = 5 deg: R_end -1494 -> -507 N/m; ex3 at psi = 5 deg: -2599 -> -779\n"
        "  N/m, beyond the 714 N/m that c cot(phi) B/2 carries up to 20 x 60, flagged gate_tension_exceeded),\n"
        "  and transiently at the outlet edge on the coarse meshes (ex2 at psi = 0: R_min -3141 and -1749 N/m\n"
        "  on 10 x 30 and 12 x 36; from 20 x 60 on it never pulls, R_min +1296 N/m). The compression-only\n"
        "  gate never pulls (R_min >= 0 on every mesh). Its cost: on the ex3 hopper about the held gate's\n"
        "  (20 x 60: 0.95-2.0 s against 0.9-2.3 s in two runs at load 3-4), 6-7 times on 24 x 72; on the flat\n"
        "  bottom 25-35 times it (ex2 20 x 60: 15-21 s against 0.6 s; 24 x 72: 133 s against 5 s, load 3.7). Why it is "
        "slow (ex2 20 x 60, its log): 2361 of\n"
        "  its 2547 iterations are spent in one increment (0.025 -> 0.030 m of gate), where the arch that\n"
        "  the solid formed over the opened gate collapses back onto it (the reaction jumps from 1.2 to\n"
        "  1.9 kN/m): a snap-through of the quasi-static path, which the watchdog and backtracking Newton\n"
        "  cannot follow and only the pseudo-transient continuation passes, after failed attempts and\n"
        "  cut-backs. Not the flipping of gate nodes inside Newton: a primal-dual active-set iteration on\n"
        "  the gate contacts (DischargeOptions::gate_active_set, `--active-set`; each pass with the gate\n"
        "  nodes fixed open or closed) is slower, 91 s against 35 s on the same run (load 3), its passes\n"
        "  with nodes fixed open meeting the same collapse with a near-singular tangent. And below 20 x 60\n"
        "  (ex3) or 16 x 48 (ex2) the solid hangs over a compression-only gate as an arch in the bottom\n"
        "  element row (the free surface's zero stress holds only at the Gauss points), so nothing flows\n"
        "  (flagged discharge_solid_hangs where the two element rows over the outlet do not both flow: ex2\n"
        "  12 x 36, ex3 10 x 30 to 16 x 48). Decision, by these numbers: the\n"
        "  default stays the held gate (ex2, the default pipeline's scene: it does not pull from 20 x 60\n"
        "  on at psi = 0 and is 25 times cheaper), and the ex3 scene sets fem.discharge.gate =\n"
        "  \"compression_only\": on its 20 x 60 mesh it costs the same, never pulls (+232 N/m against -1153),\n"
        "  keeps the mass flow and the wall loads (above).\n"
        "- Outlet reaction \"falls monotonically to a residual\": not exactly, and not because of the gate's\n"
        "  tension. On the flat bottom the reaction falls monotonically to a minimum within the first 6 mm\n"
        "  and then rises by 1-2% of the filled load to its residual, with either gate (ex2 20 x 60: held\n"
        "  R_min 1296, R_end 2004 N/m; compression-only R_min 1003, R_end 2313 N/m): the minimum of an\n"
        "  active trapdoor before its residual (Vardoulakis, Graf & Gudehus 1981, Int. J. Numer. Anal.\n"
        "  Meth. Geomech. 5:57-78); tests/fem/silo_discharge_test.cpp checks the fall to the minimum and the\n"
        "  stationary residual. On the hopper with the compression-only gate the reaction does fall\n"
        "  monotonically to its residual (R_min = R_end on every flowing mesh: 232, 385, 508 N/m).\n"
        "  The rebound row of the convergence tables measures the climb after the minimum as a share of the\n"
        "  filled load: on ex2 with the held gate 6.8, 4.6, 2.3, 0.88, 0.25% from 10 x 30 to 24 x 72 (order\n"
        "  about 3 over the last three meshes), so the fall becomes monotonic as the mesh is refined: the\n"
        "  climb is a discretisation effect of the coarse meshes, not a property of the solution (ex2 at psi =\n"
        "  5 deg: 5.5, 2.9, 0.86, 0.19%; the hopper with the held gate stays at 0.4-0.9%).\n"
        "- Hopper with psi = 0 (ex3 at psi = 0, the scene's compression-only gate): converges on 12 x 36\n"
        "  (mass flow, R_end 1143 N/m) and 16 x 48 (mass flow, R_end 1373 N/m; 3068 iterations); from 20 x 60 on the "
        "first increment cycles (the\n"
        "  plastic points at the re-entrant corner flip between loading and unloading, the rate problem of\n"
        "  the non-associated solid has no unique solution there): the Newton residual halves with the\n"
        "  increment (5.43, 2.52, 1.52 N/m on 20 x 60) and the pseudo-transient fallback fails too. Such an\n"
        "  increment now stops the discharge after two halvings with a message naming the cycle\n"
        "  (cycle_detected): 20 x 60 fails after 1440 iterations (10 s at load 3) instead of 3360 (310 s at\n"
        "  load 8 in the previous session, 45 s at load 2 today with --no-cycle-stop), 24 x 72 after 1440\n"
        "  (40 s). One halving is not evidence enough:\n"
        "  16 x 48 halved its residual once (12.0, 6.6 N/m) and converged at the next halving. Not\n"
        "  converged: a sound regularisation was not found in this round; psi = 5 deg (the ex3 scene)\n"
        "  restores convergence on every mesh.\n"
        "- Flat bottom (ex2, psi = 0): funnel flow with a stagnant zone in the base corner beside the outlet\n"
        "  on every mesh; the effective transition at the 1.48 m wall node from 12 x 36 to 20 x 60, 1.23 m on\n"
        "  24 x 72; the residual gate reaction 2-3% of the filled load.\n"
        "- Hopper (ex3, 14 deg): mass flow wherever the solid flows (held gate from 12 x 36 on, the\n"
        "  compression-only gate from 20 x 60 on), as Jenike predicts.\n"
        "- Not in the tables: the weak calibrated material of the chain (the Table 3 cobbles: phi_i 21.6 deg,\n"
        "  phi_w 20.5 deg, Janbu N = 37; data/pipelines/chain.toml) still does not discharge on the scene's\n"
        "  20 x 60 (previous session: the first gate increment stalls at the vertical-wall contact nodes,\n"
        "  all slipping); the chain keeps 12 x 36. The dilatancy angle of the discharge is a modelling choice\n"
        "  the results depend on (table above): psi = 10 deg loses the flow mechanism.\n";
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, unilateral = false, held = false;
  std::string out = std::string(SILO_SOURCE_DIR) + "/bench/fem_discharge_results.md";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      print_help();
      return 0;
    }
    if (a == "--quick")
      quick = true;
    else if (a == "--window" && i + 1 < argc)
      g_window = std::stod(argv[++i]);
    else if (a == "--psi" && i + 1 < argc)
      g_psi = std::stod(argv[++i]);
    else if (a == "--active-set")
      g_active_set = true;
    else if (a == "--no-cycle-stop")
      g_no_cycle_stop = true;
    else if (a == "--convergence" && i + 1 < argc)
      return write_convergence_tables(argv[i + 1]);
    else if (a == "--unilateral")
      unilateral = true;
    else if (a == "--held")
      held = true;
    else if (a == "--single" && i + 3 < argc)
      return run_single(argv[i + 1], std::stoi(argv[i + 2]), std::stoi(argv[i + 3]), unilateral, held);
    else if (!a.empty() && a[0] == '-') {
      std::cerr << "fem_discharge_bench: unknown option " << a << " (see --help)\n";
      return 2;
    } else
      out = a;
  }
  std::vector<std::pair<int, int>> meshes = {{10, 30}, {12, 36}, {16, 48}, {20, 60}, {24, 72}};
  if (quick) meshes.resize(2);
  // Written beside the target and renamed when complete: an interrupted run keeps the old file.
  const std::string partial = out + ".partial";
  std::ofstream md(partial);
  write_header(md);
  table(md, kExercises + "ex2_discharge_fem.toml", meshes, false);
  // ex3: the scene's compression-only gate, to 28 x 84 (below 20 x 60 the solid hangs), and the
  // held gate on the five meshes.
  std::vector<std::pair<int, int>> ex3_meshes = meshes;
  if (!quick) ex3_meshes.emplace_back(28, 84);
  table(md, kExercises + "ex3_discharge_fem.toml", ex3_meshes, true);
  table(md, kExercises + "ex3_discharge_fem.toml", meshes, true, std::nan(""), false, 0);
  // The flat bottom's window means with windows of 2 m (0.4 W): the rise where the flow
  // channel meets the wall is spread over a band that the 1 m windows cut.
  md << "\n## Flat bottom with 2 m windows\n";
  g_window = 2.0;
  table(md, kExercises + "ex2_discharge_fem.toml", meshes, false, std::nan(""), false);
  g_window = std::nan("");
  // The same mesh sequence with the other dilatancy of the two scenes (ex2 ships psi = 0, ex3
  // psi = 5 deg): the psi = 0 rate problem loses uniqueness at the hopper's re-entrant corner
  // (see "Reading the tables").
  md << "\n## Mesh convergence with the other dilatancy angle (ex2 at psi = 5 deg, ex3 at psi = 0)\n";
  std::vector<std::pair<int, int>> fine = {{12, 36}, {16, 48}, {20, 60}, {24, 72}};
  if (quick) fine.resize(2);
  table(md, kExercises + "ex2_discharge_fem.toml", fine, false, 5.0, false);
  table(md, kExercises + "ex3_discharge_fem.toml", fine, true, 0.0, false);
  dilatancy_table(md);
  gate_table(md, fine);
  write_reading_of_the_tables(md);
  md.close();
  if (!md || std::rename(partial.c_str(), out.c_str()) != 0) {
    std::cerr << "fem_discharge_bench: could not write " << out << "\n";
    return 1;
  }
  std::cout << "wrote " << out << "\n";
  return 0;
}
