#pragma once
// Exercise 2/3 geometry (W = 5 m, B = 1 m, a 14 deg hopper from h_t = 8 m) and the Table 1 sand
// on a coarse half mesh, for the discharge tests (each run takes seconds).
#include <cmath>

#include "silo/core/units.hpp"
#include "silo/fem/silo_fill.hpp"

namespace silo::fem::test {

inline FillOptions table1_sand_silo(bool hopper, Section section = Section::kPlaneStrain) {
  FillOptions o;
  o.mesh.section = section;
  o.mesh.width = 5.0;
  o.mesh.outlet_width = 1.0;
  o.mesh.hopper = hopper;
  o.mesh.hopper_height = 8.0;
  o.mesh.mean_fill_height = hopper ? 19.0 : 18.6;
  o.mesh.repose = 35.0 * kDeg;
  o.mesh.nx = 10;
  o.mesh.ny = 30;
  o.mesh.grading = 2.0;
  o.elastic.janbu = true;
  o.elastic.poisson = 0.3;
  o.phi = o.psi = 35.0 * kDeg;
  o.cohesion = 1000.0;
  o.wall_mu = std::tan(18.0 * kDeg);
  o.gravity_steps = 5;
  return o;
}

}  // namespace silo::fem::test
