// Janssen fit on synthetic benchmark profiles.
//
// Profile: exercise 1B/3 scale, W = 5 m (R = 2.5), H0 = 25 m, gamma = 15.8 kN/m^3, k = 0.5,
// mu = 0.5, 500 points evenly spaced in z from the bottom to just below H0 (about one per
// 5 cm, like a ten-particle moving average of 79 mm cobbles on both walls).
// Noise model: multiplicative Gaussian, p_i = p(z_i) (1 + 0.05 e_i), e_i ~ N(0, 1)
// independent. (A real moving average is correlated over ~10 points, which a test of the
// estimator itself does not need.)
//
// How precise can a fit be? Linearised standard errors (J^T W J)^-1 for this design, the
// estimator being least squares weighted by 1/p (relative_weights):
//   k = 0.5, mu = 0.5, 500 points: se(k) 0.51%, se(mu) 0.58%  (this test: 2% = 3.4 se)
//   k = 0.45, mu = 0.40, 500 points: 0.49%, 0.80%;  k = 0.4, mu = 0.3: 0.47%, 1.2%
//   unweighted least squares, k = mu = 0.5, 300 points: 1.0%, 0.9%
// so "within 2% over ten seeds" holds only for relative weighting, enough points and the
// higher friction of the stated range (k and mu separate only through the curvature of
// the profile, which grows with H0/z0 = mu k H0 / R = 2.5 here). The seeds are fixed; the
// chance that a set of ten seeds fails is about 1% under this noise model.
#include "silo/core/janssen_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "silo/core/error.hpp"
#include "silo/core/random.hpp"

