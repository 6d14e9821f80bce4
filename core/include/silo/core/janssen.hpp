#pragma once
/// Janssen (1895) pressures in a vertical-walled silo; plane and axisymmetric through the
/// hydraulic radius R = A/U (plane silo of width W with two friction walls: R = W/2).
/// Slice balance: dsigma_v/dz = gamma - (mu K / R) sigma_v, z the depth below the surface,
/// so sigma_v = gamma z0 (1 - exp(-z/z0)) + q0 exp(-z/z0) with z0 = R/(K mu)
/// (EN 1991-4 eq. 5.1-5.6; the plane form with R = W/2, docs/models.md "Janssen").

namespace silo {

struct JanssenParams {
  double unit_weight = 0.0;       ///< gamma = rho_b g, N/m^3; typically 15e3
  double k = 0.5;                 ///< lateral pressure ratio p_h / sigma_v; typically 0.4-0.6
  double mu = 0.3;                ///< wall friction coefficient tan(phi_w); 0 gives hydrostatic
  double hydraulic_radius = 2.5;  ///< A/U, m; W/2 for a plane silo
  double surcharge = 0.0;         ///< q0, vertical stress on the top surface, Pa
};

/// z0 = R/(K mu), m; infinite for mu K = 0.
double janssen_depth_scale(const JanssenParams& p);
/// Mean vertical stress at depth z >= 0 below the surface, Pa. Exact as mu -> 0 (gamma z + q0).
double janssen_vertical_stress(const JanssenParams& p, double depth);
/// Wall normal pressure p_h = K sigma_v, Pa.
double janssen_wall_pressure(const JanssenParams& p, double depth);
/// Wall friction traction p_w = mu p_h, Pa.
double janssen_wall_shear(const JanssenParams& p, double depth);
/// Asymptotic wall pressure gamma R / mu (z -> infinity), Pa.
double janssen_asymptotic_pressure(const JanssenParams& p);
/// Resultant vertical wall force per unit perimeter down to depth z, N/m:
/// mu K (gamma z0 (z - z0 Y) + q0 z0 Y), Y = 1 - exp(-z/z0) (EN 1991-4 eq. 5.6 with a surcharge).
double janssen_wall_force(const JanssenParams& p, double depth);

}  // namespace silo
