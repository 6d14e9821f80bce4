#pragma once
/// The names of an enumeration's values, declared once as an array in the order of the
/// enumerators (which must be the default 0, 1, ..., N - 1), so that the name a result file or
/// a log writes and the value a name parses back to come from one declaration and cannot drift.
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "silo/core/assert.hpp"

namespace silo {

/// The name of `value` in `names` (the array of an enumeration's names in enumerator order).
template <class Enum, std::size_t N>
constexpr std::string_view enum_name(const std::array<std::string_view, N>& names, Enum value) {
  const auto index = static_cast<std::size_t>(value);
  SILO_ASSERT(index < N, "an enumerator without a name in its names array");
  return names[index];
}

/// The enumerator named `name` in `names`, or nothing if no enumerator has that name.
template <class Enum, std::size_t N>
constexpr std::optional<Enum> enum_value(const std::array<std::string_view, N>& names, std::string_view name) {
  for (std::size_t i = 0; i < N; ++i)
    if (names[i] == name) return static_cast<Enum>(i);
  return std::nullopt;
}

}  // namespace silo
