#include "stage_cache.hpp"

#include <fmt/format.h>

#include "silo/calibration/dem_virtual_lab.hpp"
#include "silo/calibration/model_version.hpp"
#include "silo/core/error.hpp"
#include "silo/core/model_version.hpp"
#include "silo/core/result_store.hpp"
#include "silo/dem/model_version.hpp"
#include "silo/fem/model_version.hpp"

namespace silo::cli {

std::string model_versions_key(const std::string& kind) {
  std::string engines;
  if (kind == "dem") engines = dem::kModelVersion;
  else if (kind == "fem") engines = fem::kModelVersion;
  else if (kind == "calibration")
    engines = fmt::format("{},{},{}", calibration::kModelVersion, calibration::kDemLabVersion, dem::kModelVersion);
  else if (kind != "analytic")  // the analytic theories are core's
    throw InputError(fmt::format("no model version for scenes of kind '{}' (allowed: analytic, calibration, dem, fem)", kind));
  return fmt::format("models={},{}{}{},result-format/{}\n", kCoreModelVersion, kRunnersModelVersion,
                     engines.empty() ? "" : ",", engines, kResultFormatVersion);
}

std::string scene_key_text(const Scene& scene) {
  std::string out;
  for (const auto& [key, entry] : scene.entries()) out += key + " = " + format_value(entry.value) + "\n";
  return out;
}

std::string computed_by(const std::filesystem::path& result) {
  try {
    const ResultReader r(result);
    const auto p = r.attributes_as_text("/provenance");
    const auto version = p.find("version"), commit = p.find("git_commit");
    if (version == p.end() && commit == p.end()) return "unknown";
    return fmt::format("silo {}, commit {}", version == p.end() ? "?" : version->second,
                       commit == p.end() ? "?" : commit->second);
  } catch (const InputError&) {
    return "unknown";
  }
}

}  // namespace silo::cli
