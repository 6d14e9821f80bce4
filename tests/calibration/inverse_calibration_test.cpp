// Inverse calibration on synthetic forward models (known answers): the identity problem through
// NLopt and Ceres, the same objective through both, an unreachable target, a noisy surrogate
// reaching Table 1-like targets within the budget, repeatability and the cache.
#include "silo/calibration/inverse_calibration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <filesystem>

#include "silo/calibration/synthetic_models.hpp"
#include "silo/core/error.hpp"

namespace silo::calibration {
namespace {

MicroParameter par(const std::string& name, double lower, double upper, bool log_scale = false) {
  MicroParameter p;
  p.name = name;
  p.lower = lower;
  p.upper = upper;
  p.log_scale = log_scale;
  return p;
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::path(SILO_BINARY_DIR) / "test_output" / "calibration";
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::filesystem::remove(p);
  return p;
}

// y = A x + b with a well-conditioned A; x* = (0.35, 0.7, 0.2) inside the bounds.
const std::vector<double> kA = {2.0, 0.5, 0.1, -0.3, 1.5, 0.4, 0.2, -0.2, 1.0};
const std::vector<double> kB = {1.0, 0.0, -0.5};
const std::vector<double> kX = {0.35, 0.7, 0.2};

LinearSyntheticModel identity_model() { return LinearSyntheticModel({"p1", "p2", "p3"}, {"y1", "y2", "y3"}, kA, kB); }

InverseCalibrationOptions identity_options() {
  InverseCalibrationOptions o;
  o.parameters = {par("p1", 0.0, 1.0), par("p2", 0.0, 2.0), par("p3", -1.0, 1.0)};
  for (int i = 0; i < 3; ++i) {
    double y = kB[i];
    for (int j = 0; j < 3; ++j) y += kA[i * 3 + j] * kX[j];
    o.targets.push_back({"y" + std::to_string(i + 1), y, 1.0, 0.0});
  }
  o.seeds_per_point = 1;
  o.max_forward_runs = 3000;
  o.xtol = 1e-10;
  o.stop_when_reached = false;
  return o;
}

// Exact model, zero residual at x*: both optimisers must land on x*. BOBYQA stops when its
// trust radius is below xtol = 1e-10 in the unit cube; 1e-7 in x leaves a wide margin for the
// conditioning of A (cond ~ 3). Ceres: LM on a linear least-squares problem is exact.
TEST(InverseCalibration, IdentityProblemIsRecoveredByNlopt) {
  auto model = identity_model();
  EvaluationCache cache;
  const auto r = calibrate_nlopt(model, cache, identity_options());
  ASSERT_EQ(r.best_parameters.size(), 3u);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(r.best_parameters[j], kX[j], 1e-7) << r.text();
  EXPECT_LT(r.best_objective, 1e-12);
  EXPECT_TRUE(r.converged) << r.stop_reason;
  EXPECT_EQ(r.history.size(), static_cast<std::size_t>(r.points));
  EXPECT_EQ(r.history.front().stage, "global");
}

TEST(InverseCalibration, IdentityProblemIsRecoveredByCeres) {
  auto model = identity_model();
  EvaluationCache cache;
  auto o = identity_options();
  o.global_points = 0;  // start at the midpoint: LM needs no global stage on a linear model
  const auto r = calibrate_ceres(model, cache, o);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(r.best_parameters[j], kX[j], 1e-8) << r.text();
  EXPECT_TRUE(r.converged) << r.stop_reason;
}

// One free parameter (the others fixed by equal bounds): BOBYQA needs two, Subplex takes over.
TEST(InverseCalibration, OneFreeParameterIsSolvedToo) {
  auto model = identity_model();
  EvaluationCache cache;
  auto o = identity_options();
  o.parameters[1] = par("p2", kX[1], kX[1]);
  o.parameters[2] = par("p3", kX[2], kX[2]);
  o.targets.resize(1);
  const auto r = calibrate_nlopt(model, cache, o);
  EXPECT_NE(r.method.find("Subplex"), std::string::npos) << r.method;
  EXPECT_NEAR(r.best_parameters[0], kX[0], 1e-7) << r.text();
  EXPECT_EQ(r.best_parameters[1], kX[1]);
}

// An overdetermined, inconsistent linear problem: the minimiser of the same objective is the
// weighted least-squares solution, in closed form. Ceres and NLopt must both reach it.
TEST(InverseCalibration, SameObjectiveThroughCeresAndNloptAgrees) {
  const std::vector<double> a = {1.0, 0.2, 0.3, 1.0, 1.0, 1.0, 0.5, -0.4};
  const std::vector<double> b = {0.0, 0.0, 0.0, 0.1};
  LinearSyntheticModel model({"p1", "p2"}, {"y1", "y2", "y3", "y4"}, a, b);
  InverseCalibrationOptions o;
  o.parameters = {par("p1", -2.0, 2.0), par("p2", -2.0, 2.0)};
  o.targets = {{"y1", 0.5, 1.0, 0}, {"y2", 0.8, 0.5, 0}, {"y3", 1.0, 2.0, 0}, {"y4", 0.3, 1.0, 0}};
  o.seeds_per_point = 1;
  o.max_forward_runs = 3000;
  o.xtol = 1e-10;
  o.stop_when_reached = false;
  Eigen::Matrix<double, 4, 2> am;
  Eigen::Vector4d rhs;
  for (int i = 0; i < 4; ++i) {
    const double w = 1.0 / o.targets[i].scale;
    am(i, 0) = a[i * 2] * w;
    am(i, 1) = a[i * 2 + 1] * w;
    rhs(i) = (o.targets[i].value - b[i]) * w;
  }
  const Eigen::Vector2d x = am.colPivHouseholderQr().solve(rhs);
  const double j_min = (am * x - rhs).squaredNorm();
  EvaluationCache c1, c2;
  const auto rn = calibrate_nlopt(model, c1, o);
  const auto rc = calibrate_ceres(model, c2, o);
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(rn.best_parameters[j], x(j), 1e-6) << rn.text();
    EXPECT_NEAR(rc.best_parameters[j], x(j), 1e-8) << rc.text();
    EXPECT_NEAR(rn.best_parameters[j], rc.best_parameters[j], 1e-6);
  }
  EXPECT_NEAR(rn.best_objective, j_min, 1e-10);
  EXPECT_NEAR(rc.best_objective, j_min, 1e-12);
  EXPECT_GT(j_min, 1e-3);  // the targets really are inconsistent
}

InverseCalibrationOptions disc_options(double mu_r_upper) {
  InverseCalibrationOptions o;
  o.parameters = {par("friction", 0.05, 1.0), par("wall_friction", 0.05, 1.0),
                  par("rolling_resistance", 0.0, mu_r_upper), par("stiffness", 1e6, 1e6)};
  // The benchmark's Table 1 angles; K0 = 0.45 (what the surrogate gives at phi ~ 35 deg).
  o.targets = {{"phi_i", 35.0, 1.0, 1.0}, {"phi_w", 18.0, 1.0, 1.0}, {"k0", 0.45, 0.02, 0.02}};
  return o;
}

// Discs without rolling resistance saturate near 24 deg (the surrogate's s_sat(0)): 35 deg is
// out of reach, the report says so, names the bound and gives the closest point.
TEST(InverseCalibration, UnreachableTargetIsReportedWithTheClosestPoint) {
  DiscSurrogateModel model(0.0);  // noise-free: the closest point is known exactly
  EvaluationCache cache;
  auto o = disc_options(0.0);
  o.seeds_per_point = 1;
  o.max_forward_runs = 400;
  o.targets.pop_back();  // phi_i and phi_w only: phi_w is reachable, phi_i is not
  const auto r = calibrate_nlopt(model, cache, o);
  EXPECT_FALSE(r.reached);
  EXPECT_TRUE(r.converged) << r.stop_reason;
  const auto best_exact = DiscSurrogateModel::exact({1.0, 0.0, 0.0, 1e6});
  EXPECT_NEAR(r.best_parameters[0], 1.0, 1e-3) << r.text();  // friction pushed to its bound
  EXPECT_NEAR(r.best_outputs[0], best_exact[0], 0.01) << r.text();
  EXPECT_LT(r.best_outputs[0], 25.0);
  EXPECT_NEAR(r.best_outputs[1], 18.0, 1e-3);  // the reachable target is met meanwhile
  ASSERT_GE(r.unreached.size(), 2u);
  EXPECT_NE(r.unreached[0].find("phi_i"), std::string::npos);
  EXPECT_NE(r.unreached.back().find("outside what the parameter space reaches"), std::string::npos);
  EXPECT_NE(r.unreached.back().find("friction at its upper bound"), std::string::npos);
  EXPECT_NE(r.text().find("NOT reached"), std::string::npos);
}

// Noisy surrogate (sd 0.5 deg, 0.3 deg, 0.01 per run), K = 2 seeds, 60-run budget (the default
// calibration.max_forward_runs): the targets are reached, and the noise-free outputs at the best
// point lie within the tolerance plus 4 seed-scatter standard errors (sd/sqrt(2)) of each target.
TEST(InverseCalibration, NoisySurrogateReachesTheTargetsWithinTheBudget) {
  DiscSurrogateModel model(1.0);
  EvaluationCache cache;
  auto o = disc_options(0.3);
  o.seeds_per_point = 2;
  o.max_forward_runs = 60;
  const auto r = calibrate_nlopt(model, cache, o);
  EXPECT_TRUE(r.reached) << r.text();
  EXPECT_LE(r.forward_runs, 60);
  const auto truth = DiscSurrogateModel::exact(r.best_parameters);
  const double sd[] = {0.5, 0.3, 0.01};
  const int idx[] = {0, 1, 2};
  for (int i = 0; i < 3; ++i)
    EXPECT_LE(std::abs(truth[idx[i]] - o.targets[i].value), o.targets[i].tolerance + 4 * sd[i] / std::sqrt(2.0))
        << o.targets[i].output << "\n"
        << r.text();
}

TEST(InverseCalibration, RepeatableForASeedAndFreeOnRerun) {
  const auto file = scratch("disc_cache.jsonl");
  auto o = disc_options(0.3);
  o.seeds_per_point = 2;
  o.max_forward_runs = 60;
  DiscSurrogateModel m1(1.0), m2(1.0), m3(1.0);
  EvaluationCache fresh1, fresh2;
  const auto a = calibrate_nlopt(m1, fresh1, o);
  const auto b = calibrate_nlopt(m2, fresh2, o);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    EXPECT_EQ(a.history[i].parameters, b.history[i].parameters);
    EXPECT_EQ(a.history[i].objective, b.history[i].objective);
  }
  EXPECT_EQ(a.best_parameters, b.best_parameters);
  int hits_in_first_run = 0;
  {
    EvaluationCache persisted(file);
    hits_in_first_run = calibrate_nlopt(m3, persisted, o).cache_hits;  // points the search revisited
  }
  const int calls = m3.calls();
  EXPECT_GT(calls, 0);
  DiscSurrogateModel m4(1.0);
  EvaluationCache reread(file);
  const auto c = calibrate_nlopt(m4, reread, o);
  EXPECT_EQ(m4.calls(), 0);  // every run of the rerun came from the file
  EXPECT_EQ(c.forward_runs, 0);
  EXPECT_EQ(c.cache_hits, calls + hits_in_first_run);
  EXPECT_EQ(c.best_parameters, a.best_parameters);
  // A different seed set is a different calibration.
  auto o2 = o;
  o2.base_seed = 100;
  DiscSurrogateModel m5(1.0);
  EvaluationCache fresh3;
  const auto d = calibrate_nlopt(m5, fresh3, o2);
  EXPECT_NE(d.history.front().objective, a.history.front().objective);
}

