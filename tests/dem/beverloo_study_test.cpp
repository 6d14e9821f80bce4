// The engine's discharge rate against Beverloo's law: C and k fitted to five outlet widths of
// a small silo; the rate at a sixth width must lie within 3 standard deviations of the fitted
// law (the scatter of one measurement, from the fit's residual, plus the propagated
// uncertainty of C and k), and C must be of the order that a free-fall arch gives.
#include <gtest/gtest.h>

#include <iostream>

#include "silo/dem/beverloo_study.hpp"

namespace silo::dem {
namespace {

// The library's soft-rod Beverloo silo (beverloo_study.hpp), 1200 discs deep enough for five
// discharges of 1.5 s.
BeverlooStudyOptions small_study() {
  BeverlooStudyOptions o = soft_rod_beverloo_study();
  o.count = 1200;
  o.height = 0.6;
  o.max_time = 1.5;
  return o;
}

TEST(BeverlooStudy, RateOfASixthWidthLiesInTheBandOfTheFit) {
  BeverlooStudyOptions o = small_study();
  o.outlets = {0.05, 0.06, 0.08, 0.09, 0.10, 0.07};  // the last is the check
  const BeverlooStudyResult r = run_beverloo_study(o, &std::cout);
  ASSERT_EQ(r.points.size(), 6u);
  BeverlooStudyResult fit_part = r;
  fit_part.points.pop_back();
  const BeverlooFitResult f = fit_study(fit_part);
  ASSERT_TRUE(f.ok) << f.message;
  std::cout << "C = " << f.c << " +- " << f.c_se << ", k = " << f.k << " +- " << f.k_se << ", rms " << f.rms << "\n";
  const BeverlooPoint& check = r.points.back();
  ASSERT_FALSE(check.jammed);
  const double q_fit = beverloo_rate(f, r.fit_options, check.outlet);
  const double sd = beverloo_band_sd(f, r.fit_options, check.outlet);
  EXPECT_NEAR(check.rate, q_fit, 3.0 * sd) << "fit " << q_fit << " +- " << sd;
  // Order of magnitude: a free-fall arch gives C ~ 0.785 (beverloo_fit.hpp); discs in 2D
  // measure 0.5-1.2 depending on friction (Janda et al. 2012, PRL 108, 248001).
  EXPECT_GT(f.c, 0.3);
  EXPECT_LT(f.c, 2.0);
  EXPECT_GT(f.k, -1.0);
  EXPECT_LT(f.k, 4.0);
}

}  // namespace
}  // namespace silo::dem
