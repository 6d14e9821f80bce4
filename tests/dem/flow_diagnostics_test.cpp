// Flow diagnostics on fields whose answer is known by construction.
#include <gtest/gtest.h>

#include <cmath>

#include "silo/core/error.hpp"
#include "silo/dem/flow_diagnostics.hpp"

namespace silo::dem {
namespace {

TEST(VelocityField, IsTheMassWeightedMeanOfEachCell) {
  Particles p;
  p.add(0.05, 0.05, 0.02, 1000.0, 1.0, 0.0);   // mass m
  p.add(0.15, 0.15, 0.04, 1000.0, 0.0, -1.0);  // same cell, mass 4 m
  const VelocityField f = velocity_field(p, 0.0, 0.0, 0.2, 2, 2);
  EXPECT_NEAR(f.vx[0], 1.0 / 5.0, 1e-12);
  EXPECT_NEAR(f.vz[0], -4.0 / 5.0, 1e-12);
  EXPECT_NEAR(f.speed[0], std::hypot(0.2, 0.8), 1e-12);
  EXPECT_EQ(f.count[0], 2.0);
  EXPECT_EQ(f.count[1] + f.count[2] + f.count[3], 0.0);
  const double area = 3.141592653589793 * (0.01 * 0.01 + 0.02 * 0.02);
  EXPECT_NEAR(f.solid_fraction[0], area / 0.04, 1e-12);
}

TEST(FlowChannel, FindsTheChannelEdgesAndTheEffectiveTransition) {
  // Silo 2 m wide, one disc per 0.2 m cell, 3 m high. Above z = 1.2 m everything moves down at
  // 0.5 m/s (mass flow); below it only |x| < 0.4 m moves (the channel) and the rest rests.
  Particles p;
  for (int iz = 0; iz < 15; ++iz)
    for (int ix = 0; ix < 10; ++ix) {
      const double x = -1.0 + 0.1 + 0.2 * ix, z = 0.1 + 0.2 * iz;
      const bool flows = z > 1.2 || std::abs(x) < 0.4;
      p.add(x, z, 0.05, 1000.0, 0.0, flows ? -0.5 : 0.01);
    }
  const VelocityField f = velocity_field(p, -1.0, 0.0, 0.2, 10, 15);
  const FlowChannel c = flow_channel(f, 0.05, -1.0, 1.0);
  ASSERT_EQ(c.z.size(), 15u);
  EXPECT_NEAR(c.transition_height, 1.2, 1e-12);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(c.x_left[k], -0.4, 1e-12);
    EXPECT_NEAR(c.x_right[k], 0.4, 1e-12);
  }
  EXPECT_NEAR(c.x_left[10], -1.0, 1e-12);
  EXPECT_NEAR(c.x_right[10], 1.0, 1e-12);
  // Flowing cells: 6 rows x 4 + 9 rows x 10 = 114 of 150.
  EXPECT_NEAR(c.flowing_fraction, 114.0 / 150.0, 1e-12);
  EXPECT_NEAR(c.stagnant_fraction, 36.0 / 150.0, 1e-12);
}

TEST(FlowChannel, NoFlowHasNoTransition) {
  Particles p;
  p.add(0.0, 0.1, 0.05, 1000.0);
  const FlowChannel c = flow_channel(velocity_field(p, -1.0, 0.0, 0.2, 10, 2), 0.05, -1.0, 1.0);
  EXPECT_TRUE(std::isnan(c.transition_height));
  EXPECT_EQ(c.flowing_fraction, 0.0);
}

}  // namespace
}  // namespace silo::dem

namespace silo::dem {
namespace {

TEST(FlowChannel, MassFlowInAHopperHasItsTransitionAtTheOutlet) {
  // A wedge of discs (a hopper 2 m wide at z = 1.4 m, 0.4 m at the outlet), all moving: the
  // channel fills every row out to the inclined walls, so it meets the wall at the outlet.
  Particles p;
  for (int iz = 0; iz < 10; ++iz) {
    const double z = 0.1 + 0.2 * iz;
    const double half = std::min(1.0, 0.2 + 0.8 * z / 1.4);
    for (int ix = 0; ix < 10; ++ix) {
      const double x = -1.0 + 0.1 + 0.2 * ix;
      if (std::abs(x) < half) p.add(x, z, 0.05, 1000.0, 0.0, -0.5);
    }
  }
  const FlowChannel c = flow_channel(velocity_field(p, -1.0, 0.0, 0.2, 10, 10), 0.05, -1.0, 1.0);
  EXPECT_NEAR(c.transition_height, 0.0, 1e-12);
  EXPECT_NEAR(c.flowing_fraction, 1.0, 1e-12);
}

}  // namespace
}  // namespace silo::dem

