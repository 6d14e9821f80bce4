#include "silo/core/lateral_pressure_ratio.hpp"
#include "silo/core/units.hpp"

#include <cmath>
#include <numbers>

namespace silo {
double en_lateral_pressure_ratio(double phi_i_deg) { return 1.1 * (1.0 - std::sin(phi_i_deg * kDeg)); }

LateralPressureRatio lateral_pressure_ratio(const MacroMaterial& m) {
  if (m.k_janssen > 0.0) return {m.k_janssen, LateralRatioSource::kMeasuredJanssen};
  if (m.k0 > 0.0) return {1.1 * m.k0, LateralRatioSource::kMeasuredK0};
  return {en_lateral_pressure_ratio(m.phi_deg), LateralRatioSource::kFrictionAngle};
}

}  // namespace silo
