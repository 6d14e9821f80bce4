#pragma once
/// Beverloo check of the engine (docs/benchmark.md "Tests for truth": DEM discharge rate
/// against Beverloo's law): one small silo is filled and settled once with a closed flat base;
/// its packing is then discharged through each outlet width B in turn (each in a fresh engine
/// whose base has a gate of width B; the filled state does not depend on B, because the gate
/// lies in the base line), the steady rate is measured (steady_flow_rate), and C and k of the
/// 2D law Q = C rho_b sqrt(g) (B - k d)^(3/2) are fitted with silo::fit_beverloo, rho_b being
/// the bulk density of the filled packing.
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "silo/core/beverloo_fit.hpp"
#include "silo/dem/engine.hpp"
#include "silo/dem/size_distribution.hpp"

namespace silo::dem {

struct BeverlooStudyOptions {
  EngineConfig engine;       ///< contact laws, dt, skin, threads
  SizeDistribution sizes;    ///< typical: d = 0.01 m, CoV 0.05
  double density = 1190.0;   ///< kg/m^3
  std::size_t count = 1500;  ///< discs
  double width = 0.3;        ///< silo width W, m (30 d: the walls are far from the outlet)
  double height = 1.0;       ///< wall height, m (above the fill)
  std::uint64_t seed = 1;
  std::vector<double> outlets;     ///< B, m
  double removal_depth = 0.05;     ///< m
  double max_time = 2.0;           ///< s of discharge per width
  double stall_time = 0.3;         ///< s
  double sample_interval = 0.005;  ///< s
};

struct BeverlooPoint {
  double outlet = 0.0;  ///< B, m
  double rate = 0.0;    ///< steady mass rate, kg/s per m
  bool jammed = false;
  std::int64_t removed = 0;
};

struct BeverlooStudyResult {
  std::vector<BeverlooPoint> points;
  double bulk_density = 0.0;   ///< rho_b of the filled packing, kg/m^3
  double mean_diameter = 0.0;  ///< of the discs, m
  std::int64_t particles = 0;
  BeverlooFitOptions fit_options;
};

/// The small Beverloo silo of bench/beverloo_bench.cpp and tests/dem/beverloo_study_test.cpp:
/// Table 2's rods (docs/benchmark.md: d = 0.01 m, CoV 0.05, 1190 kg/m^3, mu_pp 0.43, mu_pw
/// 0.33) with springs ten times softer (K_n = 1e5 N/m/m particle-particle, 1.5e5 particle-wall:
/// overlaps stay below 1% of d in a fill this shallow, and the discharges take seconds), a time
/// step of 0.15 of the critical one, a skin of 0.3 d and one thread, in a silo W = 0.3 m (30 d).
/// The disc count, wall height, outlets and discharge time are the caller's.
BeverlooStudyOptions soft_rod_beverloo_study();

/// Fills once, then discharges at every outlet. Throws RunError if the filling does not settle.
BeverlooStudyResult run_beverloo_study(const BeverlooStudyOptions& options, std::ostream* log);

/// Fit of the non-jammed points of a study.
BeverlooFitResult fit_study(const BeverlooStudyResult& study);

/// Standard deviation of the fitted law at B: the rms residual (the scatter of one measurement)
/// combined with the propagated parameter covariance of C and k (delta method).
double beverloo_band_sd(const BeverlooFitResult& fit, const BeverlooFitOptions& options, double outlet);

}  // namespace silo::dem
