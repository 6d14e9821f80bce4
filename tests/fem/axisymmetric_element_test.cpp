// The axisymmetric element and its assembly against closed forms (fem/include/silo/fem/section.hpp,
// element_q4.hpp): the patch test with the hoop term, the uniaxial-strain column under gravity,
// and Lame's thick cylinder under internal pressure (convergence and no locking with B-bar).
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

constexpr double kPi = std::numbers::pi;

std::shared_ptr<const Material> elastic(double e, double nu) {
  ElasticLaw law;
  law.young = e;
  law.poisson = nu;
  return make_elastic(law);
}

// A 3 x 3 patch on 0 <= r <= 3 whose four interior nodes are moved off the grid; the left
// column is the axis.
Mesh distorted_patch_on_the_axis() {
  Mesh mesh = make_rectangle_mesh(0.0, 3.0, 0.0, 3.0, 3, 3);
  mesh.nodes[mesh.node(1, 1)] += Eigen::Vector2d(0.21, 0.13);
  mesh.nodes[mesh.node(2, 1)] += Eigen::Vector2d(-0.17, 0.24);
  mesh.nodes[mesh.node(1, 2)] += Eigen::Vector2d(0.12, -0.22);
  mesh.nodes[mesh.node(2, 2)] += Eigen::Vector2d(-0.19, -0.11);
  return mesh;
}

std::array<Eigen::Vector2d, 4> corners(const Mesh& mesh, int e) {
  std::array<Eigen::Vector2d, 4> x;
  for (int a = 0; a < 4; ++a) x[a] = mesh.nodes[mesh.elements[e][a]];
  return x;
}

TEST(AxisymmetricPatch, UniformStrainWithItsHoopPartIsExactAtEveryGaussPoint) {
  // u_r = a r, u_z = b z + c r is a uniform strain (rr, zz, tt, rz) = (a, b, a, c): the hoop
  // strain u_r / r = a everywhere. Bilinear shape functions hold it exactly, so B u must give it
  // at every Gauss point to rounding, on a distorted patch whose first column touches the axis;
  // with B-bar too, since its trace a + b + a is uniform and the element mean equals it.
  const double a = 2e-3, b = -3e-3, c = 1.5e-3;
  const Mesh mesh = distorted_patch_on_the_axis();
  for (bool bbar : {true, false}) {
    for (int e = 0; e < static_cast<int>(mesh.elements.size()); ++e) {
      const auto x = corners(mesh, e);
      Eigen::Matrix<double, 8, 1> u;
      for (int k = 0; k < 4; ++k) u.segment<2>(2 * k) = Eigen::Vector2d(a * x[k].x(), b * x[k].y() + c * x[k].x());
      for (const Q4Point& p : q4_points(x, bbar, Section::kAxisymmetric)) {
        const Vec4 eps = p.b * u;
        EXPECT_LT((eps - Vec4(a, b, a, c)).norm(), 1e-15) << "element " << e << (bbar ? " B-bar" : " plain");
      }
    }
  }
}

TEST(AxisymmetricPatch, VolumeOfTheRingIsExact) {
  // Sum of the weights 2 pi r det J w = the volume of revolution of the patch: by Pappus,
  // 2 pi r_centroid times the area, and the integrand r det J is of degree <= 2 in each of
  // xi, eta, which 2 x 2 Gauss integrates exactly. Area of the distorted patch from its outline
  // (the outer square is unchanged): 9 m^2, centroid r = 1.5 m, so 27 pi m^3.
  const Mesh mesh = distorted_patch_on_the_axis();
  double volume = 0.0;
  for (int e = 0; e < static_cast<int>(mesh.elements.size()); ++e)
    for (const Q4Point& p : q4_points(corners(mesh, e), true, Section::kAxisymmetric)) volume += p.weight;
  EXPECT_NEAR(volume, 27.0 * kPi, 1e-12 * 27.0 * kPi);
}

TEST(AxisymmetricPatch, EquilibratedUniformStressIsSolvedExactlyOnADistortedPatch) {
  // u_r = a r, u_z = b z gives sigma_rr = sigma_tt, sigma_zz uniform and no shear, which is in
  // equilibrium without body force (d sigma_rr/dr + (sigma_rr - sigma_tt)/r = 0). With the
  // boundary held at it and the interior nodes free, the discrete solution must be it: the
  // interior nodes' force integral of d(N r)/dr sigma is a polynomial 2 x 2 Gauss integrates
  // exactly, and B-bar adds only the mean stress times a zero-mean row.
  const double a = 2e-3, b = -3e-3;
  for (bool bbar : {true, false}) {
    const Mesh mesh = distorted_patch_on_the_axis();
    SolidModel model(mesh, elastic(2e7, 0.3), bbar, Section::kAxisymmetric);
    auto exact = [&](const Eigen::Vector2d& x) { return Eigen::Vector2d(a * x.x(), b * x.y()); };
    test::expect_patch_reproduced(model, mesh, exact);
    const Vec4 sigma = ElasticLaw::matrix(2e7, 0.3) * Vec4(a, b, a, 0.0);
    for (const auto& st : model.states()) EXPECT_LT((st.stress - sigma).norm(), 1e-8 * sigma.norm());
  }
}

