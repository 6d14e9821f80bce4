// The implicit integrator of fem/newmark.hpp against closed forms: the first axial mode of a
// fixed-free elastic bar (its frequency on the lumped-mass chain and the trapezoidal rule's
// period error), the energy balance of a suddenly loaded elastic block, and HHT-alpha's
// dissipation and second-order convergence.
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "silo/core/error.hpp"
#include "silo/fem/linear_solver.hpp"
#include "silo/fem/newmark.hpp"
#include "silo/fem/solid_model.hpp"

namespace silo::fem {
namespace {

constexpr double kE = 1e7, kRho = 1000.0, kL = 10.0, kWidth = 0.2;
constexpr int kRows = 20;

std::shared_ptr<const Material> elastic(double nu) {
  ElasticLaw law;
  law.young = kE;
  law.poisson = nu;
  return make_elastic(law);
}

// A fixed-free bar of one element column with every u_x held and nu = 0: each row of nodes
// moves as one, the strain is uniaxial and the stress E eps_yy, so the bar is the chain of
// kRows springs E w / h whose lumped masses are rho w h (rho w h / 2 at the free end).
struct Bar {
  Bar() : model(make_rectangle_mesh(0.0, kWidth, 0.0, kL, 1, kRows), elastic(0.0)), lin(model.pattern()) {
    const Mesh& m = model.mesh();
    for (int i = 0; i < m.node_columns; ++i)
      for (int j = 0; j < m.node_rows; ++j) {
        model.hold(2 * m.node(i, j));
        if (j == 0) model.hold(2 * m.node(i, j) + 1);
      }
  }
  double tip() const { return model.displacement()(2 * model.mesh().node(0, kRows) + 1); }
  SolidModel model;
  SparseDirectSolver lin;
};

const double kC = std::sqrt(kE / kRho);
const double kK = std::numbers::pi / (2.0 * kL);  // first mode sin(k y), k L = pi / 2
const double kH = kL / kRows;
// The chain's exact first frequency: K phi = omega^2 M phi holds for phi_j = sin(k y_j) with
// omega_h = (2 c / h) sin(k h / 2), at the interior nodes and at the free end (half mass) alike.
const double kOmegaH = 2.0 * kC / kH * std::sin(0.5 * kK * kH);
constexpr double kAmplitude = 1e-3;  // m

// Velocity of the discrete first mode with tip amplitude kAmplitude: u = A sin(k y) sin(omega_h t).
Eigen::VectorXd mode_velocity(const SolidModel& model) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model.dof_count());
  for (std::size_t n = 0; n < model.mesh().nodes.size(); ++n)
    v(2 * n + 1) = kAmplitude * kOmegaH * std::sin(kK * model.mesh().nodes[n].y());
  return v;
}

NewmarkOptions options(double alpha) {
  NewmarkOptions o;
  o.alpha = alpha;
  o.solver.tolerance = 1e-12;
  return o;
}

// Strain energy of a linear elastic model from its stress-free state, J/m: u . f_int(u) / 2,
// with f_int = r + f_body + f_load (the model's last evaluate at u).
double strain_energy(SolidModel& model, const Eigen::VectorXd& f_body) {
  Eigen::VectorXd r;
  model.evaluate(model.displacement(), r, false);
  return 0.5 * model.displacement().dot(model.full_residual() + f_body);
}

// Times at which the tip crosses zero going either way, s (linear interpolation between steps).
std::vector<double> tip_zero_crossings(double dt, double alpha, double t_end) {
  Bar bar;
  NewmarkIntegrator in(bar.model, bar.lin, kRho, Eigen::Vector2d::Zero(), options(alpha), {}, 0.0,
                       mode_velocity(bar.model));
  std::vector<double> crossings;
  double prev = bar.tip();
  while (in.time() < t_end) {
    const double t0 = in.time();
    EXPECT_TRUE(in.advance(dt).converged);
    const double now = bar.tip();
    if (prev != 0.0 && (prev < 0.0) != (now < 0.0)) crossings.push_back(t0 + dt * prev / (prev - now));
    prev = now;
  }
  return crossings;
}

