// Element and assembly verification: the patch test on a distorted mesh, and the observed
// convergence rate against a manufactured closed-form elastic solution (MFEM-style table).
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include <gtest/gtest.h>

#include "patch_test.hpp"
#include "silo/fem/element_q4.hpp"
#include "silo/fem/linear_solver.hpp"
#include "silo/fem/nonlinear_solver.hpp"
#include "silo/fem/solid_model.hpp"

namespace silo::fem {
namespace {

std::shared_ptr<const Material> elastic(double e, double nu) {
  ElasticLaw law;
  law.young = e;
  law.poisson = nu;
  return make_elastic(law);
}

TEST(PatchTest, LinearFieldIsExactOnDistortedMeshWithAndWithoutBbar) {
  for (bool bbar : {true, false}) {
    Mesh mesh = make_rectangle_mesh(0.0, 3.0, 0.0, 3.0, 3, 3);
    // Distort the four interior nodes.
    mesh.nodes[mesh.node(1, 1)] += Eigen::Vector2d(0.21, 0.13);
    mesh.nodes[mesh.node(2, 1)] += Eigen::Vector2d(-0.17, 0.24);
    mesh.nodes[mesh.node(1, 2)] += Eigen::Vector2d(0.12, -0.22);
    mesh.nodes[mesh.node(2, 2)] += Eigen::Vector2d(-0.19, -0.11);
    SolidModel model(mesh, elastic(2e7, 0.3), bbar);
    auto exact = [](const Eigen::Vector2d& x) {
      return Eigen::Vector2d(1e-3 + 2e-3 * x.x() - 1e-3 * x.y(), -5e-4 + 1e-3 * x.x() - 3e-3 * x.y());
    };
    test::expect_patch_reproduced(model, mesh, exact);
    // Constant strain -> constant stress at every Gauss point.
    const Vec4 eps(2e-3, -3e-3, 0.0, 0.0);
    const Vec4 sigma = ElasticLaw::matrix(2e7, 0.3) * eps;
    for (const auto& st : model.states()) EXPECT_LT((st.stress - sigma).norm(), 1e-8 * sigma.norm());
  }
}

// Manufactured solution on the unit square (closed form, u = 0 on the boundary):
// u_x = sin(pi x) sin(pi y), u_y = 0, so b = -div sigma is
// b_x = pi^2 (lambda + 3G) sin(pi x) sin(pi y), b_y = -pi^2 (lambda + G) cos(pi x) cos(pi y).
double l2_error(int n, bool bbar) {
  const double e = 1.0, nu = 0.3, pi = std::numbers::pi;
  const double g = e / (2 * (1 + nu)), lambda = e * nu / ((1 + nu) * (1 - 2 * nu));
  Mesh mesh = make_rectangle_mesh(0.0, 1.0, 0.0, 1.0, n, n);
  SolidModel model(mesh, elastic(e, nu), bbar);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(model.dof_count());
  for (const auto& el : mesh.elements) {
    std::array<Eigen::Vector2d, 4> x;
    for (int a = 0; a < 4; ++a) x[a] = mesh.nodes[el[a]];
    for (const auto& p : q4_points(x, bbar)) {
      const double bx = pi * pi * (lambda + 3 * g) * std::sin(pi * p.x.x()) * std::sin(pi * p.x.y());
      const double by = -pi * pi * (lambda + g) * std::cos(pi * p.x.x()) * std::cos(pi * p.x.y());
      for (int a = 0; a < 4; ++a) {
        f(2 * el[a]) += p.weight * p.shape(a) * bx;
        f(2 * el[a] + 1) += p.weight * p.shape(a) * by;
      }
    }
  }
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      if (i == 0 || j == 0 || i == n || j == n) {
        model.hold(2 * mesh.node(i, j));
        model.hold(2 * mesh.node(i, j) + 1);
      }
  model.set_extra_force(f);
  SparseDirectSolver lin(model.pattern());
  Eigen::VectorXd u = Eigen::VectorXd::Zero(model.dof_count());
  NonlinearOptions opt;
  opt.tolerance = 1e-12;
  EXPECT_TRUE(solve_step(model, lin, u, opt).converged);
  double err2 = 0.0;
  for (const auto& el : mesh.elements) {
    std::array<Eigen::Vector2d, 4> x;
    for (int a = 0; a < 4; ++a) x[a] = mesh.nodes[el[a]];
    for (const auto& p : q4_points(x, bbar)) {
      Eigen::Vector2d uh = Eigen::Vector2d::Zero();
      for (int a = 0; a < 4; ++a) uh += p.shape(a) * u.segment<2>(2 * el[a]);
      const Eigen::Vector2d ue(std::sin(pi * p.x.x()) * std::sin(pi * p.x.y()), 0.0);
      err2 += p.weight * (uh - ue).squaredNorm();
    }
  }
  return std::sqrt(err2);
}

TEST(Convergence, DisplacementL2ErrorFallsAtSecondOrder) {
  // Bilinear elements converge at O(h^2) in the L2 norm of displacement (e.g. Hughes 2000,
  // "The Finite Element Method", sec. 4.1). Observed rates between successive meshes must
  // reach 2 within 0.15 on the finer pairs.
  for (bool bbar : {true, false}) {
    double prev = 0.0;
    for (int n : {4, 8, 16, 32}) {
      const double err = l2_error(n, bbar);
      if (prev > 0.0) {
        const double rate = std::log2(prev / err);
        std::printf("  %s n = %2d  L2 error %.3e  rate %.3f\n", bbar ? "B-bar" : "plain", n, err, rate);
        if (n >= 16) {
          EXPECT_NEAR(rate, 2.0, 0.15);
        }
      }
      prev = err;
    }
  }
}

// Near-incompressibility (the locking test for the element choice): a divergence-free field
// u = curl psi, psi = sin^2(pi x) sin^2(pi y), i.e.
//   u_x = pi sin^2(pi x) sin(2 pi y),  u_y = -pi sin(2 pi x) sin^2(pi y),
// solves -div sigma = b with b = -G lap u (div u = 0), the same for every nu. With nu -> 1/2 the
// plain 4-node quad locks (its error grows without bound); B-bar keeps the nu = 0.3 accuracy.
double solenoidal_l2_error(int n, double nu, bool bbar) {
  const double e = 1.0, pi = std::numbers::pi, g = e / (2 * (1 + nu));
  Mesh mesh = make_rectangle_mesh(0.0, 1.0, 0.0, 1.0, n, n);
  SolidModel model(mesh, elastic(e, nu), bbar);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(model.dof_count());
  const double p3 = 2 * pi * pi * pi;
  for (const auto& el : mesh.elements) {
    std::array<Eigen::Vector2d, 4> x;
    for (int a = 0; a < 4; ++a) x[a] = mesh.nodes[el[a]];
    // 2x2 Gauss of the element itself is enough for the load at this order.
    for (const auto& p : q4_points(x, bbar)) {
      const double X = p.x.x(), Y = p.x.y();
      const double bx = -g * p3 * std::sin(2 * pi * Y) * (2 * std::cos(2 * pi * X) - 1);
      const double by = g * p3 * std::sin(2 * pi * X) * (2 * std::cos(2 * pi * Y) - 1);
      for (int a = 0; a < 4; ++a) {
        f(2 * el[a]) += p.weight * p.shape(a) * bx;
        f(2 * el[a] + 1) += p.weight * p.shape(a) * by;
      }
    }
  }
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      if (i == 0 || j == 0 || i == n || j == n) {
        model.hold(2 * mesh.node(i, j));
        model.hold(2 * mesh.node(i, j) + 1);
      }
  model.set_extra_force(f);
  SparseDirectSolver lin(model.pattern());
  Eigen::VectorXd u = Eigen::VectorXd::Zero(model.dof_count());
  NonlinearOptions opt;
  // Rounding limits the residual to about eps * lambda/G = 1e-16 * 5000 of the force scale at
  // nu = 0.4999 (one Newton step of a linear problem); 1e-10 is above that and far below the
  // discretisation error measured here.
  opt.tolerance = 1e-10;
  EXPECT_TRUE(solve_step(model, lin, u, opt).converged);
  double err2 = 0.0, norm2 = 0.0;
  for (const auto& el : mesh.elements) {
    std::array<Eigen::Vector2d, 4> x;
    for (int a = 0; a < 4; ++a) x[a] = mesh.nodes[el[a]];
    for (const auto& p : q4_points(x, bbar)) {
      Eigen::Vector2d uh = Eigen::Vector2d::Zero();
      for (int a = 0; a < 4; ++a) uh += p.shape(a) * u.segment<2>(2 * el[a]);
      const double X = p.x.x(), Y = p.x.y();
      const Eigen::Vector2d ue(pi * std::pow(std::sin(pi * X), 2) * std::sin(2 * pi * Y),
                               -pi * std::sin(2 * pi * X) * std::pow(std::sin(pi * Y), 2));
      err2 += p.weight * (uh - ue).squaredNorm();
      norm2 += p.weight * ue.squaredNorm();
    }
  }
  return std::sqrt(err2 / norm2);
}

TEST(Locking, BbarDoesNotLockNearIncompressibilityPlainQ4Does) {
  const int n = 16;
  const double bbar_03 = solenoidal_l2_error(n, 0.3, true);
  const double bbar_05 = solenoidal_l2_error(n, 0.4999, true);
  const double plain_03 = solenoidal_l2_error(n, 0.3, false);
  const double plain_05 = solenoidal_l2_error(n, 0.4999, false);
  std::printf("  relative L2 error, n = %d: B-bar %.3e (nu 0.3) %.3e (nu 0.4999); plain %.3e / %.3e\n", n, bbar_03,
              bbar_05, plain_03, plain_05);
  // B-bar: the error does not grow as nu -> 1/2 (within the O(h^2) error itself, here ~1e-2).
  EXPECT_LT(bbar_05, 1.5 * bbar_03);
  EXPECT_LT(bbar_05, 0.05);
  // Plain Q4 locks: its displacements are far too small (error of order one).
  EXPECT_GT(plain_05, 10.0 * bbar_05);
}

// Finite-difference check of the wall contact tangent in contact-stick, slip, and separation.
TEST(WallInterfaceTangent, MatchesFiniteDifferences) {
  WallContact c;
  c.normal = Eigen::Vector2d(std::cos(0.3), -std::sin(0.3));
  c.tangent = Eigen::Vector2d(std::sin(0.3), std::cos(0.3));
  c.weight = 0.2;
  c.mu = std::tan(18.0 * std::numbers::pi / 180.0);
  c.normal_stiffness = 1e9;
  c.tangential_stiffness = 5e8;
  ContactState old;
  old.shear = 2e3;
  old.tangential_u = 1e-5;
  const Eigen::Vector2d cases[3] = {
      1e-5 * c.normal + 1.1e-5 * c.tangent,  // stick: small tangential increment
      1e-5 * c.normal - 2e-4 * c.tangent,    // slip downward
      -1e-5 * c.normal,                      // separated
  };
  const bool slipping[3] = {false, true, false};
  for (int k = 0; k < 3; ++k) {
    const ContactResponse r = wall_contact_response(c, old, cases[k]);
    EXPECT_EQ(r.state.slipping, slipping[k]) << k;
    Eigen::Matrix2d fd;
    const double h = 1e-10;
    for (int j = 0; j < 2; ++j) {
      Eigen::Vector2d dp = cases[k], dm = cases[k];
      dp(j) += h;
      dm(j) -= h;
      fd.col(j) = (wall_contact_response(c, old, dp).force - wall_contact_response(c, old, dm).force) / (2 * h);
    }
    EXPECT_LT((fd - r.tangent).norm(), 1e-6 * c.weight * c.normal_stiffness) << k << "\n" << fd << "\n" << r.tangent;
  }
  // In slip the shear is on the Coulomb limit.
  const ContactResponse slip = wall_contact_response(c, old, cases[1]);
  EXPECT_NEAR(std::abs(slip.state.shear), c.mu * slip.state.pressure, 1e-9 * slip.state.pressure);
}

// With an elastic slip s_e the stick stiffness is mu p / s_e: from rest, a slip s < s_e carries
// tau = mu p s / s_e exactly (the law is linear in s at a fixed gap), and a slip beyond s_e
// reaches the Coulomb limit mu p, whatever the pressure.
TEST(WallInterfaceElasticSlip, MobilisesInProportionToSlipUpToTheLimit) {
  WallContact c;
  c.mu = std::tan(18.66 * std::numbers::pi / 180.0);
  c.normal_stiffness = 1.4e9;
  c.elastic_slip = 2e-3;
  const ContactState rest;
  for (double gap : {1e-6, 5e-5}) {  // p = 1.4 kPa and 70 kPa
    const double p = c.normal_stiffness * gap;
    for (double s : {0.25e-3, 1e-3, 1.9e-3}) {
      const ContactResponse r = wall_contact_response(c, rest, Eigen::Vector2d(gap, -s));
      EXPECT_FALSE(r.state.slipping) << gap << " " << s;
      EXPECT_NEAR(r.state.shear, -c.mu * p * s / c.elastic_slip, 1e-12 * c.mu * p) << gap << " " << s;
    }
    const ContactResponse beyond = wall_contact_response(c, rest, Eigen::Vector2d(gap, -2.5e-3));
    EXPECT_TRUE(beyond.state.slipping);
    EXPECT_NEAR(beyond.state.shear, -c.mu * p, 1e-12 * c.mu * p);
  }
}

// The stick tangent of the elastic-slip law carries d tau / d gap (k_t follows p): finite differences.
TEST(WallInterfaceElasticSlip, TangentMatchesFiniteDifferences) {
  WallContact c;
  c.normal = Eigen::Vector2d(std::cos(0.3), -std::sin(0.3));
  c.tangent = Eigen::Vector2d(std::sin(0.3), std::cos(0.3));
  c.weight = 0.2;
  c.mu = 0.34;
  c.normal_stiffness = 1e9;
  c.elastic_slip = 1e-3;
  ContactState old;
  old.shear = 2e3;
  old.tangential_u = 1e-5;
  const Eigen::Vector2d stick = 2e-5 * c.normal + 5e-5 * c.tangent;  // tau well inside mu p
  const ContactResponse r = wall_contact_response(c, old, stick);
  ASSERT_FALSE(r.state.slipping);
  Eigen::Matrix2d fd;
  const double h = 1e-10;
  for (int j = 0; j < 2; ++j) {
    Eigen::Vector2d dp = stick, dm = stick;
    dp(j) += h;
    dm(j) -= h;
    fd.col(j) = (wall_contact_response(c, old, dp).force - wall_contact_response(c, old, dm).force) / (2 * h);
  }
  // The force is quadratic in u here (k_t linear in the gap), so central differences are exact
  // to round-off: 1e-6 of the largest entry.
  EXPECT_LT((fd - r.tangent).norm(), 1e-6 * c.weight * c.normal_stiffness) << fd << "\n" << r.tangent;
}

}  // namespace
}  // namespace silo::fem