TEST(AxisymmetricColumn, UniaxialStrainUnderGravityIsExactAtTheCentroids) {
  // A cylinder of radius R and height H on a smooth base inside a smooth rigid wall (u_r = 0 on
  // the axis and the wall, u_z = 0 at the base), loaded by its weight: uniaxial strain,
  // sigma_zz = -gamma (H - z), sigma_rr = sigma_tt = nu/(1 - nu) sigma_zz, u_z quadratic in z.
  // The discrete problem with u_r = 0 reduces to a bar with linear elements and consistent
  // loads, whose nodal values are exact; each element's strain is then the secant, the exact
  // strain at its mid-height, so the element-mean stress equals the closed form at the centroid
  // to rounding (columns of unequal width, to show r enters only through the weights).
  const double radius = 2.0, height = 6.0, gamma = 14e3, e = 2e7, nu = 0.3;
  const int nx = 4, ny = 12;
  Mesh mesh = make_rectangle_mesh(0.0, radius, 0.0, height, nx, ny);
  const double cols[nx + 1] = {0.0, 0.3, 0.9, 1.4, radius};
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j) mesh.nodes[mesh.node(i, j)].x() = cols[i];
  SolidModel model(mesh, elastic(e, nu), true, Section::kAxisymmetric);
  for (int j = 0; j <= ny; ++j) {
    model.hold(2 * mesh.node(0, j));
    model.hold(2 * mesh.node(nx, j));
  }
  for (int i = 0; i <= nx; ++i) model.hold(2 * mesh.node(i, 0) + 1);
  model.set_body_force({0.0, -gamma});
  SparseDirectSolver lin(model.pattern());
  Eigen::VectorXd u = Eigen::VectorXd::Zero(model.dof_count());
  NonlinearOptions opt;
  opt.tolerance = 1e-13;
  ASSERT_TRUE(solve_step(model, lin, u, opt).converged);
  model.commit(u);
  const double k0 = nu / (1.0 - nu), smax = gamma * height;
  for (int el = 0; el < static_cast<int>(mesh.elements.size()); ++el) {
    const double depth = height - mesh.centroid(el).y();
    const Vec4 s = model.element_stress(el);
    EXPECT_NEAR(s(1), -gamma * depth, 1e-9 * smax) << "element " << el;
    EXPECT_NEAR(s(0), -k0 * gamma * depth, 1e-9 * smax) << "element " << el;
    EXPECT_NEAR(s(2), -k0 * gamma * depth, 1e-9 * smax) << "element " << el << " (hoop)";
    EXPECT_NEAR(s(3), 0.0, 1e-9 * smax) << "element " << el;
  }
  // The weight is gamma pi R^2 H (the ring volumes are exact), all of it on the base. The wall
  // carries 2 pi R times the integral of sigma_rr over the height, k0 gamma H^2 / 2 (the element
  // stress is linear in z, so the nodal reactions integrate it exactly), and the axis nothing:
  // the radial force of a node at r = 0 is the integral of d(N r)/dr sigma_rr, zero at both ends.
  const double weight = gamma * kPi * radius * radius * height;
  EXPECT_NEAR(model.active_weight(), weight, 1e-12 * weight);
  Eigen::VectorXd r;
  model.evaluate(u, r, false);
  const Eigen::VectorXd& rf = model.full_residual();
  double base = 0.0, wall = 0.0, axis = 0.0;
  for (int i = 0; i <= nx; ++i) base += rf(2 * mesh.node(i, 0) + 1);
  for (int j = 0; j <= ny; ++j) {
    wall += rf(2 * mesh.node(nx, j));
    axis = std::max(axis, std::abs(rf(2 * mesh.node(0, j))));
  }
  EXPECT_NEAR(base, weight, 1e-9 * weight);
  const double wall_force = 2.0 * kPi * radius * k0 * gamma * height * height / 2.0;
  EXPECT_NEAR(-wall, wall_force, 1e-9 * wall_force);  // the solid pushes the wall outward
  EXPECT_LT(axis, 1e-9 * weight);
}