// The trapezoidal rule's period on a mode omega: its discrete frequency is
// (2 / dt) atan(omega dt / 2) (Hughes 1987, sec. 9.3.2), period longer by about (omega dt)^2 / 12.
TEST(Newmark, FirstAxialModePeriodOfAFixedFreeBarHasTheTrapezoidalRulesError) {
  for (double omega_dt : {0.3, 0.15}) {
    const double dt = omega_dt / kOmegaH;
    const double t_h = 2.0 * std::numbers::pi / kOmegaH;
    const std::vector<double> zc = tip_zero_crossings(dt, 0.0, 3.2 * t_h);
    ASSERT_GE(zc.size(), 6u);
    // The tip starts at zero going up: crossings at half periods.
    const double period = 2.0 * (zc.back() - zc.front()) / static_cast<double>(zc.size() - 1);
    const double trapezoid = 2.0 * std::numbers::pi / (2.0 / dt * std::atan(0.5 * kOmegaH * dt));
    const double elongation = omega_dt * omega_dt / 12.0;
    // The elongation predicted to within its next term, (omega dt)^4 / 80 (Taylor series of
    // the arctangent), and the measurement to within the interpolation of the crossings, whose
    // time error is under (omega dt)^3 / (24 omega) each (the cubic term of the sine), over
    // about 3 periods: 1e-4 of the period at omega dt = 0.3.
    EXPECT_NEAR(trapezoid / t_h - 1.0, elongation, std::pow(omega_dt, 4) / 80.0);
    EXPECT_NEAR(period / trapezoid, 1.0, 1e-4) << "omega dt = " << omega_dt;
    EXPECT_GT(period / t_h - 1.0, 0.5 * elongation);
    // The continuum bar, omega = pi c / (2 L): the chain's frequency is lower by about
    // (k h)^2 / 24 = 2.6e-4 (the sine above), so its period longer by as much.
    const double t_exact = 4.0 * kL / kC;
    EXPECT_NEAR(period / t_exact - 1.0, elongation + std::pow(kK * kH, 2) / 24.0, 2e-4);
  }
}

// A block fixed at its base, stress-free and at rest, whose weight is switched on at t = 0:
// with alpha = 0 and no damping, T + U - W_gravity stays 0, U = u.f_int/2 the strain energy of
// the linear elastic solid. What may remain is the Newton residual's work: each step at most
// |du| (|R_n| + |R_n+1|) / 2 (NewmarkIntegrator's error_bound), plus rounding.
TEST(Newmark, SuddenlyLoadedElasticBlockConservesEnergyWithTheTrapezoidalRule) {
  SolidModel model(make_rectangle_mesh(0.0, 2.0, 0.0, 4.0, 4, 8), elastic(0.3));
  const Mesh& m = model.mesh();
  for (int i = 0; i < m.node_columns; ++i) {
    model.hold(2 * m.node(i, 0));
    model.hold(2 * m.node(i, 0) + 1);
  }
  const Eigen::Vector2d b(0.0, -kRho * 9.81);
  model.set_body_force(b);
  SparseDirectSolver lin(model.pattern());
  NewmarkOptions o = options(0.0);
  o.solver.tolerance = 1e-10;
  NewmarkIntegrator in(model, lin, kRho, b, o);
  Eigen::VectorXd f_body = -9.81 * lumped_mass(model, kRho);
  for (int d = 0; d < model.dof_count(); d += 2) f_body(d) = 0.0;
  double largest_kinetic = 0.0;
  for (int k = 0; k < 200; ++k) {
    ASSERT_TRUE(in.advance(2e-3).converged);
    const double t = in.energy().kinetic, w = f_body.dot(model.displacement());
    const double u = strain_energy(model, f_body);
    const double tol = in.energy().error_bound + 1e-12 * w;
    EXPECT_NEAR(t + u - w, 0.0, tol) << "step " << k;
    EXPECT_NEAR(in.energy().error, 0.0, tol) << "step " << k;
    EXPECT_NEAR(in.energy().body_work, w, 1e-12 * w);
    largest_kinetic = std::max(largest_kinetic, t);
  }
  // A sudden load makes the block vibrate about its static deflection: at the static point
  // T = W / 2 (U = W / 2 there), so the largest kinetic energy is of the order of the work.
  EXPECT_GT(largest_kinetic, 0.1 * in.energy().body_work);
}

// Energy of the bar's mode, T + U, J/m.
double mode_energy(Bar& bar, const NewmarkIntegrator& in) {
  return in.energy().kinetic + strain_energy(bar.model, Eigen::VectorXd::Zero(bar.model.dof_count()));
}

