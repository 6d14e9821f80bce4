#pragma once
/// Model versions. Each module declares one (this file for core; silo/dem/model_version.hpp,
/// silo/fem/model_version.hpp, silo/calibration/model_version.hpp for the engines) and bumps it
/// in the commit that changes what a run of the same scene, seeds and threads writes: its numbers
/// (a new contact law, a fixed integration step, another fit) or its contents (a new scalar or
/// dataset, which a cached result would lack). A change that keeps every number and dataset (a
/// refactor, a speed-up that is bit-identical, a message, a plot) keeps the version.
///
/// `silo pipeline` keys its stage cache on these versions and on the effective scene, not on
/// the silo version or the git commit (workflows/src/stage_cache.hpp): an upgrade then reruns
/// only the stages whose numbers can have changed, and an hour-long DEM ensemble is reused
/// across commits that did not touch what it computes.
namespace silo {

/// core/: the silo theories (Janssen, EN 1991-4, hoppers, the slice method), the Janssen and
/// Beverloo fits, units and the macro material file that the engines read and write.
inline constexpr const char* kCoreModelVersion = "core/2";

}  // namespace silo
