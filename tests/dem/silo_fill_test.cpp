// A small silo filled through the central slot and settled: vertical equilibrium (weight = base
// force + wall friction) within 1%, and the wall friction it develops within the Coulomb limit.
// The feed hopper above the slot: its walls, and a stream that leaves through the slot.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "silo/core/error.hpp"
#include "silo/dem/engine.hpp"
#include "silo/dem/filling.hpp"
#include "silo/dem/probes.hpp"
#include "silo/dem/size_distribution.hpp"
#include "small_silo_fixture.hpp"

namespace silo::dem {
namespace {

TEST(SiloFill, SettledSmallSiloIsInVerticalEquilibrium) {
  const testing::SmallSilo silo = testing::settled_small_silo();
  Engine& eng = *silo.engine;
  const EngineConfig& c = silo.config;
  const FillSummary& s = silo.fill;
  ASSERT_TRUE(s.settled);
  ASSERT_EQ(s.inserted, 400);

  // The settled column still rings (its slowest vertical mode, period about 4 H0 sqrt(rho/K_n)
  // = 0.04 s here, carries a few % of the weight as inertia). Averaged over 0.3 s, more than 7
  // periods, the inertia term falls below amplitude / (pi 7) < 0.2%.
  std::vector<EquilibriumCheck> checks;
  for (int k = 0; k < 60; ++k) {
    eng.run(static_cast<std::int64_t>(0.005 / c.dt));
    checks.push_back(vertical_equilibrium(eng));
  }
  const EquilibriumCheck e = average(checks);
  EXPECT_LT(e.error, 0.01) << "weight " << e.weight << " base " << e.base_force << " walls " << e.wall_force;
  // Bookkeeping identity: weight - base - walls = -(sum of net forces), to round-off.
  EXPECT_NEAR(e.weight - e.base_force - e.wall_force + e.net_force, 0.0, 1e-9 * e.weight);

  // Coulomb: the shear on a wall never exceeds mu_pw times its normal force.
  for (WallTag t : {WallTag::kLeft, WallTag::kRight}) {
    const WallForces w = wall_forces(eng, t);
    double n = 0, sh = 0;
    for (std::size_t k = 0; k < w.s.size(); ++k) {
      EXPECT_LE(std::fabs(w.shear[k]), 0.33 * w.normal[k] * (1 + 1e-9) + 1e-12);
      n += w.normal[k];
      sh += w.shear[k];
    }
    EXPECT_GT(n, 0.0);
    EXPECT_LE(std::fabs(sh) / n, 0.33);
  }
}

}  // namespace
}  // namespace silo::dem

