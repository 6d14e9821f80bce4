#pragma once
/// Discs as rods of unit length (everything per metre of thickness), stored as a
/// structure of arrays so that each loop streams only the fields it uses.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace silo::dem {

struct Particles {
  std::vector<double> x, y;    ///< centre, m
  std::vector<double> vx, vy;  ///< velocity, m/s
  std::vector<double> w;       ///< angular velocity (counter-clockwise), rad/s
  std::vector<double> fx, fy;  ///< force of the last evaluation, N per m
  std::vector<double> tq;      ///< torque of the last evaluation, N m per m
  std::vector<double> r;       ///< radius, m
  std::vector<double> m;       ///< mass per metre, kg/m: rho pi r^2
  std::vector<double> inv_m;   ///< 1/m
  std::vector<double> inv_i;   ///< 1/I with I = m r^2 / 2 (solid disc), per metre

  std::size_t size() const { return x.size(); }
  void reserve(std::size_t n);
  /// Appends a disc of diameter d and density rho (kg/m^3); returns its index.
  std::size_t add(double px, double py, double d, double rho, double pvx = 0.0, double pvy = 0.0);
};

}  // namespace silo::dem