namespace silo {
namespace {

constexpr double kGamma = 15.8e3, kR = 2.5, kH0 = 25.0, kK = 0.5, kMu = 0.5;

double truth(double z, double k = kK, double mu = kMu, double h0 = kH0) {
  return kGamma * kR / mu * (1 - std::exp(-mu * k * (h0 - z) / kR));
}

struct Profile {
  std::vector<double> z, p;
};

Profile synthetic(unsigned seed, int n = 500, double noise = 0.05) {
  Random rng(seed);
  Profile out;
  for (int i = 0; i < n; ++i) {
    const double z = kH0 * i / n;
    out.z.push_back(z);
    out.p.push_back(truth(z) * (1 + noise * rng.normal()));
  }
  return out;
}

JanssenFitOptions options() {
  JanssenFitOptions o;
  o.unit_weight = kGamma;
  o.hydraulic_radius = kR;
  o.h0 = kH0;
  o.k_initial = 0.3;  // start away from the truth
  o.mu_initial = 0.2;
  o.relative_weights = true;
  return o;
}

TEST(JanssenFit, ExactDataIsRecoveredExactly) {
  for (bool weighted : {false, true}) {
    const Profile d = synthetic(1, 200, 0.0);
    JanssenFitOptions o = options();
    o.relative_weights = weighted;
    const JanssenFitResult f = fit_janssen(d.z, d.p, o);
    ASSERT_TRUE(f.ok) << f.message;
    EXPECT_NEAR(f.k, kK, 1e-8);
    EXPECT_NEAR(f.mu, kMu, 1e-8);
    EXPECT_LT(f.rms_pa, 1e-6 * truth(0.0));
    EXPECT_EQ(f.points, 200);
    EXPECT_NEAR(janssen_fit_curve(f, o, 3.0), truth(3.0), 1e-6 * truth(3.0));
    EXPECT_EQ(janssen_fit_curve(f, o, kH0), 0.0);
  }
}

TEST(JanssenFit, RecoversKAndMuWithinTwoPercentOverTenSeeds) {
  for (unsigned seed = 100; seed < 110; ++seed) {
    const Profile d = synthetic(seed);
    const JanssenFitResult f = fit_janssen(d.z, d.p, options());
    ASSERT_TRUE(f.ok) << f.message;
    EXPECT_LT(std::abs(f.k / kK - 1), 0.02) << "seed " << seed << " k " << f.k;
    EXPECT_LT(std::abs(f.mu / kMu - 1), 0.02) << "seed " << seed << " mu " << f.mu;
    // The reported errors are the linearised ones quoted above (to sampling noise of s^2).
    EXPECT_NEAR(f.k_se / kK, 0.0051, 0.0010);
    EXPECT_NEAR(f.mu_se / kMu, 0.0058, 0.0010);
  }
}

// P(X = j) for X ~ Binomial(n, p).
double binomial_pmf(int n, int j, double p) {
  return std::exp(std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0) + j * std::log(p) +
                  (n - j) * std::log1p(-p));
}

TEST(JanssenFit, StandardErrorsCoverTheTruthAtTheStatedRate) {
  // If the errors are right, the count of seeds whose 95% interval (1.96 se: the t quantile
  // with ~500 dof differs by 0.1%) holds the truth is Binomial(200, 0.95). Accept the
  // central band that holds that count with probability >= 1 - 1e-3 per parameter
  // (5e-4 in each tail), derived here from the binomial pmf.
  const int seeds = 200;
  const double p = 0.95, tail = 5e-4;
  int lo = 0, hi = seeds;
  for (double cdf = 0; lo <= seeds && cdf + binomial_pmf(seeds, lo, p) <= tail; ++lo) cdf += binomial_pmf(seeds, lo, p);
  for (double sf = 0; hi >= 0 && sf + binomial_pmf(seeds, hi, p) <= tail; --hi) sf += binomial_pmf(seeds, hi, p);
  ASSERT_LT(lo, hi);
  int cover_k = 0, cover_mu = 0;
  for (int s = 0; s < seeds; ++s) {
    const Profile d = synthetic(1000 + static_cast<unsigned>(s));
    const JanssenFitResult f = fit_janssen(d.z, d.p, options());
    ASSERT_TRUE(f.ok) << f.message;
    cover_k += std::abs(f.k - kK) <= 1.96 * f.k_se;
    cover_mu += std::abs(f.mu - kMu) <= 1.96 * f.mu_se;
  }
  EXPECT_GE(cover_k, lo);
  EXPECT_LE(cover_k, hi);
  EXPECT_GE(cover_mu, lo);
  EXPECT_LE(cover_mu, hi);
  std::printf("coverage of 95%% intervals over %d seeds: k %d, mu %d (band %d-%d)\n", seeds, cover_k, cover_mu, lo, hi);
}

TEST(JanssenFit, RobustLossRejectsGrossOutliers) {
  Profile d = synthetic(7);
  // Ten gross outliers (2% of the points): a wall sensor reading three times the pressure.
  for (int i = 20; i < 500; i += 48) d.p[static_cast<std::size_t>(i)] *= 3.0;
  JanssenFitOptions o = options();
  const JanssenFitResult plain = fit_janssen(d.z, d.p, o);
  ASSERT_TRUE(plain.ok);
  // Without a robust loss the outliers pull the fit outside 2% (what makes this test bite).
  EXPECT_GT(std::max(std::abs(plain.k / kK - 1), std::abs(plain.mu / kMu - 1)), 0.02);
  for (RobustLoss loss : {RobustLoss::kHuber, RobustLoss::kCauchy}) {
    o.loss = loss;
    const JanssenFitResult f = fit_janssen(d.z, d.p, o);
    ASSERT_TRUE(f.ok) << f.message;
    EXPECT_LT(std::abs(f.k / kK - 1), 0.02) << static_cast<int>(loss) << " k " << f.k;
    EXPECT_LT(std::abs(f.mu / kMu - 1), 0.02) << static_cast<int>(loss) << " mu " << f.mu;
  }
}

TEST(JanssenFit, FitsTheSurfaceHeight) {
  JanssenFitOptions o = options();
  o.fit_h0 = true;
  o.h0 = 25.6;  // initial guess 0.6 m high; all points lie below it
  for (unsigned seed = 200; seed < 210; ++seed) {
    const Profile d = synthetic(seed);
    const JanssenFitResult f = fit_janssen(d.z, d.p, o);
    ASSERT_TRUE(f.ok) << f.message;
    ASSERT_GT(f.h0_se, 0.0);
    // Four reported standard errors: a false alarm has probability ~6e-5 per estimate.
    EXPECT_LT(std::abs(f.h0 - kH0), 4 * f.h0_se) << "seed " << seed << " h0 " << f.h0;
    EXPECT_LT(std::abs(f.k - kK), 4 * f.k_se) << "seed " << seed;
    EXPECT_LT(std::abs(f.mu - kMu), 4 * f.mu_se) << "seed " << seed;
  }
}

TEST(JanssenFit, IgnoresPointsAboveTheSurfaceAndRejectsBadInput) {
  Profile d = synthetic(3, 100, 0.0);
  d.z.push_back(26.0);
  d.p.push_back(1e9);  // above H0: must be ignored
  const JanssenFitResult f = fit_janssen(d.z, d.p, options());
  EXPECT_EQ(f.points, 100);
  EXPECT_NEAR(f.k, kK, 1e-8);
  EXPECT_THROW(fit_janssen({1.0, 2.0}, {1.0}, options()), InputError);
  EXPECT_THROW(fit_janssen({1.0, 2.0}, {1.0, 2.0}, options()), InputError);
  JanssenFitOptions o = options();
  o.hydraulic_radius = -1;
  EXPECT_THROW(fit_janssen(d.z, d.p, o), InputError);
}

}  // namespace
}  // namespace silo
