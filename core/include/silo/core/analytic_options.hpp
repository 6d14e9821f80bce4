#pragma once
/// The options of a scene of kind "analytic" (the keys of add_core_schema: [geometry], [solid],
/// [analytic]) as a plain struct, built and checked once from a validated Scene, as every other
/// kind builds its own (dem::dem_options, fem::fill_options), and the inputs each closed-form
/// theory takes from them. The `silo analytic` runner and a library caller read the same struct.
#include <string>
#include <vector>

#include "silo/core/en1991_4.hpp"
#include "silo/core/hopper.hpp"
#include "silo/core/janssen.hpp"
#include "silo/core/scene.hpp"
#include "silo/core/slice_method.hpp"

namespace silo {

struct AnalyticOptions {
  bool axisymmetric = false;                                 ///< geometry.shape: a circular silo instead of a plane one
  double width = 5.0;                                        ///< W (diameter if axisymmetric), m
  double wall_height = 25.0;                                 ///< H, m
  bool hopper = false;                                       ///< geometry.bottom = "hopper"
  double hopper_height = 8.0;                                ///< h_t, m
  double outlet_width = 0.0;                                 ///< B, m
  double outlet_offset = 0.0;                                ///< e_o, the outlet's centre from the axis, m
  double unit_weight = 13.9e3;                               ///< gamma, N/m^3
  double k = 0.469;                                          ///< mean lateral pressure ratio
  bool k_from_phi = true;                                    ///< K was not given or measured: EN 1.1 (1 - sin phi_i)
  double mu = 0.325;                                         ///< tan phi_w
  double phi_i_deg = 35.0;                                   ///< angle of internal friction, deg
  double phi_w_deg = 18.0;                                   ///< wall friction angle, deg
  double phi_r_deg = 35.0;                                   ///< angle of repose, deg
  double fill_height = 25.0;                                 ///< equivalent surface above the outlet, m
  double surcharge = 0.0;                                    ///< q0, Pa
  std::vector<std::string> theories;                         ///< of "janssen", "en1991_4", "slice"
  int points = 201;                                          ///< points of each profile over the height
  bool discharge = true;                                     ///< also the discharge pressures
  bool plot = true;                                          ///< a PNG of the profiles beside the result
  double a_k = 1.11, a_mu = 1.16, a_phi = 1.09, c_op = 0.4;  ///< EN 1991-4 Table E.1 factors
  double hopper_b = 0.2;                                     ///< EN 1991-4 eq. 6.8 coefficient b
  double c_b = 1.0;                                          ///< bottom load magnifier C_b (EN 6.1(2))

  double hydraulic_radius() const { return axisymmetric ? width / 4.0 : width / 2.0; }
  /// Height of the bottom of the vertical section (0, or h_t over a hopper).
  double transition_height() const { return hopper ? hopper_height : 0.0; }
  bool wants(const std::string& theory) const;
  /// A hopper whose outlet is off-centre: two walls of different slopes, which EN 1991-4's
  /// hopper loads and the slice method (both for a symmetric hopper) do not cover.
  bool asymmetric_hopper() const { return hopper && outlet_offset > 0.0; }
  /// EN 1991-4 5.2.4.1: a slender silo (h_c/d_c >= 2) whose outlet eccentricity exceeds
  /// e_o,cr = 0.25 d_c discharges with a flow channel against one wall, EN's "large
  /// eccentricity" procedure (5.2.4.2-5.2.4.3), which this code does not implement.
  bool en_large_eccentricity() const;
};

/// Reads the scene's keys; a non-empty analytic.material_file (a [material] table, relative to
/// the scene) replaces the solid's density, angles and K (lateral_pressure_ratio). Throws
/// InputError (through scene.error) for cross-key violations: both or neither of unit_weight and
/// density, fill height above the walls or below the hopper transition, outlet wider than the
/// silo, hopper too tall or without an outlet, an outlet offset past the wall or in a circular
/// silo, the slice method over an asymmetric hopper, a missing material file, K >= 1 over a
/// hopper, a frictionless wall for EN 1991-4, a hopper discharge with phi_w >= phi_i.
AnalyticOptions analytic_options(const Scene& scene);

/// Janssen over the vertical section, R = A/U.
JanssenParams janssen_params(const AnalyticOptions& o);

/// EN 1991-4's solid: the mean values with Table E.1's factors; k_m = 0 (EN's own
/// 1.1 (1 - sin phi_i)) when K was neither given nor measured.
EnSolid en_solid(const AnalyticOptions& o);
/// EN 1991-4's vertical section: h_c from the transition to the equivalent surface, d_c = W,
/// the outlet eccentricity e_o (the patch loads' E = 2 e / d_c, en_patch_load).
EnGeometry en_geometry(const AnalyticOptions& o);
/// EN 1991-4 section 6's hopper (wedge, or cone if axisymmetric) with the characteristic K and mu
/// of a load case and the mean vertical stress p_vft at the transition; x is measured from the
/// apex of the converging walls, which lies below the outlet.
HopperParams en_hopper_params(const AnalyticOptions& o, const EnCharacteristic& cv, double p_vft);

/// The wall as a polyline, bottom to top: the outlet's edge (over a hopper), the transition, the
/// top of the walls.
std::vector<WallVertex> wall_polyline(const AnalyticOptions& o);
/// The slice method along wall_polyline in filling or discharge, with EN 1991-4's discharge
/// factors C_h and C_w of the silo's slenderness (discharge_factors of en_geometry), the same
/// that EN's discharge profiles use (1.15 and 1.10 for a slender silo, 1 for a squat one).
SliceOptions slice_options(const AnalyticOptions& o, SliceMode mode);

}  // namespace silo
