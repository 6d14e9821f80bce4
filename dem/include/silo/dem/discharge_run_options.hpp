#pragma once
/// The options of a silo discharge (the [dem.discharge] keys, discharge_schema.hpp), built once
/// from a validated Scene as dem_options builds the rest of a DEM scene's.
#include <vector>

#include "silo/core/scene.hpp"
#include "silo/dem/discharge.hpp"
#include "silo/dem/walls.hpp"

namespace silo::dem {

struct DischargeRunOptions {
  bool enabled = false;           ///< dem.discharge.enabled: discharge after the filled-state probes
  DischargeOptions process;       ///< the gate, the removal and when to stop (discharge.hpp)
  double flowing_speed = 0.05;    ///< a velocity cell flows above this mean speed, m/s
  double channel_fraction = 0.5;  ///< relative channel: a cell flows at this fraction of its row's centre-line descent
  double cell = 0.2;              ///< side of the velocity field's cells, m
  double profile_window = 0.1;    ///< an instant t averages the samples in [t, t + window), s
  double rate_window = 0.2;       ///< the flow-rate series differences over this, s
  std::vector<double> instants;   ///< s after the gate opens, ascending
};

/// Throws InputError (through scene.error) for a discharge without an outlet or an instant
/// before the gate opens, when the discharge is enabled (a disabled one is not checked).
DischargeRunOptions discharge_run_options(const Scene& scene, const SiloGeometry& silo);

}  // namespace silo::dem