// K = 1 during the search, then the best point confirmed over 4 seeds: the reported means are
// the 4-seed means at the best point (recomputed here from the model), with a non-zero error,
// and the confirmation runs stay inside the budget.
TEST(InverseCalibration, BestPointIsConfirmedOverMoreSeeds) {
  DiscSurrogateModel model(1.0);
  EvaluationCache cache;
  auto o = disc_options(0.3);
  o.seeds_per_point = 1;
  o.confirm_seeds = 4;
  o.max_forward_runs = 40;
  const auto r = calibrate_nlopt(model, cache, o);
  EXPECT_EQ(r.best_seeds, 4);
  EXPECT_LE(r.forward_runs, 40);
  DiscSurrogateModel check(1.0);
  for (int i = 0; i < 3; ++i) {
    double mean = 0.0;
    for (std::uint64_t s = 1; s <= 4; ++s)
      mean += check.evaluate(r.best_parameters, s)[static_cast<std::size_t>(i)] / 4.0;
    EXPECT_NEAR(r.best_outputs[i], mean, 1e-12);
    EXPECT_GT(r.best_outputs_se[i], 0.0);
  }
  EXPECT_NE(r.text().find("over 4 seeds"), std::string::npos);
}

// Rule 2 of the stopping rule: with a noisy model and an unreachable target, the search stops
// when its progress is below the seed scatter, long before a generous budget.
TEST(InverseCalibration, NoiseRuleStopsAStalledSearch) {
  DiscSurrogateModel model(1.0);
  EvaluationCache cache;
  auto o = disc_options(0.0);  // phi_i = 35 deg out of reach
  o.seeds_per_point = 2;
  o.max_forward_runs = 2000;
  o.xtol = 1e-12;  // rule 3 effectively off: only the noise rule can end the search early
  const auto r = calibrate_nlopt(model, cache, o);
  EXPECT_TRUE(r.converged);
  EXPECT_NE(r.stop_reason.find("seed-scatter standard error"), std::string::npos) << r.stop_reason;
  EXPECT_LT(r.forward_runs, 2000);
  EXPECT_FALSE(r.reached);
  ASSERT_FALSE(r.unreached.empty());
  EXPECT_NE(r.unreached.back().find("noise level"), std::string::npos) << r.text();
}

