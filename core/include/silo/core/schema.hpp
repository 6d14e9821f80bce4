#pragma once
/// The declaration of every scene key, once: type, default, unit, allowed range and help.
/// Modules add their keys through explicit functions (no static self-registration);
/// `silo schema` prints them all and the scene parser checks files against them.
#include <concepts>
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "silo/core/units.hpp"

namespace silo {

enum class ValueType { kNumber, kInteger, kBool, kString, kNumberList, kStringList };

using Value = std::variant<double, std::int64_t, bool, std::string, std::vector<double>, std::vector<std::string>>;

std::string_view value_type_name(ValueType t);
/// TOML spelling of a value (strings quoted, lists in brackets).
std::string format_value(const Value& v);

struct KeySpec {
  std::string key;  ///< dotted path as written in the file, e.g. "geometry.width"
  ValueType type = ValueType::kNumber;
  Dimension dimension = Dimension::kNone;
  std::optional<Value> default_value;  ///< none: required (unless optional is set)
  bool optional = false;               ///< may be absent with no default (the run derives it)
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;
  std::vector<std::string> choices;  ///< allowed strings (kString, kStringList)
  std::string help;
  /// A string naming an input file, a relative path read from the scene file's folder
  /// (Scene::file_path); a run that moves the scene (a pipeline stage) hands it over absolute.
  bool input_file = false;

  /// "0 < value <= 90 deg", "one of: flat, hopper", "any"; used in every error message.
  std::string allowed_text() const;
  /// True if a number (or integer, or each list element) lies in the allowed range.
  bool in_range(double v) const;
};

/// Fluent construction so that each declaration reads as one line of the schema.
class KeyBuilder {
 public:
  explicit KeyBuilder(KeySpec* spec) : spec_(spec) {}
  KeyBuilder& unit(Dimension d) {
    spec_->dimension = d;
    return *this;
  }
  KeyBuilder& min(double v, bool inclusive = true) {
    spec_->min = v;
    spec_->min_inclusive = inclusive;
    return *this;
  }
  KeyBuilder& max(double v, bool inclusive = true) {
    spec_->max = v;
    spec_->max_inclusive = inclusive;
    return *this;
  }
  KeyBuilder& positive() { return min(0.0, false); }
  KeyBuilder& non_negative() { return min(0.0, true); }
  KeyBuilder& choices(std::vector<std::string> c) {
    spec_->choices = std::move(c);
    return *this;
  }
  KeyBuilder& optional() {
    spec_->optional = true;
    return *this;
  }
  KeyBuilder& help(std::string h) {
    spec_->help = std::move(h);
    return *this;
  }

 private:
  KeySpec* spec_;
};

/// The default of a key that has none in a table of keys (key_rows below): the file must give
/// it, or the run derives it when the file does not.
enum class NoDefault { kRequired, kDerived };
inline constexpr NoDefault kRequired = NoDefault::kRequired;
inline constexpr NoDefault kDerived = NoDefault::kDerived;

/// A key's default as a row of a table gives it: a value of the key's type, or NoDefault.
template <class T>
struct KeyDefault {
  KeyDefault(T v) : value(std::move(v)) {}
  template <class U>
  requires std::constructible_from<T, U> KeyDefault(U&& v) : value(T(std::forward<U>(v))) {}
  KeyDefault(NoDefault n) : derived(n == NoDefault::kDerived) {}
  std::optional<T> value;
  bool derived = false;
};

/// Rows of a module's table of keys (Schema::declare), one function per type. `interval` is
/// the allowed range in interval notation, "(0, 1]", "[1, 1e5]", "[0, inf)", "(-inf, inf)"
/// (an infinite end is open); `choices` the allowed strings (empty: any text).
KeySpec number_key(std::string key, KeyDefault<double> def, Dimension unit, std::string_view interval,
                   std::string help);
KeySpec number_key(std::string key, KeyDefault<double> def, std::string_view interval, std::string help);
KeySpec integer_key(std::string key, KeyDefault<std::int64_t> def, std::string_view interval, std::string help);
KeySpec boolean_key(std::string key, KeyDefault<bool> def, std::string help);
KeySpec string_key(std::string key, KeyDefault<std::string> def, std::string help);
KeySpec string_key(std::string key, KeyDefault<std::string> def, std::vector<std::string> choices, std::string help);
/// A string key naming an input file relative to the scene (KeySpec::input_file); "" for none.
KeySpec input_file_key(std::string key, std::string help);
KeySpec number_list_key(std::string key, KeyDefault<std::vector<double>> def, Dimension unit, std::string_view interval,
                        std::string help);
KeySpec number_list_key(std::string key, KeyDefault<std::vector<double>> def, std::string_view interval,
                        std::string help);
KeySpec string_list_key(std::string key, KeyDefault<std::vector<std::string>> def, std::vector<std::string> choices,
                        std::string help);

/// A scene kind ("analytic", "dem", "fem", ...) and the top-level tables it reads.
struct SceneKindSpec {
  std::string name;
  std::vector<std::string> tables;
  std::string help;
};

class Schema {
 public:
  /// Declare a key; `def` absent means required. Returns a builder for range, unit and help.
  KeyBuilder number(std::string key, std::optional<double> def);
  KeyBuilder integer(std::string key, std::optional<std::int64_t> def);
  KeyBuilder boolean(std::string key, std::optional<bool> def);
  KeyBuilder string(std::string key, std::optional<std::string> def);
  KeyBuilder number_list(std::string key, std::optional<std::vector<double>> def);
  KeyBuilder string_list(std::string key, std::optional<std::vector<std::string>> def);
  /// Declare the rows of a table of keys (number_key, string_key, ...), in their order.
  void declare(std::vector<KeySpec> rows);
  void add_kind(SceneKindSpec kind);

  const KeySpec* find(std::string_view key) const;
  const SceneKindSpec* find_kind(std::string_view name) const;
  const std::deque<KeySpec>& keys() const { return keys_; }
  const std::vector<SceneKindSpec>& kinds() const { return kinds_; }
  /// Names of the keys closest to `key` by edit distance (for "did you mean").
  std::vector<std::string> suggestions(std::string_view key, std::size_t max_count = 3) const;

 private:
  KeyBuilder add(KeySpec spec);
  std::deque<KeySpec> keys_;  // deque: a KeyBuilder's pointer stays valid across later adds
  std::vector<SceneKindSpec> kinds_;
};

/// Keys every scene has ([scene] table) and those of the analytic theories (core).
void add_core_schema(Schema& schema);

/// Levenshtein distance, for suggestions.
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace silo
