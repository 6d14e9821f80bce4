#pragma once
// The discharge phase of a DEM run (scenes with dem.discharge.enabled = true): called by
// run_dem_scene after the filled-state report, it opens the gate, discharges and writes the
// series /series/discharge, the profiles /profiles/t_<instant>/... (and /profiles/discharge/...
// for t = 1 s), the fields /fields/velocity/t_<instant> and /fields/flow_channel/t_<instant>, and
// the discharge scalars. What is written is recorded and reduced in dem/ (discharge_record.hpp).
#include <ostream>

#include "silo/core/result_store.hpp"
#include "silo/core/scene.hpp"
#include "silo/dem/dem_options.hpp"
#include "silo/dem/discharge_record.hpp"
#include "silo/dem/discharge_run_options.hpp"
#include "silo/dem/engine.hpp"

namespace silo::cli {

/// True if the scene asks for a discharge.
bool discharge_enabled(const Scene& scene);

/// Writes what a discharge recorded (series, flow rates, scalars, instants) for either engine;
/// `end` is the discs when the discharge stopped.
void report_discharge(const dem::DischargeRunOptions& d, const dem::DemOptions& o,
                      const dem::DischargeRecorder& recorder, const dem::DischargeSummary& sum,
                      const dem::FilledReference& filled, const dem::Particles& end, ResultWriter& out,
                      std::ostream& log);

/// Runs the discharge; returns true if the outlet jammed.
bool run_dem_discharge(const dem::DischargeRunOptions& d, const dem::DemOptions& o, dem::Engine& eng,
                       const dem::FilledReference& filled, ResultWriter& out, std::ostream& log);

}  // namespace silo::cli
