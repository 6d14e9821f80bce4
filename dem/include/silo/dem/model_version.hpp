#pragma once
/// The DEM engine's model version (the rule: silo/core/model_version.hpp): the contact laws,
/// integration, walls, filling, discharge and probes of dem/, and what the DEM runner
/// (workflows/src/run_dem.cpp, run_dem_discharge.cpp) derives from them.
namespace silo::dem {

inline constexpr const char* kModelVersion = "dem/1";

}  // namespace silo::dem
