#pragma once
/// A TOML table of named numbers (the macro material's [material], the disc material's
/// [discs]): parsed once here, so that every such file refuses bad input the same way.
#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "silo/core/error.hpp"

namespace silo {

struct NumberTableEntry {
  std::string key;
  int line = 0;
  double value = 0.0;
};

struct NumberTable {
  std::optional<std::string> name;        ///< the table's `name`, if given
  std::vector<NumberTableEntry> numbers;  ///< in file order
};

/// The table `table` of a TOML text: an optional string `name` and numbers under `keys`.
/// Throws InputError naming `origin`, the line and the key for a syntax error, a missing table,
/// a name that is not a string, an unknown key (listing the allowed ones) or a value that is
/// not a number. Range checks are the caller's (each key has its own).
NumberTable parse_number_table(const std::string& text, const std::string& origin, const std::string& table,
                               const std::vector<std::string>& keys);

/// One numeric key of a record's table (a field of `Record`), declared once for its reader, its
/// writers and its range check: allowed min < value (min_exclusive) or min <= value, and, when
/// max is finite, value <= max (max_inclusive) or value < max.
template <class Record>
struct NumberKey {
  const char* key;
  double Record::*field;
  double min, max;
  bool min_exclusive, max_inclusive;
  const char* unit;  ///< "" dimensionless
  const char* help;

  bool allows(double v) const { return (min_exclusive ? v > min : v >= min) && (max_inclusive ? v <= max : v < max); }
  /// "0 < value <= 1 m", as the error messages and the writers' notes say it.
  std::string range_text() const {
    const std::string lo = fmt::format("{} {} value", min, min_exclusive ? "<" : "<=");
    if (max == std::numeric_limits<double>::infinity()) return lo;
    return fmt::format("{} {} {}{}", lo, max_inclusive ? "<=" : "<", max, unit[0] ? std::string(" ") + unit : "");
  }
};

/// The record of table `table` in a TOML text: `name` and the numbers of `keys`, each range
/// checked; keys not given keep the Record's defaults. Throws InputError naming `origin`, the
/// line, the key, the value and the allowed range.
template <class Record>
Record parse_number_record(const std::string& text, const std::string& origin, const std::string& table,
                           const std::vector<NumberKey<Record>>& keys) {
  std::vector<std::string> names;
  for (const auto& k : keys) names.push_back(k.key);
  const NumberTable t = parse_number_table(text, origin, table, names);
  Record r;
  if (t.name) r.name = *t.name;
  for (const auto& e : t.numbers) {
    const auto spec =
        std::find_if(keys.begin(), keys.end(), [&](const NumberKey<Record>& k) { return e.key == k.key; });
    if (!spec->allows(e.value))
      throw InputError(fmt::format("{}:{}: {}.{} = {} is out of range (allowed: {})", origin, e.line, table, e.key,
                                   e.value, spec->range_text()));
    r.*(spec->field) = e.value;
  }
  return r;
}

}  // namespace silo
