#pragma once
/// A validated "fem" scene turned into the solver's plain options (parsed at the edge, once).
#include "silo/core/macro_material.hpp"
#include "silo/core/scene.hpp"
#include "silo/fem/dynamic_discharge.hpp"
#include "silo/fem/silo_discharge.hpp"
#include "silo/fem/silo_fill.hpp"

namespace silo::fem {

/// Throws InputError (naming key, value and allowed range) for cross-key problems: an outlet
/// not narrower than the silo, a hopper reaching the top, a fill above the walls, both or
/// neither of solid.unit_weight and solid.density.
FillOptions fill_options(const Scene& scene);
/// Refuses fem.loading.agitated_depth_from = "fill_test" when no material file gave the fill
/// test's readings (a run's check; a pipeline's pre-check has no material file yet).
void check_fill_test_source(const Scene& scene, const FillOptions& o);

/// fem.analysis = "fill_discharge" (filling then discharge) or "fill".
bool discharge_requested(const Scene& scene);
/// The fem.discharge.* keys.
DischargeOptions discharge_options(const Scene& scene);
/// fem.analysis = "fill_discharge" with fem.discharge.mode = "dynamic".
bool dynamic_discharge_requested(const Scene& scene);
/// The fem.discharge.dynamic.* keys and the solver's, checked across keys (dt and t_open at
/// most end_time; a dynamic mode needs fem.analysis = "fill_discharge" and the held gate).
DynamicDischargeOptions dynamic_discharge_options(const Scene& scene);

/// Puts a calibrated macro material (what calibration/ writes) into the options unchanged:
/// gamma = density g, phi, psi, c, wall friction, repose (heap slope), Janbu N, n, p_a, nu.
/// Janbu elasticity is switched on; the plasticity model is kept. K0 and k_janssen are
/// outputs of the FEM, not inputs, and are not read.
void apply_macro_material(const MacroMaterial& m, FillOptions& o);

}  // namespace silo::fem