TEST(InverseCalibration, BudgetStopsTheSearchHonestly) {
  DiscSurrogateModel model(1.0);
  EvaluationCache cache;
  auto o = disc_options(0.3);
  o.seeds_per_point = 3;
  o.max_forward_runs = 10;  // three points of three seeds
  const auto r = calibrate_nlopt(model, cache, o);
  EXPECT_EQ(r.forward_runs, 9);
  EXPECT_EQ(r.points, 3);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.stop_reason.find("budget"), std::string::npos);
  if (!r.reached) {
    EXPECT_NE(r.unreached.back().find("not decided"), std::string::npos);
  }
}

TEST(InverseCalibration, RejectsInconsistentOptions) {
  DiscSurrogateModel model(0.0);
  EvaluationCache cache;
  auto o = disc_options(0.3);
  o.parameters[0].name = "mu";
  EXPECT_THROW(calibrate_nlopt(model, cache, o), InputError);
  o = disc_options(0.3);
  o.parameters[1].lower = 2.0;  // lower > upper
  EXPECT_THROW(calibrate_nlopt(model, cache, o), InputError);
  o = disc_options(0.3);
  o.parameters[2].log_scale = true;  // lower bound 0 in log space
  EXPECT_THROW(calibrate_nlopt(model, cache, o), InputError);
  o = disc_options(0.3);
  o.seeds_per_point = 5;
  o.max_forward_runs = 4;
  EXPECT_THROW(calibrate_nlopt(model, cache, o), InputError);
  EXPECT_EQ(parse_local_method("sbplx"), LocalMethod::kSbplx);
  EXPECT_THROW(parse_local_method("bfgs"), InputError);
}

