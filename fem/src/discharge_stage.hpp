#pragma once
// What the quasi-static (fem/silo_discharge.hpp) and the dynamic discharge
// (fem/dynamic_discharge.hpp) do alike to a filled model: switch to the discharge's material,
// and classify the flow of a velocity field. Internal to fem/.
#include <iosfwd>

#include <Eigen/Core>

#include "silo/fem/silo_discharge.hpp"
#include "silo/fem/solid_model.hpp"

namespace silo::fem {

// The filling's material with the discharge's dilatancy (at most phi) and cohesion, where the
// options give them (DischargeOptions::psi, ::cohesion).
void use_discharge_material(SolidModel& model, const FillOptions& fill, const DischargeOptions& o);

// The flow of velocity v, given per unit gate speed (discharge_flow.hpp), classified into res:
// flow ratios, flowing elements, wall flow, effective transition, mass flow, channel boundary,
// and for a compression-only gate whether the solid hangs over the outlet.
void classify_flow(const SolidModel& model, const Eigen::VectorXd& v, const SiloMeshOptions& m,
                   const DischargeOptions& o, DischargeResult& res, std::ostream* log);

}  // namespace silo::fem
