// Beverloo check of the DEM engine (docs/benchmark.md "Tests for truth"): the library's small
// silo (soft_rod_beverloo_study: W = 0.3 m = 30 d, Table 2 rods of d = 0.01 m with K_n = 1e5
// N/m/m) with 1500 discs, filled once and discharged through seven outlet widths from 4 to 10
// d, for two packings (seeds); C and k of the 2D Beverloo law are fitted to all non-jammed
// points (silo::fit_beverloo) and written with their standard errors.
// usage: beverloo_bench [OUT.md]   (default: stdout only)
#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <iostream>

#include "silo/dem/beverloo_study.hpp"

int main(int argc, char** argv) {
  using namespace silo::dem;
  BeverlooStudyOptions o = soft_rod_beverloo_study();
  o.count = 1500;
  o.height = 0.7;
  o.max_time = 2.0;
  o.outlets = {0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.10};
  const auto t0 = std::chrono::steady_clock::now();
  BeverlooStudyResult all;
  std::string rows;
  for (std::uint64_t seed : {1u, 2u}) {
    o.seed = seed;
    const BeverlooStudyResult r = run_beverloo_study(o, &std::cout);
    if (all.points.empty())
      all = r;
    else
      all.points.insert(all.points.end(), r.points.begin(), r.points.end());
    for (const auto& p : r.points)
      rows += fmt::format("| {} | {:.3f} | {:.2f} | {:.2f} | {} | {} |\n", seed, p.outlet, p.outlet / r.mean_diameter,
                          p.rate, p.removed, p.jammed ? "yes" : "no");
  }
  const silo::BeverlooFitResult f = fit_study(all);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::string md = fmt::format(
      "## Beverloo check (bench/beverloo_bench.cpp)\n\n"
      "Small flat silo W = {} m, {} discs d = {} m (CoV {}), rho = {} kg/m^3, K_n = {:g} N/m/m, mu_pp = {}, "
      "mu_pw = {}; bulk density of the filled packing rho_b = {:.1f} kg/m^3; steady rate = slope of removed "
      "mass between 10% and 60% of what left in {} s.\n\n"
      "| seed | B (m) | B/d | Q (kg/s/m) | discs out | jammed |\n|---|---|---|---|---|---|\n{}\n"
      "Fit Q = C rho_b sqrt(g) (B - k d)^1.5 over {} points: **C = {:.3f} +- {:.3f}, k = {:.2f} +- {:.2f}** "
      "(correlation {:.2f}, rms residual {:.2f} kg/s/m){}. Wall time {:.0f} s (1 thread).\n",
      o.width, all.particles, o.sizes.mean_diameter, o.sizes.cov, o.density, o.engine.pp.kn, o.engine.pp.mu,
      o.engine.pw.mu, all.bulk_density, o.max_time, rows, f.points, f.c, f.c_se, f.k, f.k_se, f.correlation, f.rms,
      f.ok ? "" : " (" + f.message + ")", wall);
  std::cout << md;
  if (argc > 1) {
    std::ofstream out(argv[1], std::ios::app);
    out << md;
  }
  return f.ok ? 0 : 1;
}
