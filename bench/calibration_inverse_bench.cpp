// Description: cost and convergence of the calibration layer on the synthetic virtual lab (the
// stand-in until the DEM virtual tests exist): time of each curve-fit reduction, evaluations and
// wall time of the inverse calibration to the benchmark's Table 1 targets for K = 1, 2, 3, 5 seeds
// per point, the unreachable case (discs without rolling resistance) and the forward
// measurement of a Table 3-like parameter set with its scatter over seeds.
// Sample runs:
//   build/bench/calibration_inverse_bench                 # writes bench_results/calibration_inverse_bench.md
//   build/bench/calibration_inverse_bench out.md          # elsewhere
// Times are wall-clock on this machine, single thread, with other jobs sharing the cores. With
// the DEM lab the time per point is that of K x (3 biaxial + oedometer + wall + heap) DEM runs,
// so the evaluation counts, not these times, are the transferable figures.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "silo/calibration/inverse_calibration.hpp"
#include "silo/calibration/synthetic_lab.hpp"
#include "silo/calibration/virtual_lab.hpp"

using namespace silo::calibration;

namespace {

template <typename F>
double median_seconds(int reps, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

MicroParameter par(const std::string& name, double lo, double hi, bool log_scale = false) {
  MicroParameter p;
  p.name = name;
  p.lower = lo;
  p.upper = hi;
  p.log_scale = log_scale;
  return p;
}

InverseCalibrationOptions table1(double mu_r_upper, int k) {
  InverseCalibrationOptions o;
  o.parameters = {par("friction", 0.05, 1.0), par("wall_friction", 0.05, 1.0),
                  par("rolling_resistance", 0.0, mu_r_upper), par("stiffness", 2e5, 5e6, true)};
  // The benchmark's Table 1: phi_i = 35 deg, phi_w = 18 deg, Janbu N = 960; tolerances
  // 1 deg; 5% for the modulus number.
  o.targets = {{"phi_i", 35.0, 1.0, 1.0}, {"phi_w", 18.0, 1.0, 1.0}, {"janbu_number", 960.0, 48.0, 48.0}};
  o.seeds_per_point = k;
  o.max_forward_runs = 60;
  return o;
}

// The biaxial and wall-shear tests only (no oedometer, no heap): what the Table 1 targets read.
VirtualLabPlan biaxial_and_wall_plan() {
  VirtualLabPlan plan;
  plan.oedometer_stress = 0.0;
  plan.heap = false;
  return plan;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out_path =
      argc > 1 ? std::filesystem::path(argv[1]) : std::filesystem::path("bench_results/calibration_inverse_bench.md");
  if (out_path.has_parent_path()) std::filesystem::create_directories(out_path.parent_path());
  std::ostringstream md;
  md << "# calibration_inverse_bench\n\nSynthetic virtual lab (calibration/synthetic_lab.hpp), "
        "noise 0.003 of q_f per curve point; not DEM.\n\n";

  // 1. Reductions.
  SyntheticVirtualLab lab(0.003);
  const std::vector<double> micro = {0.5, 0.35, 0.1, 1e6};
  std::vector<BiaxialCurve> curves;
  for (double s3 : {50e3, 100e3, 200e3}) curves.push_back(lab.biaxial(micro, s3, 1));
  const auto oed = lab.oedometer(micro, 200e3, 1);
  std::vector<WallShearCurve> walls;
  for (double sn : {25e3, 50e3, 100e3}) walls.push_back(lab.wall_shear(micro, sn, 1));
  const double t_biax = median_seconds(200, [&] { fit_biaxial_series(curves); });
  const double t_k0 = median_seconds(200, [&] { fit_k0(oed); });
  const double t_wall = median_seconds(200, [&] { fit_wall_friction(walls); });
  const double t_lab = median_seconds(100, [&] { run_virtual_lab(lab, VirtualLabPlan{}, micro, 1); });
  md << "## Curve-fit reductions (median of 100-200 repetitions)\n\n| reduction | time (ms) |\n|---|---|\n";
  md << fmt::format("| biaxial series, 3 curves x 200 points (MC peak + cs, psi, E, nu, Janbu) | {:.3f} |\n",
                    1e3 * t_biax);
  md << fmt::format("| oedometer K0, 61 points | {:.3f} |\n", 1e3 * t_k0);
  md << fmt::format("| wall friction, 3 curves x 101 points | {:.3f} |\n", 1e3 * t_wall);
  md << fmt::format("| whole synthetic lab point (curves + all fits) | {:.3f} |\n\n", 1e3 * t_lab);

  // 2. Inverse to Table 1, K seeds per point.
  md << "## Inverse calibration to Table 1 (phi_i 35 +- 1 deg, phi_w 18 +- 1 deg, Janbu N 960 +- 5%), "
        "budget 60 runs, LHS(2d+1) + BOBYQA\n\n";
  md << "| K seeds | reached | points | forward runs | wall time (s) | phi_i | phi_w | N | stop |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (int k : {1, 2, 3, 5, -1}) {  // -1: K = 1 and the best point confirmed over 5 seeds
    SyntheticVirtualLab l(0.003);
    VirtualLabModel model(l, biaxial_and_wall_plan());
    EvaluationCache cache;
    auto o = table1(0.3, k < 0 ? 1 : k);
    if (k < 0) o.confirm_seeds = 5;
    const auto r = calibrate_nlopt(model, cache, o);
    md << fmt::format("| {} | {} | {} | {} | {:.3f} | {:.2f} +- {:.2f} | {:.2f} +- {:.2f} | {:.0f} +- {:.0f} | {} |\n",
                      k < 0 ? std::string("1+5") : std::to_string(k), r.reached ? "yes" : "no", r.points,
                      r.forward_runs, r.wall_seconds, r.best_outputs[0], r.best_outputs_se[0], r.best_outputs[1],
                      r.best_outputs_se[1], r.best_outputs[2], r.best_outputs_se[2], r.stop_reason);
    if (k < 0) md << "(last row: K = 1 in the search, best point confirmed over 5 seeds)\n";
  }

  // 3. Unreachable: no rolling resistance.
  {
    SyntheticVirtualLab l(0.003);
    VirtualLabModel model(l, biaxial_and_wall_plan());
    EvaluationCache cache;
    auto o = table1(0.0, 2);
    o.max_forward_runs = 120;
    const auto r = calibrate_nlopt(model, cache, o);
    md << "\n## Table 1 without rolling resistance (mu_r = 0), K = 2, budget 120\n\n```\n" << r.text() << "```\n";
  }

  // 4. Forward: a Table 3-like micro set (mu = 1.0, mu_w = 0.5, no rolling resistance,
  // k_n = 1e7 N/m/m in the kN reading of docs/benchmark.md), 8 seeds.
  {
    SyntheticVirtualLab l(0.003);
    VirtualLabModel model(l, VirtualLabPlan{});
    const auto names = model.output_names();
    std::vector<std::vector<double>> runs;
    for (std::uint64_t s = 1; s <= 8; ++s) runs.push_back(model.evaluate({1.0, 0.5, 0.0, 1e7}, s));
    md << "\n## Forward: Table 3-like micro parameters (mu 1.0, mu_w 0.5, mu_r 0, k_n 1e7), 8 seeds\n\n"
          "| output | mean | sd over seeds |\n|---|---|---|\n";
    for (std::size_t i = 0; i < names.size(); ++i) {
      double m = 0, ss = 0;
      const double n = static_cast<double>(runs.size());
      for (const auto& r : runs) m += r[i] / n;
      for (const auto& r : runs) ss += (r[i] - m) * (r[i] - m);
      md << fmt::format("| {} | {:.4g} | {:.2g} |\n", names[i], m, std::sqrt(ss / (n - 1.0)));
    }
  }
  std::ofstream(out_path) << md.str();
  std::cout << md.str() << "\nwritten to " << out_path << "\n";
  return 0;
}
