// The discharge of a circular silo (fem/include/silo/fem/silo_discharge.hpp with the axisymmetric
// section): refused until verified (bench/fem_axisym_results.md, "The discharge"); the flow
// probes' continuity mean speed of a circular section, which that discharge will read.
#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "silo/core/error.hpp"
#include "silo/fem/discharge_flow.hpp"
#include "silo/fem/silo_discharge.hpp"

namespace silo::fem {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The exercise 2/3 proportions in a circular silo (D = 5 m, B = 1 m, a cone of 14 deg from
// h_t = 8 m) and the Table 1 sand, on the coarse mesh of tests/fem/silo_discharge_test.cpp.
FillOptions circular_sand(bool hopper) {
  FillOptions o;
  o.mesh.section = Section::kAxisymmetric;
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

TEST(AxisymmetricDischarge, IsRefusedNamingTheShape) {
  // Not verified (bench/fem_axisym_results.md, "The discharge"): run_discharge refuses it before
  // the filling, naming the key and what is allowed.
  try {
    run_discharge(circular_sand(true), DischargeOptions{}, nullptr);
    ADD_FAILURE() << "an axisymmetric discharge was run";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("geometry.shape"), std::string::npos) << e.what();
  }
}

TEST(AxisymmetricDischarge, ContinuityMeanSpeedOfACircularSection) {
  // The outlet's flux pi (B/2)^2 v_gate crosses the disc of radius r_wall(z) at the mean speed
  // ((B/2)/r_wall)^2 v_gate: 1/25 in the cylinder of D = 5 m over B = 1 m, and in the cone at
  // mid-height (r_wall = 1.5 m) 1/9; the plane section's is the ratio itself.
  FillOptions o = circular_sand(true);
  EXPECT_DOUBLE_EQ(continuity_mean_speed(o.mesh, 12.0), 1.0 / 25.0);
  EXPECT_NEAR(continuity_mean_speed(o.mesh, 4.0), 1.0 / 9.0, 1e-15);
  o.mesh.section = Section::kPlaneStrain;
  EXPECT_DOUBLE_EQ(continuity_mean_speed(o.mesh, 12.0), 1.0 / 5.0);
}

}  // namespace
}  // namespace silo::fem