namespace silo::dem {
namespace {

// A flat-bottomed silo 2 m wide, one disc per 0.2 m cell, 3 m high, discharging through a centre
// outlet: below z = 1.2 m the wall cells rest and only |x| < 0.4 m descends (converging flow);
// above, the whole row descends, the walls at `wall_share` of the centre line's speed.
Particles converging_below_parallel_above(double centre_speed, double wall_share) {
  Particles p;
  for (int iz = 0; iz < 15; ++iz)
    for (int ix = 0; ix < 10; ++ix) {
      const double x = -1.0 + 0.1 + 0.2 * ix, z = 0.1 + 0.2 * iz;
      const double share = z > 1.2 ? 1.0 - (1.0 - wall_share) * std::abs(x) / 0.9 : (std::abs(x) < 0.4 ? 1.0 : 0.0);
      p.add(x, z, 0.05, 1000.0, 0.0, -centre_speed * share);
    }
  return p;
}

TEST(RelativeFlowChannel, FindsTheTransitionAtAnyDischargeRate) {
  // The same pattern at 0.02 m/s and at 2 m/s: the relative criterion finds the transition at
  // z = 1.2 m in both; the absolute 0.05 m/s one sees no flow at all in the slow discharge.
  for (double speed : {0.02, 2.0}) {
    const VelocityField f = velocity_field(converging_below_parallel_above(speed, 0.7), -1.0, 0.0, 0.2, 10, 15);
    const FlowChannel c = relative_flow_channel(f, 0.5, -1.0, 1.0);
    EXPECT_NEAR(c.transition_height, 1.2, 1e-12) << speed;
    EXPECT_NEAR(c.x_left[2], -0.4, 1e-12) << speed;
    EXPECT_NEAR(c.x_right[2], 0.4, 1e-12) << speed;
    EXPECT_TRUE(std::isnan(c.flowing_speed));
    EXPECT_EQ(c.fraction, 0.5);
  }
  const FlowChannel slow =
      flow_channel(velocity_field(converging_below_parallel_above(0.02, 0.7), -1.0, 0.0, 0.2, 10, 15), 0.05, -1.0, 1.0);
  EXPECT_TRUE(std::isnan(slow.transition_height));
}

TEST(RelativeFlowChannel, WallsSlowerThanTheFractionMakeFunnelFlowToTheTop) {
  // Above z = 1.2 m the walls descend at 0.3 of the centre line: below a fraction of 0.5 the
  // channel never reaches them.
  const VelocityField f = velocity_field(converging_below_parallel_above(1.0, 0.3), -1.0, 0.0, 0.2, 10, 15);
  EXPECT_TRUE(std::isnan(relative_flow_channel(f, 0.5, -1.0, 1.0).transition_height));
  EXPECT_NEAR(relative_flow_channel(f, 0.25, -1.0, 1.0).transition_height, 1.2, 1e-12);
  EXPECT_THROW(relative_flow_channel(f, 0.0, -1.0, 1.0), InputError);
  EXPECT_THROW(relative_flow_channel(f, 1.5, -1.0, 1.0), InputError);
}

TEST(DescentProfile, IsTheWallsDescentOverTheCentreLinesRowByRow) {
  const VelocityField f = velocity_field(converging_below_parallel_above(1.0, 0.7), -1.0, 0.0, 0.2, 10, 15);
  const DescentProfile d = descent_profile(f, -1.0, 1.0);
  ASSERT_EQ(d.z.size(), 15u);
  for (std::size_t k = 0; k < d.z.size(); ++k) {
    // Centre cell (x = 0.1): share 1 - 0.3 * 0.1 / 0.9 above 1.2 m, 1 below; wall cells
    // (|x| = 0.9): 0.7 above, 0 below.
    const bool above = d.z[k] > 1.2;
    const double centre = above ? 1.0 - 0.3 * 0.1 / 0.9 : 1.0;
    EXPECT_NEAR(d.centre[k], centre, 1e-12) << d.z[k];
    EXPECT_NEAR(d.wall[k], above ? 0.7 : 0.0, 1e-12) << d.z[k];
    EXPECT_NEAR(d.ratio[k], (above ? 0.7 : 0.0) / centre, 1e-12) << d.z[k];
  }
  // A resting packing has no ratio: nothing descends.
  Particles rest;
  for (int ix = 0; ix < 10; ++ix) rest.add(-0.9 + 0.2 * ix, 0.1, 0.05, 1000.0);
  const DescentProfile r = descent_profile(velocity_field(rest, -1.0, 0.0, 0.2, 10, 1), -1.0, 1.0);
  ASSERT_EQ(r.ratio.size(), 1u);
  EXPECT_TRUE(std::isnan(r.ratio[0]));
}

}  // namespace
}  // namespace silo::dem
