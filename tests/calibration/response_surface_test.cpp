// The response-surface search (local_method = "response_surface") and its seed-blocked linear
// fit: exact recovery on exact data, honest standard errors on noisy data, and on a DEM-like
// noisy model with seed effects (the scatter of the DEM lab: a fabric per seed plus run noise)
// the root within the error it reports, in fewer runs than Nelder-Mead.
#include "silo/calibration/response_surface.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "silo/calibration/inverse_calibration.hpp"
#include "silo/calibration/synthetic_models.hpp"
#include "silo/core/error.hpp"

namespace silo::calibration {
namespace {

// Two parameters in [0, 1] (think rolling resistance and log stiffness), two angle-like
// outputs, mildly nonlinear, each run = true value + seed effect (the same for a seed at every
// point: common random numbers, sd 1.2 and 0.6 deg) + run noise (sd 0.6 and 0.5 deg), the
// magnitudes of the 400-disc biaxial and the 12-heap reading (bench/calibration_table1_results.md).
class SeedBlockedModel : public ForwardModel {
 public:
  static constexpr double kSeedSd[2] = {1.2, 0.6};
  static constexpr double kRunSd[2] = {0.6, 0.5};
  std::string identity() const override { return "seed-blocked-test/1"; }
  std::vector<std::string> parameter_names() const override { return {"a", "b"}; }
  std::vector<std::string> output_names() const override { return {"phi_i", "phi_r"}; }
  static std::vector<double> exact(const std::vector<double>& x) {
    const double a = x[0], b = x[1];
    return {30.0 + 8.0 * b + 2.0 * a + 1.5 * a * b, 31.0 + 6.0 * a - 1.5 * a * a + 1.0 * b};
  }
  std::vector<double> evaluate(const std::vector<double>& x, std::uint64_t seed) override {
    ++calls_;
    auto y = exact(x);
    for (std::size_t i = 0; i < 2; ++i)
      y[i] += kSeedSd[i] * synthetic_normal({}, seed, 10 + i) + kRunSd[i] * synthetic_normal(x, seed, 20 + i);
    return y;
  }
  int calls() const { return calls_; }

