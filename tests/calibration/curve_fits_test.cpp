// Curve fits on exact synthetic curves (each recovers the value the curve was built from) and
// on noisy ones (errors checked against closed forms of the linear special cases).
#include <gtest/gtest.h>

#include <cmath>

#include "silo/calibration/dilatancy_fit.hpp"
#include "silo/calibration/elastic_fit.hpp"
#include "silo/calibration/k0_fit.hpp"
#include "silo/calibration/wall_friction_fit.hpp"
#include "silo/core/error.hpp"
#include "silo/core/random.hpp"
#include "synthetic_curves.hpp"

namespace silo::calibration {
namespace {

using testing::kDeg;

TEST(DilatancyFit, RecoversPsiFromThePlaneStrainRelation) {
  for (double psi : {0.0, 5.0, 12.0}) {
    testing::SyntheticMaterial m;
    m.psi_deg = psi;
    const auto c = testing::biaxial_curve(m, 100e3);
    const auto fit = fit_dilatancy(c);
    ASSERT_TRUE(fit.info.ok) << fit.info.message;
    EXPECT_NEAR(fit.psi_deg.value, psi, 1e-7);
    // sin psi = -m/(2 - m) (Vermeer & de Borst 1984): check the slope independently.
    const double sp = std::sin(psi * kDeg);
    EXPECT_NEAR(fit.slope.value, -2.0 * sp / (1.0 - sp), 1e-9);
    EXPECT_NEAR(-fit.slope.value / (2.0 - fit.slope.value), sp, 1e-9);
  }
}

// Noise on eps_v: the line eps_v = a + m eps_1 is a linear regression and psi a bijective
// reparametrisation of m, so se(psi) = se(m) / |dm/dpsi| with dm/dpsi = -2 cos psi/(1 - sin psi)^2
// and se(m) the OLS closed form.
TEST(DilatancyFit, NoisyErrorsMatchTheLineRegression) {
  testing::SyntheticMaterial m;
  auto c = testing::biaxial_curve(m, 100e3);
  Random g(3);
  auto noise = [&g] { return g.normal(0.0, 2e-5); };
  for (double& v : c.volumetric_strain) v += noise();
  const auto fit = fit_dilatancy(c);
  std::vector<double> x, y;
  for (std::size_t i = 0; i < c.axial_strain.size(); ++i)
    if (c.axial_strain[i] >= fit.window_min && c.axial_strain[i] <= fit.window_max)
      x.push_back(c.axial_strain[i]), y.push_back(c.volumetric_strain[i]);
  const double n = static_cast<double>(x.size());
  double xm = 0, ym = 0;
  for (std::size_t i = 0; i < x.size(); ++i) xm += x[i] / n, ym += y[i] / n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sxx += (x[i] - xm) * (x[i] - xm), sxy += (x[i] - xm) * (y[i] - ym);
  const double b = sxy / sxx, a = ym - b * xm;
  double rss = 0;
  for (std::size_t i = 0; i < x.size(); ++i) rss += std::pow(y[i] - a - b * x[i], 2);
  const double se_m = std::sqrt(rss / (n - 2) / sxx);
  EXPECT_NEAR(fit.slope.value, b, 1e-9);
  const double psi = fit.psi_deg.value * kDeg, sp = std::sin(psi);
  const double dm = 2.0 * std::cos(psi) / ((1 - sp) * (1 - sp));
  EXPECT_NEAR(fit.psi_deg.se * kDeg, se_m / dm, 1e-6 * se_m / dm);
  EXPECT_NEAR(fit.slope.se, se_m, 1e-6 * se_m);
  EXPECT_LT(std::abs(fit.psi_deg.value - m.psi_deg), 4.0 * fit.psi_deg.se);  // t, ~47 dof
}

TEST(DilatancyFit, ExplicitWindowAndErrors) {
  testing::SyntheticMaterial m;
  const auto c = testing::biaxial_curve(m, 100e3);
  DilatancyFitOptions o;
  o.axial_strain_min = 1.0;  // beyond the curve
  o.axial_strain_max = 2.0;
  EXPECT_THROW(fit_dilatancy(c, o), InputError);
  BiaxialCurve bad = c;
  bad.volumetric_strain.pop_back();
  EXPECT_THROW(fit_dilatancy(bad), InputError);
}

TEST(InitialStiffnessFit, RecoversYoungsModulusAndPoissonRatio) {
  for (double nu : {0.2, 0.3, 0.4}) {
    testing::SyntheticMaterial m;
    m.poisson = nu;
    const double s3 = 150e3;
    const auto fit = fit_initial_stiffness(testing::biaxial_curve(m, s3));
    ASSERT_TRUE(fit.deviator_info.ok) << fit.deviator_info.message;
    ASSERT_TRUE(fit.volumetric_info.ok) << fit.volumetric_info.message;
    const double e = testing::janbu_e(m, s3);
    EXPECT_NEAR(fit.poisson.value, nu, 1e-9);
    EXPECT_NEAR(fit.youngs_modulus.value / e, 1.0, 1e-8);
    EXPECT_NEAR(fit.plane_strain_modulus.value / (e / (1 - nu * nu)), 1.0, 1e-8);
  }
}

// A servo that lets the lateral stress rise: the curve's initial slopes are those of a
// plane-strain Hooke solid (E, nu) loaded with d sigma_xx = s3 d eps_1 (elastic_fit.cpp), the
// deviator sigma_1 - sigma_xx a Kondner hyperbola with that initial slope and eps_v linear, and q
// is recorded as the lab records it, the stress ratio at the nominal sigma3.
BiaxialCurve hooke_curve_with_rising_lateral_stress(double e, double nu, double s3, double lateral_slope) {
  const double a = (1 - nu * nu) / e, b = nu * (1 + nu) / e;
  const double s1 = (1 + b * lateral_slope) / a;    // from d eps_1 = a d sigma_1 - b d sigma_3
  const double r = 1 + a * lateral_slope - b * s1;  // d eps_3 = a d sigma_3 - b d sigma_1
  const double ed = s1 - lateral_slope, q_ult = 2.0 * s3;
  BiaxialCurve c;
  c.sigma3 = s3;
  // d reaches 3/4 of its asymptote; denser at the start, where q (a ratio over the rising
  // sigma_xx) peaks early in the rigid box.
  const double eps_end = 3.0 * q_ult / ed;
  for (int i = 0; i <= 200; ++i) {
    const double eps = eps_end * (i / 200.0) * (i / 200.0);
    const double d = ed * eps / (1 + ed * eps / q_ult);
    const double sxx = s3 + lateral_slope * eps;
    c.axial_strain.push_back(eps);
    c.lateral_stress.push_back(sxx);
    c.deviator.push_back(s3 * d / sxx);
    c.volumetric_strain.push_back(r * eps);
  }
  return c;
}

TEST(InitialStiffnessFit, UsesTheMeasuredLateralStressIncrement) {
  const double e = 60e6, s3 = 100e3;
  for (double nu : {0.1, 0.25, 0.4}) {
    // A rigid box (eps_3 = 0: d sigma_xx/d eps_1 = nu/(1 - nu) s1, s1 = A/(A^2 - B^2)), a servo
    // letting a third of that through, and one that over-relaxes (sigma_xx falling).
    const double a = (1 - nu * nu) / e, b = nu * (1 + nu) / e;
    const double rigid = b / (a * a - b * b);
    for (double slope : {rigid, rigid / 3, -0.2 * rigid}) {
      const auto c = hooke_curve_with_rising_lateral_stress(e, nu, s3, slope);
      const auto fit = fit_initial_stiffness(c);
      ASSERT_TRUE(fit.lateral_info.ok) << fit.lateral_info.message;
      EXPECT_NEAR(fit.lateral_slope.value / slope, 1.0, 1e-8) << "nu " << nu;
      EXPECT_NEAR(fit.poisson.value, nu, 1e-8) << "lateral slope " << slope;
      EXPECT_NEAR(fit.youngs_modulus.value / e, 1.0, 1e-7) << "lateral slope " << slope;
      EXPECT_NEAR(fit.plane_strain_modulus.value * a, 1.0, 1e-7);
    }
    // The rigid box read as if sigma_3 were held: eps_v = eps_1, so nu = 0 (the old lab's bias).
    auto held = hooke_curve_with_rising_lateral_stress(e, nu, s3, rigid);
    held.lateral_stress.clear();
    EXPECT_NEAR(fit_initial_stiffness(held).poisson.value, 0.0, 1e-8);
  }
  auto bad = hooke_curve_with_rising_lateral_stress(e, 0.3, s3, 1e6);
  bad.lateral_stress.pop_back();
  EXPECT_THROW(fit_initial_stiffness(bad), InputError);
}

TEST(InitialStiffnessFit, RejectsANonElasticInitialSlope) {
  testing::SyntheticMaterial m;
  auto c = testing::biaxial_curve(m, 100e3);
  for (double& v : c.volumetric_strain) v = -v;  // dilating from the start: nu > 0.5
  EXPECT_THROW(fit_initial_stiffness(c), InputError);
}

TEST(JanbuFit, RecoversNumberAndExponentExactly) {
  testing::SyntheticMaterial m;
  std::vector<double> s3 = {25e3, 50e3, 100e3, 200e3, 400e3}, e;
  for (double s : s3) e.push_back(testing::janbu_e(m, s));
  const auto fit = fit_janbu(s3, e, m.p_atm);
  ASSERT_TRUE(fit.info.ok) << fit.info.message;
  EXPECT_NEAR(fit.modulus_number.value, 960.0, 1e-7);
  EXPECT_NEAR(fit.exponent.value, 0.57, 1e-10);
  EXPECT_THROW(fit_janbu({1e5, 2e5}, {1e8, 1.5e8}, 1e5), InputError);
  EXPECT_THROW(fit_janbu({1e5, 2e5, -1}, {1e8, 1.5e8, 2e8}, 1e5), InputError);
}

// Equal relative errors as weights change nothing but the scale of the weights, which the
// residual-variance scaling cancels: same estimate, same standard errors.
TEST(JanbuFit, EqualRelativeWeightsGiveTheUnweightedFit) {
  testing::SyntheticMaterial m;
  Random g(13);
  auto noise = [&g] { return g.normal(0.0, 0.05); };
  std::vector<double> s3 = {25e3, 50e3, 100e3, 200e3, 400e3}, e, se;
  for (double s : s3) e.push_back(testing::janbu_e(m, s) * std::exp(noise())), se.push_back(0.05 * e.back());
  const auto plain = fit_janbu(s3, e, m.p_atm);
  const auto weighted = fit_janbu(s3, e, m.p_atm, se);
  EXPECT_NEAR(weighted.exponent.value, plain.exponent.value, 1e-10);
  EXPECT_NEAR(weighted.exponent.se, plain.exponent.se, 1e-9);
  EXPECT_NEAR(weighted.modulus_number.value, plain.modulus_number.value, 1e-6);
  EXPECT_THROW(fit_janbu(s3, e, m.p_atm, {1.0}), InputError);
}

// Multiplicative noise E_i (1 + eps_i) is additive in log space: the exponent is the OLS slope
// of ln E on ln(s3/p_a), se(n) = s_res / sqrt(Sxx) exactly.
TEST(JanbuFit, NoisyErrorsMatchTheLogSpaceRegression) {
  testing::SyntheticMaterial m;
  Random g(11);
  auto noise = [&g] { return g.normal(0.0, 0.05); };
  std::vector<double> s3 = {25e3, 50e3, 75e3, 100e3, 150e3, 200e3, 300e3, 400e3}, e, x, y;
  for (double s : s3) {
    e.push_back(testing::janbu_e(m, s) * std::exp(noise()));
    x.push_back(std::log(s / m.p_atm));
    y.push_back(std::log(e.back() / m.p_atm));
  }
  const auto fit = fit_janbu(s3, e, m.p_atm);
  const double n = static_cast<double>(x.size());
  double xm = 0, ym = 0;
  for (std::size_t i = 0; i < x.size(); ++i) xm += x[i] / n, ym += y[i] / n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sxx += (x[i] - xm) * (x[i] - xm), sxy += (x[i] - xm) * (y[i] - ym);
  const double b = sxy / sxx, a = ym - b * xm;
  double rss = 0;
  for (std::size_t i = 0; i < x.size(); ++i) rss += std::pow(y[i] - a - b * x[i], 2);
  EXPECT_NEAR(fit.exponent.value, b, 1e-9);
  EXPECT_NEAR(fit.exponent.se, std::sqrt(rss / (n - 2) / sxx), 1e-9);
  EXPECT_NEAR(fit.modulus_number.value, std::exp(a), 1e-6 * std::exp(a));
  // The truth lies within 4 standard errors (a 1-in-10^3 event otherwise, t with 6 dof).
  EXPECT_LT(std::abs(fit.exponent.value - 0.57), 4.0 * fit.exponent.se);
}

OedometerCurve oedometer(double k0, double alpha, double sv_max, bool with_strain) {
  OedometerCurve c;
  const double m_mod = 20e6;
  for (int i = 0; i <= 40; ++i) {
    const double sv = sv_max * i / 40.0;
    c.sigma_v.push_back(sv);
    c.sigma_h.push_back(k0 * sv);
    if (with_strain) c.axial_strain.push_back(sv / m_mod);
  }
  for (int i = 1; i <= 20; ++i) {
    const double sv = sv_max * (1.0 - 0.045 * i);
    c.sigma_v.push_back(sv);
    c.sigma_h.push_back(k0 * sv * std::pow(sv_max / sv, alpha));  // Mayne & Kulhawy (1982)
    if (with_strain) c.axial_strain.push_back(c.axial_strain.back());
  }
  return c;
}

TEST(K0Fit, RecoversLoadingK0AndTheUnloadingExponent) {
  const auto fit = fit_k0(oedometer(0.45, 0.55, 400e3, true));
  ASSERT_TRUE(fit.loading_info.ok);
  ASSERT_TRUE(fit.has_unloading);
  EXPECT_NEAR(fit.k0_loading.value, 0.45, 1e-12);
  EXPECT_NEAR(fit.mayne_kulhawy_alpha.value, 0.55, 1e-9);
  EXPECT_NEAR(fit.constrained_modulus.value, 20e6, 1e-3);
  EXPECT_NEAR(fit.k0_unloaded_end, 0.45 * std::pow(1.0 / 0.1, 0.55), 1e-9);
  // Unloading with alpha > 0 relaxes sigma_h more slowly than sigma_v: slope below K0.
  EXPECT_LT(fit.unloading_slope.value, 0.45);
}

TEST(K0Fit, ElasticUnloadingSlopeIsNuOverOneMinusNu) {
  // Linear-elastic 1D compression: K0 = nu/(1-nu) on loading and unloading (docs/models.md).
  const double nu = 0.3, k = nu / (1 - nu);
  OedometerCurve c;
  for (int i = 0; i <= 20; ++i) c.sigma_v.push_back(300e3 * i / 20), c.sigma_h.push_back(k * c.sigma_v.back());
  for (int i = 1; i <= 10; ++i) c.sigma_v.push_back(300e3 * (1 - 0.08 * i)), c.sigma_h.push_back(k * c.sigma_v.back());
  const auto fit = fit_k0(c);
  EXPECT_NEAR(fit.k0_loading.value, k, 1e-12);
  EXPECT_NEAR(fit.unloading_slope.value, k, 1e-9);
  EXPECT_NEAR(fit.mayne_kulhawy_alpha.value, 0.0, 1e-9);
  OedometerCurve too_short;
  too_short.sigma_v = {1.0, 2.0};
  too_short.sigma_h = {0.5, 1.0};
  EXPECT_THROW(fit_k0(too_short), InputError);
}

WallShearCurve wall_curve(double sn, double mu_peak, double mu_steady) {
  WallShearCurve c;
  c.normal_stress = sn;
  for (int i = 0; i <= 100; ++i) {
    const double d = 0.001 * i;  // m
    c.displacement.push_back(d);
    // Rise to the peak at 10 mm, then decay to the steady value (gone by 40 mm).
    const double tau =
        d <= 0.01 ? mu_peak * sn * d / 0.01 : sn * (mu_steady + (mu_peak - mu_steady) * std::exp(-(d - 0.01) / 0.002));
    c.shear_stress.push_back(tau);
  }
  return c;
}

TEST(WallFrictionFit, RecoversPeakAndSteadyWallFriction) {
  const double peak = std::tan(22 * kDeg), steady = std::tan(18 * kDeg);
  std::vector<WallShearCurve> curves;
  for (double sn : {25e3, 50e3, 100e3}) curves.push_back(wall_curve(sn, peak, steady));
  const auto fit = fit_wall_friction(curves);
  ASSERT_TRUE(fit.peak.info.ok && fit.steady.info.ok);
  EXPECT_NEAR(fit.peak.phi_wall_deg.value, 22.0, 1e-9);
  // Steady window: the last 30 mm; exp(-20/2) leaves 5e-5 of the excess at its start, so the mean
  // excess is below (mu_p - mu_s) * 2/30 * (e^-10) ~ 3e-7 in mu: 1e-4 deg is a safe bound.
  EXPECT_NEAR(fit.steady.phi_wall_deg.value, 18.0, 1e-4);
  WallFrictionFitOptions o;
  o.fit_adhesion = true;
  const auto with_a = fit_wall_friction(curves, o);
  EXPECT_NEAR(with_a.peak.adhesion.value, 0.0, 1e-6);
}

// Through-origin regression tau = mu sigma_n: se(mu) = s_res / sqrt(sum sigma_n^2) and
// se(phi_w) = se(mu) cos^2(phi_w) (d atan(mu)/d mu = 1/(1 + mu^2)).
TEST(WallFrictionFit, NoisyErrorsMatchTheClosedForm) {
  Random g(5);
  auto noise = [&g] { return g.normal(0.0, 1e3); };
  std::vector<double> sn = {20e3, 40e3, 60e3, 80e3, 100e3, 120e3}, tau;
  const double mu = std::tan(18 * kDeg);
  for (double s : sn) tau.push_back(mu * s + noise());
  const auto fit = fit_wall_friction_line(sn, tau, false);
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < sn.size(); ++i) sxx += sn[i] * sn[i], sxy += sn[i] * tau[i];
  const double b = sxy / sxx;
  double rss = 0;
  for (std::size_t i = 0; i < sn.size(); ++i) rss += std::pow(tau[i] - b * sn[i], 2);
  const double se_b = std::sqrt(rss / static_cast<double>(sn.size() - 1) / sxx);
  EXPECT_NEAR(std::tan(fit.phi_wall_deg.value * kDeg), b, 1e-10);
  const double c2 = std::pow(std::cos(fit.phi_wall_deg.value * kDeg), 2);
  EXPECT_NEAR(fit.phi_wall_deg.se * kDeg, se_b * c2, 1e-6 * se_b * c2);
  EXPECT_LT(std::abs(fit.phi_wall_deg.value - 18.0), 4.0 * fit.phi_wall_deg.se);
  EXPECT_THROW(fit_wall_friction_line({-1.0}, {1.0}, false), InputError);
}

}  // namespace
}  // namespace silo::calibration
