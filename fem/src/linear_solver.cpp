#include "silo/fem/linear_solver.hpp"

#include <type_traits>

#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#ifdef SILO_FEM_HAVE_UMFPACK
#include <Eigen/UmfPackSupport>
#endif
#ifdef SILO_FEM_HAVE_KLU
#include <Eigen/KLUSupport>
#endif

#include "silo/core/enum_names.hpp"

namespace silo::fem {

namespace {
using SpMat = Eigen::SparseMatrix<double>;

LinearBackend resolve(LinearBackend b) {
#ifndef SILO_FEM_HAVE_KLU
  if (b == LinearBackend::kKlu) b = LinearBackend::kAuto;
#endif
#ifndef SILO_FEM_HAVE_UMFPACK
  if (b == LinearBackend::kUmfpack) b = LinearBackend::kAuto;
#endif
  if (b != LinearBackend::kAuto) return b;
    // UMFPACK first: faster than KLU at 20 000 dofs (bench/fem_bench), KLU equal at 2 500.
#if defined(SILO_FEM_HAVE_UMFPACK)
  return LinearBackend::kUmfpack;
#elif defined(SILO_FEM_HAVE_KLU)
  return LinearBackend::kKlu;
#else
  return LinearBackend::kSparseLu;
#endif
}

std::string name_of(LinearBackend b) {
  // kAuto is resolved before a solver is made (resolve()); the names are the ones result files carry.
  static constexpr std::array<std::string_view, 4> kNames{"auto", "klu", "umfpack", "eigen_sparse_lu"};
  return std::string(enum_name(kNames, b));
}

// One interface over the Eigen solver classes (each does analyzePattern once).
struct Factorization {
  virtual ~Factorization() = default;
  virtual void analyze(const SpMat& a) = 0;
  virtual bool factorize(const SpMat& a) = 0;
  virtual void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
};

template <class Solver>
struct EigenFactorization final : Factorization {
  Solver lu;
  EigenFactorization() {
#ifdef SILO_FEM_HAVE_UMFPACK
    // Newton corrects the solution anyway: UMFPACK's iterative refinement (2 steps by default,
    // each a residual and a solve) only costs time here.
    if constexpr (std::is_same_v<Solver, Eigen::UmfPackLU<SpMat>>) lu.umfpackControl()(UMFPACK_IRSTEP) = 0;
#endif
  }
  void analyze(const SpMat& a) override { lu.analyzePattern(a); }
  bool factorize(const SpMat& a) override {
    lu.factorize(a);
    return lu.info() == Eigen::Success;
  }
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override { x = lu.solve(b); }
};

}  // namespace

struct SparseDirectSolver::Impl {
  const CscPattern* pattern = nullptr;
  LinearBackend backend = LinearBackend::kSparseLu;
  SpMat a;
  std::unique_ptr<Factorization> f;
  bool analysed = false;

  void load(const std::vector<double>& values) {
    if (a.rows() == 0) {
      a.resize(pattern->size, pattern->size);
      std::vector<Eigen::Triplet<double>> t;
      t.reserve(pattern->inner.size());
      for (int c = 0; c < pattern->size; ++c)
        for (int k = pattern->outer[c]; k < pattern->outer[c + 1]; ++k) t.emplace_back(pattern->inner[k], c, 1.0);
      a.setFromTriplets(t.begin(), t.end());
      a.makeCompressed();
    }
    std::copy(values.begin(), values.end(), a.valuePtr());
  }
};

SparseDirectSolver::SparseDirectSolver(const CscPattern& pattern, LinearBackend backend)
    : impl_(std::make_unique<Impl>()) {
  impl_->pattern = &pattern;
  impl_->backend = resolve(backend);
  switch (impl_->backend) {
#ifdef SILO_FEM_HAVE_KLU
    case LinearBackend::kKlu:
      impl_->f = std::make_unique<EigenFactorization<Eigen::KLU<SpMat>>>();
      break;
#endif
#ifdef SILO_FEM_HAVE_UMFPACK
    case LinearBackend::kUmfpack:
      impl_->f = std::make_unique<EigenFactorization<Eigen::UmfPackLU<SpMat>>>();
      break;
#endif
    default:
      impl_->f = std::make_unique<EigenFactorization<Eigen::SparseLU<SpMat, Eigen::COLAMDOrdering<int>>>>();
      impl_->backend = LinearBackend::kSparseLu;
  }
}
SparseDirectSolver::~SparseDirectSolver() = default;

bool SparseDirectSolver::factorize(const std::vector<double>& values) {
  impl_->load(values);
  if (!impl_->analysed) {
    impl_->f->analyze(impl_->a);
    impl_->analysed = true;
  }
  ++factorizations_;
  return impl_->f->factorize(impl_->a);
}

void SparseDirectSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) { impl_->f->solve(b, x); }

void SparseDirectSolver::multiply(const std::vector<double>& values, const Eigen::VectorXd& x,
                                  Eigen::VectorXd& y) const {
  const CscPattern& p = *impl_->pattern;
  y.setZero(p.size);
  for (int c = 0; c < p.size; ++c)
    for (int k = p.outer[c]; k < p.outer[c + 1]; ++k) y(p.inner[k]) += values[k] * x(c);
}

std::string SparseDirectSolver::backend() const { return name_of(impl_->backend); }
std::string SparseDirectSolver::default_backend() { return name_of(resolve(LinearBackend::kAuto)); }

}  // namespace silo::fem
