#include "silo/core/schema.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <fmt/format.h>

#include "silo/core/assert.hpp"
#include "silo/core/enum_names.hpp"

namespace silo {

std::string_view value_type_name(ValueType t) {
  static constexpr std::array<std::string_view, 6> kNames{"number", "integer",         "boolean",
                                                          "string", "list of numbers", "list of strings"};
  return enum_name(kNames, t);
}

namespace {
std::string format_number(double v) { return fmt::format("{}", v); }
}  // namespace

std::string format_value(const Value& v) {
  struct Visitor {
    std::string operator()(double d) const { return format_number(d); }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const std::string& s) const { return "\"" + s + "\""; }
    std::string operator()(const std::vector<double>& l) const {
      std::string out = "[";
      for (std::size_t i = 0; i < l.size(); ++i) out += (i ? ", " : "") + format_number(l[i]);
      return out + "]";
    }
    std::string operator()(const std::vector<std::string>& l) const {
      std::string out = "[";
      for (std::size_t i = 0; i < l.size(); ++i) out += (i ? ", \"" : "\"") + l[i] + "\"";
      return out + "]";
    }
  };
  return std::visit(Visitor{}, v);
}

std::string KeySpec::allowed_text() const {
  if (!choices.empty()) {
    std::string out = "one of: ";
    for (std::size_t i = 0; i < choices.size(); ++i) out += (i ? ", " : "") + choices[i];
    return out;
  }
  if (type == ValueType::kBool) return "true or false";
  if (type == ValueType::kString || type == ValueType::kStringList) return "any text";
  const std::string unit(si_unit(dimension));
  const std::string u = unit.empty() ? "" : " " + unit;
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (has_min && has_max)
    return fmt::format("{} {} value {} {}{}", format_number(min), min_inclusive ? "<=" : "<",
                       max_inclusive ? "<=" : "<", format_number(max), u);
  if (has_min) return fmt::format("value {} {}{}", min_inclusive ? ">=" : ">", format_number(min), u);
  if (has_max) return fmt::format("value {} {}{}", max_inclusive ? "<=" : "<", format_number(max), u);
  return "any finite value" + (u.empty() ? std::string() : " (" + unit + ")");
}

bool KeySpec::in_range(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_inclusive ? v < min : v <= min) return false;
  if (max_inclusive ? v > max : v >= max) return false;
  return true;
}

KeyBuilder Schema::add(KeySpec spec) {
  keys_.push_back(std::move(spec));
  return KeyBuilder(&keys_.back());
}

namespace {

template <class T>
KeySpec key_of_type(std::string key, ValueType type, std::optional<T> def) {
  KeySpec s;
  s.key = std::move(key);
  s.type = type;
  if (def) s.default_value = std::move(*def);
  return s;
}

template <class T>
KeySpec table_row(std::string key, ValueType type, KeyDefault<T> def, std::string help) {
  KeySpec s = key_of_type(std::move(key), type, std::move(def.value));
  s.optional = def.derived;
  s.help = std::move(help);
  return s;
}

// One end of an interval: "[1" or "(0" (lower), "1e5]" or "inf)" (upper); an infinite end
// keeps the KeySpec default (inclusive), as KeyBuilder leaves it.
void set_interval(KeySpec& s, std::string_view interval) {
  const auto comma = interval.find(',');
  SILO_ASSERT(interval.size() >= 5 && comma != std::string_view::npos &&
                  (interval.front() == '[' || interval.front() == '(') &&
                  (interval.back() == ']' || interval.back() == ')'),
              "a key's interval is written \"[a, b]\", \"(a, b)\" or half-open: " + s.key);
  const std::string lo(interval.substr(1, comma - 1)), hi(interval.substr(comma + 1, interval.size() - comma - 2));
  char* end = nullptr;
  s.min = std::strtod(lo.c_str(), &end);
  SILO_ASSERT(end != lo.c_str() && *end == '\0', "the lower end of " + s.key + "'s interval is not a number");
  s.max = std::strtod(hi.c_str(), &end);
  SILO_ASSERT(end != hi.c_str() && *end == '\0', "the upper end of " + s.key + "'s interval is not a number");
  SILO_ASSERT(s.min <= s.max, "the interval of " + s.key + " is empty");
  if (std::isfinite(s.min)) s.min_inclusive = interval.front() == '[';
  if (std::isfinite(s.max)) s.max_inclusive = interval.back() == ']';
}

}  // namespace

