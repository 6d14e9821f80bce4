// Slice method (CVODE) against the closed forms: Janssen for vertical walls, the general
// hopper equation for a wedge and a cone, and both together for exercise 3's geometry.
#include "silo/core/slice_method.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "silo/core/error.hpp"
#include "silo/core/hopper.hpp"
#include "silo/core/janssen.hpp"

namespace silo {
namespace {

// CVODE runs at rtol 1e-10; 1e-6 relative is the requirement, and leaves four
// orders of margin for the error accumulated over ~200 output points.
constexpr double kRel = 1e-6;

SliceOptions vertical_silo(SliceShape shape) {
  SliceOptions o;
  o.shape = shape;
  o.wall = {{0.0, 2.5}, {25.0, 2.5}};
  o.surface_height = 25.0;
  o.surcharge = 5e3;
  o.unit_weight = 15.8e3;
  o.k = 0.45;
  o.mu = 0.4;
  return o;
}

TEST(SliceMethod, VerticalWallsMatchJanssen) {
  for (SliceShape shape : {SliceShape::kPlane, SliceShape::kAxisymmetric}) {
    const SliceOptions o = vertical_silo(shape);
    const SliceResult r = solve_slice(o);
    ASSERT_TRUE(r.ok) << r.message;
    JanssenParams j;
    j.unit_weight = o.unit_weight;
    j.k = o.k;
    j.mu = o.mu;
    j.surcharge = o.surcharge;
    // R = A/U: W/2 for the plane silo, radius/2 for the circular one.
    j.hydraulic_radius = shape == SliceShape::kPlane ? 2.5 : 1.25;
    const WallPressureProfile& p = r.profile;
    ASSERT_EQ(p.size(), static_cast<std::size_t>(o.points));
    ASSERT_EQ(p.normal.size(), p.size());
    ASSERT_EQ(p.vertical.size(), p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double depth = o.surface_height - p.z[i];
      const double sv = janssen_vertical_stress(j, depth);
      EXPECT_NEAR(p.vertical[i], sv, kRel * sv) << "z " << p.z[i];
      EXPECT_NEAR(p.normal[i], o.k * sv, kRel * o.k * sv);
      EXPECT_NEAR(p.shear[i], o.mu * p.normal[i], 1e-12 * p.normal[i]);
    }
    EXPECT_DOUBLE_EQ(p.z.front(), 25.0);
    EXPECT_DOUBLE_EQ(p.z.back(), 0.0);
    EXPECT_GT(r.steps, 0);
  }
}

TEST(SliceMethod, DischargeMagnifiesVerticalWallsOnly) {
  SliceOptions o = vertical_silo(SliceShape::kPlane);
  const SliceResult f = solve_slice(o);
  o.mode = SliceMode::kDischarge;
  const SliceResult e = solve_slice(o);
  ASSERT_TRUE(f.ok && e.ok);
  for (std::size_t i = 0; i < f.profile.size(); ++i) {
    EXPECT_NEAR(e.profile.vertical[i], f.profile.vertical[i], 1e-9 * f.profile.vertical[i]);
    EXPECT_NEAR(e.profile.normal[i], 1.15 * f.profile.normal[i], 1e-9 * f.profile.normal[i]);
    EXPECT_NEAR(e.profile.shear[i], 1.10 * f.profile.shear[i], 1e-9 * std::abs(f.profile.shear[i]));
  }
}

// Hopper only: from half-width b_out at z = 0 to b_top at z = height, surface at the top
// with a surcharge standing for p_vft. Closed form: x measured from the apex.
void check_hopper(SliceShape shape, SliceMode mode, bool steep = true) {
  SliceOptions o;
  o.shape = shape;
  o.mode = mode;
  const double b_out = 0.5, b_top = 2.5, hh = steep ? 8.0 : 2.0 / std::tan(40.0 * 3.14159265358979 / 180);
  o.wall = {{0.0, b_out}, {hh, b_top}};
  o.surface_height = hh;
  o.surcharge = 60e3;
  o.unit_weight = 15.8e3;
  o.k = 0.45;
  o.mu = steep ? 0.3 : 0.5;
  o.phi_i_deg = 35.0;
  const SliceResult r = solve_slice(o);
  ASSERT_TRUE(r.ok) << r.message;

  HopperParams h;
  h.shape = shape == SliceShape::kPlane ? HopperShape::kWedge : HopperShape::kCone;
  h.half_angle = std::atan((b_top - b_out) / hh);
  h.height = b_top / std::tan(h.half_angle);  // apex to the top of the hopper
  h.mu = o.mu;
  h.k = o.k;
  h.phi_i_deg = o.phi_i_deg;
  h.unit_weight = o.unit_weight;
  h.p_vft = o.surcharge;
  ASSERT_EQ(hopper_is_steep(h), steep);
  const double mu_eff = hopper_effective_friction(h);
  const double f = mode == SliceMode::kFilling ? hopper_filling_f(h) : hopper_discharge_f(h);
  const double apex = h.height - hh;  // apex lies this far below the outlet
  for (std::size_t i = 0; i < r.profile.size(); ++i) {
    const double x = apex + r.profile.z[i];
    const double pv = hopper_vertical_stress(h, f, x);
    EXPECT_NEAR(r.profile.vertical[i], pv, kRel * pv) << "x " << x;
    EXPECT_NEAR(r.profile.normal[i], f * pv, kRel * f * pv);
    EXPECT_NEAR(r.profile.shear[i], mu_eff * f * r.profile.vertical[i], 1e-9 * f * pv);
  }
}

TEST(SliceMethod, WedgeMatchesGeneralHopperEquation) {
  check_hopper(SliceShape::kPlane, SliceMode::kFilling);
  check_hopper(SliceShape::kPlane, SliceMode::kDischarge);
}

TEST(SliceMethod, ConeMatchesGeneralHopperEquation) {
  check_hopper(SliceShape::kAxisymmetric, SliceMode::kFilling);
  check_hopper(SliceShape::kAxisymmetric, SliceMode::kDischarge);
}

TEST(SliceMethod, ShallowWedgeUsesTheMobilisedFriction) {
  // beta = 40 deg, K = 0.45, mu = 0.5: tan beta = 0.84 > (1 - K)/(2 mu) = 0.55, shallow;
  // filling and discharge both use mu_heff (EN 6.3.3).
  check_hopper(SliceShape::kPlane, SliceMode::kFilling, false);
  check_hopper(SliceShape::kPlane, SliceMode::kDischarge, false);
  check_hopper(SliceShape::kAxisymmetric, SliceMode::kFilling, false);
}

TEST(SliceMethod, Exercise3VerticalSectionOverHopper) {
  // W = 5, H = 25, wedge hopper h_t = 8 m from W down to B = 1 (docs/benchmark.md).
  SliceOptions o;
  o.wall = {{0.0, 0.5}, {8.0, 2.5}, {25.0, 2.5}};
  o.surface_height = 25.0;
  o.unit_weight = 15.8e3;
  o.k = 0.45;
  o.mu = 0.3;
  const SliceResult r = solve_slice(o);
  ASSERT_TRUE(r.ok) << r.message;
  const WallPressureProfile& p = r.profile;
  ASSERT_EQ(p.size(), static_cast<std::size_t>(o.points) + 1);  // the transition twice

  JanssenParams j;
  j.unit_weight = o.unit_weight;
  j.k = o.k;
  j.mu = o.mu;
  j.hydraulic_radius = 2.5;
  HopperParams h;
  h.half_angle = std::atan(2.0 / 8.0);
  h.height = 2.5 / std::tan(h.half_angle);
  h.mu = o.mu;
  h.k = o.k;
  h.unit_weight = o.unit_weight;
  h.p_vft = janssen_vertical_stress(j, 17.0);  // C_b = 1: continuity
  const double f = hopper_filling_f(h);

  int transitions = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.z[i] >= 8.0) {
      const double sv = janssen_vertical_stress(j, 25.0 - p.z[i]);
      EXPECT_NEAR(p.vertical[i], sv, kRel * sv) << "z " << p.z[i];
    }
    if (p.z[i] <= 8.0) {
      const double pv = hopper_vertical_stress(h, f, 2.0 + p.z[i]);
      EXPECT_NEAR(p.vertical[i], pv, kRel * pv) << "z " << p.z[i];
    }
    if (i > 0 && p.z[i] == 8.0 && p.z[i - 1] == 8.0) {
      ++transitions;
      EXPECT_EQ(p.vertical[i], p.vertical[i - 1]);  // sigma_v continuous: the same state
      EXPECT_NEAR(p.normal[i - 1], o.k * p.vertical[i], 1e-12 * p.normal[i - 1]);
      EXPECT_NEAR(p.normal[i], f * p.vertical[i], 1e-12 * p.normal[i]);  // the switch in ratio
    }
  }
  EXPECT_EQ(transitions, 1);
}

