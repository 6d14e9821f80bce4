#pragma once
// The patch test (Zienkiewicz & Taylor, "The Finite Element Method", vol. 1, ch. 10): a
// displacement field the element represents exactly, held on the boundary of a 4 x 4-node patch,
// is reproduced at every inner node by the solve.
#include <functional>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "silo/fem/linear_solver.hpp"
#include "silo/fem/mesh.hpp"
#include "silo/fem/nonlinear_solver.hpp"
#include "silo/fem/solid_model.hpp"

namespace silo::fem::test {

inline void expect_patch_reproduced(SolidModel& model, const Mesh& mesh,
                                    const std::function<Eigen::Vector2d(const Eigen::Vector2d&)>& exact) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(model.dof_count());
  for (int i = 0; i <= 3; ++i)
    for (int j = 0; j <= 3; ++j) {
      const int n = mesh.node(i, j);
      if (i == 0 || j == 0 || i == 3 || j == 3) {
        u.segment<2>(2 * n) = exact(mesh.nodes[n]);
        model.hold(2 * n);
        model.hold(2 * n + 1);
      }
    }
  SparseDirectSolver lin(model.pattern());
  NonlinearOptions opt;
  opt.tolerance = 1e-13;
  // Force scale is zero without loads: converge on the absolute residual of the held field.
  model.set_extra_force(Eigen::VectorXd::Zero(model.dof_count()));
  const SolveSummary s = solve_step(model, lin, u, opt);
  ASSERT_LE(s.iterations, 2);
  model.commit(u);
  for (std::size_t n = 0; n < mesh.nodes.size(); ++n)
    EXPECT_NEAR((u.segment<2>(2 * n) - exact(mesh.nodes[n])).norm(), 0.0, 1e-14) << "node " << n;
}

}  // namespace silo::fem::test