// A forward run that fails inside the NLopt search (a DEM test that does not settle, say) must
// reach the user with its own message: NLopt's C++ wrapper turns foreign exceptions into a bare
// "nlopt failure", which said nothing about which run failed or why.
class FailsAfter : public ForwardModel {
 public:
  explicit FailsAfter(int runs) : left_(runs) {}
  std::string identity() const override { return "fails-after"; }
  std::vector<std::string> parameter_names() const override { return {"p1", "p2", "p3"}; }
  std::vector<std::string> output_names() const override { return {"y1", "y2", "y3"}; }
  std::vector<double> evaluate(const std::vector<double>& x, std::uint64_t seed) override {
    if (left_-- <= 0) throw RunError("DEM heap: the poured heap did not settle in 40 s");
    return inner_.evaluate(x, seed);
  }

 private:
  int left_;
  LinearSyntheticModel inner_ = identity_model();
};

TEST(InverseCalibration, AForwardRunFailureInsideNloptKeepsItsMessage) {
  for (int global : {0, 8}) {  // the failure in the local search, with and without a global stage first
    FailsAfter model(global + 5);
    EvaluationCache cache;
    auto o = identity_options();
    o.global_points = global;
    try {
      calibrate_nlopt(model, cache, o);
      FAIL() << "the failing forward run was swallowed";
    } catch (const RunError& e) {
      EXPECT_NE(std::string(e.what()).find("did not settle"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace silo::calibration
