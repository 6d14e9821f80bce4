#include "silo/core/schema.hpp"

#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "silo/core/assert.hpp"

namespace silo {
namespace {

TEST(Schema, EveryCoreKeyHasHelpAndItsDefaultIsInRange) {
  Schema s;
  add_core_schema(s);
  ASSERT_FALSE(s.keys().empty());
  for (const auto& k : s.keys()) {
    EXPECT_FALSE(k.help.empty()) << k.key;
    if (!k.default_value) continue;
    if (const double* d = std::get_if<double>(&*k.default_value)) {
      EXPECT_TRUE(k.in_range(*d)) << k.key;
    }
    if (const auto* i = std::get_if<std::int64_t>(&*k.default_value)) {
      EXPECT_TRUE(k.in_range(static_cast<double>(*i))) << k.key;
    }
    if (const auto* str = std::get_if<std::string>(&*k.default_value); str && !k.choices.empty()) {
      EXPECT_NE(std::find(k.choices.begin(), k.choices.end(), *str), k.choices.end()) << k.key;
    }
  }
}

TEST(Schema, KeysAreDeclaredOnce) {
  Schema s;
  add_core_schema(s);
  std::set<std::string> seen;
  for (const auto& k : s.keys()) EXPECT_TRUE(seen.insert(k.key).second) << "declared twice: " << k.key;
}

TEST(Schema, RangeBoundsOpenAndClosed) {
  Schema s;
  s.number("a.x", 1.0).min(0.0, false).max(90.0, true).help("x");
  const KeySpec* k = s.find("a.x");
  ASSERT_NE(k, nullptr);
  EXPECT_FALSE(k->in_range(0.0));
  EXPECT_TRUE(k->in_range(1e-12));
  EXPECT_TRUE(k->in_range(90.0));
  EXPECT_FALSE(k->in_range(90.0000001));
  EXPECT_FALSE(k->in_range(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(k->allowed_text(), "0 < value <= 90");
}

// A table row's interval declares what the builder declares: a row and a builder chain of the
// same key give the same KeySpec, an infinite end stays inclusive as the builder leaves it.
TEST(Schema, ATableRowDeclaresWhatTheBuilderDeclares) {
  Schema built, table;
  built.number("a.x", 1.0).unit(Dimension::kLength).min(0.0, false).max(90.0).help("x");
  built.integer("a.n", 3).min(1).help("n");
  built.number("a.d", std::nullopt).positive().optional().help("d");
  built.string("a.s", std::string("p")).choices({"p", "q"}).help("s");
  table.declare({
      number_key("a.x", 1.0, Dimension::kLength, "(0, 90]", "x"),
      integer_key("a.n", 3, "[1, inf)", "n"),
      number_key("a.d", kDerived, "(0, inf)", "d"),
      string_key("a.s", "p", {"p", "q"}, "s"),
  });
  ASSERT_EQ(built.keys().size(), table.keys().size());
  for (std::size_t i = 0; i < built.keys().size(); ++i) {
    const KeySpec &b = built.keys()[i], &t = table.keys()[i];
    EXPECT_EQ(b.key, t.key);
    EXPECT_EQ(b.type, t.type) << b.key;
    EXPECT_EQ(b.dimension, t.dimension) << b.key;
    EXPECT_EQ(b.default_value, t.default_value) << b.key;
    EXPECT_EQ(b.optional, t.optional) << b.key;
    EXPECT_EQ(b.min, t.min) << b.key;
    EXPECT_EQ(b.max, t.max) << b.key;
    EXPECT_EQ(b.min_inclusive, t.min_inclusive) << b.key;
    EXPECT_EQ(b.max_inclusive, t.max_inclusive) << b.key;
    EXPECT_EQ(b.choices, t.choices) << b.key;
    EXPECT_EQ(b.help, t.help) << b.key;
  }
}

TEST(Schema, ARequiredRowHasNoDefaultAndIsNotOptional) {
  const KeySpec k = string_key("a.kind", kRequired, "kind");
  EXPECT_FALSE(k.default_value.has_value());
  EXPECT_FALSE(k.optional);
}

// A malformed interval is a bug in a module's table, not bad input.
TEST(Schema, AMalformedIntervalIsAnInvariantError) {
  EXPECT_THROW(number_key("a.x", 1.0, "0, 1", "x"), InvariantError);
  EXPECT_THROW(number_key("a.x", 1.0, "[0; 1]", "x"), InvariantError);
  EXPECT_THROW(number_key("a.x", 1.0, "[one, 2]", "x"), InvariantError);
  EXPECT_THROW(number_key("a.x", 1.0, "[2, 1]", "x"), InvariantError);
}

TEST(Schema, SuggestsTheNearestKey) {
  Schema s;
  add_core_schema(s);
  const auto sug = s.suggestions("geometry.widht");
  ASSERT_FALSE(sug.empty());
  EXPECT_EQ(sug.front(), "geometry.width");
  EXPECT_TRUE(s.suggestions("completely.unrelated_thing").empty());
}

TEST(Schema, EditDistance) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("same", "same"), 0u);
}

}  // namespace
}  // namespace silo
