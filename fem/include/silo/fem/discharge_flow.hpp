#pragma once
/// The flow of a discharge's last gate increment (fem/silo_discharge.hpp) classified: which
/// elements flow and which yield, how the solid moves along the right wall, mass or funnel
/// flow, and the boundary of the flow channel. Probes: they read the velocity field (the last
/// displacement increment per unit gate displacement) and the converged model, and are run
/// once, after the stepping.
///
/// Speeds are compared with the continuity mean speed: a plane flow that leaves through the
/// outlet at the gate speed crosses the section at height z, of half-width x_wall(z), at
/// (B/2) v_gate / x_wall(z); an axisymmetric one crosses the disc of radius r_wall(z) at
/// (B/2)^2 v_gate / r_wall(z)^2. A solid moving at a fraction `threshold` of that or more flows
/// (DischargeOptions::flow_threshold).
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "silo/fem/mesh.hpp"
#include "silo/fem/solid_model.hpp"
#include "silo/fem/wall_interface.hpp"

namespace silo::fem {

/// Motion of the solid along the right wall at one wall node in the last increment.
struct WallFlow {
  double z = 0.0;  ///< m
  WallKind kind = WallKind::kVertical;
  bool slipping = false;    ///< at the Coulomb limit
  double slip_ratio = 0.0;  ///< downward slip speed per unit gate speed / continuity mean speed
  bool sliding = false;     ///< slip_ratio >= flow_threshold (slipping, or separated)
};

/// Abscissa of the right (side = 1) or left (side = -1) wall at height z: the vertical wall,
/// or the hopper wall below h_t, m; the right one is the half-width when the outlet is centred.
double wall_abscissa(const SiloMeshOptions& m, double z, int side = 1);

/// The continuity mean speed at height z per unit gate speed, B over the section's width
/// x_right(z) - x_left(z) (plane; (B/2) / x_wall(z) when centred) or ((B/2) / r_wall(z))^2
/// (axisymmetric), -.
double continuity_mean_speed(const SiloMeshOptions& m, double z);

/// Per element of the model's mesh.
struct ElementFlow {
  /// Speed of the element (mean of its nodes) per unit gate speed over the continuity mean
  /// speed at its centroid (1 for a uniform plug; 0 stagnant).
  std::vector<double> ratio;
  std::vector<char> flowing;       ///< ratio >= threshold
  std::vector<char> plastic_rate;  ///< a point of the element is not elastic (it yielded in the last increment)
  double stagnant_area = 0.0;      ///< area of the non-flowing elements, m^2 (modelled part; the
                                   ///< meridian half-plane's in a circular silo)
};

/// `v`: velocity per unit gate speed, 2 per node; `m`: the mesh options of the model's mesh.
ElementFlow element_flow(const SolidModel& model, const Eigen::VectorXd& v, const SiloMeshOptions& m, double threshold);

/// Whether the solid hangs over the outlet: some element over the outlet (|x - e_o| < B/2) in the
/// bottom row, and either no such element of the bottom row flows or none of the second row
/// does (an arch in the bottom row, or in the second with the bottom row following the gate).
/// A compression-only gate's test (DischargeOptions::unilateral_gate).
bool solid_hangs_over_outlet(const Mesh& mesh, const std::vector<char>& flowing, const SiloMeshOptions& m);

/// The right (side = 1) or left (side = -1) wall's nodes (vertical and hopper, active, not held
/// in both directions: the fixed outlet-edge node has no contact force of its own) by height;
/// at the transition height the hopper node comes first.
std::vector<WallFlow> wall_flow(const SolidModel& model, const Eigen::VectorXd& v, const SiloMeshOptions& m,
                                double threshold, int side = 1);

/// Height where the flow channel meets the right wall, m: the lowest wall node of the run of
/// sliding nodes that reaches the top (the node below it does not slide). 0 when the solid
/// slides along the whole wall, NaN when the top node does not slide (or there is no wall
/// node). `wall` sorted by height (wall_flow).
double effective_transition_height(const std::vector<WallFlow>& wall);

/// Mass flow in Jenike's sense: a hopper whose solid slides along the whole hopper wall, the
/// transition node left out (at a re-entrant corner, touching both walls, it cannot move down
/// the hopper wall without entering the vertical one). A flat bottom is rough or smooth but
/// its solid beside the outlet never slides along a wall: funnel flow.
bool is_mass_flow(const std::vector<WallFlow>& wall, const SiloMeshOptions& m);

/// Per element row, where the flow ends (x, z), m: from the axis (the outlet's centre on a
/// full model) towards the right wall, where the ratio
/// first falls below the threshold, interpolated between the centroids; the wall where the
/// whole row flows; rows that do not flow on the axis are left out.
std::vector<Eigen::Vector2d> flow_channel_boundary(const Mesh& mesh, const ElementFlow& flow, const SiloMeshOptions& m,
                                                   double threshold);

}  // namespace silo::fem
