// The sparse direct solver's free-block factorisation (SparseDirectSolver::factorize with a
// free mask): the same solution as the whole system, whose held dofs are identity rows and
// columns, on every backend; a new symbolic analysis only for a new free set; a held row that is
// not the identity's refused.
#include <cmath>
#include <limits>
#include <memory>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "silo/core/assert.hpp"
#include "silo/fem/linear_solver.hpp"
#include "silo/fem/material.hpp"
#include "silo/fem/mesh.hpp"
#include "silo/fem/solid_model.hpp"

namespace silo::fem {
namespace {

// An elastic 3 m x 2 m block (E = 10 MPa, nu = 0.3) under its weight, held on its base and,
// in x, on its left side; the elements of its top row inactive (their nodes held, as the
// unfilled layers of a layered fill are). The tangent of evaluate() at u = 0.
std::unique_ptr<SolidModel> held_block() {
  ElasticLaw law;
  law.young = 1e7;
  law.poisson = 0.3;
  const int nx = 6, ny = 4;
  auto m = std::make_unique<SolidModel>(make_rectangle_mesh(0.0, 3.0, 0.0, 2.0, nx, ny),
                                        std::shared_ptr<const Material>(make_elastic(law)));
  const Mesh& mesh = m->mesh();
  for (int i = 0; i <= nx; ++i) {
    m->hold(2 * mesh.node(i, 0));
    m->hold(2 * mesh.node(i, 0) + 1);
  }
  for (int j = 0; j <= ny; ++j) m->hold(2 * mesh.node(0, j));
  std::vector<char> active(mesh.elements.size(), 1);
  for (int i = 0; i < nx; ++i) active[i * ny + ny - 1] = 0;  // element (i, j) = i * ny + j
  m->set_active(active);
  m->set_body_force({0.0, -2e4});
  Eigen::VectorXd r;
  m->evaluate(m->displacement(), r, true);
  return m;
}

Eigen::MatrixXd dense(const SolidModel& m) {
  const CscPattern& p = m.pattern();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(p.size, p.size);
  for (int c = 0; c < p.size; ++c)
    for (int k = p.outer[c]; k < p.outer[c + 1]; ++k) a(p.inner[k], c) = m.tangent_values()[k];
  return a;
}

TEST(SparseDirectSolver, FreeBlockGivesTheWholeSystemsSolution) {
  auto m = held_block();
  const std::vector<char> free = m->free_dofs();
  int held = 0;
  for (char f : free) held += f ? 0 : 1;
  ASSERT_GT(held, 0);
  ASSERT_LT(held, m->dof_count());
  // A right-hand side nonzero at the held dofs too, so that x_d = b_d there is checked.
  Eigen::VectorXd b(m->dof_count());
  for (int d = 0; d < m->dof_count(); ++d) b(d) = std::sin(1.0 + d);
  const Eigen::MatrixXd a = dense(*m);
  const Eigen::VectorXd exact = a.fullPivLu().solve(b);
  // Both solves are backward stable: the forward error of each is below about n eps kappa(A)
  // (Higham 2002, "Accuracy and Stability of Numerical Algorithms", eq. 7.2 with growth
  // factors of order 1); a factor 10 covers the growth of partial pivoting on this matrix.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a);
  const double kappa = svd.singularValues()(0) / svd.singularValues().tail(1)(0);
  const double bound = 10.0 * m->dof_count() * std::numeric_limits<double>::epsilon() * kappa;
  for (LinearBackend backend : {LinearBackend::kKlu, LinearBackend::kUmfpack, LinearBackend::kSparseLu}) {
    SparseDirectSolver whole(m->pattern(), backend), part(m->pattern(), backend);
    ASSERT_TRUE(whole.factorize(m->tangent_values()));
    ASSERT_TRUE(part.factorize(m->tangent_values(), free));
    EXPECT_EQ(whole.factorized_size(), m->dof_count());
    EXPECT_EQ(part.factorized_size(), m->dof_count() - held);
    Eigen::VectorXd xw, xp;
    whole.solve(b, xw);
    part.solve(b, xp);
    EXPECT_LE((xw - exact).norm(), bound * exact.norm()) << whole.backend();
    EXPECT_LE((xp - exact).norm(), bound * exact.norm()) << part.backend();
    for (int d = 0; d < m->dof_count(); ++d) {
      if (!free[d]) {
        EXPECT_EQ(xp(d), b(d)) << "held dof " << d;
      }
    }
  }
}

TEST(SparseDirectSolver, SymbolicAnalysisIsRedoneOnlyForANewFreeSet) {
  auto m = held_block();
  SparseDirectSolver lin(m->pattern());
  std::vector<char> free = m->free_dofs();
  ASSERT_TRUE(lin.factorize(m->tangent_values(), free));
  ASSERT_TRUE(lin.factorize(m->tangent_values(), free));
  EXPECT_EQ(lin.analyses(), 1);
  // One more dof held: its row and column made the identity's, a new free set.
  int d = 0;
  while (!free[d]) ++d;
  m->hold(d);
  Eigen::VectorXd r;
  m->evaluate(m->displacement(), r, true);
  free = m->free_dofs();
  ASSERT_TRUE(lin.factorize(m->tangent_values(), free));
  EXPECT_EQ(lin.analyses(), 2);
  EXPECT_EQ(lin.factorizations(), 3);
  // Back to the whole pattern: a third analysis.
  ASSERT_TRUE(lin.factorize(m->tangent_values()));
  EXPECT_EQ(lin.analyses(), 3);
  EXPECT_EQ(lin.factorized_size(), m->dof_count());
}

TEST(SparseDirectSolver, FreeBlockRefusesAHeldRowThatIsNotTheIdentity) {
  auto m = held_block();
  const std::vector<char> free = m->free_dofs();
  std::vector<double> values = m->tangent_values();
  // Couple a held dof to a free one: dropping it would change the solution.
  const CscPattern& p = m->pattern();
  int changed = 0;
  for (int c = 0; c < p.size && !changed; ++c)
    for (int k = p.outer[c]; k < p.outer[c + 1]; ++k)
      if (free[c] && !free[p.inner[k]]) {
        values[k] = 1.0;
        changed = 1;
        break;
      }
  ASSERT_TRUE(changed);
  SparseDirectSolver lin(m->pattern());
  EXPECT_THROW(lin.factorize(values, free), InvariantError);
}

}  // namespace
}  // namespace silo::fem
