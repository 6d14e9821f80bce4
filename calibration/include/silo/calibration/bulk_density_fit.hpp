#pragma once
/// The bulk density of a specimen from its oedometer curve: particle density x solid fraction
/// (sum of the particle areas / box area, 2D) at a chosen vertical stress of the loading branch.
/// The FEM reads this density unchanged as the weight of the stored solid.
#include "silo/calibration/curves.hpp"

namespace silo::calibration {

/// True if the curve carries what bulk_density_at needs (solid fractions and a particle density).
bool has_bulk_density(const OedometerCurve& curve);

/// rho_b = rho_s nu at sigma_v = `stress` (Pa) on the loading branch, kg/m^3 (typical 1335 for
/// the Table 3 cobbles at 10 kPa); nu linearly interpolated between the two points around it.
/// stress <= the first point's sigma_v (0 included): the first loading point, the loosest state
/// of the test (a silo fill is poured, so its low-stress state is the representative one).
/// Throws InputError if the curve has no solid fraction, sizes differ, or `stress` is above the
/// largest sigma_v of the curve.
double bulk_density_at(const OedometerCurve& curve, double stress);

}  // namespace silo::calibration
