#include "stage_cache.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ostream>

#include <fmt/format.h>

#include "child_run.hpp"
#include "pipeline.hpp"

#include "silo/calibration/dem_virtual_lab.hpp"
#include "silo/calibration/model_version.hpp"
#include "silo/core/error.hpp"
#include "silo/core/model_version.hpp"
#include "silo/core/result_store.hpp"
#include "silo/dem/disc_material.hpp"
#include "silo/dem/model_version.hpp"
#include "silo/fem/model_version.hpp"

namespace silo::cli {

std::string model_versions_key(const std::string& kind) {
  std::string engines;
  if (kind == "dem")
    engines = dem::kModelVersion;
  else if (kind == "fem")
    engines = fem::kModelVersion;
  else if (kind == "calibration")
    engines = fmt::format("{},{},{}", calibration::kModelVersion, calibration::kDemLabVersion, dem::kModelVersion);
  else if (kind != "analytic")  // the analytic theories are core's
    throw InputError(
        fmt::format("no model version for scenes of kind '{}' (allowed: analytic, calibration, dem, fem)", kind));
  return fmt::format("models={},{}{}{},result-format/{}\n", kCoreModelVersion, kRunnersModelVersion,
                     engines.empty() ? "" : ",", engines, kResultFormatVersion);
}

std::string scene_key_text(const Scene& scene) {
  // A DEM scene that does not discharge is not shaped by the discharge's options: leaving them
  // out keeps a filling's key (and its cached ensemble) when a discharge option is added.
  const auto it = scene.entries().find("dem.discharge.enabled");
  const bool discharges = it == scene.entries().end() || it->second.value == Value(true);
  std::string out;
  for (const auto& [key, entry] : scene.entries()) {
    if (!discharges && key.rfind("dem.discharge.", 0) == 0 && key != "dem.discharge.enabled") continue;
    // A centred outlet is what every scene was before the key existed (the DEM takes no other):
    // leaving it out keeps those keys, and the DEM's cached ensembles.
    if (key == "geometry.outlet_offset" && entry.value == Value(0.0)) continue;
    out += key + " = " + format_value(entry.value) + "\n";
  }
  return out;
}

std::string discs_key_text(const std::filesystem::path& discs_file) {
  return content_hash(dem::disc_material_toml(dem::read_disc_material_toml(discs_file), ""));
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

namespace {

// The pid the holder wrote into the lock file ("" if none yet).
std::string holder_of(int fd) {
  char buf[32] = {};
  const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
  std::string s = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

StageLock::StageLock(const std::filesystem::path& file, const std::string& stage, std::ostream& log) {
  fd_ = open(file.c_str(), O_RDWR | O_CREAT, 0644);  // no O_CLOEXEC: the stage's processes hold it too
  if (fd_ < 0)
    throw RunError(fmt::format("stage {}: cannot open its lock {}: {}", stage, file.string(), std::strerror(errno)));
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    if (errno != EWOULDBLOCK) {
      const int e = errno;
      close(fd_);
      throw RunError(fmt::format("stage {}: cannot lock {}: {}", stage, file.string(), std::strerror(e)));
    }
    const std::string pid = holder_of(fd_);
    log << fmt::format("stage {} is being computed by another silo (pid {}, lock {}): waiting for it\n", stage,
                       pid.empty() ? "unknown" : pid, file.string())
        << std::flush;
    while (flock(fd_, LOCK_EX) != 0) {  // a stop signal interrupts the wait (EINTR)
      const int e = errno, sig = stop_signal();
      if (e == EINTR && !sig) continue;
      close(fd_);
      if (sig) throw Interrupted(sig, "pipeline, waiting for stage " + stage);
      throw RunError(fmt::format("stage {}: cannot lock {}: {}", stage, file.string(), std::strerror(e)));
    }
  }
  const std::string me = fmt::format("{}\n", getpid());
  if (ftruncate(fd_, 0) != 0 || pwrite(fd_, me.data(), me.size(), 0) < 0) {
    // The pid is only for the message of a waiting pipeline; the lock holds without it.
  }
}

StageLock::~StageLock() {
  if (fd_ >= 0) close(fd_);  // releases the lock once the stage's processes have ended too
}

}  // namespace silo::cli
