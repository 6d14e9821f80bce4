// The dynamic discharge (fem/dynamic_discharge.hpp) on a coarse exercise 2 silo (10 x 30): it starts from
// the filled state, the gate's force falls to zero over t_open, the solid over the outlet
// accelerates downward, and with alpha = 0 the energy balances to what the Newton tolerance
// allows; bad options are refused naming the key.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "sand_silo_fixture.hpp"
#include "silo/core/error.hpp"
#include "silo/fem/dynamic_discharge.hpp"

namespace silo::fem {
namespace {

// The fixture's 10 x 30 half mesh. Measured: on 6 x 20, the coarsest whose row over the gate is
// no taller than B, the solid stays hanging as an arch in the bottom row over the open outlet
// (drop 3.5 mm, then it rings about it), as the compression-only gate's solid does on coarse
// meshes (fem/silo_discharge.hpp); from 10 x 30 on it falls.
FillOptions tiny_silo() { return test::table1_sand_silo(false); }

DynamicDischargeOptions short_run(double alpha) {
  DynamicDischargeOptions d;
  d.dt = 0.01;
  d.end_time = 0.15;
  d.t_open = 0.03;
  d.report_times = {0.0, 0.05, 0.15, 1.0};
  d.integrator.alpha = alpha;
  return d;
}

const DynamicDischargeResult& trapezoidal_run() {
  static const DynamicDischargeResult r = run_dynamic_discharge(tiny_silo(), DischargeOptions{}, short_run(0.0));
  return r;
}

TEST(DynamicDischarge, StartsFromTheFilledStateAndReportsItsInstants) {
  const DynamicDischargeResult& r = trapezoidal_run();
  ASSERT_TRUE(r.discharge.converged) << r.discharge.message;
  EXPECT_NEAR(r.time_reached, 0.15, 1e-12);
  // 1 s lies beyond the end: the instants are 0, 0.05 and 0.15 s, the last one "the discharge".
  ASSERT_EQ(r.instants.size(), 3u);
  EXPECT_NEAR(r.instants[1].time, 0.05, 1e-12);
  EXPECT_NEAR(r.discharged_time, 0.15, 1e-12);
  // t = 0 is the filled state: the same wall tractions.
  const auto& f = r.discharge.filled.wall;
  const auto& w0 = r.instants[0].state.wall;
  ASSERT_EQ(f.size(), w0.size());
  for (std::size_t k = 0; k < f.size(); ++k) EXPECT_NEAR(w0[k].pressure, f[k].pressure, 1e-9 * (1.0 + f[k].pressure));
  EXPECT_EQ(r.series.time.size(), static_cast<std::size_t>(r.time_steps + 1));
}

// An instant is the mean of the states at the steps of [t, t + window): the same as the mean of
// the single-step instants at those steps (to the rounding of the step times).
TEST(DynamicDischarge, AnInstantIsTheMeanOfTheStatesInItsWindow) {
  const DynamicDischargeResult& r = trapezoidal_run();
  ASSERT_TRUE(r.discharge.converged) << r.discharge.message;
  const DynamicInstant& windowed = r.instants[1];
  EXPECT_EQ(windowed.samples, 10);  // 0.05, 0.06, ..., 0.14 s
  EXPECT_NEAR(windowed.window, 0.1, 1e-12);
  EXPECT_EQ(r.instants[2].samples, 1);  // 0.15 s is the end: its window holds that state alone
  DynamicDischargeOptions single = short_run(0.0);
  single.profile_window = 0.0;
  single.report_times.clear();
  for (int k = 5; k < 15; ++k) single.report_times.push_back(0.01 * k);
  const DynamicDischargeResult s = run_dynamic_discharge(tiny_silo(), DischargeOptions{}, single);
  ASSERT_EQ(s.instants.size(), 10u);
  for (std::size_t w = 0; w < windowed.state.wall.size(); ++w) {
    double mean = 0.0;
    for (const auto& ins : s.instants) mean += ins.state.wall[w].pressure / 10.0;
    EXPECT_NEAR(windowed.state.wall[w].pressure, mean, 1e-9 * (1.0 + std::abs(mean))) << "wall node " << w;
  }
}

TEST(DynamicDischarge, GateForceFallsToZeroAndTheOutletAccelerates) {
  const DynamicDischargeResult& r = trapezoidal_run();
  ASSERT_TRUE(r.discharge.converged) << r.discharge.message;
  const DynamicSeries& s = r.series;
  EXPECT_GT(s.gate_force.front(), 0.0);
  for (std::size_t k = 0; k < s.time.size(); ++k) {
    // The ramp (1 - t / t_open) R_0 of the header, exactly.
    const double left = std::max(0.0, 1.0 - s.time[k] / 0.03);
    EXPECT_NEAR(s.gate_force[k], left * s.gate_force.front(), 1e-9 * s.gate_force.front());
  }
  // Unsupported, the solid over the outlet falls; no faster than free fall from the opening
  // (g (t - t_open / 2)^2 / 2 would be free fall after a linear release, which bounds it).
  EXPECT_GT(s.outlet_drop.back(), 0.0);
  EXPECT_GT(s.outlet_speed.back(), 0.0);
  const double t = s.time.back();
  EXPECT_LT(s.outlet_drop.back(), 0.5 * 9.81 * t * t);
  EXPECT_GT(s.kinetic.back(), 0.0);
}

// Newmark's trapezoidal rule makes the energy change over a step equal the trapezoidal work of
// the forces, for any nonlinear residual (fem/newmark.hpp), so with alpha = 0 and no damping
// T - T_0 + W_internal - W_gravity - W_gate stays within the Newton tolerance's bound, while
// plasticity and wall friction take their share of the work.
TEST(DynamicDischarge, TrapezoidalRuleBalancesTheEnergyToTheNewtonBound) {
  const DynamicDischargeResult& r = trapezoidal_run();
  ASSERT_TRUE(r.discharge.converged) << r.discharge.message;
  const DynamicSeries& s = r.series;
  for (std::size_t k = 0; k < s.time.size(); ++k)
    EXPECT_LE(std::abs(s.energy_error[k]), s.energy_error_bound[k] + 1e-10 * std::abs(s.body_work[k])) << "step " << k;
  EXPECT_GT(s.body_work.back(), 0.0);
  EXPECT_GT(s.internal_work.back(), 0.0);
}

TEST(DynamicDischarge, HhtAlphaLosesEnergyTheTrapezoidalRuleKeeps) {
  const DynamicDischargeResult r = run_dynamic_discharge(tiny_silo(), DischargeOptions{}, short_run(-0.3));
  ASSERT_TRUE(r.discharge.converged) << r.discharge.message;
  EXPECT_LT(r.energy.error, -r.energy.error_bound);
}

TEST(DynamicDischarge, FlagsTheOutletDropBeyondTheSmallStrainLimit) {
  DynamicDischargeOptions d = short_run(-0.05);
  d.max_outlet_drop = 1e-5;  // 0.19 mm on the 18.6 m fill: passed within the first steps
  d.stop_on_large_drop = true;
  const DynamicDischargeResult r = run_dynamic_discharge(tiny_silo(), DischargeOptions{}, d);
  EXPECT_TRUE(r.small_strain_exceeded);
  EXPECT_TRUE(r.stopped_on_drop);
  EXPECT_LT(r.time_reached, 0.15);
  EXPECT_NEAR(r.small_strain_exceeded_time, r.time_reached, 1e-12);
  EXPECT_NEAR(r.discharged_time, r.time_reached, 1e-12);  // the last state stands for the discharge
}

void expect_refused(DynamicDischargeOptions d, const std::string& key) {
  try {
    run_dynamic_discharge(tiny_silo(), DischargeOptions{}, d);
    ADD_FAILURE() << "accepted a bad " << key;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(DynamicDischarge, RefusesBadOptionsNamingTheKey) {
  DynamicDischargeOptions d = short_run(0.0);
  d.dt = 0.5;
  expect_refused(d, "fem.discharge.dynamic.dt");
  d = short_run(0.0);
  d.integrator.alpha = -0.5;
  expect_refused(d, "fem.discharge.dynamic.alpha");
  d = short_run(0.0);
  d.t_open = 1.0;
  expect_refused(d, "fem.discharge.dynamic.t_open");
  d = short_run(0.0);
  d.report_times = {-1.0};
  expect_refused(d, "fem.discharge.dynamic.report_times");
}

}  // namespace
}  // namespace silo::fem
