#include "silo/core/beverloo_fit.hpp"

#include <gtest/gtest.h>

#include "silo/core/error.hpp"
#include "silo/core/random.hpp"

namespace silo {
namespace {

// Exercise-like numbers: cobbles d = 0.1 m, bulk density ~ 0.82 * 1607 kg/m^3; the study
// widths B/d = 8, 12, 16, 24, 32 (five widths or more, docs/models.md "Beverloo's law in 2D").
const BeverlooFitOptions kOpt{0.82 * 1607.0, 0.1, 9.81};
const std::vector<double> kWidths = {0.8, 1.2, 1.6, 2.4, 3.2};

std::vector<double> exact_rates(double c, double k) {
  BeverlooFitResult truth;
  truth.c = c;
  truth.k = k;
  std::vector<double> q;
  for (double b : kWidths) q.push_back(beverloo_rate(truth, kOpt, b));
  return q;
}

TEST(BeverlooFit, RecoversExactConstants) {
  const auto fit = fit_beverloo(kWidths, exact_rates(0.7, 1.4), kOpt);
  ASSERT_TRUE(fit.ok) << fit.message;
  EXPECT_NEAR(fit.c, 0.7, 1e-8);
  EXPECT_NEAR(fit.k, 1.4, 1e-6);
  EXPECT_LT(fit.rms, 1e-6);
}

TEST(BeverlooFit, StandardErrorsCoverTheTruth) {
  // 3% multiplicative noise on each rate, weighted by its standard deviation (a DEM ensemble
  // gives it per width). Over 200 seeds the 95% intervals must cover the truth in a fraction
  // inside the binomial band. With n - 2 = 3 degrees of freedom the Student t quantile is
  // 3.182, not 1.96: we use it, as the fit's user must.
  Random rng(11);
  auto noise = [&rng] { return rng.normal(0.0, 0.03); };
  const double t95 = 3.182;
  int cover_c = 0, cover_k = 0;
  const int trials = 200;
  const auto truth = exact_rates(0.7, 1.4);
  std::vector<double> sd;
  for (double v : truth) sd.push_back(0.03 * v);
  for (int s = 0; s < trials; ++s) {
    auto q = truth;
    for (double& v : q) v *= 1.0 + noise();
    const auto fit = fit_beverloo(kWidths, q, kOpt, sd);
    ASSERT_TRUE(fit.ok) << fit.message;
    EXPECT_NEAR(fit.c, 0.7, 0.2);
    cover_c += std::abs(fit.c - 0.7) < t95 * fit.c_se;
    cover_k += std::abs(fit.k - 1.4) < t95 * fit.k_se;
  }
  // Binomial(200, 0.95): mean 190, sd 3.08; P(X < 180) = 0.0010, so [180, 199] fails a
  // correct estimator about once in 500 runs of this fixed-seed test (it is deterministic).
  EXPECT_GE(cover_c, 180);
  EXPECT_LE(cover_c, 199);
  EXPECT_GE(cover_k, 180);
  EXPECT_LE(cover_k, 199);
}

TEST(BeverlooFit, RefusesTooFewOrInvalidPoints) {
  EXPECT_THROW(fit_beverloo({1.0, 2.0}, {1.0, 2.0}, kOpt), InputError);
  EXPECT_THROW(fit_beverloo({1.0, 2.0, 3.0}, {1.0, 0.0, 2.0}, kOpt), InputError);
  EXPECT_THROW(fit_beverloo({1.0, 1.0, 1.0}, {1.0, 1.1, 0.9}, kOpt), InputError);
  EXPECT_THROW(fit_beverloo({1.0, 2.0, 3.0}, {1.0, 2.0}, kOpt), InputError);
}

TEST(BeverlooFit, RateIsZeroBelowTheEmptyAnnulus) {
  BeverlooFitResult f;
  f.c = 0.7;
  f.k = 1.5;
  EXPECT_EQ(beverloo_rate(f, kOpt, 0.15), 0.0);
  EXPECT_GT(beverloo_rate(f, kOpt, 0.16), 0.0);
}

}  // namespace
}  // namespace silo
