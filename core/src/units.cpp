#include "silo/core/units.hpp"

#include <utility>

#include "silo/core/enum_names.hpp"

namespace silo {
namespace {

struct UnitRow {
  const char* name;
  double factor;  // to SI (angles: to degrees)
};

// First row of each table is the SI unit. Per-metre-of-thickness quantities accept both the
// "/m" spelling and the explicit "N/m per m" of the benchmark's tables, written N/m/m.
std::vector<UnitRow> rows(Dimension d) {
  switch (d) {
    case Dimension::kNone:
      return {{"1", 1.0}, {"-", 1.0}, {"%", 0.01}};
    case Dimension::kLength:
      return {{"m", 1.0}, {"mm", 1e-3}, {"cm", 1e-2}, {"km", 1e3}};
    case Dimension::kTime:
      return {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"min", 60.0}, {"h", 3600.0}};
    case Dimension::kVelocity:
      return {{"m/s", 1.0}, {"mm/s", 1e-3}, {"cm/s", 1e-2}};
    case Dimension::kAcceleration:
      return {{"m/s^2", 1.0}, {"m/s2", 1.0}};
    case Dimension::kAngle:
      return {{"deg", 1.0}, {"rad", 57.295779513082320876798}};
    case Dimension::kDensity:
      return {{"kg/m^3", 1.0}, {"kg/m3", 1.0}, {"t/m^3", 1e3}, {"g/cm^3", 1e3}};
    case Dimension::kUnitWeight:
      return {{"N/m^3", 1.0}, {"N/m3", 1.0}, {"kN/m^3", 1e3}, {"kN/m3", 1e3}};
    case Dimension::kPressure:
      return {{"Pa", 1.0}, {"kPa", 1e3}, {"MPa", 1e6}, {"GPa", 1e9}, {"bar", 1e5}};
    case Dimension::kStiffness:
      return {{"N/m/m", 1.0}, {"kN/m/m", 1e3}, {"MN/m/m", 1e6}, {"N/m^2", 1.0}, {"kN/m^2", 1e3}};
    case Dimension::kDamping:
      return {{"N s/m/m", 1.0}, {"kN s/m/m", 1e3}, {"Ns/m/m", 1.0}, {"kNs/m/m", 1e3}};
    case Dimension::kMassRate:
      return {{"kg/s/m", 1.0}, {"t/s/m", 1e3}, {"t/h/m", 1e3 / 3600.0}};
    case Dimension::kForce:
      return {{"N/m", 1.0}, {"kN/m", 1e3}, {"MN/m", 1e6}};
    case Dimension::kTorque:
      return {{"N m/m", 1.0}, {"kN m/m", 1e3}};
  }
  return {};
}

}  // namespace

std::string_view dimension_name(Dimension d) {
  static constexpr std::array<std::string_view, 14> kNames{
      "dimensionless", "length",   "time",      "velocity", "acceleration", "angle", "density",
      "unit_weight",   "pressure", "stiffness", "damping",  "mass_rate",    "force", "torque"};
  return enum_name(kNames, d);
}

std::string_view si_unit(Dimension d) {
  static const std::pair<Dimension, const char*> table[] = {
      {Dimension::kNone, ""},           {Dimension::kLength, "m"},           {Dimension::kTime, "s"},
      {Dimension::kVelocity, "m/s"},    {Dimension::kAcceleration, "m/s^2"}, {Dimension::kAngle, "deg"},
      {Dimension::kDensity, "kg/m^3"},  {Dimension::kUnitWeight, "N/m^3"},   {Dimension::kPressure, "Pa"},
      {Dimension::kStiffness, "N/m/m"}, {Dimension::kDamping, "N s/m/m"},    {Dimension::kMassRate, "kg/s/m"},
      {Dimension::kForce, "N/m"},       {Dimension::kTorque, "N m/m"}};
  for (const auto& [dim, unit] : table)
    if (dim == d) return unit;
  return "";
}

std::vector<std::string> accepted_units(Dimension d) {
  std::vector<std::string> out;
  for (const auto& r : rows(d)) out.emplace_back(r.name);
  return out;
}

bool unit_factor(Dimension d, std::string_view unit, double* factor) {
  for (const auto& r : rows(d)) {
    if (unit == r.name) {
      *factor = r.factor;
      return true;
    }
  }
  return false;
}

}  // namespace silo
