// Circular silos by the axisymmetric FEM (fem/include/silo/fem/section.hpp): a slender elastic
// fill on slipping walls against the axisymmetric Janssen pressure, and a conical hopper with a
// cone-shaped heap whose weight is its volume's and which stands in vertical equilibrium.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "silo/core/janssen.hpp"
#include "silo/fem/fill_figures.hpp"
#include "silo/fem/silo_fill.hpp"

namespace silo::fem {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// R = 1 m, H = 30 m (H/D = 15), elastic, smooth base, walls of friction tan(18 deg).
FillOptions slender_circular_silo() {
  FillOptions o;
  o.mesh.section = Section::kAxisymmetric;
  o.mesh.width = 2.0;
  o.mesh.mean_fill_height = 30.0;
  o.mesh.nx = 8;
  o.mesh.ny = 60;
  o.model = MaterialModel::kElastic;
  o.elastic.young = 2e7;
  o.elastic.poisson = 0.3;
  o.unit_weight = 14e3;
  o.gravity_steps = 1;
  o.base = BaseCondition::kSmooth;
  return o;
}

// What Janssen's constant K leaves out, from the slice balance itself. With the wall slipping
// (tau = mu p) the mean vertical stress s of a slice obeys ds/dd = gamma - (mu / R_h) p exactly
// (d the depth, R_h = A/U), whatever p is; Janssen takes p = K s with one K. Writing the model's
// own p = K s + g(d), the difference from Janssen with that K solves the same linear equation
// driven by g, so
//   p - p_J = g(d) - (mu K / R_h) int_0^d exp(-(d - t)/z0) g(t) dt,  z0 = R_h/(mu K),
// the deviation that the variation of the model's lateral ratio implies. Integrated by the
// trapezoidal rule over the wall nodes from the surface down.
struct SliceDeviation {
  std::vector<double> z, pressure, janssen, predicted;  ///< at the wall nodes, m and Pa
};

SliceDeviation slice_deviation(const FillResult& r, const FillOptions& o, const JanssenParams& jp) {
  const double h = o.mesh.mean_fill_height, z0 = janssen_depth_scale(jp);
  std::vector<WallSample> prof = wall_profile(r, 1);
  std::reverse(prof.begin(), prof.end());  // from the surface down
  SliceDeviation out;
  std::vector<double> depth, g;
  double integral = 0.0;
  for (const WallSample& s : prof) {
    const double sv = mean_vertical_stress(r, s.z);
    if (sv <= 0.0) continue;  // the top half row, above the highest centroids: no mean there
    const double d = h - s.z, gd = s.pressure - jp.k * sv;
    if (!depth.empty()) {
      const double step = d - depth.back();
      integral = integral * std::exp(-step / z0) + 0.5 * step * (gd + g.back() * std::exp(-step / z0));
    }
    depth.push_back(d);
    g.push_back(gd);
    out.z.push_back(s.z);
    out.pressure.push_back(s.pressure);
    out.janssen.push_back(janssen_wall_pressure(jp, d));
    out.predicted.push_back(gd - jp.mu * jp.k / jp.hydraulic_radius * integral);
  }
  return out;
}

TEST(AxisymmetricSilo, SlippingWallFollowsAxisymmetricJanssenWithItsOwnK) {
  // Janssen in a circular silo: R_h = A/U = R/2 (core/janssen.hpp), with the model's own K
  // (p_wall over the mean vertical stress, averaged over the middle 80 % of the wall, as the
  // plane test SiloFill.SlippingWallFollowsJanssenWithItsOwnK takes it).
  const FillOptions o = slender_circular_silo();
  const FillResult r = run_fill(o);
  ASSERT_TRUE(r.converged) << r.message;
  const double h = o.mesh.mean_fill_height, radius = 0.5 * o.mesh.width;
  auto in_window = [&](double z) { return z >= 0.1 * h && z <= 0.9 * h; };
  double ksum = 0.0;
  int count = 0;
  for (const WallSample& s : wall_profile(r, 1))
    if (in_window(s.z)) {
      EXPECT_TRUE(s.slipping) << "z = " << s.z;
      ksum += s.pressure / mean_vertical_stress(r, s.z);
      ++count;
    }
  ASSERT_GT(count, 30);
  JanssenParams jp;
  jp.unit_weight = o.unit_weight;
  jp.k = ksum / count;
  jp.mu = o.wall_mu;
  jp.hydraulic_radius = 0.5 * radius;
  EXPECT_DOUBLE_EQ(janssen_fit_options(o).hydraulic_radius, jp.hydraulic_radius);
  // The tolerance at each node: the deviation the model's own varying K implies through the
  // exact slice balance (slice_deviation; here at most 0.5 % of p_J), plus the error of that
  // prediction, which is the discretisation of the mean vertical stress (centroids, second
  // order) and the trapezoidal rule: measured 2.9e-4 of p_J on this mesh, at most 7.4e-4 on
  // meshes 2 and 4 times finer (bench/fem_axisym_results.md); 1e-3 bounds it.
  const double prediction_error = 1e-3;
  const SliceDeviation dev = slice_deviation(r, o, jp);
  double worst = 0.0;
  for (std::size_t k = 0; k < dev.z.size(); ++k) {
    if (!in_window(dev.z[k])) continue;
    const double pj = dev.janssen[k], diff = dev.pressure[k] - pj;
    EXPECT_NEAR(diff, dev.predicted[k], prediction_error * pj) << "z = " << dev.z[k];
    EXPECT_LE(std::abs(diff), std::abs(dev.predicted[k]) + prediction_error * pj)
        << "z = " << dev.z[k] << ", K = " << jp.k;
    worst = std::max(worst, std::abs(diff) / pj);
  }
  std::printf("  K = %.4f, largest |p - p_J| / p_J = %.2e over the middle 80 %% of the wall\n", jp.k, worst);
  // Janssen is a good description here (the model's K varies little): the match is within 1 %.
  EXPECT_LT(worst, 0.01);
  // The hydraulic radius is what the test discriminates: the plane silo's R_h = W/2 = R would
  // double the deep pressure gamma R_h / mu.
  JanssenParams plane = jp;
  plane.hydraulic_radius = radius;
  const double z_deep = 0.1 * h;
  const double p_deep =
      dev.pressure[std::distance(dev.z.begin(), std::min_element(dev.z.begin(), dev.z.end(), [&](double a, double b) {
                                   return std::abs(a - z_deep) < std::abs(b - z_deep);
                                 }))];
  EXPECT_GT(janssen_wall_pressure(plane, h - z_deep) / p_deep, 1.8);
}

// A conical hopper (exercise 3's proportions in a circular silo) under a cone of repose.
FillOptions circular_hopper() {
  FillOptions o;
  o.mesh.section = Section::kAxisymmetric;
  o.mesh.width = 5.0;
  o.mesh.hopper = true;
  o.mesh.hopper_height = 4.0;
  o.mesh.outlet_width = 1.0;
  o.mesh.mean_fill_height = 14.0;
  o.mesh.repose = 35.0 * kDeg;
  o.mesh.nx = 8;
  o.mesh.ny = 30;
  o.mesh.grading = 2.0;
  o.elastic.janbu = true;
  o.elastic.poisson = 0.3;
  o.phi = o.psi = 35.0 * kDeg;
  o.cohesion = 1000.0;  // the exercise scenes' numerical cohesion, which layers need
  o.unit_weight = 1417.0 * 9.81;
  o.gravity_steps = 4;
  o.layers = 6;
  return o;
}

TEST(AxisymmetricSilo, ConicalHopperUnderAHeapWeighsItsVolumeAndStandsInEquilibrium) {
  // The fill's volume: the heap's mean height over the circle is the mean fill height
  // (mesh.hpp), so a cylinder pi R^2 H, less the solid cone below the hopper wall,
  // int_b^R 2 pi r h_t (r - b)/(R - b) dr = 2 pi h_t/(R - b) (R^3/3 - b R^2/2 + b^3/6),
  // b = B/2. Every element edge is straight on the mesh's boundary lines, and r det J is
  // integrated exactly (AxisymmetricPatch.VolumeOfTheRingIsExact), so the weight is exact to
  // rounding. Vertical equilibrium: the free-dof residual is below tol * scale in the 2-norm,
  // so its vertical sum below sqrt(n) tol scale (as SiloFill.VerticalEquilibrium*).
  for (FillMethod method : {FillMethod::kGravity, FillMethod::kLayers}) {
    FillOptions o = circular_hopper();
    o.method = method;
    const FillResult r = run_fill(o);
    ASSERT_TRUE(r.converged) << r.message;
    EXPECT_EQ(r.section, Section::kAxisymmetric);
    const double big_r = 0.5 * o.mesh.width, b = 0.5 * o.mesh.outlet_width, ht = o.mesh.hopper_height;
    const double volume =
        kPi * big_r * big_r * o.mesh.mean_fill_height -
        2.0 * kPi * ht / (big_r - b) * (std::pow(big_r, 3) / 3.0 - b * big_r * big_r / 2.0 + std::pow(b, 3) / 6.0);
    EXPECT_NEAR(r.weight, o.unit_weight * volume, 1e-9 * r.weight);
    const double scale = r.stages.back().summary.force_scale;
    const double bound = std::sqrt(static_cast<double>(r.degrees_of_freedom)) * o.solver.tolerance * scale;
    EXPECT_LT(std::abs(r.weight - r.base_force - r.wall_force), bound);
    EXPECT_GT(r.base_force, 0.0);
    bool hopper_loaded = false, vertical_loaded = false;
    for (const WallSample& s : r.wall) {
      hopper_loaded |= s.kind == WallKind::kHopper && s.pressure > 0.0;
      vertical_loaded |= s.kind == WallKind::kVertical && s.pressure > 0.0;
    }
    EXPECT_TRUE(hopper_loaded);
    EXPECT_TRUE(vertical_loaded);
  }
}

}  // namespace
}  // namespace silo::fem
