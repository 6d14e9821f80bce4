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

#include "silo/core/assert.hpp"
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
  SpMat a;  // the factorised system: the free block of the pattern (all of it without a mask)
  std::unique_ptr<Factorization> f;
  bool analysed = false;
  int analyses = 0;
  bool built = false;  // `a` has the pattern of the current free set
  bool masked = false;
  std::vector<char> free;   // with `masked`: 1 for a dof in the factorised system
  std::vector<int> kept;    // with `masked`: factorised dof k is the pattern's dof kept[k]
  std::vector<int> source;  // with `masked`: value k of `a` is the pattern's value source[k]
  Eigen::VectorXd b_kept, x_kept;

  // The pattern of `a` for this free set (nullptr: every dof); a new one needs a new analysis.
  void set_free(const std::vector<char>* mask) {
    const bool same = built && (mask ? masked && *mask == free : !masked);
    if (same) return;
    built = true;
    masked = mask != nullptr;
    const CscPattern& p = *pattern;
    std::vector<int> index(p.size, -1);
    kept.clear();
    for (int d = 0; d < p.size; ++d)
      if (!masked || (*mask)[d]) {
        index[d] = static_cast<int>(kept.size());
        kept.push_back(d);
      }
    if (masked) free = *mask;
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(p.inner.size());
    source.clear();
    for (int c = 0; c < p.size; ++c) {
      if (index[c] < 0) continue;
      for (int k = p.outer[c]; k < p.outer[c + 1]; ++k)
        if (index[p.inner[k]] >= 0) {
          t.emplace_back(index[p.inner[k]], index[c], 1.0);
          source.push_back(k);
        }
    }
    const int n = static_cast<int>(kept.size());
    a = SpMat(n, n);
    // Columns in order and rows sorted within each (CscPattern), index increasing: the
    // compressed matrix stores its values in the order `source` lists them.
    a.setFromTriplets(t.begin(), t.end());
    a.makeCompressed();
    SILO_ASSERT(static_cast<std::size_t>(a.nonZeros()) == source.size(), "reduced pattern has duplicate entries");
    analysed = false;
  }

  // The held part must be the identity for the free block's solution to be the whole one's.
  void check_identity_outside(const std::vector<double>& values) const {
    const CscPattern& p = *pattern;
    for (int c = 0; c < p.size; ++c)
      for (int k = p.outer[c]; k < p.outer[c + 1]; ++k) {
        const int r = p.inner[k];
        if (free[c] && free[r]) continue;
        SILO_ASSERT(values[k] == (r == c ? 1.0 : 0.0),
                    "a held dof's row or column is not the identity's (SparseDirectSolver::factorize with a mask)");
      }
  }

  void load(const std::vector<double>& values) {
    if (!masked) {
      std::copy(values.begin(), values.end(), a.valuePtr());
      return;
    }
    check_identity_outside(values);
    double* v = a.valuePtr();
    for (std::size_t k = 0; k < source.size(); ++k) v[k] = values[source[k]];
  }

  bool factorize_loaded() {
    if (a.rows() == 0) return true;  // every dof held: the identity
    if (!analysed) {
      f->analyze(a);
      analysed = true;
      ++analyses;
    }
    return f->factorize(a);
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
  impl_->set_free(nullptr);
  impl_->load(values);
  ++factorizations_;
  return impl_->factorize_loaded();
}

bool SparseDirectSolver::factorize(const std::vector<double>& values, const std::vector<char>& free) {
  SILO_ASSERT(static_cast<int>(free.size()) == impl_->pattern->size, "free mask of the wrong size");
  impl_->set_free(&free);
  impl_->load(values);
  ++factorizations_;
  return impl_->factorize_loaded();
}

void SparseDirectSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  Impl& m = *impl_;
  if (!m.masked) {
    m.f->solve(b, x);
    return;
  }
  const int n = static_cast<int>(m.kept.size());
  if (n == 0) {
    x = b;
    return;
  }
  m.b_kept.resize(n);
  for (int k = 0; k < n; ++k) m.b_kept(k) = b(m.kept[k]);
  m.f->solve(m.b_kept, m.x_kept);
  x = b;  // identity rows: x_d = b_d at a held dof
  for (int k = 0; k < n; ++k) x(m.kept[k]) = m.x_kept(k);
}

int SparseDirectSolver::analyses() const { return impl_->analyses; }
int SparseDirectSolver::factorized_size() const { return static_cast<int>(impl_->a.rows()); }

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
