#pragma once
/// The stage cache of `silo pipeline`: what a stage's key is made of, and who computed a result
/// that the cache hands back.
///
/// A stage's result is determined by its effective scene (every key's value, defaults included),
/// its seeds, its threads per run (a DEM run's force sums depend on them) and the numbers of the
/// code it runs through. The last is the model version of each module the kind uses
/// (silo/core/model_version.hpp), not the silo version or the git commit: an upgrade that does
/// not touch a stage's numbers reuses its cached result.
#include <filesystem>
#include <iosfwd>
#include <string>

#include "silo/core/scene.hpp"

namespace silo::cli {

/// The runners' own model version: what workflows/ adds to every kind's numbers (the ensemble's
/// mean, sd and band, ensemble.cpp). Bumped by the rule of silo/core/model_version.hpp.
inline constexpr const char* kRunnersModelVersion = "runners/1";

/// "models=core/2,runners/1,dem/1,result-format/1\n": the versions of the code a scene of `kind`
/// runs through (a calibration: its search, the DEM lab and the DEM engine). Throws InputError
/// for a kind that is not an engine's.
std::string model_versions_key(const std::string& kind);

/// The scene's part of a stage key: "key = value" of every entry of the effective configuration,
/// sorted by key; not the scene's origin (the folder it was read from) nor the line each value
/// came from, which change no number; for a DEM scene with dem.discharge.enabled = false, not the
/// discharge's other options either.
std::string scene_key_text(const Scene& scene);

/// The part of a DEM stage's key that stands for the discs it runs (dem.discs_file): a hash of the
/// discs' values, not of the file's text, whose comments name the calibration's own key (which
/// changes with anything the calibration reads, a fill test's conditions say, discs or not).
/// Throws InputError for a file that does not parse.
std::string discs_key_text(const std::filesystem::path& discs_file);

/// "silo 0.1.0, commit 1a2b3c4" from a result file's /provenance; "unknown" when it has none.
std::string computed_by(const std::filesystem::path& result);

/// The one writer of a stage: an exclusive flock(2) on `file` (cache/<stage>-<key>.lock), held
/// from before the cache is looked at until the stage's result is published. The descriptor is
/// inherited by the stage's processes (not close-on-exec), so the lock is held while any of them
/// lives, also after a pipeline killed outright; the kernel drops it when the last one ends.
/// A pipeline that finds it held says by whom (the pid in the file) and waits, then finds the
/// other's result in the cache. Throws Interrupted on a stop signal while waiting (StopSignals).
class StageLock {
 public:
  StageLock(const std::filesystem::path& file, const std::string& stage, std::ostream& log);
  ~StageLock();
  StageLock(const StageLock&) = delete;
  StageLock& operator=(const StageLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace silo::cli
