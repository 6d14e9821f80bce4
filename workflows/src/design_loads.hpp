#pragma once
/// What a design reads from one case's FEM and analytic results: the wall normal pressure
/// profiles (FEM, EN 1991-4's envelope of its load cases, the slice method) after filling and
/// in discharge, their maxima in each zone of the wall, and the flow pattern.
///
/// Zones (docs/design.md): the vertical wall above the transition band, the band of half-height
/// design.transition_band x d_c around the hopper-to-wall junction, and the hopper below it; a
/// flat-bottomed silo has the vertical wall only.
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "design_plan.hpp"

namespace silo::cli {

enum class Zone { kWall, kTransition, kHopper };
inline constexpr std::array<Zone, 3> kZones = {Zone::kWall, Zone::kTransition, Zone::kHopper};
const char* zone_name(Zone z);  ///< "wall", "transition", "hopper"

/// A wall normal pressure profile, points from top to bottom as the result holds them.
struct PressureProfile {
  std::vector<double> z;  ///< height above the outlet, m
  std::vector<double> p;  ///< normal pressure on the wall, Pa
  bool empty() const { return z.empty(); }
};

/// The FEM's mesh-objective wall loads: the pressure averaged over windows of fixed length along
/// the wall (fem/include/silo/fem/wall_windows.hpp says why a pointwise pressure next to the
/// transition's corner or the outlet edge is not a design quantity).
struct WindowProfile {
  std::vector<double> z0, z1;   ///< heights of each window's ends, m
  std::vector<double> p;        ///< mean normal pressure over the window, Pa
  std::vector<bool> hopper;     ///< the window lies on the hopper wall
  std::vector<double> covered;  ///< length of the window in contact with the solid, m
  bool empty() const { return p.empty(); }
};

using ZoneValues = std::array<double, 3>;  ///< per Zone, NaN where the case has no such zone
inline ZoneValues no_zone_values() { return {NAN, NAN, NAN}; }

/// The largest pressure of `p` in each zone of case `c` (NaN for a zone with no point).
ZoneValues zone_maxima(const PressureProfile& p, const DesignCase& c, double band);
/// The same over the FEM's windows, each in the zone of its centre.
ZoneValues zone_maxima(const WindowProfile& w, const DesignCase& c, double band);

/// The profiles of one state (filled or discharge) of one case at one material.
struct StateLoads {
  PressureProfile fem, en, slice;
  PressureProfile fem_left;        ///< the left wall of a full model (an eccentric case), else empty
  WindowProfile fem_windows;       ///< empty when the FEM wrote none (a filling-only run)
  WindowProfile fem_left_windows;  ///< the left wall's, a full model's (an eccentric case), else empty
  WindowProfile en_windows;        ///< EN's envelope averaged over the FEM's windows
  /// The maxima compared: the largest window mean of the FEM and of EN over the same windows
  /// (both pointwise when the FEM wrote no windows), of the worse wall when the FEM models two;
  /// the slice method's pointwise.
  ZoneValues fem_max = no_zone_values(), en_max = no_zone_values(), slice_max = no_zone_values();
  ZoneValues fem_peak = no_zone_values();  ///< the FEM's pointwise maxima, mesh dependent at a corner
  ZoneValues en_peak = no_zone_values();   ///< EN's pointwise maxima
  double fem_wall_force = NAN;             ///< normal force on one vertical wall (the worse), N/m (the FEM's resultant)
  double en_wall_force = NAN;              ///< EN's envelope integrated over the vertical wall, N/m
};

struct CaseLoads {
  bool ok = false;
  std::string note;
  StateLoads filled, discharge;
  double unit_weight = NAN;    ///< gamma of the FEM run, N/m^3
  bool converged = false;      ///< every FEM load step (and gate increment) converged
  double fem_mass_flow = NAN;  ///< the FEM discharge's classification: 1 mass flow, 0 not, NaN no discharge
  double fem_k = NAN;          ///< the FEM's own lateral ratio k_global (vertical wall, middle 80 %)
  std::string en_slenderness;  ///< EN 1991-4 class of h_c/d_c
  /// EN 1991-4 5.2.4's large-eccentricity discharge applies (e_o > 0.25 d_c, slender) and is
  /// not implemented: EN's discharge loads here do not cover it.
  bool en_large_eccentricity = false;
  bool en_hopper_missing = false;  ///< an asymmetric hopper: EN's hopper loads are not computed
  /// EN 1991-4's patch-load factors (5.2.1.2, 5.2.2.2; en_patch_load), recorded by the analytic
  /// stage but not in the zone maxima: a plane section has no circumferential patch.
  double en_patch_c_pf = NAN, en_patch_c_pe = NAN;
};

/// Reads a case's FEM and analytic results (nominal or varied material). A run that failed or a
/// result without the expected profiles leaves ok false with the reason in note.
CaseLoads read_case_loads(const std::filesystem::path& fem_result, const std::filesystem::path& analytic_result,
                          const DesignCase& c, double band, bool discharge);

/// The hopper half-angle, deg, below which Jenike's criterion predicts mass flow in a plane
/// (wedge) hopper of this material, or a conical one (fem::jenike_mass_flow_limit).
double jenike_limit_deg(double phi_i_deg, double phi_w_deg, bool conical = false);

/// "mass" or "funnel": Jenike's prediction for the case (a flat bottom: funnel). An eccentric
/// case's asymmetric hopper flows in mass flow only if both walls do: its shallower wall, of
/// half-angle atan((d_c/2 + e_o - B/2) / h_t), decides.
std::string predicted_flow_pattern(const DesignCase& c, double phi_i_deg, double phi_w_deg);

}  // namespace silo::cli
