#pragma once
/// Sparse direct solver on a fixed pattern: the symbolic analysis (ordering, elimination
/// structure) is done once on the first factorisation and reused for every later one, until the
/// set of free degrees of freedom changes (factorize with a free mask). Backends:
/// KLU or UMFPACK (SuiteSparse, through Eigen) when the build found them, and Eigen's SparseLU
/// always; bench/fem_bench compares them. The tangent is
/// unsymmetric in general (frictional slip, non-associated flow), hence LU. Eigen's sparse
/// headers stay inside linear_solver.cpp.
#include <memory>
#include <string>
#include <vector>

#include "silo/fem/solid_model.hpp"

namespace silo::fem {

enum class LinearBackend { kAuto, kKlu, kUmfpack, kSparseLu };

class SparseDirectSolver {
 public:
  /// kAuto: UMFPACK if built, else KLU if built, else SparseLU. A backend this build lacks
  /// falls back the same way.
  explicit SparseDirectSolver(const CscPattern& pattern, LinearBackend backend = LinearBackend::kAuto);
  ~SparseDirectSolver();
  SparseDirectSolver(const SparseDirectSolver&) = delete;
  SparseDirectSolver& operator=(const SparseDirectSolver&) = delete;

  /// Numeric factorisation of the matrix with these values (same pattern). False if singular.
  bool factorize(const std::vector<double>& values);
  /// The same, for a matrix whose dofs with free[d] == 0 have identity rows and columns (held
  /// dofs, SolidModel::evaluate): only the free block is factorised, and solve() returns
  /// x_d = b_d at the others, the same solution. A layered fill holds every dof of its unfilled
  /// layers, so the factorised system grows with the fill instead of being the whole mesh's. A
  /// new free set means a new symbolic analysis (once per layer); the same set reuses it. An
  /// entry of a held row or column that is not the identity's is an invariant error.
  bool factorize(const std::vector<double>& values, const std::vector<char>& free);
  /// x = A^-1 b with the last factorisation.
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x);
  /// y = A x with the given values (same pattern).
  void multiply(const std::vector<double>& values, const Eigen::VectorXd& x, Eigen::VectorXd& y) const;
  /// "klu", "umfpack" or "eigen_sparse_lu".
  std::string backend() const;
  /// The backend kAuto resolves to in this build.
  static std::string default_backend();
  int factorizations() const { return factorizations_; }
  /// Symbolic analyses so far (1 for a fixed pattern; one per new free set).
  int analyses() const;
  /// Order of the last factorised system (the free dofs' count after a masked factorize).
  int factorized_size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int factorizations_ = 0;
};

}  // namespace silo::fem