// Lame (plane strain along the axis, eps_zz = 0 held): a thick cylinder a <= r <= b under an
// internal pressure p has u_r = (1 + nu)/E ((1 - 2 nu) A r + B / r) with A = p a^2 / (b^2 - a^2),
// B = p a^2 b^2 / (b^2 - a^2) (Timoshenko S.P., Goodier J.N. 1970, *Theory of Elasticity*, 3rd
// ed., ch. 4, the thick-walled cylinder). Returns the relative L2 error of u_r over the ring on n elements across.
double lame_error(int n, double nu, bool bbar) {
  const double a = 1.0, b = 2.0, p = 1e5, e = 2e7, len = 0.25;
  Mesh mesh = make_rectangle_mesh(a, b, 0.0, len, n, 1);
  SolidModel model(mesh, elastic(e, nu), bbar, Section::kAxisymmetric);
  for (std::size_t k = 0; k < mesh.nodes.size(); ++k) model.hold(2 * static_cast<int>(k) + 1);
  // The pressure on the inner face: 2 pi a times each node's half of the face, outward.
  Eigen::VectorXd f = Eigen::VectorXd::Zero(model.dof_count());
  for (int j = 0; j <= 1; ++j) f(2 * mesh.node(0, j)) = p * 2.0 * kPi * a * 0.5 * len;
  model.set_extra_force(f);
  SparseDirectSolver lin(model.pattern());
  Eigen::VectorXd u = Eigen::VectorXd::Zero(model.dof_count());
  NonlinearOptions opt;
  // A linear problem: one Newton step; rounding grows with lambda / G = 5000 at nu = 0.4999,
  // so 1e-10 of the force scale, far below the discretisation error measured.
  opt.tolerance = 1e-10;
  EXPECT_TRUE(solve_step(model, lin, u, opt).converged);
  const double ca = p * a * a / (b * b - a * a), cb = ca * b * b;
  auto exact = [&](double r) { return (1.0 + nu) / e * ((1.0 - 2.0 * nu) * ca * r + cb / r); };
  double err2 = 0.0, norm2 = 0.0;
  for (int el = 0; el < static_cast<int>(mesh.elements.size()); ++el) {
    for (const Q4Point& q : q4_points(corners(mesh, el), bbar, Section::kAxisymmetric)) {
      double uh = 0.0;
      for (int k = 0; k < 4; ++k) uh += q.shape(k) * u(2 * mesh.elements[el][k]);
      err2 += q.weight * std::pow(uh - exact(q.x.x()), 2);
      norm2 += q.weight * std::pow(exact(q.x.x()), 2);
    }
  }
  return std::sqrt(err2 / norm2);
}

TEST(AxisymmetricLame, ThickCylinderConvergesAtSecondOrder) {
  // Bilinear elements converge at O(h^2) in the L2 norm of displacement (e.g. Hughes 2000,
  // "The Finite Element Method", sec. 4.1, as tests/fem/element_test.cpp); the hoop term is of lower order
  // in the derivatives and does not change the rate. The rate between the finer pairs must be
  // 2 within 0.15, as the plane-strain test asks.
  for (bool bbar : {true, false}) {
    double prev = 0.0;
    for (int n : {4, 8, 16, 32}) {
      const double err = lame_error(n, 0.3, bbar);
      if (prev > 0.0) {
        const double rate = std::log2(prev / err);
        std::printf("  %s n = %2d  L2 error of u_r %.3e  rate %.3f\n", bbar ? "B-bar" : "plain", n, err, rate);
        if (n >= 16) {
          EXPECT_NEAR(rate, 2.0, 0.15);
        }
      }
      prev = err;
    }
  }
}

TEST(AxisymmetricLame, BbarWithTheHoopTermDoesNotLockPlainQ4Does) {
  // As nu -> 1/2 the cylinder's u_r tends to the isochoric B / r, whose trace
  // du_r/dr + u_r/r vanishes only with the hoop term: a B-bar that averaged du_r/dr + du_z/dz
  // alone would still lock. With it the error stays that of nu = 0.3 (within the O(h^2) error
  // itself); the plain element locks (its displacement is far too small).
  const int n = 8;
  const double bbar_03 = lame_error(n, 0.3, true), bbar_05 = lame_error(n, 0.4999, true);
  const double plain_05 = lame_error(n, 0.4999, false);
  std::printf("  relative L2 error of u_r, n = %d: B-bar %.3e (nu 0.3) %.3e (nu 0.4999); plain %.3e (nu 0.4999)\n", n,
              bbar_03, bbar_05, plain_05);
  EXPECT_LT(bbar_05, 2.0 * bbar_03);
  EXPECT_GT(plain_05, 10.0 * bbar_05);
}

}  // namespace
}  // namespace silo::fem
