#pragma once
// The discharge phase of a DEM run (scenes with dem.discharge.enabled = true): called by
// run_dem_scene after the filled-state report, it opens the gate, discharges and writes the
// series /series/discharge, the profiles /profiles/t_<instant>/... (and /profiles/discharge/...
// for t = 1 s), the fields /fields/velocity/t_<instant> and /fields/flow_channel/t_<instant>, and
// the discharge scalars.
#include <ostream>

#include "silo/core/result_store.hpp"
#include "silo/core/scene.hpp"
#include "silo/core/wall_profile.hpp"
#include "silo/dem/dem_options.hpp"
#include "silo/dem/engine.hpp"

namespace silo::cli {

struct FilledState {
  WallPressureProfile mean_cg;  ///< coarse-grained mean wall pressure of the filled state
  WallPressureProfile left_cg, right_cg;  ///< the same, each wall
  double porosity = 0.0;        ///< of the filled state
  double surface_height = 0.0;  ///< H0, m
};

/// True if the scene asks for a discharge.
bool discharge_enabled(const Scene& scene);

/// Runs the discharge; returns true if the outlet jammed.
bool run_dem_discharge(const Scene& scene, const dem::DemOptions& o, dem::Engine& eng, const FilledState& filled,
                       ResultWriter& out, std::ostream& log);

}  // namespace silo::cli
