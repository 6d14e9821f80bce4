// Hopper pressures: classification, F values, the exponent n and the closed form.
#include "silo/core/hopper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "silo/core/error.hpp"

namespace silo {
namespace {

constexpr double kPi = 3.14159265358979323846;
double rad(double deg) { return deg * kPi / 180.0; }

HopperParams exercise3() {
  HopperParams h;  // exercise 3: W = 5 down to B = 1 over 8 m, beta = atan(2/8)
  h.shape = HopperShape::kWedge;
  h.half_angle = std::atan(2.0 / 8.0);
  h.height = 2.5 / std::tan(h.half_angle);  // apex to transition (apex 2 m below the outlet)
  h.mu = 0.325;
  h.k = 0.5;
  h.phi_i_deg = 35.0;
  h.unit_weight = 15.8e3;
  h.p_vft = 60e3;
  return h;
}

TEST(Hopper, DlubalExampleIsShallow) {
  // Dlubal 001450: tan 39.8 deg = 0.83 > (1 - 0.450)/(2 0.458) = 0.60, shallow (EN eq. 6.1).
  HopperParams h;
  h.shape = HopperShape::kCone;
  h.half_angle = rad(39.8);
  h.k = 0.450;
  h.mu = 0.458;
  EXPECT_NEAR(std::tan(h.half_angle), 0.83, 0.005);
  EXPECT_NEAR((1 - h.k) / (2 * h.mu), 0.60, 0.005);
  EXPECT_FALSE(hopper_is_steep(h));
  // Shallow: mobilised friction (1 - K)/(2 tan beta), and discharge F = filling F (EN 6.3.3).
  EXPECT_DOUBLE_EQ(hopper_effective_friction(h), (1 - h.k) / (2 * std::tan(h.half_angle)));
  EXPECT_DOUBLE_EQ(hopper_discharge_f(h), hopper_filling_f(h));
  // Just steeper than the boundary tan beta = 0.60 is steep.
  h.half_angle = std::atan(0.995 * (1 - h.k) / (2 * h.mu));
  EXPECT_TRUE(hopper_is_steep(h));
  EXPECT_DOUBLE_EQ(hopper_effective_friction(h), h.mu);
}

TEST(Hopper, FillingExponentIsEnFormForBothShapes) {
  // With F = 1 - b/(1 + tan beta/mu) (eq. 6.7), S (F (1 + mu cot beta) - 1) reduces to
  // EN's S (1 - b) mu cot beta (eq. 6.8) for any S: an algebraic identity.
  for (HopperShape shape : {HopperShape::kWedge, HopperShape::kCone}) {
    HopperParams h = exercise3();
    h.shape = shape;
    const double s = shape == HopperShape::kCone ? 2.0 : 1.0;
    const double f = hopper_filling_f(h);
    EXPECT_NEAR(f, 1 - h.b / (1 + std::tan(h.half_angle) / h.mu), 1e-15);
    EXPECT_NEAR(hopper_exponent(h, f), s * (1 - h.b) * h.mu / std::tan(h.half_angle), 1e-12);
  }
}

TEST(Hopper, ConeDischargeExponentIsEnForm) {
  HopperParams h = exercise3();
  h.shape = HopperShape::kCone;
  const double f = hopper_discharge_f(h);
  const double cot = 1 / std::tan(h.half_angle);
  EXPECT_NEAR(hopper_exponent(h, f), 2 * (f * h.mu * cot + f) - 2, 1e-12);
  // The wedge uses -S = -1, not EN's printed -2 (header comment).
  h.shape = HopperShape::kWedge;
  EXPECT_NEAR(hopper_exponent(h, f), (f * h.mu * cot + f) - 1, 1e-12);
}

// Passive (discharge) stress state at a hopper wall, built from a Mohr circle of radius
// s sin phi_i and a wall traction with tau/sigma_n = mu (friction upward on the solid).
// Returns sigma_n / sigma_v at the wall: what EN's F_e stands for.
double mohr_passive_ratio(double beta, double mu, double phi_i) {
  const double nx = -std::cos(beta), ny = std::sin(beta);  // right wall, normal into the solid
  const double tx = std::sin(beta), ty = std::cos(beta);   // up the wall
  const double r = std::sin(phi_i);
  auto traction = [&](double th, double* sn, double* syy) {
    const double sxx = 1 + r * std::cos(2 * th), syy_ = 1 - r * std::cos(2 * th), sxy = r * std::sin(2 * th);
    const double ax = sxx * nx + sxy * ny, ay = sxy * nx + syy_ * ny;
    *sn = ax * nx + ay * ny;
    *syy = syy_;
    return ax * tx + ay * ty - mu * *sn;  // zero when the friction is fully mobilised
  };
  double best_sn = -1, best_ratio = 0;
  const int steps = 3600;
  for (int i = 0; i < steps; ++i) {
    double a = kPi * i / steps, b = kPi * (i + 1) / steps, sn, syy;
    double fa = traction(a, &sn, &syy), fb = traction(b, &sn, &syy);
    if (fa * fb > 0) continue;
    for (int it = 0; it < 200; ++it) {
      const double m = 0.5 * (a + b);
      const double fm = traction(m, &sn, &syy);
      if (fa * fm <= 0) {
        b = m;
      } else {
        a = m;
        fa = fm;
      }
    }
    traction(0.5 * (a + b), &sn, &syy);
    if (sn > best_sn) {  // the passive root: sigma_n on the major side of the circle
      best_sn = sn;
      best_ratio = sn / syy;
    }
  }
  return best_ratio;
}

TEST(Hopper, DischargeFMatchesThePassiveMohrCircle) {
  // cos(2 beta + eps), not cos(beta + eps) (docs/models.md "Hoppers").
  int cases = 0;
  for (double beta_deg : {10.0, 14.04, 20.0, 25.0}) {
    for (double mu : {0.2, 0.325, 0.5}) {
      HopperParams h = exercise3();
      h.half_angle = rad(beta_deg);
      h.mu = mu;
      h.k = 0.4;
      h.phi_i_deg = 35.0;
      if (!hopper_is_steep(h)) continue;
      const double fe = hopper_discharge_f(h);
      const double mohr = mohr_passive_ratio(h.half_angle, mu, rad(h.phi_i_deg));
      EXPECT_NEAR(fe, mohr, 1e-9 * mohr) << beta_deg << " " << mu;
      const double pw = std::atan(mu), pi = rad(h.phi_i_deg);
      const double eps = pw + std::asin(std::sin(pw) / std::sin(pi));
      const double beta_plus_eps =
          (1 + std::sin(pi) * std::cos(eps)) / (1 - std::sin(pi) * std::cos(h.half_angle + eps));
      EXPECT_GT(std::abs(beta_plus_eps - mohr), 1e-3);  // the other printed form is wrong
      ++cases;
    }
  }
  EXPECT_EQ(cases, 12);
}

TEST(Hopper, DischargeRejectsWallRougherThanSolid) {
  HopperParams h = exercise3();
  h.k = 0.2;  // keep it steep with a rough wall
  h.half_angle = rad(5.0);
  h.mu = std::tan(rad(36.0));
  h.phi_i_deg = 35.0;
  ASSERT_TRUE(hopper_is_steep(h));
  EXPECT_THROW(hopper_discharge_f(h), InputError);
}

TEST(Hopper, FrictionlessFluidIsHydrostatic) {
  for (HopperShape shape : {HopperShape::kWedge, HopperShape::kCone}) {
    HopperParams h = exercise3();
    h.shape = shape;
    h.mu = 0.0;
    EXPECT_DOUBLE_EQ(hopper_filling_f(h), 1.0);
    EXPECT_DOUBLE_EQ(hopper_exponent(h, 1.0), 0.0);
    for (double x : {0.01 * h.height, 0.3 * h.height, h.height}) {
      const double expect = h.unit_weight * (h.height - x) + h.p_vft;
      EXPECT_NEAR(hopper_vertical_stress(h, 1.0, x), expect, 1e-12 * expect);
    }
  }
}

TEST(Hopper, ClosedFormSolvesTheSliceOde) {
  // x p' = -gamma x + n p and p(h) = p_vft, checked by a central difference (error ~ dx^2).
  for (HopperShape shape : {HopperShape::kWedge, HopperShape::kCone}) {
    HopperParams h = exercise3();
    h.shape = shape;
    for (double f : {hopper_filling_f(h), hopper_discharge_f(h)}) {
      const double n = hopper_exponent(h, f);
      EXPECT_NEAR(hopper_vertical_stress(h, f, h.height), h.p_vft, 1e-9 * h.p_vft);
      for (double xi : {0.2, 0.5, 0.9}) {
        const double x = xi * h.height, dx = 1e-4 * h.height;
        const double dp = (hopper_vertical_stress(h, f, x + dx) - hopper_vertical_stress(h, f, x - dx)) / (2 * dx);
        const double lhs = x * dp, rhs = -h.unit_weight * x + n * hopper_vertical_stress(h, f, x);
        EXPECT_NEAR(lhs, rhs, 1e-6 * (std::abs(rhs) + h.unit_weight * x));
      }
    }
  }
}

TEST(Hopper, ExponentOneIsContinuous) {
  HopperParams h = exercise3();
  const double cot = 1 / std::tan(h.half_angle);
  const double f1 = 2.0 / (1 + h.mu * cot);  // wedge: n = F (1 + mu cot beta) - 1 = 1
  ASSERT_NEAR(hopper_exponent(h, f1), 1.0, 1e-15);
  for (double xi : {0.1, 0.5, 0.99}) {
    const double x = xi * h.height;
    const double limit = -h.unit_weight * x * std::log(xi) + h.p_vft * xi;
    const double at_one = hopper_vertical_stress(h, f1, x);
    ASSERT_TRUE(std::isfinite(at_one));
    EXPECT_NEAR(at_one, limit, 1e-12 * limit);
    // n = 1 +- 1e-8: the solution moves by O(1e-8) relative, no 0/0 blow-up.
    for (double d : {-1e-8, 1e-8}) {
      const double f = (2.0 + d) / (1 + h.mu * cot);
      EXPECT_NEAR(hopper_vertical_stress(h, f, x), limit, 1e-7 * limit);
    }
  }
}

TEST(Hopper, RejectsBadInput) {
  HopperParams h = exercise3();
  EXPECT_THROW(hopper_vertical_stress(h, 1.0, 0.0), InputError);
  EXPECT_THROW(hopper_vertical_stress(h, 1.0, 2 * h.height), InputError);
  h.half_angle = -0.1;
  EXPECT_THROW(hopper_is_steep(h), InputError);
}

}  // namespace
}  // namespace silo

namespace silo {
namespace {

TEST(WaltersSwitch, IsRankinePassiveOnASmoothWall) {
  const double s = std::sin(30.0 * 3.14159265358979323846 / 180.0);
  EXPECT_NEAR(walters_switch_ratio(30.0, 0.0), (1 + s) / (1 - s), 1e-12);  // = 3
}

TEST(WaltersSwitch, EqualsTheHopperDischargeFAtAVerticalWall) {
  HopperParams h;
  h.half_angle = 1e-9;
  h.phi_i_deg = 35.0;
  h.mu = std::tan(18.0 * 3.14159265358979323846 / 180.0);
  h.k = 0.45;
  EXPECT_NEAR(walters_switch_ratio(35.0, h.mu), hopper_discharge_f(h), 1e-7);
  // The switch ratio exceeds the filling K by far: the reason for the transition peak.
  EXPECT_GT(walters_switch_ratio(35.0, h.mu), 2.0);
  EXPECT_THROW(walters_switch_ratio(20.0, std::tan(25.0 * 3.14159265358979323846 / 180.0)), InputError);
}

}  // namespace
}  // namespace silo
