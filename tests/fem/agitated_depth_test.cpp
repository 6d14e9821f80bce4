// The agitated surface zone of a layered fill and its identification from a fill test
// (fem/include/silo/fem/agitated_depth.hpp).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "silo/core/error.hpp"
#include "silo/fem/agitated_depth.hpp"
#include "silo/fem/fill_figures.hpp"

namespace silo::fem {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// An elastic column with the deposition coupling K_d, frictional walls, one element row per layer.
FillOptions column(double height, int layers) {
  FillOptions o;
  o.model = MaterialModel::kElastic;
  o.mesh.width = 5.0;
  o.mesh.mean_fill_height = height;
  o.mesh.nx = 10;
  o.mesh.ny = layers;
  o.elastic.young = 5e6;
  o.elastic.poisson = 0.25;
  o.elastic.deposition_ratio = 0.9;
  o.unit_weight = 13e3;
  o.wall_mu = std::tan(18.66 * kDeg);
  o.penalty_factor = 1e4;
  o.method = FillMethod::kLayers;
  o.layers = layers;
  return o;
}

// The friction a filled column develops, as the identification reads it.
double friction(const FillResult& r, const FillOptions& o) {
  return fill_wall_figures(r, o.mesh).wall_friction_mobilised.value_or(0.0);
}

TEST(AgitatedDepth, AZoneAsDeepAsTheFillLeavesTheWallsFrictionlessAtKd) {
  // Every wall node stays within the zone, so no wall holds shear and each layer's increment is
  // uniaxial strain: p_h = K_d gamma (H - z), the frictionless closed form (within the penalty
  // compliance of SiloFill.ElasticColumnBetweenFrictionlessWallsHasK0).
  FillOptions o = column(4.0, 20);
  o.wall_agitated_depth = 4.0;
  const FillResult r = run_fill(o);
  ASSERT_TRUE(r.converged) << r.message;
  const double tol = 4.0 * o.elastic.young / ((1.0 - 0.25 * 0.25) * r.normal_stiffness * 2.5);
  EXPECT_EQ(friction(r, o), 0.0);
  for (const auto& w : wall_profile(r, 1)) {
    if (w.z > 0.0 && w.z < 4.0) {
      EXPECT_NEAR(w.pressure, 0.9 * o.unit_weight * (4.0 - w.z), tol * 0.9 * o.unit_weight * 4.0 + 1e-6) << w.z;
    }
  }
}

TEST(AgitatedDepth, TheDevelopedFrictionFallsWithTheDepth) {
  // Without a zone the walls carry friction; a deeper zone leaves less of the wall frictional
  // (what the identification's bracketing relies on).
  FillOptions o = column(4.0, 20);
  const FillResult full = run_fill(o);
  o.wall_agitated_depth = 1.0;
  const FillResult some = run_fill(o);
  o.wall_agitated_depth = 2.5;
  const FillResult less = run_fill(o);
  ASSERT_TRUE(full.converged && some.converged && less.converged);
  const double f0 = friction(full, o), f1 = friction(some, o), f2 = friction(less, o);
  EXPECT_GT(f0, 0.25);
  EXPECT_LT(f1, f0);
  EXPECT_LT(f2, f1);
  EXPECT_GT(f2, 0.0);
}

TEST(AgitatedDepth, IdentificationRecoversTheDepthOfAColumnWithinALayer) {
  // The inverse of the forward run: the friction an FEM column develops at a known depth is the
  // target; the identification must land within one layer (the friction's step) of that depth.
  const FillOptions silo = column(12.0, 60);  // 0.2 m layers, one row each
  const FillTestColumn probe{5.0, 4.0, 0.0};
  FillOptions c = fill_test_column_options(silo, probe);
  EXPECT_EQ(c.layers, 20);
  EXPECT_EQ(c.mesh.ny, 20);
  c.wall_agitated_depth = 2.3;
  const FillResult known = run_fill(c);
  ASSERT_TRUE(known.converged);
  const FillTestColumn test{5.0, 4.0, friction(known, c)};
  const AgitatedDepthFit fit = identify_agitated_depth(silo, test);
  EXPECT_TRUE(fit.within);
  EXPECT_NEAR(fit.depth, 2.3, 0.2 + 1e-9);
  EXPECT_NEAR(fit.friction, test.wall_friction, 0.2 * test.wall_friction);
  EXPECT_LE(fit.trial_depths.size(), 12u);
}

TEST(AgitatedDepth, TheFillTestColumnOfACircularSiloIsPlane) {
  // The lab's fill test is a plane column of discs (calibration/dem_virtual_lab.hpp), whatever
  // silo it is used for: a circular silo's column is identified in plane strain.
  FillOptions silo = column(12.0, 60);
  silo.mesh.section = Section::kAxisymmetric;
  EXPECT_EQ(fill_test_column_options(silo, {5.0, 4.0, 0.1}).mesh.section, Section::kPlaneStrain);
}

TEST(AgitatedDepth, TargetsOutsideTheReachAreClampedAndSaid) {
  const FillOptions silo = column(12.0, 60);
  const AgitatedDepthFit rough = identify_agitated_depth(silo, {5.0, 4.0, 0.9});  // above the wall's own tan(phi_w)
  EXPECT_EQ(rough.depth, 0.0);
  EXPECT_FALSE(rough.within);
  EXPECT_THROW(identify_agitated_depth(silo, {0.0, 4.0, 0.1}), InputError);
}

}  // namespace
}  // namespace silo::fem
