#pragma once
/// Physical dimensions of scene keys and the unit names accepted for each. Inside the
/// program everything is SI per metre of thickness (docs/architecture.md, core/); files
/// may name other units, converted once here. Angles are degrees in files, radians inside.
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

namespace silo {

/// Standard gravity, m/s^2: the benchmark's g and every engine's default.
inline constexpr double kGravity = 9.81;

/// One degree in radians: angle_rad = angle_deg * kDeg (angles are degrees in files, radians inside).
inline constexpr double kDeg = std::numbers::pi / 180.0;

enum class Dimension {
  kNone,          ///< dimensionless (ratios, coefficients, counts)
  kLength,        ///< m
  kTime,          ///< s
  kVelocity,      ///< m/s
  kAcceleration,  ///< m/s^2
  kAngle,         ///< deg in files, rad inside
  kDensity,       ///< kg/m^3
  kUnitWeight,    ///< N/m^3
  kPressure,      ///< Pa
  kStiffness,     ///< N/m per m of thickness (contact stiffness of a rod)
  kDamping,       ///< N s/m per m of thickness
  kMassRate,      ///< kg/s per m of thickness
  kForce,         ///< N per m of thickness
  kTorque,        ///< N m per m of thickness
};

/// Name used in `<name>_unit` keys and in `silo schema`, e.g. "stiffness".
std::string_view dimension_name(Dimension d);
/// The SI unit the program works in, e.g. "N/m/m".
std::string_view si_unit(Dimension d);
/// Every unit name accepted for d, SI first.
std::vector<std::string> accepted_units(Dimension d);
/// Factor f such that value_in_si = f * value_in_unit; false if the unit is not accepted.
/// Angles: the factor converts to degrees (the file convention), not to radians.
bool unit_factor(Dimension d, std::string_view unit, double* factor);

}  // namespace silo
