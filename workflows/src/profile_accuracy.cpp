#include "profile_accuracy.hpp"

#include <fmt/format.h>

#include "silo/core/error.hpp"
#include "silo/core/number_table.hpp"
#include "silo/core/text_file.hpp"
#include "silo/embedded.hpp"

namespace silo::cli {

const std::vector<std::string>& profile_accuracy_keys() {
  static const std::vector<std::string> keys{"phi_i_difference_deg",
                                             "flow_rate_relative",
                                             "flow_rate_se_relative",
                                             "jammed_fraction_quick",
                                             "jammed_fraction_full",
                                             "dem_filled_rms_relative",
                                             "dem_t1_rms_relative",
                                             "fem_filled_rms_relative",
                                             "fem_discharge_rms_relative",
                                             "members_rms_relative",
                                             "fem_fill_numerics_rms_relative",
                                             "fem_fill_material_rms_relative",
                                             "filled_verdict_agrees",
                                             "time_ratio",
                                             "quick_wall_s",
                                             "full_wall_s"};
  return keys;
}

std::optional<std::string> read_profile_accuracy(const Scene& pipe, const std::string& profile,
                                                 const std::filesystem::path& pipeline_file, bool embedded,
                                                 const std::string& origin) {
  const std::string key = fmt::format("pipeline.{}.accuracy", profile);
  const std::string ref = pipe.string(key);
  if (ref.empty()) return std::nullopt;
  std::optional<std::string> text;
  std::string where;
  if (embedded) {
    const std::string rel = (std::filesystem::path("pipelines") / ref).lexically_normal().string();
    for (const auto& [path, content] : embedded::data_files)
      if (path == rel) text = std::string(content);
    where = "<embedded data/" + rel + ">";
  } else {
    const std::filesystem::path p = (pipeline_file.parent_path() / ref).lexically_normal();
    text = read_text_file(p);
    where = p.string();
  }
  if (!text)
    throw InputError(
        fmt::format("{}: {}: '{}' not found (looked for {}; allowed: a file written by "
                    "bench/profile_trade.py --toml, relative to the pipeline file)",
                    origin, key, ref, where));
  parse_number_table(*text, where, "profile_accuracy", profile_accuracy_keys());
  return text;
}

}  // namespace silo::cli