TEST(SliceMethod, SurfaceBelowTheWallTop) {
  SliceOptions o = vertical_silo(SliceShape::kPlane);
  o.wall = {{0.0, 2.5}, {30.0, 2.5}};
  o.surface_height = 20.0;
  o.surcharge = 0.0;
  const SliceResult r = solve_slice(o);
  ASSERT_TRUE(r.ok);
  EXPECT_DOUBLE_EQ(r.profile.z.front(), 20.0);
  EXPECT_EQ(r.profile.vertical.front(), 0.0);
}

TEST(SliceMethod, RejectsInvalidWalls) {
  SliceOptions o = vertical_silo(SliceShape::kPlane);
  o.wall = {{0.0, 2.5}, {10.0, 2.5}, {5.0, 2.5}};
  try {
    solve_slice(o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wall[2].z"), std::string::npos) << e.what();
  }
  o.wall = {{0.0, 0.0}, {25.0, 2.5}};
  EXPECT_THROW(solve_slice(o), InputError);
  o.wall = {{0.0, 2.5}, {25.0, 2.5}};
  o.surface_height = 26.0;
  EXPECT_THROW(solve_slice(o), InputError);
  o.surface_height = 25.0;
  o.wall = {{0.0, 2.5}};
  EXPECT_THROW(solve_slice(o), InputError);
}

}  // namespace
}  // namespace silo
