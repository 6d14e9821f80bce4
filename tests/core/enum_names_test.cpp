// enum_names.hpp: a name for every enumerator, each name parsed back to its enumerator, and an
// enumerator outside its names array caught as a broken invariant.
#include "silo/core/enum_names.hpp"

#include <gtest/gtest.h>

#include "silo/core/consistency.hpp"
#include "silo/core/en1991_4.hpp"
#include "silo/core/schema.hpp"
#include "silo/core/units.hpp"

namespace silo {
namespace {

enum class Colour { kRed, kGreen, kBlue };
constexpr std::array<std::string_view, 3> kColourNames{"red", "green", "blue"};

TEST(EnumNames, EveryNameParsesBackToItsEnumerator) {
  for (auto c : {Colour::kRed, Colour::kGreen, Colour::kBlue})
    EXPECT_EQ(enum_value<Colour>(kColourNames, enum_name(kColourNames, c)), c);
  EXPECT_FALSE(enum_value<Colour>(kColourNames, "purple").has_value());
}

TEST(EnumNames, AnEnumeratorWithoutANameIsABrokenInvariant) {
  EXPECT_THROW(enum_name(kColourNames, static_cast<Colour>(3)), InvariantError);
}

// The tables that replaced the name switches keep the names result files and logs carry.
TEST(EnumNames, TheLibraryNamesAreTheOnesResultFilesCarry) {
  EXPECT_EQ(to_string(ConsistencyVerdict::kUndecided), "undecided");
  EXPECT_EQ(slenderness_name(SlendernessClass::kRetaining), "retaining");
  EXPECT_EQ(value_type_name(ValueType::kStringList), "list of strings");
  EXPECT_EQ(dimension_name(Dimension::kNone), "dimensionless");
  EXPECT_EQ(dimension_name(Dimension::kTorque), "torque");
}

}  // namespace
}  // namespace silo
