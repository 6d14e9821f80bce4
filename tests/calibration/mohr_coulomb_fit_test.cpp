// Mohr-Coulomb envelope fit: exact Mohr circles, the principal-stress-ratio closed form, and
// noisy failure states whose errors are checked against the ordinary-least-squares closed form
// and for coverage.
#include "silo/calibration/mohr_coulomb_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "silo/core/error.hpp"
#include "silo/core/random.hpp"
#include "synthetic_curves.hpp"

namespace silo::calibration {
namespace {

using testing::failure_deviator;
using testing::kDeg;

std::vector<StressState> exact_states(double phi_deg, double c, const std::vector<double>& s3s) {
  std::vector<StressState> v;
  for (double s3 : s3s) v.push_back({s3 + failure_deviator(s3, phi_deg, c), s3});
  return v;
}

// Solver tolerances are 1e-15 on the cost; 1e-9 deg and 1e-6 Pa are far above what they leave.
TEST(MohrCoulombFit, RecoversFrictionAndCohesionFromExactCircles) {
  for (double phi : {20.0, 35.0, 45.0})
    for (double c : {0.0, 10e3}) {
      const auto fit = fit_mohr_coulomb(exact_states(phi, c, {50e3, 100e3, 200e3, 400e3}));
      ASSERT_TRUE(fit.info.ok) << fit.info.message;
      EXPECT_NEAR(fit.phi_deg.value, phi, 1e-9);
      EXPECT_NEAR(fit.cohesion.value, c, 1e-6);
      EXPECT_LT(fit.phi_deg.se, 1e-9);  // exact data: no residual variance
    }
}

TEST(MohrCoulombFit, CohesionlessFitReproducesTheStressRatio) {
  // sigma1/sigma3 = (1 + sin phi)/(1 - sin phi) at failure of a cohesionless MC solid.
  const double phi = 35.0;
  const double ratio = mohr_coulomb_stress_ratio(phi);
  EXPECT_NEAR(ratio, (1 + std::sin(35 * kDeg)) / (1 - std::sin(35 * kDeg)), 1e-15);
  std::vector<StressState> states;
  for (double s3 : {30e3, 60e3, 120e3}) states.push_back({ratio * s3, s3});
  MohrCoulombFitOptions o;
  o.fit_cohesion = false;
  const auto fit = fit_mohr_coulomb(states, o);
  ASSERT_TRUE(fit.info.ok);
  EXPECT_NEAR(fit.phi_deg.value, phi, 1e-9);
  EXPECT_EQ(fit.cohesion.value, 0.0);
  EXPECT_NEAR(mohr_coulomb_stress_ratio(fit.phi_deg.value), ratio, 1e-9);
}

// With noise on t, t = a + b s is a linear regression; (phi, c) is a bijective
// reparametrisation (b = sin phi, a = c cos phi), so the delta-method errors of the Ceres fit
// must equal the OLS closed form se(b) = s_res / sqrt(Sxx), se(phi) = se(b) / cos(phi).
TEST(MohrCoulombFit, StandardErrorsMatchTheLinearRegressionClosedForm) {
  Random g(7);
  auto noise = [&g] { return g.normal(0.0, 2e3); };
  auto states = exact_states(32.0, 5e3, {40e3, 80e3, 120e3, 160e3, 200e3, 300e3, 400e3, 500e3});
  std::vector<double> s, t;
  for (auto& st : states) {
    const double dt = noise();
    st.sigma1 += 2.0 * dt;  // t = (sigma1 - sigma3)/2 moves by dt; s moves by dt too
    s.push_back(0.5 * (st.sigma1 + st.sigma3));
    t.push_back(0.5 * (st.sigma1 - st.sigma3));
  }
  const auto fit = fit_mohr_coulomb(states);
  ASSERT_TRUE(fit.info.ok);
  const double n = static_cast<double>(s.size());
  double sm = 0, tm = 0;
  for (std::size_t i = 0; i < s.size(); ++i) sm += s[i] / n, tm += t[i] / n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < s.size(); ++i) sxx += (s[i] - sm) * (s[i] - sm), sxy += (s[i] - sm) * (t[i] - tm);
  const double b = sxy / sxx, a = tm - b * sm;
  double rss = 0;
  for (std::size_t i = 0; i < s.size(); ++i) rss += std::pow(t[i] - a - b * s[i], 2);
  const double se_b = std::sqrt(rss / (n - 2) / sxx);
  const double phi = std::asin(b);
  EXPECT_NEAR(fit.phi_deg.value * kDeg, phi, 1e-9);
  EXPECT_NEAR(fit.cohesion.value, a / std::cos(phi), 1e-4);
  EXPECT_NEAR(fit.phi_deg.se * kDeg, se_b / std::cos(phi), 1e-6 * se_b / std::cos(phi));
}

// 95% t-intervals (8 points, 6 degrees of freedom: t_0.975,6 = 2.447, standard tables) must
// cover the true phi in 95% of 400 replicates; the binomial standard error of the rate is
// sqrt(0.95 * 0.05 / 400) = 0.011, so 4 of them bound the rate to [0.906, 0.994].
TEST(MohrCoulombFit, StandardErrorsCoverTheTruthAtTheNominalRate) {
  Random g(2026);
  auto noise = [&g] { return g.normal(0.0, 3e3); };
  const double phi = 30.0, c = 0.0;
  int covered = 0;
  const int reps = 400;
  for (int k = 0; k < reps; ++k) {
    auto states = exact_states(phi, c, {40e3, 80e3, 120e3, 160e3, 200e3, 300e3, 400e3, 500e3});
    for (auto& st : states) st.sigma1 += 2.0 * noise();
    const auto fit = fit_mohr_coulomb(states);
    ASSERT_TRUE(fit.info.ok);
    if (std::abs(fit.phi_deg.value - phi) <= 2.447 * fit.phi_deg.se) ++covered;
  }
  const double rate = double(covered) / reps;
  EXPECT_GT(rate, 0.906);
  EXPECT_LT(rate, 0.994);
}

TEST(MohrCoulombFit, RejectsTooFewOrInvertedStates) {
  EXPECT_THROW(fit_mohr_coulomb({{200e3, 100e3}, {400e3, 200e3}}), InputError);
  MohrCoulombFitOptions no_c;
  no_c.fit_cohesion = false;
  EXPECT_THROW(fit_mohr_coulomb({}, no_c), InputError);
  // One state with c = 0: the secant angle, sin phi = (sigma1 - sigma3)/(sigma1 + sigma3) = 0.5.
  EXPECT_NEAR(fit_mohr_coulomb({{300e3, 100e3}}, no_c).phi_deg.value, 30.0, 1e-7);
  EXPECT_THROW(fit_mohr_coulomb({{50e3, 100e3}, {400e3, 200e3}, {800e3, 400e3}}), InputError);
  EXPECT_THROW(fit_mohr_coulomb({{100e3, 100e3}, {200e3, 200e3}, {300e3, 300e3}}), InputError);
}

}  // namespace
}  // namespace silo::calibration
