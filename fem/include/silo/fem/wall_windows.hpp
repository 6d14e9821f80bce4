#pragma once
/// Mesh-objective wall loads: the wall traction averaged over windows of fixed length along the
/// wall, and its resultants per wall zone. Why: a pointwise wall pressure next to a stress
/// singularity (the re-entrant corner of a hopper transition, the outlet edge, a shear band
/// meeting the wall) grows without bound as the mesh is refined, while the force on a wall
/// segment of fixed length converges (the traction of such a singularity, r^(lambda - 1) with
/// 0 < lambda < 1, is integrable; Williams 1952, J. Appl. Mech. 19:526). The force over a
/// window is what a wall panel carries, so it is also the design quantity (EN 1991-4 applies
/// its patch load over a band of height s = pi d_c / 16, about 0.2 d_c, EN 5.2.1.2 [V]).
#include <vector>

#include "silo/fem/mesh.hpp"
#include "silo/fem/silo_fill.hpp"
#include "silo/fem/wall_interface.hpp"

namespace silo::fem {

/// One window of a wall part: [s0, s1] in arc length along it, from its anchor (the vertical
/// wall from its foot, z = 0 for a flat bottom and h_t for a hopper, upward; the hopper wall
/// from the transition downward to the outlet edge).
struct WallWindow {
  WallKind kind = WallKind::kVertical;
  double s0 = 0.0, s1 = 0.0;  ///< along the wall part, m
  double z0 = 0.0, z1 = 0.0;  ///< heights of the window's ends (z0 < z1), m
  double covered = 0.0;       ///< length of the window that carries contact nodes, m (less than
                              ///< s1 - s0 where a node is held, e.g. the rough base corner)
  double normal_force = 0.0;  ///< integral of the wall pressure, N/m (per metre out of plane)
  double shear_force = 0.0;   ///< integral of the friction on the solid along the wall upward, N/m
  /// Mean pressure over the covered length, Pa (typical 10-100 kPa on the exercise silos).
  double pressure() const { return covered > 0.0 ? normal_force / covered : 0.0; }
  /// Mean friction traction over the covered length, Pa.
  double shear() const { return covered > 0.0 ? shear_force / covered : 0.0; }
};

/// Resultant of the wall traction over one wall part (right wall).
struct WallResultant {
  WallKind kind = WallKind::kVertical;
  double normal_force = 0.0;    ///< N/m (typical 1e5-1e6 on the exercise silos)
  double shear_force = 0.0;     ///< friction on the solid along the wall upward, N/m
  double vertical_force = 0.0;  ///< upward force of the wall part on the solid, N/m
  double normal_height = 0.0;   ///< height of the normal force's line of action on the wall, m
};

/// Where each wall part of the right wall begins and how long it is (SiloMeshOptions geometry).
struct WallPartGeometry {
  WallKind kind = WallKind::kVertical;
  Eigen::Vector2d anchor = Eigen::Vector2d::Zero();  ///< s = 0, m
  Eigen::Vector2d along = Eigen::Vector2d::UnitY();  ///< unit direction of increasing s
  double length = 0.0;  ///< m: the vertical wall up to the top surface, the hopper wall to the outlet edge
};
std::vector<WallPartGeometry> right_wall_parts(const SiloMeshOptions& m);

/// Wall samples seen in the mirror at x = 0 (x and the side negated): with mirrored(m)
/// (mesh.hpp), the left wall's samples are a right wall's, and every function below serves it.
std::vector<WallSample> mirrored_samples(const std::vector<WallSample>& samples);

/// Windows of length `window` (m, > 0) along each part of the right wall, from samples of
/// wall_profile(r, 1). Each node's force p w (w: its tributary length, the lumped interface
/// of wall_interface.hpp) is spread uniformly over its tributary segment, so the window forces
/// sum to the nodal forces exactly. The windows tile each part from its anchor to its end
/// (WallPartGeometry::length, the same on every mesh); the last one may be shorter. Windows without a node are left out.
std::vector<WallWindow> wall_windows(const std::vector<WallSample>& samples, const SiloMeshOptions& m, double window);

/// Resultant per part of the right wall (vertical, then hopper) from the same samples.
std::vector<WallResultant> wall_resultants(const std::vector<WallSample>& samples, const SiloMeshOptions& m);

}  // namespace silo::fem
