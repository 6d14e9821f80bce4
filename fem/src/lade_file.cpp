#include "silo/fem/lade_file.hpp"

#include <algorithm>
#include <string>

#include <fmt/format.h>

#include "silo/core/error.hpp"
#include "silo/core/number_table.hpp"
#include "silo/core/text_file.hpp"

namespace silo::fem {

const std::vector<LadeKey>& lade_keys() {
  using P = LadeParameters;
  static const std::vector<LadeKey> keys = {
      {"collapse_modulus", &P::collapse_modulus, true},
      {"collapse_exponent", &P::collapse_exponent, true},
      {"eta1", &P::eta1, true},
      {"yield_exponent", &P::yield_exponent, true},
      {"potential_s", &P::potential_s, true},
      {"potential_r", &P::potential_r, true},
      {"potential_t", &P::potential_t, true},
      {"hardening_alpha", &P::hardening_alpha, true},
      {"hardening_beta", &P::hardening_beta, true},
      {"peak_work_coefficient", &P::peak_work_coefficient, true},
      {"peak_work_exponent", &P::peak_work_exponent, true},
      {"attraction", &P::attraction, false},
  };
  return keys;
}

LadeParameters read_lade_file(const std::filesystem::path& path) {
  const std::string origin = path.string();
  const auto text = read_text_file(path);
  if (!text)
    throw InputError(
        fmt::format("{}: no such Lade material file (allowed: a TOML file with a [lade] table of "
                    "Lade's constants, for example data/materials/table1_sand_lade.toml)",
                    origin));
  std::vector<std::string> names;
  for (const auto& k : lade_keys()) names.push_back(k.key);
  const NumberTable t = parse_number_table(*text, origin, "lade", names);
  LadeParameters p;
  if (t.name) p.name = *t.name;
  for (const auto& e : t.numbers) {
    const auto k =
        std::find_if(lade_keys().begin(), lade_keys().end(), [&](const LadeKey& c) { return e.key == c.key; });
    p.*(k->field) = e.value;
  }
  for (const auto& k : lade_keys())
    if (k.required &&
        std::none_of(t.numbers.begin(), t.numbers.end(), [&](const NumberTableEntry& e) { return e.key == k.key; }))
      throw InputError(
          fmt::format("{}: [lade] lacks {} (every constant of Lade's model but the attraction is "
                      "required; they have no defaults)",
                      origin, k.key));
  const LadeParameterError err = lade_parameter_error(p);
  if (!err.key.empty()) {
    const auto bad =
        std::find_if(t.numbers.begin(), t.numbers.end(), [&](const NumberTableEntry& e) { return e.key == err.key; });
    const int line = bad == t.numbers.end() ? 0 : bad->line;
    const double value = bad == t.numbers.end() ? 0.0 : bad->value;
    throw InputError(
        fmt::format("{}:{}: lade.{} = {} is out of range (allowed: {})", origin, line, err.key, value, err.allowed));
  }
  return p;
}

}  // namespace silo::fem