 private:
  int calls_ = 0;
};

MicroParameter par(const std::string& name) {
  MicroParameter p;
  p.name = name;
  p.lower = 0.0;
  p.upper = 1.0;
  return p;
}

InverseCalibrationOptions seed_blocked_options(LocalMethod method) {
  InverseCalibrationOptions o;
  o.parameters = {par("a"), par("b")};
  o.targets = {{"phi_i", 35.0, 1.0, 1.0}, {"phi_r", 35.0, 1.0, 1.0}};
  o.seeds_per_point = 3;
  o.max_forward_runs = 60;
  o.global_points = 0;  // from the midpoint, as the Table 1 scene
  o.local_method = method;
  o.xtol = 0.01;
  o.stall_points = 8;
  return o;
}

// y = a_s + g.(u - c) exactly: the fit returns the gradient and the mean intercept exactly,
// with residual degrees of freedom n - seeds - d.
TEST(ResponseSurface, ExactLinearDataWithSeedEffectsIsRecovered) {
  const std::vector<double> c = {0.4, 0.6};
  const double g[2][2] = {{3.0, -1.0}, {0.5, 2.0}};
  const double a[2][3] = {{10.0, 11.0, 9.5}, {-2.0, -1.0, -2.5}};
  std::vector<ResponseObservation> obs;
  for (const auto& u : std::vector<std::vector<double>>{{0.4, 0.6}, {0.55, 0.6}, {0.4, 0.75}, {0.2, 0.3}})
    for (int s = 0; s < 3; ++s) {
      ResponseObservation o{u, s, {}};
      for (int i = 0; i < 2; ++i) o.y.push_back(a[i][s] + g[i][0] * (u[0] - c[0]) + g[i][1] * (u[1] - c[1]));
      obs.push_back(o);
    }
  const auto lr = fit_local_response(obs, c);
  EXPECT_EQ(lr.observations, 12);
  EXPECT_EQ(lr.dof, 12 - 3 - 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(lr.value[i], (a[i][0] + a[i][1] + a[i][2]) / 3.0, 1e-12);
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(lr.gradient[i][k], g[i][k], 1e-12);
    // No run noise: the error is the seed population's alone, sd(a_s) / sqrt(3).
    double m = 0.0, ss = 0.0;
    for (double v : a[i]) m += v / 3.0;
    for (double v : a[i]) ss += (v - m) * (v - m);
    EXPECT_NEAR(lr.value_se[i], std::sqrt(ss / 2.0 / 3.0), 1e-9);
  }
}

// The step on an exact linear model y = v + G delta: the root when it lies inside the bounds
// and the trust region; scaled back to the trust radius along the same direction; and with the
// root beyond a bound, that coordinate held at the bound and the other solving its target alone.
TEST(ResponseSurface, StepReachesTheRootOrStopsAtTheTrustRegionOrTheBound) {
  LocalResponse lr;
  lr.value = {34.0, 36.0};
  lr.gradient = {{10.0, 2.0}, {1.0, 8.0}};
  const std::vector<MacroTarget> t = {{"phi_i", 35.0, 1.0, 1.0}, {"phi_r", 35.0, 1.0, 1.0}};
  // Root: 10 a + 2 b = 1, a + 8 b = -1 -> a = 10/78, b = -11/78.
  const auto d = response_surface_step(lr, t, {0.5, 0.5}, 0.3);
  EXPECT_NEAR(d[0], 10.0 / 78.0, 1e-12);
  EXPECT_NEAR(d[1], -11.0 / 78.0, 1e-12);
  const auto dt = response_surface_step(lr, t, {0.5, 0.5}, 0.07);
  EXPECT_NEAR(std::max(std::abs(dt[0]), std::abs(dt[1])), 0.07, 1e-12);
  EXPECT_NEAR(dt[0] / dt[1], d[0] / d[1], 1e-12);  // same direction
  // b at 0.05 from its lower bound: held at 0 (delta -0.05), a re-solved on both targets.
  const auto db = response_surface_step(lr, t, {0.5, 0.05}, 0.3);
  EXPECT_NEAR(db[1], -0.05, 1e-12);
  // Least squares in a alone: r = (-1 - 0.1 + 10 a, 1 - 0.4 + a) -> a = (10 * 1.1 - 0.6) / 101.
  EXPECT_NEAR(db[0], (10.0 * 1.1 - 0.6) / 101.0, 1e-12);
}

TEST(ResponseSurface, ADesignThatCannotDetermineTheGradientIsRefused) {
  // Three points on a line in 2D: the gradient across the line is not determined.
  std::vector<ResponseObservation> obs;
  for (double t : {0.1, 0.5, 0.9})
    for (int s = 0; s < 2; ++s) obs.push_back({{t, t}, s, {1.0 + t + 0.1 * s}});
  EXPECT_THROW(fit_local_response(obs, {0.5, 0.5}), InputError);
  EXPECT_THROW(fit_local_response({}, {0.5}), InputError);
  EXPECT_THROW(fit_local_response({{{0.1, 0.2}, 0, {1.0}}}, {0.5}), InputError);  // coordinates
}

// Coverage of the reported error: 400 replicates of a 4-point, 3-seed design with seed effects
// (sd 1) and run noise (sd 0.5); |fit - truth| <= 2 se should hold about 95 % of the time (the
// se is estimated from few dof, and the method-of-moments seed term is clipped at 0, so the
// band is 85-99 %: below 85 % the error would be understated).
TEST(ResponseSurface, ReportedErrorCoversTheSeedPopulationMean) {
  int covered = 0;
  const int reps = 400;
  const std::vector<double> c = {0.5, 0.5};
  for (int r = 0; r < reps; ++r) {
    std::vector<ResponseObservation> obs;
    for (const auto& u : std::vector<std::vector<double>>{{0.5, 0.5}, {0.65, 0.5}, {0.5, 0.65}, {0.3, 0.4}})
      for (int s = 0; s < 3; ++s) {
        const auto seed = static_cast<std::uint64_t>(1000 * r + s);
        const double y = 2.0 + 4.0 * (u[0] - 0.5) - 3.0 * (u[1] - 0.5) + 1.0 * synthetic_normal({}, seed, 1) +
                         0.5 * synthetic_normal(u, seed, 2);
        obs.push_back({u, s, {y}});
      }
    const auto lr = fit_local_response(obs, c);
    if (std::abs(lr.value[0] - 2.0) <= 2.0 * lr.value_se[0]) ++covered;
  }
  const double rate = static_cast<double>(covered) / reps;
  EXPECT_GE(rate, 0.85);
  EXPECT_LE(rate, 0.995);
}

// The search alone (no confirmation), K = 3 from the midpoint, over 20 seed sets (base seeds
// 1, 101, ...): it stops by its own rule (rule b of inverse_calibration.hpp), its chosen point's noise-free outputs lie
// within 3 of the standard errors it reports there for at least 80 % of the targets (an
// honest error: with a 3-seed se, P(|t_2| <= 3) = 0.905; 40 draws scatter by 5 %), and
// against Nelder-Mead on the same model, seeds and budget it needs fewer runs on average and
// lands no farther from the root on average (noise-free objective; both are limited by the
// 3-seed population error, which no search at K = 3 can beat, so "no farther" is the claim).
TEST(ResponseSurface, SearchFindsTheRootOfANoisyModelInFewerRunsThanNelderMead) {
  const int reps = 20;
  double rs_runs = 0.0, nm_runs = 0.0, rs_obj = 0.0, nm_obj = 0.0;
  int covered = 0, own_rule = 0;
  for (int r = 0; r < reps; ++r) {
    SeedBlockedModel rs_model, nm_model;
    EvaluationCache c1, c2;
    auto o = seed_blocked_options(LocalMethod::kResponseSurface);
    o.stop_when_reached = false;
    o.base_seed = 1 + 100 * static_cast<std::uint64_t>(r);
    auto onm = seed_blocked_options(LocalMethod::kNelderMead);
    onm.base_seed = o.base_seed;
    const auto rs = calibrate_nlopt(rs_model, c1, o);
    const auto nm = calibrate_nlopt(nm_model, c2, onm);
    if (rs.converged && rs.stop_reason.find("below its standard error") != std::string::npos) ++own_rule;
    const auto truth = SeedBlockedModel::exact(rs.best_parameters);
    const auto nm_truth = SeedBlockedModel::exact(nm.best_parameters);
    for (int i = 0; i < 2; ++i) {
      rs_obj += std::pow(truth[i] - 35.0, 2) / reps;
      nm_obj += std::pow(nm_truth[i] - 35.0, 2) / reps;
      if (std::abs(truth[i] - rs.best_outputs[i]) <= 3.0 * rs.best_outputs_se[i]) ++covered;
    }
    rs_runs += static_cast<double>(rs.forward_runs) / reps;
    nm_runs += static_cast<double>(nm.forward_runs) / reps;
  }
  std::printf("response surface: %.1f runs, true objective %.3f; Nelder-Mead: %.1f runs, %.3f; coverage %d/%d\n",
              rs_runs, rs_obj, nm_runs, nm_obj, covered, 2 * reps);
  EXPECT_GE(own_rule, reps * 3 / 4);
  EXPECT_GE(covered, 2 * reps * 8 / 10);
  EXPECT_LT(rs_runs, nm_runs);
  EXPECT_LE(rs_obj, nm_obj);
}

// Search plus sequential confirmation within 60 runs (the default calibration.max_forward_runs): the verdict is decided
// and right about the noise-free truth, and the reported seed mean is honest (within 3 se).
TEST(ResponseSurface, SearchThenSequentialConfirmationDecidesWithinTheBudget) {
  SeedBlockedModel model;
  EvaluationCache cache;
  auto o = seed_blocked_options(LocalMethod::kResponseSurface);
  o.stop_when_reached = false;
  o.confirm_seeds = 40;
  o.confirm_step = 2;
  const auto r = calibrate_nlopt(model, cache, o);
  EXPECT_LE(r.forward_runs, 60);
  EXPECT_EQ(model.calls(), r.forward_runs);
  EXPECT_GT(r.best_seeds, 3);
  EXPECT_NE(r.confirmation.find("decided"), std::string::npos) << r.text();
  const auto truth = SeedBlockedModel::exact(r.best_parameters);
  for (int i = 0; i < 2; ++i) {
    EXPECT_LE(std::abs(r.best_outputs[i] - truth[i]), 3.0 * r.best_outputs_se[i]) << r.text();
    if (r.reached) {
      EXPECT_LE(std::abs(truth[i] - 35.0), 1.0) << r.text();
    }
  }
  EXPECT_TRUE(r.reached) << r.text();
}

// A budget that cannot pay for the confirmation (13 runs: start, two axis points, one step of
// 3 seeds, 1 run left): the search ends inside the budget, at an evaluated point, undecided, and
// says why.
TEST(ResponseSurface, ABudgetTooSmallToConfirmEndsUndecidedAndSaysWhy) {
  for (int budget : {9, 10, 13, 16}) {
    SeedBlockedModel model;
    EvaluationCache cache;
    auto o = seed_blocked_options(LocalMethod::kResponseSurface);
    o.stop_when_reached = false;
    o.max_forward_runs = budget;
    o.confirm_seeds = 30;
    o.confirm_step = 2;
    const auto r = calibrate_nlopt(model, cache, o);
    EXPECT_LE(r.forward_runs, budget);
    ASSERT_EQ(r.best_parameters.size(), 2u) << budget;
    EXPECT_FALSE(r.reached) << r.text();
    const bool says_budget =
        r.stop_reason.find("budget") != std::string::npos || r.confirmation.find("budget") != std::string::npos;
    EXPECT_TRUE(says_budget) << budget << "\n" << r.text();
    // The point reported is one that was run with the seeds it reports.
    ASSERT_FALSE(r.history.empty());
    bool found = false;
    for (const auto& h : r.history) found = found || h.parameters == r.best_parameters;
    EXPECT_TRUE(found) << r.text();
  }
}

TEST(ResponseSurface, LocalMethodNameRoundTrips) {
  EXPECT_EQ(parse_local_method("response_surface"), LocalMethod::kResponseSurface);
  EXPECT_EQ(local_method_name(LocalMethod::kResponseSurface), "response_surface");
  try {
    parse_local_method("kriging");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("response_surface"), std::string::npos);
  }
}

}  // namespace
}  // namespace silo::calibration
