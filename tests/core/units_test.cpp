#include "silo/core/units.hpp"

#include <gtest/gtest.h>

namespace silo {
namespace {

TEST(Units, SiUnitIsAcceptedWithFactorOne) {
  for (Dimension d : {Dimension::kLength, Dimension::kPressure, Dimension::kStiffness, Dimension::kDamping,
                      Dimension::kDensity, Dimension::kUnitWeight, Dimension::kTime}) {
    double f = 0.0;
    ASSERT_TRUE(unit_factor(d, si_unit(d), &f)) << dimension_name(d);
    EXPECT_EQ(f, 1.0);
    EXPECT_EQ(accepted_units(d).front(), si_unit(d));
  }
}

TEST(Units, KiloNewtonStiffnessOfTable3) {
  // docs/benchmark.md: Table 3 read in kN gives K_n = 1.0e4 kN/m/m = 1.0e7 N/m/m.
  double f = 0.0;
  ASSERT_TRUE(unit_factor(Dimension::kStiffness, "kN/m/m", &f));
  EXPECT_DOUBLE_EQ(1.0e4 * f, 1.0e7);
  ASSERT_TRUE(unit_factor(Dimension::kDamping, "kN s/m/m", &f));
  EXPECT_DOUBLE_EQ(8.6 * f, 8600.0);
}

TEST(Units, TyposAndWrongDimensionsAreRejected) {
  double f = 0.0;
  EXPECT_FALSE(unit_factor(Dimension::kStiffness, "kN/mm", &f));
  EXPECT_FALSE(unit_factor(Dimension::kLength, "kPa", &f));
  EXPECT_FALSE(unit_factor(Dimension::kPressure, "kpa", &f));  // case matters: k vs K is not cosmetic
}

}  // namespace
}  // namespace silo