TEST(Newmark, HhtAlphaDissipatesTheModesEnergy) {
  for (double alpha : {-0.1, -0.3}) {
    Bar bar;
    const double dt = 1.0 / kOmegaH;  // omega dt = 1: a coarsely resolved mode
    NewmarkIntegrator in(bar.model, bar.lin, kRho, Eigen::Vector2d::Zero(), options(alpha), {}, 0.0,
                         mode_velocity(bar.model));
    const double e0 = mode_energy(bar, in);
    double last_period_energy = e0;
    const double period = 2.0 * std::numbers::pi / kOmegaH;
    for (int cycle = 1; cycle <= 4; ++cycle) {
      while (in.time() < cycle * period - 1e-12)
        ASSERT_TRUE(in.advance(std::min(dt, cycle * period - in.time())).converged);
      const double e = mode_energy(bar, in);
      EXPECT_LT(e, last_period_energy) << "alpha " << alpha << ", cycle " << cycle;
      last_period_energy = e;
      // The integrator's balance error is the energy lost: T + U - E_0 (no load, no damping).
      EXPECT_NEAR(in.energy().error, e - e0, 1e-9 * e0 + in.energy().error_bound);
    }
    EXPECT_LT(last_period_energy, 0.99 * e0) << "alpha " << alpha;
  }
}

// Rayleigh damping C = a_M M + b_K K on one mode: its damping ratio is zeta = a_M / (2 omega) +
// b_K omega / 2, so the mode's energy decays as exp(-2 zeta omega t) = exp(-(a_M + b_K omega^2) t)
// (Clough & Penzien 1993, Dynamics of Structures, sec. 12-4), up to a ripple within each cycle of
// relative size about zeta (the damping force's work is not uniform over the cycle). The
// trapezoidal rule keeps the balance with the damping's work to the Newton bound.
TEST(Newmark, RayleighDampingDecaysTheModesEnergyAtItsClosedFormRate) {
  Bar bar;
  NewmarkOptions o = options(0.0);
  o.rayleigh_mass = 0.5;        // 1/s
  o.rayleigh_stiffness = 1e-3;  // s
  const double rate = o.rayleigh_mass + o.rayleigh_stiffness * kOmegaH * kOmegaH;
  const double zeta = 0.5 * rate / kOmegaH;
  NewmarkIntegrator in(bar.model, bar.lin, kRho, Eigen::Vector2d::Zero(), o, {}, 0.0, mode_velocity(bar.model));
  const double e0 = mode_energy(bar, in);
  const double dt = 0.1 / kOmegaH, period = 2.0 * std::numbers::pi / kOmegaH;
  for (int cycle = 1; cycle <= 4; ++cycle) {
    while (in.time() < cycle * period - 1e-12)
      ASSERT_TRUE(in.advance(std::min(dt, cycle * period - in.time())).converged);
    const double e = mode_energy(bar, in);
    EXPECT_NEAR(e / e0, std::exp(-rate * in.time()), 2.0 * zeta * std::exp(-rate * in.time())) << "cycle " << cycle;
    EXPECT_NEAR(in.energy().error, 0.0, in.energy().error_bound + 1e-12 * e0);
    EXPECT_NEAR(in.energy().damping_work, e0 - e, in.energy().error_bound + 1e-12 * e0);
  }
}

// Observed order of the tip displacement's error at t = 1 s against the exact motion of the
// discrete mode, A sin(omega_h t): p = log2(e(dt) / e(dt / 2)). Second order for every alpha in
// [-1/3, 0] (Hilber et al. 1977); observed within 0.2 of 2 once omega dt <= 0.2.
double tip_error(double dt, double alpha) {
  Bar bar;
  NewmarkIntegrator in(bar.model, bar.lin, kRho, Eigen::Vector2d::Zero(), options(alpha), {}, 0.0,
                       mode_velocity(bar.model));
  const int steps = static_cast<int>(std::lround(1.0 / dt));
  for (int k = 0; k < steps; ++k) EXPECT_TRUE(in.advance(1.0 / steps).converged);
  return std::abs(bar.tip() - kAmplitude * std::sin(kOmegaH * in.time()));
}

TEST(Newmark, HhtAlphaConvergesAtSecondOrder) {
  for (double alpha : {0.0, -0.1, -0.3}) {
    const double e1 = tip_error(1.0 / 100, alpha), e2 = tip_error(1.0 / 200, alpha), e3 = tip_error(1.0 / 400, alpha);
    EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.2) << "alpha " << alpha;
    EXPECT_NEAR(std::log2(e2 / e3), 2.0, 0.2) << "alpha " << alpha;
  }
}

TEST(Newmark, AlphaOutsideTheStableRangeIsRefused) {
  Bar bar;
  for (double alpha : {0.1, -0.5}) {
    NewmarkOptions o = options(alpha);
    EXPECT_THROW(NewmarkIntegrator(bar.model, bar.lin, kRho, Eigen::Vector2d::Zero(), o), InputError);
  }
}

}  // namespace
}  // namespace silo::fem
