// Consistency figures of a model profile against an ensemble (consistency.hpp) on synthetic
// profiles whose figures are known in closed form.
#include "silo/core/consistency.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "silo/core/error.hpp"
#include "silo/core/student_t.hpp"

namespace silo {
namespace {

// p(z) = a (H - z) + offset on 0..H, sampled at n points.
ProfileSamples line(double a, double offset, double h = 20.0, int n = 41) {
  ProfileSamples c;
  for (int k = 0; k < n; ++k) {
    const double z = h * k / (n - 1);
    c.z.push_back(z);
    c.value.push_back(a * (h - z) + offset);
  }
  return c;
}

// Members offset by -2, -1, 0, 1, 2 kPa from a base line: the type-7 5 % and 95 % quantiles of
// {-2, -1, 0, 1, 2} are -1.8 and +1.8, so the band's half-width is 1.8 kPa everywhere.
std::vector<ProfileSamples> five_members() {
  std::vector<ProfileSamples> m;
  for (double d : {-2e3, -1e3, 0.0, 1e3, 2e3}) m.push_back(line(5e3, d));
  return m;
}

TEST(Consistency, ModelOnTheMeanIsConsistent) {
  const auto f = compare_with_ensemble(line(5e3, 0.0), five_members(), 0.0, 20.0);
  EXPECT_EQ(f.members, 5);
  EXPECT_DOUBLE_EQ(f.z0, 2.0);
  EXPECT_DOUBLE_EQ(f.z1, 18.0);
  EXPECT_DOUBLE_EQ(f.fraction_inside, 1.0);
  EXPECT_NEAR(f.rms, 0.0, 1e-9);
  EXPECT_NEAR(f.mean_half_width, 1.8e3, 1e-6);
  EXPECT_EQ(f.verdict, ConsistencyVerdict::kConsistent);
}

TEST(Consistency, OffsetBeyondTheBandIsInconsistent) {
  // 3 kPa above the mean: outside the +-1.8 kPa band everywhere, RMS 3 kPa = 1.67 half-widths.
  const auto f = compare_with_ensemble(line(5e3, 3e3), five_members(), 0.0, 20.0);
  EXPECT_DOUBLE_EQ(f.fraction_inside, 0.0);
  EXPECT_NEAR(f.rms, 3e3, 1e-6);
  EXPECT_NEAR(f.rms_over_half_width, 3.0 / 1.8, 1e-9);
  EXPECT_EQ(f.verdict, ConsistencyVerdict::kInconsistent);
}

TEST(Consistency, FractionInsideCountsTheHeightsInTheBand) {
  // A model whose slope differs: p_model - p_mean = 0.5 kPa/m (z - 10), inside |.| <= 1.8 kPa
  // for |z - 10| <= 3.6 m, i.e. 7.2 m of the 16 m range (2..18 m): 45 %, within one grid step.
  ProfileSamples model = line(5e3, 0.0);
  for (std::size_t k = 0; k < model.z.size(); ++k) model.value[k] += 0.5e3 * (model.z[k] - 10.0);
  const auto f = compare_with_ensemble(model, five_members(), 0.0, 20.0);
  EXPECT_NEAR(f.fraction_inside, 7.2 / 16.0, 1.0 / 199.0);
  // RMS of 0.5 (z - 10) over a uniform 2..18: 0.5 * 8 / sqrt(3) kPa (the grid's sum within 1 %).
  EXPECT_NEAR(f.rms, 0.5e3 * 8.0 / std::sqrt(3.0), 0.01 * 0.5e3 * 8.0 / std::sqrt(3.0));
  EXPECT_EQ(f.verdict, ConsistencyVerdict::kInconsistent);
}

TEST(Consistency, FewMembersGiveATIntervalAndNoVerdict) {
  // Three members at -1, 0, +1 kPa: s = 1 kPa, the 90 % t interval of the mean is
  // +- t_{0.95, 2} / sqrt(3) kPa = +- 2.920 / 1.732 kPa.
  std::vector<ProfileSamples> m = {line(5e3, -1e3), line(5e3, 0.0), line(5e3, 1e3)};
  const auto f = compare_with_ensemble(line(5e3, 0.0), m, 0.0, 20.0);
  EXPECT_NEAR(f.mean_half_width, student_t_quantile(0.95, 2) * 1e3 / std::sqrt(3.0), 1e-6);
  EXPECT_NEAR(student_t_quantile(0.95, 2), 2.920, 1e-3);
  EXPECT_EQ(f.verdict, ConsistencyVerdict::kUndecided);
  EXPECT_NE(f.band_kind.find("Student t"), std::string::npos);
  EXPECT_NE(f.reason.find("would pass"), std::string::npos);
}

TEST(Consistency, RangeIsClippedToWhatEveryCurveCovers) {
  // The model covers only 0..10 m of a 20 m fill: the range 2..18 m shrinks to 2..10 m, half of
  // it (the least accepted); a model covering 0..8 m gives no verdict.
  ProfileSamples short_model = line(5e3, 0.0, 10.0, 11);
  for (auto& v : short_model.value) v += 50e3;  // the same line as the members: a (20 - z)
  const auto f = compare_with_ensemble(short_model, five_members(), 0.0, 20.0);
  EXPECT_DOUBLE_EQ(f.z1, 10.0);
  EXPECT_EQ(f.verdict, ConsistencyVerdict::kConsistent);
  const auto g = compare_with_ensemble(line(5e3, 0.0, 8.0, 9), five_members(), 0.0, 20.0);
  EXPECT_EQ(g.verdict, ConsistencyVerdict::kUndecided);
  EXPECT_NE(g.reason.find("share only"), std::string::npos);
}

TEST(Consistency, RangeStartsAtTheFootOfTheVerticalWall) {
  // A hopper silo: vertical wall from z = 4 m, surface at 20 m: range 5.6..18.4 m.
  const auto f = compare_with_ensemble(line(5e3, 0.0), five_members(), 4.0, 20.0);
  EXPECT_DOUBLE_EQ(f.z0, 4.0 + 0.1 * 16.0);
  EXPECT_DOUBLE_EQ(f.z1, 4.0 + 0.9 * 16.0);
}

TEST(Consistency, RefusesBadCurves) {
  ProfileSamples bad = line(5e3, 0.0);
  bad.value.pop_back();
  EXPECT_THROW(compare_with_ensemble(bad, five_members(), 0.0, 20.0), InputError);
  EXPECT_THROW(compare_with_ensemble(line(5e3, 0.0), {}, 0.0, 20.0), InputError);
  EXPECT_THROW(compare_with_ensemble(line(5e3, 0.0), five_members(), 20.0, 20.0), InputError);
}

TEST(Consistency, QuantileType7) {
  EXPECT_DOUBLE_EQ(quantile_type7({1, 2, 3, 4}, 0.05), 1.15);
  EXPECT_DOUBLE_EQ(quantile_type7({4, 1, 3, 2}, 0.95), 3.85);
  EXPECT_DOUBLE_EQ(quantile_type7({7}, 0.3), 7.0);
}

}  // namespace
}  // namespace silo
