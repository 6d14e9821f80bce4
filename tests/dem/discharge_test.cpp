// Discharge: exact count and mass conservation (discs in = in silo + removed), removal that
// keeps the contact history of the others, jam detection, and the steady-rate estimator.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "silo/core/error.hpp"
#include "silo/dem/discharge.hpp"
#include "silo/dem/engine.hpp"
#include "silo/dem/filling.hpp"
#include "silo/dem/size_distribution.hpp"
#include "small_silo_fixture.hpp"

namespace silo::dem {
namespace {

constexpr double kRho = 1190.0;

// A settled fill of `n` discs in a silo with a closed gate of width `outlet`.
Engine filled_small_silo(double outlet, std::size_t n, std::uint64_t seed) {
  SiloGeometry g;
  g.width = 0.12;
  g.height = 0.5;
  g.outlet_width = outlet;
  Engine eng(testing::table2_rod_config(), build_silo_walls(g));
  FillOptions f;
  f.slot_width = 0.3 * g.width;
  f.slot_height = g.height;
  f.band_height = 0.04;
  f.inlet_speed = 1.0;
  f.density = kRho;
  f.diameters = sample_diameters({0.01, 0.05, 2.0}, n, seed);
  f.seed = seed;
  f.min_settle_time = 0.2;
  f.max_time = 20.0;
  const FillSummary s = fill_and_settle(eng, f, nullptr);
  EXPECT_TRUE(s.settled);
  return eng;
}

double total_mass(const Particles& p) {
  double m = 0;
  for (double v : p.m) m += v;
  return m;
}

TEST(Discharge, CountAndMassAreConservedExactly) {
  Engine eng = filled_small_silo(0.05, 300, 5);  // B = 5 d: flows
  const auto n0 = static_cast<std::int64_t>(eng.particles().size());
  const double m0 = total_mass(eng.particles());
  DischargeOptions d;
  d.outlet_width = 0.05;
  d.removal_depth = 0.05;
  d.max_time = 0.6;
  d.sample_interval = 0.005;
  d.stall_time = 0.3;
  int samples = 0;
  const DischargeSummary s = discharge(
      eng, d,
      [&](const Engine& e, const DischargeSample& smp) {
        ++samples;
        // Every sample: counts add up exactly; masses to round-off of the sums (n0 terms).
        EXPECT_EQ(smp.in_silo + smp.removed, n0);
        EXPECT_EQ(smp.in_silo, static_cast<std::int64_t>(e.particles().size()));
        EXPECT_NEAR(total_mass(e.particles()) + smp.removed_mass, m0, 1e-12 * m0);
      },
      nullptr);
  EXPECT_GT(samples, 100);
  EXPECT_EQ(s.initial, n0);
  EXPECT_EQ(s.initial, s.removed + s.remaining);
  EXPECT_GT(s.removed, 30);  // the gate did open: at least a tenth has left in 0.6 s
  EXPECT_FALSE(s.jammed);
  for (double y : eng.particles().y) EXPECT_GE(y, -d.removal_depth - 0.05);  // removed below, nothing lost
}

TEST(Discharge, RemovalKeepsTheOthersAndTheirContactHistory) {
  // The same settled packing twice, one with an extra disc in the middle of the index order,
  // high above the fill (it touches nothing). Removing it must leave the rest on exactly the
  // trajectory of the run that never had it: any lost or misassigned tangential spring would
  // release its elastic strain (mu f_n / k_s ~ 1e-6 m here) and move the discs far more than
  // round-off.
  Engine base = filled_small_silo(0.0, 200, 7);
  const Particles& p = base.particles();
  SiloGeometry g;
  g.width = 0.12;
  g.height = 0.5;
  Engine a(testing::table2_rod_config(), build_silo_walls(g)), b(testing::table2_rod_config(), build_silo_walls(g));
  const std::size_t mid = p.size() / 2;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (i == mid) a.add_particle(0.0, 0.45, 0.01, kRho);
    a.add_particle(p.x[i], p.y[i], 2.0 * p.r[i], kRho);
    b.add_particle(p.x[i], p.y[i], 2.0 * p.r[i], kRho);
  }
  a.run(400);
  b.run(400);
  std::vector<char> gone(a.particles().size(), 0);
  gone[mid] = 1;
  EXPECT_EQ(a.remove_particles(gone), 1u);
  ASSERT_EQ(a.particles().size(), b.particles().size());
  a.run(600);
  b.run(600);
  double worst = 0.0, moved = 0.0;
  for (std::size_t i = 0; i < b.particles().size(); ++i) {
    worst =
        std::max(worst, std::hypot(a.particles().x[i] - b.particles().x[i], a.particles().y[i] - b.particles().y[i]));
    moved = std::max(moved, std::hypot(b.particles().x[i] - p.x[i], b.particles().y[i] - p.y[i]));
  }
  EXPECT_LT(worst, 1e-10) << "largest displacement of a disc since the fill: " << moved;
}

TEST(Discharge, SmallOutletJamsAndIsReported) {
  // B = 1.5 mean diameters: a 2D outlet below about 3 d arches at once (To et al. 2001, PRL
  // 86, 71: jamming probability -> 1 for B/d < 3 with discs).
  Engine eng = filled_small_silo(0.015, 200, 3);
  const auto n0 = static_cast<std::int64_t>(eng.particles().size());
  DischargeOptions d;
  d.outlet_width = 0.015;
  d.removal_depth = 0.05;
  d.max_time = 20.0;
  d.stall_time = 0.3;
  const DischargeSummary s = discharge(eng, d, nullptr, nullptr);
  EXPECT_TRUE(s.stalled);
  EXPECT_TRUE(s.jammed);
  EXPECT_GT(s.arch_particles, 0);
  EXPECT_LT(s.end_time, 5.0);  // stopped by the jam criterion, long before max_time
  EXPECT_EQ(s.initial, s.removed + s.remaining);
  EXPECT_EQ(s.initial, n0);
  // The arch: a chain of touching discs from one side of the opening to the other, its ends on
  // the walls beside the opening, and no disc of it below the outlet level by more than a radius.
  const Arch& a = s.arch;
  ASSERT_GE(a.discs.size(), 2u) << "B = 1.5 d: one disc cannot span the opening";
  const Particles& p = eng.particles();
  for (std::size_t k = 0; k + 1 < a.discs.size(); ++k) {
    const std::size_t i = a.discs[k], j = a.discs[k + 1];
    EXPECT_LT(std::hypot(p.x[i] - p.x[j], p.y[i] - p.y[j]), 1.01 * (p.r[i] + p.r[j]));
  }
  EXPECT_LT(a.x_left, 0.0);
  EXPECT_GT(a.x_right, 0.0);
  for (std::size_t i : a.discs) EXPECT_GT(p.y[i], -p.r[i]);
  EXPECT_GE(a.apex, 0.0);
  EXPECT_LE(s.last_exit_time, s.end_time - d.stall_time + 1e-9);  // the jam formed a stall time before the stop
}

// Four discs of d = 0.01 m built as an arch over an opening of 0.02 m in a flat base: two rest
// on the base beside the opening (x = -+0.0125), two touch each other above it (x = -+0.005) and
// each its neighbour on the base, at z = 0.005 + sqrt(0.01^2 - 0.0075^2). A fifth disc may rest
// on the two upper ones, a sixth lies apart on the base.
TEST(FindArch, IdentifiesHandBuiltArchesAndNoArchOverAGap) {
  SiloGeometry g{0.12, 0.5, 0.02, 0.0};
  auto walls = build_silo_walls(g);
  for (auto& w : walls)
    if (w.tag == WallTag::kGate) w.active = false;
  const double r = 0.005, zm = r + std::sqrt(0.01 * 0.01 - 0.0075 * 0.0075);
  // half_gap: x of the upper discs (0.005: touching); the base discs move out with them.
  auto build = [&](double half_gap, bool top) {
    Particles p;
    p.add(-0.0125 - (half_gap - 0.005), r, 2 * r, kRho);
    p.add(-half_gap, zm, 2 * r, kRho);
    p.add(half_gap, zm, 2 * r, kRho);
    p.add(0.0125 + (half_gap - 0.005), r, 2 * r, kRho);
    p.add(-0.04, r, 2 * r, kRho);
    if (top) p.add(0.0, zm + std::sqrt(0.01 * 0.01 - half_gap * half_gap), 2 * r, kRho);
    return p;
  };
  const Arch a = find_arch(build(0.005, true), walls, g.outlet_width);
  EXPECT_EQ(a.discs, (std::vector<std::size_t>{0, 1, 2, 3}));  // the shortest chain, not over the top disc
  EXPECT_NEAR(a.x_left, -0.0125, 1e-12);
  EXPECT_NEAR(a.x_right, 0.0125, 1e-12);
  EXPECT_NEAR(a.apex, zm, 1e-12);
  // The upper two 1 mm apart (a gap of 20% of a radius): the disc on top closes the arch ...
  EXPECT_EQ(find_arch(build(0.0055, true), walls, g.outlet_width).discs, (std::vector<std::size_t>{0, 1, 5, 2, 3}));
  // ... and without it no chain spans the opening.
  EXPECT_TRUE(find_arch(build(0.0055, false), walls, g.outlet_width).discs.empty());
}

TEST(Discharge, DiscsFallingToADeepRemovalLineAreNotAJam) {
  // Removal 1 m below a 5 d outlet: a disc needs sqrt(2 * 1 m / g) = 0.45 s to fall there, longer
  // than the stall time of 0.3 s. Those in flight below the outlet are flow, not an arch.
  Engine eng = filled_small_silo(0.05, 300, 5);
  DischargeOptions d;
  d.outlet_width = 0.05;
  d.removal_depth = 1.0;
  d.max_time = 0.6;
  d.sample_interval = 0.005;
  d.stall_time = 0.3;
  const DischargeSummary s = discharge(eng, d, nullptr, nullptr);
  EXPECT_FALSE(s.stalled);
  EXPECT_FALSE(s.jammed);
  EXPECT_GT(s.removed, 0);  // the first discs reached the removal line after 0.45 s
  EXPECT_EQ(s.initial, s.removed + s.remaining);
}

TEST(Discharge, StallTimeShorterThanTheFallOffTheOutletIsRefused) {
  // d_max = 0.011 m: a disc at the outlet falls clear of it in sqrt(2 d_max / g) = 0.047 s.
  Engine eng = filled_small_silo(0.05, 100, 5);
  DischargeOptions d;
  d.outlet_width = 0.05;
  d.sample_interval = 0.005;
  d.stall_time = 0.04;
  EXPECT_THROW(discharge(eng, d, nullptr, nullptr), InputError);
}

TEST(Discharge, ClosedSiloIsRefused) {
  Engine eng(testing::table2_rod_config(), build_silo_walls(SiloGeometry{0.12, 0.5, 0.0, 0.0}));
  DischargeOptions d;
  d.outlet_width = 0.05;
  EXPECT_THROW(discharge(eng, d, nullptr, nullptr), InputError);
}

TEST(SteadyFlowRate, SlopeOfALinearDischargeIsExact) {
  // Removed mass 2 kg/m/s after a 0.1 s delay, then a plateau at 10 kg/m.
  std::vector<double> t, m;
  for (int k = 0; k <= 200; ++k) {
    const double tt = 0.01 * k;
    t.push_back(tt);
    m.push_back(std::min(10.0, std::max(0.0, 2.0 * (tt - 0.1))));
  }
  // Only the samples between 1 and 6 kg/m enter: they lie on the line of slope 2.
  EXPECT_NEAR(steady_flow_rate(t, m, m), 2.0, 1e-9);
}

}  // namespace
}  // namespace silo::dem
