// Contact kernels and parameter conversions against their closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "silo/dem/hertz_mindlin.hpp"
#include "silo/dem/linear_spring_dashpot.hpp"
#include "silo/dem/pair_properties.hpp"
#include "silo/dem/rolling_resistance.hpp"
#include "silo/dem/tangential_spring.hpp"

namespace silo::dem {
namespace {

TEST(PairProperties, RestitutionDampingRoundTrip) {
  // Damping ratios tabulated to 3 significant digits (zeta = -ln e / sqrt(pi^2 + ln^2 e)).
  EXPECT_NEAR(damping_ratio_from_restitution(0.3), 0.358, 5e-4);
  EXPECT_NEAR(damping_ratio_from_restitution(0.5), 0.215, 5e-4);
  EXPECT_NEAR(damping_ratio_from_restitution(0.9), 0.034, 5e-4);
  for (double e : {0.1, 0.3, 0.6, 0.95}) {
    const double c = damping_from_restitution(e, 0.05, 1e6);
    EXPECT_NEAR(restitution_from_damping(c, 0.05, 1e6), e, 1e-12);
  }
}

TEST(PairProperties, Table2DampingImpliesLowerRestitution) {
  // Table 2: C_n = 150 with m_eff = m/2 (d = 0.01 m, rho = 1190) gives e ~ 0.31.
  const double m = 1190.0 * std::numbers::pi * 0.01 * 0.01 / 4.0;
  EXPECT_NEAR(restitution_from_damping(150.0, m / 2.0, 1e6), 0.31, 0.01);
}

TEST(LinearSpringDashpot, ForceIsSpringPlusDashpotCutAtZero) {
  PairProperties p;
  p.kn = 1e6;
  p.cn = 100.0;
  ContactGeometry g;
  g.overlap = 1e-4;
  g.vn = 0.5;
  EXPECT_DOUBLE_EQ(linear_normal_force(g, p), 1e6 * 1e-4 + 100.0 * 0.5);
  g.vn = -5.0;  // separating fast: the dashpot would pull, the cut keeps it at 0
  EXPECT_DOUBLE_EQ(linear_normal_force(g, p), 0.0);
}

TEST(TangentialSpring, StickThenCoulombCap) {
  ContactGeometry g;
  g.vt = 1e-3;
  g.dt = 1e-3;
  double xi = 0.0;
  // Stick: F = -k xi.
  double ft = tangential_force(g, 1e5, 0.0, 0.5, 100.0, xi);
  EXPECT_DOUBLE_EQ(xi, 1e-6);
  EXPECT_DOUBLE_EQ(ft, -0.1);
  // Slide: capped at mu F_n, and the spring carries exactly the cap.
  g.vt = 10.0;
  ft = tangential_force(g, 1e5, 0.0, 0.5, 100.0, xi);
  EXPECT_DOUBLE_EQ(ft, -50.0);
  EXPECT_DOUBLE_EQ(-1e5 * xi, -50.0);
}

TEST(HertzMindlin, ForceOverlapClosedForm) {
  // F_n = 4/3 E* sqrt(R*) delta^1.5 (Johnson 1985, eq. 4.22); S_t = 8 G* sqrt(R* delta).
  PairProperties p;
  p.e_star = 1e8;
  p.g_star = 4e7;
  p.hertz_beta = 0.0;
  ContactGeometry g;
  g.r_eff = 0.025;
  g.m_eff = 1.0;
  for (double delta : {1e-6, 1e-5, 1e-4, 1e-3}) {
    g.overlap = delta;
    const HertzStiffness h = hertz_mindlin_normal(g, p);
    const double expected = 4.0 / 3.0 * p.e_star * std::sqrt(g.r_eff) * std::pow(delta, 1.5);
    EXPECT_NEAR(h.fn, expected, 1e-12 * expected);
    EXPECT_NEAR(h.kt, 8.0 * p.g_star * std::sqrt(g.r_eff * delta), 1e-9 * h.kt);
  }
}

TEST(RollingResistance, ElasticThenCapped) {
  PairProperties p;
  p.mu_roll = 0.1;
  p.roll_k_factor = 2.25;
  double m = 0.0;
  const double kn = 1e6, r = 0.005, fn = 10.0;
  const double kr = 2.25 * kn * 0.01 * r * r;
  double t = rolling_torque(1.0, fn, kn, r, 1e-6, 1e-6, p, m);
  EXPECT_NEAR(t, -kr * 1e-6, 1e-15);
  // Large rotation: capped at mu_r R_r F_n.
  t = rolling_torque(1e6, fn, kn, r, 1e-6, 1.0, p, m);
  EXPECT_NEAR(t, -0.1 * r * fn, 1e-12);
}

}  // namespace
}  // namespace silo::dem
