#pragma once
/// Hopper pressures: the general hopper equation of EN 1991-4 section 6 with filling and
/// discharge F values, and the Walker-type plane wedge slice. x is measured up from the apex.
///
/// Slice balance (derived in hopper.cpp; docs/models.md "Hoppers"):
///   x dp_v/dx = -gamma x + n p_v,  n = S (F (1 + mu cot beta) - 1),  S = 1 wedge, S = 2 cone,
/// solved by p_v = gamma h/(n-1) [(x/h) - (x/h)^n] + p_vft (x/h)^n (EN eq. 6.2).
/// For the cone this is EN's n = S(1-b) mu cot beta (filling, eq. 6.8) and
/// S(F mu cot beta + F) - 2 (discharge); for the wedge the filling form still agrees, but the
/// discharge "- 2" does not: we use the derived "- S" form (the printed "- 2" gives n = -1 for a
/// frictionless fluid in a wedge, p_v ~ 1/x at the apex).

#include <string>

namespace silo {

enum class HopperShape { kWedge, kCone };

struct HopperParams {
  HopperShape shape = HopperShape::kWedge;
  double height = 8.0;        ///< h_h, apex to transition, m (the apex lies below a real outlet)
  double half_angle = 0.245;  ///< beta from the vertical, rad
  double mu = 0.325;          ///< hopper wall friction coefficient
  double k = 0.5;             ///< lateral pressure ratio of the vertical section (shallow test)
  double phi_i_deg = 35.0;    ///< angle of internal friction (discharge F)
  double b = 0.2;             ///< EN empirical coefficient (eq. 6.8), 0.2
  double unit_weight = 15e3;  ///< N/m^3
  double p_vft = 0.0;         ///< mean vertical stress at the transition, Pa (C_b p_vf(h_c))
};

/// EN 6.1: steep if tan beta < (1 - K) / (2 mu).
bool hopper_is_steep(const HopperParams& h);
/// Friction used in F and n: mu for a steep hopper, the mobilised
/// mu_heff = (1 - K) / (2 tan beta) for a shallow one (EN eq. 6.26).
double hopper_effective_friction(const HopperParams& h);
/// Filling F: 1 - b / (1 + tan beta / mu_eff) (EN eq. 6.7; shallow: eq. 6.27 with mu_heff).
double hopper_filling_f(const HopperParams& h);
/// Discharge F of a steep hopper (EN eq. 6.22, Walker/Jenike passive stress state):
/// F_e = (1 + sin phi_i cos eps) / (1 - sin phi_i cos(2 beta + eps)),
/// eps = phi_wh + asin(sin phi_wh / sin phi_i). Shallow hoppers use the filling F (EN 6.3.3).
/// Throws InputError if phi_wh > phi_i (no passive state: the wall is rougher than the solid).
double hopper_discharge_f(const HopperParams& h);
/// Exponent n of the general hopper equation for a given F (see the header comment), with
/// mu_eff of hopper_effective_friction.
double hopper_exponent(const HopperParams& h, double f);
/// Mean vertical stress at height x above the apex (0 < x <= height) for a given F, Pa.
/// Continuous through n = 1 (limit -gamma x ln(x/h) + p_vft x/h).
double hopper_vertical_stress(const HopperParams& h, double f, double x);

}  // namespace silo

namespace silo {

/// Walters (1973) switch at the transition of a discharging silo: when flow starts, the solid
/// just above the transition switches from the active (filling) to the passive state, and the
/// vertical wall there carries p_n = R sigma_v with the passive wall ratio
///   R = (1 + sin phi_i cos eps) / (1 - sin phi_i cos eps), eps = phi_w + asin(sin phi_w / sin phi_i),
/// the Mohr circle of the passive state touching the wall yield locus on a vertical wall (the
/// EN F_e of eq. 6.22 at beta = 0; Walker's distribution factor D taken as 1). mu = 0 gives
/// Rankine's passive (1 + sin phi)/(1 - sin phi). Throws InputError if phi_w >= phi_i.
double walters_switch_ratio(double phi_i_deg, double mu);

}  // namespace silo