namespace silo::dem {
namespace {

// The small silo of the fixture with the feed hopper of the scenes: slot 0.3 W = 0.036 m at the
// top of the walls (0.5 m), walls two band heights (0.08 m) tall at 30 degrees from the vertical.
constexpr double kSlot = 0.036, kSlotZ = 0.5, kHopperH = 0.08, kAngle = 30.0;

// Signed distance of a disc centre from a feed hopper wall, positive inside the hopper: both
// walls run left to right (the left one down to its slot edge, the right one up from its edge),
// so the inside is to the left of the direction of travel, the normal (-e_y, e_x).
double inside_distance(const WallSegment& w, double x, double y) {
  const double ex = w.bx - w.ax, ey = w.by - w.ay, len = std::hypot(ex, ey);
  return ((x - w.ax) * -ey + (y - w.ay) * ex) / len;
}

TEST(FeedHopper, WallsRiseFromTheSlotEdges) {
  const auto w = build_feed_hopper_walls(0.0, kSlot, kSlotZ, kHopperH, kAngle);
  ASSERT_EQ(w.size(), 2u);
  const double spread = kHopperH * std::tan(kAngle * std::numbers::pi / 180.0);
  EXPECT_DOUBLE_EQ(w[0].bx, -0.5 * kSlot);
  EXPECT_DOUBLE_EQ(w[0].by, kSlotZ);
  EXPECT_DOUBLE_EQ(w[0].ax, -0.5 * kSlot - spread);
  EXPECT_DOUBLE_EQ(w[0].ay, kSlotZ + kHopperH);
  EXPECT_DOUBLE_EQ(w[1].ax, 0.5 * kSlot);
  EXPECT_DOUBLE_EQ(w[1].bx, 0.5 * kSlot + spread);
  for (const auto& s : w) {
    EXPECT_EQ(s.tag, WallTag::kFeed);
    EXPECT_EQ(s.in_x, 0.0);  // two-sided
  }
  // A point on the axis is inside both walls; one beyond a wall outside it.
  EXPECT_GT(inside_distance(w[0], 0.0, kSlotZ + 0.04), 0.0);
  EXPECT_GT(inside_distance(w[1], 0.0, kSlotZ + 0.04), 0.0);
  EXPECT_LT(inside_distance(w[0], -0.06, kSlotZ + 0.04), 0.0);
  EXPECT_LT(inside_distance(w[1], 0.06, kSlotZ + 0.04), 0.0);
  EXPECT_THROW(build_feed_hopper_walls(0.0, kSlot, kSlotZ, kHopperH, 80.0), InputError);
  EXPECT_THROW(build_feed_hopper_walls(0.0, kSlot, kSlotZ, 0.0, kAngle), InputError);
}

// Discs thrown sideways inside the feed hopper (1 m/s towards a wall: in free flight they would
// leave the hopper's span 3 cm beside the slot) bounce off its walls and all leave through the
// slot: no centre is ever outside a wall, and every centre crossing the slot level lies within it.
TEST(FeedHopper, DiscsThrownSidewaysLeaveThroughTheSlot) {
  EngineConfig c = testing::table2_rod_config();
  c.skin = 0.003;
  auto walls = build_silo_walls(SiloGeometry{0.12, kSlotZ, 0.0, 0.0});
  const auto feed = build_feed_hopper_walls(0.0, kSlot, kSlotZ, kHopperH, kAngle);
  walls.insert(walls.end(), feed.begin(), feed.end());
  Engine eng(c, walls);
  for (int k = 0; k < 6; ++k) {
    const double y = kSlotZ + 0.02 + 0.012 * k, dir = k % 2 ? 1.0 : -1.0;
    eng.add_particle(0.0, y, 0.01, 1190.0, dir * 1.0, -0.2);
  }
  const std::size_t n = eng.particles().size();
  std::vector<double> prev_y(eng.particles().y);
  int crossed = 0, hit_wall = 0;
  const auto every = static_cast<std::int64_t>(2e-4 / c.dt);         // 0.2 mm of travel at 1 m/s
  for (int s = 0; s < 5000 && crossed < static_cast<int>(n); ++s) {  // up to 1 s
    eng.run(every);
    const Particles& p = eng.particles();
    for (std::size_t i = 0; i < n; ++i) {
      if (p.y[i] >= kSlotZ && p.y[i] <= kSlotZ + kHopperH) {
        EXPECT_GT(inside_distance(feed[0], p.x[i], p.y[i]), 0.0) << "disc " << i << " at step " << eng.step();
        EXPECT_GT(inside_distance(feed[1], p.x[i], p.y[i]), 0.0) << "disc " << i << " at step " << eng.step();
      }
      if (prev_y[i] >= kSlotZ && p.y[i] < kSlotZ) {
        ++crossed;
        EXPECT_LT(std::abs(p.x[i]), 0.5 * kSlot) << "disc " << i << " passed the slot level outside the slot";
      }
      prev_y[i] = p.y[i];
    }
    for (const auto& wc : eng.wall_contacts())
      if (eng.walls()[wc.segment].tag == WallTag::kFeed) ++hit_wall;
  }
  EXPECT_EQ(crossed, static_cast<int>(n));
  EXPECT_GT(hit_wall, 0);
}

// A whole fill through the feed hopper, as fast as the slot passes the discs (feed_rate = 0,
// the most crowded stream): after every batch every disc in the hopper's height is inside it,
// the stream just below the slot is within the slot's width, and the fill settles.
TEST(FeedHopper, FillStreamLeavesThroughTheSlotAndSettles) {
  const EngineConfig c = testing::table2_rod_config();
  const SizeDistribution sd{0.01, 0.05, 2.0};
  Engine eng(c, build_silo_walls(SiloGeometry{0.12, kSlotZ, 0.0, 0.0}));
  FillOptions f;
  f.slot_width = kSlot;
  f.slot_height = kSlotZ;
  f.band_height = 0.04;
  f.hopper_height = kHopperH;
  f.hopper_angle_deg = kAngle;
  f.inlet_speed = 1.0;
  f.density = 1190.0;
  f.diameters = sample_diameters(sd, 200, 5);
  f.min_settle_time = 0.3;
  f.max_time = 20.0;
  const auto feed = build_feed_hopper_walls(0.0, kSlot, kSlotZ, kHopperH, kAngle);
  int batches = 0, below_slot = 0;
  f.observer = [&](const Engine& e) {
    ++batches;
    const Particles& p = e.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.y[i] >= kSlotZ && p.y[i] <= kSlotZ + kHopperH) {
        EXPECT_GT(inside_distance(feed[0], p.x[i], p.y[i]), 0.0);
        EXPECT_GT(inside_distance(feed[1], p.x[i], p.y[i]), 0.0);
      }
      if (p.y[i] < kSlotZ && p.y[i] > kSlotZ - 0.05) {  // the first 5 cm of the stream
        ++below_slot;
        EXPECT_LE(std::abs(p.x[i]), 0.5 * kSlot) << "disc " << i << " at z = " << p.y[i];
      }
    }
  };
  const FillSummary s = fill_and_settle(eng, f, nullptr);
  int feed_walls = 0;
  for (const auto& w : eng.walls()) feed_walls += w.tag == WallTag::kFeed;
  EXPECT_EQ(feed_walls, 2);
  EXPECT_EQ(s.inserted, 200);
  EXPECT_TRUE(s.settled);
  EXPECT_GT(below_slot, 0);  // the check saw the stream
  EXPECT_GT(batches, 3);
}

}  // namespace
}  // namespace silo::dem