KeyBuilder Schema::number(std::string key, std::optional<double> def) {
  return add(key_of_type(std::move(key), ValueType::kNumber, std::move(def)));
}
KeyBuilder Schema::integer(std::string key, std::optional<std::int64_t> def) {
  return add(key_of_type(std::move(key), ValueType::kInteger, std::move(def)));
}
KeyBuilder Schema::boolean(std::string key, std::optional<bool> def) {
  return add(key_of_type(std::move(key), ValueType::kBool, std::move(def)));
}
KeyBuilder Schema::string(std::string key, std::optional<std::string> def) {
  return add(key_of_type(std::move(key), ValueType::kString, std::move(def)));
}
KeyBuilder Schema::number_list(std::string key, std::optional<std::vector<double>> def) {
  return add(key_of_type(std::move(key), ValueType::kNumberList, std::move(def)));
}
KeyBuilder Schema::string_list(std::string key, std::optional<std::vector<std::string>> def) {
  return add(key_of_type(std::move(key), ValueType::kStringList, std::move(def)));
}

void Schema::declare(std::vector<KeySpec> rows) {
  for (auto& r : rows) keys_.push_back(std::move(r));
}

KeySpec number_key(std::string key, KeyDefault<double> def, Dimension unit, std::string_view interval,
                   std::string help) {
  KeySpec s = table_row(std::move(key), ValueType::kNumber, std::move(def), std::move(help));
  s.dimension = unit;
  set_interval(s, interval);
  return s;
}
KeySpec number_key(std::string key, KeyDefault<double> def, std::string_view interval, std::string help) {
  return number_key(std::move(key), std::move(def), Dimension::kNone, interval, std::move(help));
}
KeySpec integer_key(std::string key, KeyDefault<std::int64_t> def, std::string_view interval, std::string help) {
  KeySpec s = table_row(std::move(key), ValueType::kInteger, std::move(def), std::move(help));
  set_interval(s, interval);
  return s;
}
KeySpec boolean_key(std::string key, KeyDefault<bool> def, std::string help) {
  return table_row(std::move(key), ValueType::kBool, std::move(def), std::move(help));
}
KeySpec string_key(std::string key, KeyDefault<std::string> def, std::string help) {
  return table_row(std::move(key), ValueType::kString, std::move(def), std::move(help));
}
KeySpec input_file_key(std::string key, std::string help) {
  KeySpec s = string_key(std::move(key), std::string(), std::move(help));
  s.input_file = true;
  return s;
}
KeySpec string_key(std::string key, KeyDefault<std::string> def, std::vector<std::string> choices, std::string help) {
  KeySpec s = table_row(std::move(key), ValueType::kString, std::move(def), std::move(help));
  s.choices = std::move(choices);
  return s;
}
KeySpec number_list_key(std::string key, KeyDefault<std::vector<double>> def, Dimension unit, std::string_view interval,
                        std::string help) {
  KeySpec s = table_row(std::move(key), ValueType::kNumberList, std::move(def), std::move(help));
  s.dimension = unit;
  set_interval(s, interval);
  return s;
}
KeySpec number_list_key(std::string key, KeyDefault<std::vector<double>> def, std::string_view interval,
                        std::string help) {
  return number_list_key(std::move(key), std::move(def), Dimension::kNone, interval, std::move(help));
}
KeySpec string_list_key(std::string key, KeyDefault<std::vector<std::string>> def, std::vector<std::string> choices,
                        std::string help) {
  KeySpec s = table_row(std::move(key), ValueType::kStringList, std::move(def), std::move(help));
  s.choices = std::move(choices);
  return s;
}

void Schema::add_kind(SceneKindSpec kind) { kinds_.push_back(std::move(kind)); }

const KeySpec* Schema::find(std::string_view key) const {
  for (const auto& k : keys_)
    if (k.key == key) return &k;
  return nullptr;
}

const SceneKindSpec* Schema::find_kind(std::string_view name) const {
  for (const auto& k : kinds_)
    if (k.name == name) return &k;
  return nullptr;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::vector<std::string> Schema::suggestions(std::string_view key, std::size_t max_count) const {
  // Compare whole paths and last components, so that a typo in either is found; accept a
  // distance of at most a third of the key's length (at least 2).
  const auto last = [](std::string_view s) {
    const auto p = s.rfind('.');
    return p == std::string_view::npos ? s : s.substr(p + 1);
  };
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const auto& k : keys_) {
    const std::size_t d = std::min(edit_distance(key, k.key),
                                   edit_distance(last(key), last(k.key)) + (edit_distance(key, k.key) > 0 ? 1 : 0));
    const std::size_t limit = std::max<std::size_t>(2, last(key).size() / 3);
    if (d <= limit) scored.emplace_back(d, k.key);
  }
  std::stable_sort(scored.begin(), scored.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::string> out;
  for (const auto& [d, k] : scored) {
    if (out.size() == max_count) break;
    out.push_back(k);
  }
  return out;
}

}  // namespace silo
