#pragma once
/// Coulomb friction between the solid and a rigid straight wall, node to wall with a penalty
/// (Wriggers 2006, "Computational Contact Mechanics", 2nd ed., sec. 4.2 and 5.2: penalty
/// regularisation of the normal contact and of stick, return mapping onto the Coulomb cone).
/// Each wall node carries its tributary length (lumped, Newton-Cotes integration of the
/// interface, which avoids spurious traction oscillations). Slip and separation are allowed.
#include <Eigen/Core>

namespace silo::fem {

/// Which boundary a contact belongs to (for the output profiles).
enum class WallKind { kBase, kVertical, kHopper };

struct WallContact {
  int node = 0;
  Eigen::Vector2d normal{1.0, 0.0};   ///< unit normal from the solid into the wall
  Eigen::Vector2d tangent{0.0, 1.0};  ///< unit tangent along the wall (upward, or +x on a base)
  /// Integration weight of the node: its tributary length, m (plane strain), or the area of the
  /// ring it stands for, 2 pi r times that length, m^2 (axisymmetric, section.hpp): the
  /// Newton-Cotes (nodal) rule of the interface, exact for the ring's area since r is linear
  /// along a straight wall.
  double weight = 0.0;
  double length = 0.0;                ///< tributary length of the node along the wall, m (in either section)
  double mu = 0.0;                    ///< Coulomb coefficient tan(phi_w)
  double normal_stiffness = 1e9;      ///< penalty k_n, Pa/m; typical 100 E / h
  double tangential_stiffness = 1e9;  ///< penalty k_t for stick, Pa/m (when elastic_slip = 0)
  /// Elastic slip of the interface, m: > 0 gives stick a stiffness k_t = mu p / elastic_slip,
  /// so that the friction is fully mobilised after this slip at any pressure (the "elastic slip"
  /// of penalty friction, Wriggers 2006 sec. 5.2.2; for soil-structure interfaces the slip to
  /// mobilise is of the order of the grain size, Uesugi and Kishida 1986). 0: stick is the
  /// rigid penalty tangential_stiffness.
  double elastic_slip = 0.0;
  WallKind kind = WallKind::kVertical;
  int side = 1;              ///< +1 right wall, -1 left wall, 0 base
  double wall_offset = 0.0;  ///< displacement of the wall along `normal`, m (a gate
                             ///< being lowered); the gap is u.n - wall_offset
  /// 0 (default): unilateral, touching where u.n >= wall_offset. An active-set iteration may
  /// fix it for one solve: 1 closed (the penalty spring acts on either side, carrying tension
  /// too), -1 open (no force).
  int mode = 0;
};

/// Converged history of one contact.
struct ContactState {
  double shear = 0.0;         ///< tangential traction tau (resisting), Pa
  double tangential_u = 0.0;  ///< u . t at the converged state, m
  double pressure = 0.0;      ///< normal pressure p >= 0, Pa
  bool slipping = false;
};

struct ContactResponse {
  Eigen::Vector2d force = Eigen::Vector2d::Zero();    ///< w (p n + tau t), N/m: added to the
                                                      ///< internal force of the node
  Eigen::Matrix2d tangent = Eigen::Matrix2d::Zero();  ///< d force / d u (non-symmetric in slip)
  ContactState state;                                 ///< trial state
};

/// Response at nodal displacement u (m) from the converged state:
///   p = k_n <u.n - wall_offset>,  tau_trial = tau_n + k_t (u.t - u_n.t),  |tau| <= mu p (return to the cone),
/// with k_t = mu p / elastic_slip when elastic_slip > 0.
ContactResponse wall_contact_response(const WallContact& c, const ContactState& converged, const Eigen::Vector2d& u);

}  // namespace silo::fem
