// Silo filling verification: K0 of an elastic column between frictionless walls, Janssen for a
// slipping wall, vertical equilibrium, half against full model, Newton against KINSOL, layers.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "silo/fem/silo_fill.hpp"

namespace silo::fem {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

FillOptions small_silo() {
  FillOptions o;
  o.mesh.width = 5.0;
  o.mesh.mean_fill_height = 15.0;
  o.mesh.nx = 10;
  o.mesh.ny = 30;
  o.elastic.young = 2e7;
  o.elastic.poisson = 0.3;
  o.unit_weight = 14e3;
  o.gravity_steps = 1;
  return o;
}

TEST(SiloFill, ElasticColumnBetweenFrictionlessWallsHasK0) {
  FillOptions o = small_silo();
  o.model = MaterialModel::kElastic;
  o.wall_mu = 0.0;
  o.penalty_factor = 1e4;
  const FillResult r = run_fill(o);
  ASSERT_TRUE(r.converged) << r.message;
  const double nu = o.elastic.poisson;
  const double k0 = nu / (1.0 - nu);
  // Penalty compliance: the wall yields by p / k_n, a lateral strain of p / (k_n L) over the
  // modelled width L, which lowers sigma_h by about E / ((1 - nu^2) k_n L) relative;
  const double l = 0.5 * o.mesh.width;
  // Measured: 2.2 times this slice estimate in the top element, where the stress varies most
  // over the element; the tolerance is 4 times it (it scales with 1/k_n: checked at 1e2 and 1e4).
  const double tol = 4.0 * o.elastic.young / ((1.0 - nu * nu) * r.normal_stiffness * l);
  for (std::size_t e = 0; e < r.mesh.elements.size(); ++e) {
    const Vec4& s = r.element_stress[e];
    EXPECT_NEAR(s(0) / s(1), k0, tol * k0) << "element " << e;
  }
  for (const auto& w : wall_profile(r, 1)) {
    // sigma_v = gamma (H - z) at the wall node (uniaxial strain, no wall shear).
    if (w.z > 0.0 && w.z < o.mesh.mean_fill_height) {
      EXPECT_NEAR(w.pressure, k0 * o.unit_weight * (o.mesh.mean_fill_height - w.z),
                  tol * k0 * o.unit_weight * o.mesh.mean_fill_height + 1e-6);
    }
  }
}

TEST(SiloFill, SteppedPoissonRatioGivesBilinearLateralStressInLayeredColumn) {
  // Between frictionless walls each increment of a layered elastic column is uniaxial strain,
  // so sigma_h rises by nu / (1 - nu) of sigma_v's rise with the nu in force at its start:
  // sigma_h = k1 sigma_v up to the transition stress, k1 s_t + k2 (sigma_v - s_t) above.
  FillOptions o = small_silo();
  o.model = MaterialModel::kElastic;
  o.wall_mu = 0.0;
  o.penalty_factor = 1e4;
  o.method = FillMethod::kLayers;
  o.layers = o.mesh.ny;  // one element row per layer: 0.5 m, 7 kPa of sigma_v each
  o.elastic.poisson = 0.45;
  o.elastic.poisson_loaded = 0.30;
  o.elastic.poisson_transition_stress = 60e3;
  const FillResult r = run_fill(o);
  ASSERT_TRUE(r.converged) << r.message;
  const double k1 = 0.45 / 0.55, k2 = 0.30 / 0.70, st = o.elastic.poisson_transition_stress;
  // The switch comes at the start of the first layer after sigma_1 passes s_t, so sigma_h may
  // lag by (k1 - k2) of one layer's sigma_v; plus the penalty compliance of the K0 test.
  const double dz = o.mesh.mean_fill_height / o.layers;
  const double tol_step = (k1 - k2) * o.unit_weight * dz;
  const double l = 0.5 * o.mesh.width;
  const double tol_pen = 4.0 * o.elastic.young / ((1.0 - 0.45 * 0.45) * r.normal_stiffness * l);
  int above = 0;
  for (std::size_t e = 0; e < r.mesh.elements.size(); ++e) {
    const double sv = -r.element_stress[e](1), sh = -r.element_stress[e](0);
    const double expected = sv < st ? k1 * sv : k1 * st + k2 * (sv - st);
    if (sv >= st) ++above;
    EXPECT_NEAR(sh, expected, tol_step + tol_pen * k1 * sv) << "element " << e << ", sigma_v " << sv;
  }
  EXPECT_GT(above, static_cast<int>(r.mesh.elements.size()) / 4);  // both branches are tested
}

TEST(SiloFill, DepositionRatioSetsTheLateralRatioOfALayeredColumn) {
  // Between frictionless walls each layer's increment is uniaxial strain, so with the
  // deposition coupling sigma_h = K_d sigma_v exactly, whatever nu is (0.25 alone gives 0.33),
  // within the penalty compliance of the K0 test.
  FillOptions o = small_silo();
  o.model = MaterialModel::kMohrCoulomb;
  o.phi = o.psi = 30.0 * kDeg;
  o.cohesion = 1e3;  // the scenes' numerical cohesion: a stress-free new layer is not at the apex
  o.wall_mu = 0.0;
  o.penalty_factor = 1e4;
  o.method = FillMethod::kLayers;
  o.layers = 10;
  o.elastic.poisson = 0.25;
  o.elastic.deposition_ratio = 0.9;
  const FillResult r = run_fill(o);
  ASSERT_TRUE(r.converged) << r.message;
  const double l = 0.5 * o.mesh.width;
  const double tol = 4.0 * o.elastic.young / ((1.0 - 0.25 * 0.25) * r.normal_stiffness * l);
  for (std::size_t e = 0; e < r.mesh.elements.size(); ++e) {
    const Vec4& s = r.element_stress[e];
    EXPECT_NEAR(s(0) / s(1), 0.9, tol * 0.9) << "element " << e;
  }
  for (const auto& w : wall_profile(r, 1)) {
    if (w.z > 0.0 && w.z < o.mesh.mean_fill_height) {
      EXPECT_NEAR(w.pressure, 0.9 * o.unit_weight * (o.mesh.mean_fill_height - w.z),
                  tol * 0.9 * o.unit_weight * o.mesh.mean_fill_height + 1e-6);
    }
  }
}

TEST(SiloFill, LayersPlacedStressFreeMatchGravityForUniaxialElasticColumn) {
  // Between frictionless walls a linear elastic column is in uniaxial strain whatever the load
  // path, so sigma_v = gamma (H - z) after filling in layers as after gravity at once, provided
  // each layer is placed stress-free (a pre-strained layer would carry a spurious stress).
  FillOptions o = small_silo();
  o.model = MaterialModel::kElastic;
  o.wall_mu = 0.0;
  o.penalty_factor = 1e4;
  const FillResult g = run_fill(o);
  o.method = FillMethod::kLayers;
  o.layers = 5;
  const FillResult l = run_fill(o);
  ASSERT_TRUE(g.converged && l.converged);
  EXPECT_EQ(l.stages.size(), 5u);
  const double smax = o.unit_weight * o.mesh.mean_fill_height;
  for (std::size_t e = 0; e < g.mesh.elements.size(); ++e) {
    // Same penalty-compliance bound as the K0 test, on the largest stress.
    EXPECT_NEAR(l.element_stress[e](1), g.element_stress[e](1), 1e-4 * smax) << "element " << e;
    EXPECT_NEAR(l.element_stress[e](0), g.element_stress[e](0), 1e-4 * smax) << "element " << e;
  }
}

TEST(SiloFill, SlippingWallFollowsJanssenWithItsOwnK) {
  // A slender elastic fill (H/W = 15) on a smooth base with walls of friction tan(18 deg): the
  // wall slips over the middle 80%% of the height, where the model's own lateral pressure ratio
  // k = p_wall / mean sigma_v (averaged there) put into plane Janssen,
  // p = gamma W/(2 mu) (1 - exp(-2 mu k (H - z)/W)) (docs/models.md), must give p within 2%%.
  FillOptions o = small_silo();
  o.mesh.width = 2.0;
  o.mesh.mean_fill_height = 30.0;
  o.mesh.nx = 8;
  o.mesh.ny = 90;
  o.model = MaterialModel::kElastic;
  o.base = BaseCondition::kSmooth;
  const FillResult r = run_fill(o);
  ASSERT_TRUE(r.converged) << r.message;
  const double h = o.mesh.mean_fill_height, w = o.mesh.width, mu = o.wall_mu;
  const auto prof = wall_profile(r, 1);
  double ksum = 0.0;
  int count = 0;
  for (const auto& s : prof) {
    if (s.z < 0.1 * h || s.z > 0.9 * h) continue;
    ksum += s.pressure / mean_vertical_stress(r, s.z);
    ++count;
  }
  ASSERT_GT(count, 10);
  const double k = ksum / count;
  for (const auto& s : prof) {
    if (s.z < 0.1 * h || s.z > 0.9 * h) continue;
    EXPECT_TRUE(s.slipping) << "z = " << s.z;
    EXPECT_NEAR(s.shear, mu * s.pressure, 1e-9 * s.pressure) << "z = " << s.z;
    const double janssen = o.unit_weight * w / (2 * mu) * (1 - std::exp(-2 * mu * k * (h - s.z) / w));
    EXPECT_NEAR(s.pressure, janssen, 0.02 * janssen) << "z = " << s.z << ", k = " << k;
  }
}

// Table 1 sand on a coarse exercise-2-like mesh (Mohr-Coulomb, Janbu elasticity).
FillOptions sand_silo() {
  FillOptions o;
  o.mesh.width = 5.0;
  o.mesh.mean_fill_height = 18.6;
  o.mesh.repose = 35.0 * kDeg;
  o.mesh.nx = 8;
  o.mesh.ny = 30;
  o.mesh.grading = 3.0;
  o.elastic.janbu = true;
  o.elastic.poisson = 0.3;
  o.phi = o.psi = 35.0 * kDeg;
  o.unit_weight = 1417.0 * 9.81;
  o.gravity_steps = 5;
  return o;
}

// Vertical equilibrium: weight = base force + wall support. The free-dof residual is below
// tol * scale in the 2-norm, so its vertical sum is below sqrt(n) tol scale.
void expect_equilibrium(const FillResult& r, const FillOptions& o) {
  ASSERT_TRUE(r.converged) << r.message;
  const double scale = r.stages.back().summary.force_scale;
  const double bound = std::sqrt(static_cast<double>(r.degrees_of_freedom)) * o.solver.tolerance * scale;
  EXPECT_LT(std::abs(r.weight - r.base_force - r.wall_force), bound);
  EXPECT_GT(r.wall_force, 0.0);
  EXPECT_GT(r.base_force, 0.0);
}

TEST(SiloFill, VerticalEquilibriumMohrCoulombJanbuGravityAndLayers) {
  for (BaseCondition base : {BaseCondition::kRough, BaseCondition::kSmooth, BaseCondition::kFrictional}) {
    FillOptions o = sand_silo();
    o.base = base;
    expect_equilibrium(run_fill(o), o);
  }
  FillOptions o = sand_silo();
  o.method = FillMethod::kLayers;
  o.layers = 6;
  const FillResult r = run_fill(o);
  expect_equilibrium(r, o);
  // Weight: the whole heap-topped fill (area = W * mean height, half model).
  EXPECT_NEAR(r.weight, o.unit_weight * 0.5 * o.mesh.width * o.mesh.mean_fill_height, 1e-9 * r.weight);
  EXPECT_EQ(r.stages.size(), 6u);
}

TEST(SiloFill, HopperEquilibrium) {
  FillOptions o = sand_silo();
  o.mesh.hopper = true;
  o.mesh.mean_fill_height = 19.0;
  o.mesh.nx = 10;
  const FillResult r = run_fill(o);
  expect_equilibrium(r, o);
  bool hopper_loaded = false;
  for (const auto& s : r.wall)
    if (s.kind == WallKind::kHopper && s.pressure > 0.0) hopper_loaded = true;
  EXPECT_TRUE(hopper_loaded);
}

TEST(SiloFill, HalfAndFullModelsAgree) {
  // The full mesh is the half mesh mirrored, so the two discrete problems have the same
  // solution up to the nonlinear tolerance: right-wall pressures agree to 1e-6 of the largest.
  for (FillMethod method : {FillMethod::kGravity, FillMethod::kLayers}) {
    FillOptions half = sand_silo();
    half.method = method;
    half.layers = 4;
    half.solver.tolerance = 1e-11;
    FillOptions full = half;
    full.mesh.half = false;
    full.mesh.nx = 2 * half.mesh.nx;
    const FillResult a = run_fill(half), b = run_fill(full);
    ASSERT_TRUE(a.converged && b.converged);
    const auto pa = wall_profile(a, 1), pb = wall_profile(b, 1), pl = wall_profile(b, -1);
    ASSERT_EQ(pa.size(), pb.size());
    double pmax = 0.0;
    for (const auto& s : pa) pmax = std::max(pmax, s.pressure);
    for (std::size_t k = 0; k < pa.size(); ++k) {
      EXPECT_NEAR(pa[k].pressure, pb[k].pressure, 1e-6 * pmax) << "z = " << pa[k].z;
      EXPECT_NEAR(pl[k].pressure, pb[k].pressure, 1e-6 * pmax) << "left/right z = " << pa[k].z;
      EXPECT_NEAR(pa[k].shear, pb[k].shear, 1e-6 * pmax) << "z = " << pa[k].z;
    }
    EXPECT_NEAR(2.0 * a.weight, b.weight, 1e-12 * b.weight);
  }
}

TEST(SiloFill, NewtonAndKinsolAgree) {
  FillOptions n = sand_silo();
  n.solver.tolerance = 1e-11;
  FillOptions k = n;
  k.solver.method = NonlinearMethod::kKinsol;
  const FillResult a = run_fill(n), b = run_fill(k);
  ASSERT_TRUE(a.converged) << a.message;
  ASSERT_TRUE(b.converged) << b.message;
  double pmax = 0.0;
  for (const auto& s : a.wall) pmax = std::max(pmax, s.pressure);
  ASSERT_EQ(a.wall.size(), b.wall.size());
  for (std::size_t i = 0; i < a.wall.size(); ++i) EXPECT_NEAR(a.wall[i].pressure, b.wall[i].pressure, 1e-6 * pmax);
  std::printf("  Newton %d iterations, KINSOL %d iterations\n", a.newton_iterations, b.newton_iterations);
}

// Two fills that must end on the same solution of every stage (only the solver's path differs,
// at a tolerance of 1e-11): wall pressures and shears agree to 1e-6 of the largest pressure, the
// bound of Newton against KINSOL (SiloFill.NewtonAndKinsolAgree).
void expect_same_wall(const FillResult& a, const FillResult& b) {
  ASSERT_EQ(a.wall.size(), b.wall.size());
  double pmax = 0.0;
  for (const auto& s : a.wall) pmax = std::max(pmax, s.pressure);
  for (std::size_t i = 0; i < a.wall.size(); ++i) {
    EXPECT_NEAR(a.wall[i].pressure, b.wall[i].pressure, 1e-6 * pmax) << "z = " << a.wall[i].z;
    EXPECT_NEAR(a.wall[i].shear, b.wall[i].shear, 1e-6 * pmax) << "z = " << a.wall[i].z;
  }
}

TEST(SiloFill, WatchdogAndBacktrackingReachTheSameState) {
  // The watchdog changes only the path of the iterates, not the equations: with a tight
  // tolerance, both end on the same solution of every stage, so the wall pressures agree to
  // 1e-6 of the largest (the same bound as Newton against KINSOL). Layers with the scenes'
  // 1 kPa cohesion: the case whose first iterations the watchdog lets run at full step.
  for (FillMethod method : {FillMethod::kGravity, FillMethod::kLayers}) {
    FillOptions w = sand_silo();
    w.method = method;
    w.layers = 6;
    w.cohesion = 1000.0;
    w.solver.tolerance = 1e-11;
    FillOptions b = w;
    b.solver.watchdog = 0;
    const FillResult a = run_fill(w), c = run_fill(b);
    ASSERT_TRUE(a.converged) << a.message;
    ASSERT_TRUE(c.converged) << c.message;
    expect_same_wall(a, c);
    std::printf("  watchdog %d iterations, backtracking only %d iterations\n", a.newton_iterations,
                c.newton_iterations);
  }
}

TEST(SiloFill, FreeBlockAndWholeSystemGiveTheSameFill) {
  // Factorising only the free dofs' block (NonlinearOptions::free_block_only) solves the same
  // linear systems as the whole pattern with identity rows at the held dofs, so the iterates
  // differ by rounding only and both end within the Newton tolerance of the same solution of
  // every stage: as for Newton against KINSOL, wall pressures and shears agree to 1e-6 of the
  // largest pressure at a tolerance of 1e-11. Layers: the case where the unfilled layers' dofs
  // are held and the factorised block grows layer by layer.
  for (FillMethod method : {FillMethod::kGravity, FillMethod::kLayers}) {
    FillOptions part = sand_silo();
    part.method = method;
    part.layers = 6;
    part.cohesion = 1000.0;
    part.solver.tolerance = 1e-11;
    FillOptions whole = part;
    whole.solver.free_block_only = false;
    const FillResult a = run_fill(part), b = run_fill(whole);
    ASSERT_TRUE(a.converged) << a.message;
    ASSERT_TRUE(b.converged) << b.message;
    expect_same_wall(a, b);
    // The block is smaller than the pattern: the base's held dofs always, the unfilled layers too.
    EXPECT_LT(a.mean_factorized_dofs, b.mean_factorized_dofs);
    EXPECT_EQ(b.mean_factorized_dofs, b.degrees_of_freedom);
    std::printf("  %s: free block %.0f dofs on average, whole system %d\n",
                method == FillMethod::kLayers ? "layers" : "gravity", a.mean_factorized_dofs, b.degrees_of_freedom);
  }
}

TEST(SiloFill, PredictorFromTheSurfaceReachesTheSameFillInFewerIterations) {
  // The predictor only moves Newton's first iterate (FillOptions::predict_from_surface): both
  // runs end every layer within the Newton tolerance of the same solution, so, as for Newton
  // against KINSOL, wall pressures and shears agree to 1e-6 of the largest pressure at a
  // tolerance of 1e-11. One element row per layer, as the scenes' layered fills.
  FillOptions shifted = sand_silo();
  shifted.method = FillMethod::kLayers;
  shifted.layers = shifted.mesh.ny;
  shifted.cohesion = 1000.0;
  shifted.solver.tolerance = 1e-11;
  FillOptions own = shifted;
  own.predict_from_surface = false;
  const FillResult a = run_fill(shifted), b = run_fill(own);
  ASSERT_TRUE(a.converged) << a.message;
  ASSERT_TRUE(b.converged) << b.message;
  expect_same_wall(a, b);
  // What it is for: a better start. Deterministic counts (one thread count, one build).
  EXPECT_LT(a.newton_iterations, b.newton_iterations);
  std::printf("  predictor from the surface %d iterations, own node %d\n", a.newton_iterations, b.newton_iterations);
}

TEST(SiloFill, NewtonConvergesQuadraticallyAtTheEnd) {
  // With the consistent tangent (material and wall contact) Newton converges q-quadratically
  // once the active sets (yielding points, slipping contacts) have settled: in relative
  // residuals rho = |r| / force scale, rho_{k+1} <= C rho_k^2. C is O(10-100) here (the
  // curvature of the residual over its slope, bench runs); an inconsistent tangent converges
  // linearly, rho_{k+1} ~ 0.1 rho_k, which breaks the bound C = 1e3 once rho_k < 1e-4. The
  // last iteration of every stage is checked; 1e-13 covers rounding in the sum of the forces.
  // (Gravity steps after the first converge in one iteration: nothing yields anew in them.)
  int checked = 0;
  for (FillMethod method : {FillMethod::kGravity, FillMethod::kLayers}) {
    FillOptions o = sand_silo();
    o.method = method;
    o.layers = 6;
    o.cohesion = 1000.0;
    const FillResult r = run_fill(o);
    ASSERT_TRUE(r.converged) << r.message;
    for (const auto& st : r.stages) {
      const auto& h = st.summary.history;
      if (h.size() < 3) continue;  // converged in one iteration (linear in the step)
      const double scale = st.summary.force_scale;
      const double before = h[h.size() - 2] / scale, last = h.back() / scale;
      if (before > 1e-4) continue;  // still changing active sets
      EXPECT_LE(last, 1e3 * before * before + 1e-13) << st.name << ": " << before << " -> " << last;
      ++checked;
    }
  }
  EXPECT_GE(checked, 3);
}

TEST(SiloFill, NonConvergenceIsReportedNotThrown) {
  FillOptions o = sand_silo();
  o.solver.max_iterations = 1;
  o.solver.tolerance = 1e-16;
  FillResult r;
  EXPECT_NO_THROW(r = run_fill(o));
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.message.empty());
}

}  // namespace
}  // namespace silo::fem
