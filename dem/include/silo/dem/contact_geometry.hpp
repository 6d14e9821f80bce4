#pragma once
/// The immutable input of every contact kernel: what the pair looks like now.
/// In 2D the tangential direction is t = (-n_y, n_x), n the unit normal from i to j (or from
/// the particle to the wall), so tangential quantities are scalars along t and the tangential
/// spring turns with the contact without a projection.

namespace silo::dem {

struct ContactGeometry {
  double overlap = 0.0;  ///< delta = r_i + r_j - |x_j - x_i| > 0, m
  double vn = 0.0;       ///< approach speed (v_i - v_j).n, positive when closing, m/s
  double vt = 0.0;       ///< sliding speed of i's contact point relative to j's along t, m/s
  double m_eff = 0.0;    ///< m_i m_j / (m_i + m_j), or m_i at a wall, kg/m
  double r_eff = 0.0;    ///< r_i r_j / (r_i + r_j), or r_i at a wall, m
  double dt = 0.0;       ///< time step, s
};

/// Normal force magnitude (repulsive, >= 0) and tangential force on i along t, N per m.
struct ContactForce {
  double fn = 0.0;
  double ft = 0.0;
};

}  // namespace silo::dem
