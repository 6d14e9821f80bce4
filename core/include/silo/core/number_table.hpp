#pragma once
/// A TOML table of named numbers (the macro material's [material], the disc material's
/// [discs]): parsed once here, so that every such file refuses bad input the same way.
#include <optional>
#include <string>
#include <vector>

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

}  // namespace silo
