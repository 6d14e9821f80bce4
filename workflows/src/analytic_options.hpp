#pragma once
/// The analytic reference of a scene as a plain struct, built from a validated Scene.
#include <string>
#include <vector>

#include "silo/core/units.hpp"
#include "silo/core/scene.hpp"

namespace silo::cli {

struct AnalyticOptions {
  bool axisymmetric = false;
  double width = 5.0;            ///< W (diameter if axisymmetric), m
  double wall_height = 25.0;     ///< H, m
  bool hopper = false;
  double hopper_height = 8.0;    ///< h_t, m
  double outlet_width = 0.0;     ///< B, m
  double unit_weight = 13.9e3;   ///< N/m^3
  double k = 0.469;              ///< mean lateral pressure ratio
  bool k_from_phi = true;        ///< K was not given: EN 1.1 (1 - sin phi_i)
  double mu = 0.325;             ///< tan phi_w
  double phi_i_deg = 35.0;
  double phi_w_deg = 18.0;
  double phi_r_deg = 35.0;
  double fill_height = 25.0;     ///< equivalent surface above the outlet, m
  double surcharge = 0.0;        ///< Pa
  std::vector<std::string> theories;
  int points = 201;
  bool discharge = true;
  bool plot = true;
  double a_k = 1.11, a_mu = 1.16, a_phi = 1.09, c_op = 0.4;
  double hopper_b = 0.2, c_b = 1.0;

  double hydraulic_radius() const { return axisymmetric ? width / 4.0 : width / 2.0; }
  /// Height of the bottom of the vertical section (0, or h_t over a hopper).
  double transition_height() const { return hopper ? hopper_height : 0.0; }
};

/// Throws InputError (via scene.error) for cross-key violations: both or neither of unit_weight
/// and density, fill height above the walls, outlet wider than the silo, hopper too tall.
AnalyticOptions analytic_options(const Scene& scene);

/// Gravitational acceleration used to turn densities into unit weights, m/s^2.

}  // namespace silo::cli
