// The discharge of a circular silo (fem/include/silo/fem/silo_discharge.hpp with the axisymmetric
// section): refused until verified (bench/fem_axisym_results.md, "The discharge"); the flow
// probes' continuity mean speed of a circular section, which that discharge will read.
#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "sand_silo_fixture.hpp"
#include "silo/core/error.hpp"
#include "silo/fem/discharge_flow.hpp"
#include "silo/fem/silo_discharge.hpp"

namespace silo::fem {
namespace {

// The exercise 2/3 proportions in a circular silo (D = 5 m, B = 1 m, a cone of 14 deg from h_t = 8 m).
FillOptions circular_sand(bool hopper) { return test::table1_sand_silo(hopper, Section::kAxisymmetric); }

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
