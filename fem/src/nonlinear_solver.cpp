#include "silo/fem/nonlinear_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include "silo/fem/linear_solver.hpp"

namespace silo::fem {

std::string method_name(NonlinearMethod m) { return m == NonlinearMethod::kNewton ? "newton" : "kinsol"; }

namespace {

// The step's calls into the model and the linear solver, their time added to the summary.
class TimedSystem {
 public:
  TimedSystem(SolidModel& model, SparseDirectSolver& lin, const NonlinearOptions& o, SolveSummary& s)
      : model_(model), lin_(lin), free_block_only_(o.free_block_only), s_(s) {}
  void evaluate(const Eigen::VectorXd& u, Eigen::VectorXd& r, bool tangent) {
    const auto t0 = Clock::now();
    model_.evaluate(u, r, tangent);
    s_.assembly_seconds += seconds_since(t0);
  }
  bool factorize(const std::vector<double>& values) {
    const auto t0 = Clock::now();
    const bool ok = free_block_only_ ? lin_.factorize(values, model_.free_dofs()) : lin_.factorize(values);
    s_.factorization_seconds += seconds_since(t0);
    return ok;
  }
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
    const auto t0 = Clock::now();
    lin_.solve(b, x);
    s_.solve_seconds += seconds_since(t0);
  }
  SolidModel& model() { return model_; }
  SparseDirectSolver& lin() { return lin_; }

 private:
  using Clock = std::chrono::steady_clock;
  static double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
  SolidModel& model_;
  SparseDirectSolver& lin_;
  bool free_block_only_;
  SolveSummary& s_;
};

// The end of an iteration: converged if the last residual is within the target; if not, and
// `back_to_best`, the iterate goes back to the best point known (its trial states re-evaluated),
// and the summary says which `method` did not converge in how many `iterations`.
void end_iteration(SolidModel& model, const SparseDirectSolver& lin, int start_factorizations, Eigen::VectorXd& u,
                   Eigen::VectorXd& r, double& norm, double target, bool back_to_best, const Eigen::VectorXd& best_u,
                   double best_norm, const std::string& method, int iterations, SolveSummary& s) {
  if (!s.converged && norm <= target) s.converged = true;
  if (!s.converged && back_to_best) {
    u = best_u;
    model.evaluate(u, r, false);
    norm = best_norm;
  }
  s.final_residual = norm;
  s.factorizations = lin.factorizations() - start_factorizations;
  if (!s.converged && s.message.empty())
    s.message = method + "no convergence in " + std::to_string(iterations) + " iterations, residual " +
                std::to_string(norm) + " " + std::string(force_unit(model.section())) + " against " +
                std::to_string(target);
}

SolveSummary newton(SolidModel& model, SparseDirectSolver& lin, Eigen::VectorXd& u, const NonlinearOptions& o) {
  // Newton-Raphson on the consistent tangent with a backtracking line search on ||r||
  // (e.g. Wriggers 2008, "Nonlinear Finite Element Methods", sec. 5.1 and 5.1.4), guarded by a
  // watchdog (Chamberlain, Powell, Lemarechal & Pedersen 1982, Math. Prog. Study 16:1-17):
  // full steps are tried first and the line search is applied, from the point where the watch
  // began, only if they fail to reduce ||r|| within o.watchdog iterations.
  SolveSummary s;
  TimedSystem sys(model, lin, o, s);
  Eigen::VectorXd r, r_try, du;
  sys.evaluate(u, r, true);
  double norm = r.norm();
  s.initial_residual = norm;
  s.force_scale = model.force_scale();
  const double target = o.tolerance * s.force_scale;
  s.history.push_back(norm);
  const int start = lin.factorizations();
  // Watch state: the point, its residual norm and its Newton direction.
  Eigen::VectorXd u_watch, du_watch;
  double norm_watch = 0.0;
  int watched = 0;  // full steps taken since the watch began (0: no watch)
  auto backtrack = [&](const Eigen::VectorXd& from, double from_norm, const Eigen::VectorXd& dir) {
    const LineSearchStep ls = backtracking_line_search(
        [&](double alpha) {
          sys.evaluate(from + alpha * dir, r_try, true);
          return r_try.norm();
        },
        from_norm, o.max_backtracks);
    if (!ls.last_is_best) sys.evaluate(from + ls.alpha * dir, r_try, true);
    u = from + ls.alpha * dir;
    r = r_try;
    norm = ls.norm;
  };
  for (int it = 0; it < o.max_iterations; ++it) {
    if (norm <= target) {
      s.converged = true;
      break;
    }
    if (!sys.factorize(model.tangent_values())) {
      s.message = "singular tangent at iteration " + std::to_string(it);
      break;
    }
    sys.solve(-r, du);
    if (o.watchdog <= 0) {
      backtrack(u, norm, du);
    } else {
      if (watched == 0) {
        u_watch = u;
        du_watch = du;
        norm_watch = norm;
      }
      sys.evaluate(u + du, r_try, true);
      const double n_try = r_try.norm();
      if (std::isfinite(n_try) && n_try <= (1.0 - 1e-4) * norm_watch) {
        u += du;  // sufficient decrease against the watch point: a new watch begins
        r = r_try;
        norm = n_try;
        watched = 0;
      } else if (std::isfinite(n_try) && watched + 1 < o.watchdog) {
        u += du;  // tolerated increase
        r = r_try;
        norm = n_try;
        ++watched;
      } else {
        backtrack(u_watch, norm_watch, du_watch);  // the watch failed: line search from its start
        watched = 0;
      }
    }
    s.iterations = it + 1;
    s.history.push_back(norm);
    if (!std::isfinite(norm)) {
      s.message = "residual not finite";
      break;
    }
  }
  // The best point known is the watch point.
  end_iteration(model, lin, start, u, r, norm, target, watched > 0 && norm > norm_watch, u_watch, norm_watch, "",
                o.max_iterations, s);
  return s;
}

struct KinsolData {
  TimedSystem* sys;
  Eigen::VectorXd r, x;
  bool factor_ok = true;
};

Eigen::Map<Eigen::VectorXd> view(N_Vector v) {
  return {N_VGetArrayPointer(v), static_cast<Eigen::Index>(N_VGetLength(v))};
}

int kin_residual(N_Vector u, N_Vector f, void* data) {
  auto* d = static_cast<KinsolData*>(data);
  d->x = view(u);
  d->sys->evaluate(d->x, d->r, false);
  if (!d->r.allFinite()) return 1;  // recoverable: KINSOL shortens the step
  view(f) = d->r;
  return 0;
}

int kin_setup(N_Vector u, N_Vector, N_Vector, N_Vector, void* data) {
  auto* d = static_cast<KinsolData*>(data);
  d->x = view(u);
  d->sys->evaluate(d->x, d->r, true);
  d->factor_ok = d->sys->factorize(d->sys->model().tangent_values());
  return d->factor_ok ? 0 : -1;
}

int kin_psolve(N_Vector, N_Vector, N_Vector, N_Vector, N_Vector v, void* data) {
  auto* d = static_cast<KinsolData*>(data);
  Eigen::VectorXd rhs = view(v);
  d->sys->solve(rhs, d->x);
  view(v) = d->x;
  return 0;
}

int kin_jtimes(N_Vector v, N_Vector jv, N_Vector, sunbooleantype*, void* data) {
  auto* d = static_cast<KinsolData*>(data);
  Eigen::VectorXd y;
  d->sys->lin().multiply(d->sys->model().tangent_values(), view(v), y);
  view(jv) = y;
  return 0;
}

SolveSummary kinsol(SolidModel& model, SparseDirectSolver& lin, Eigen::VectorXd& u, const NonlinearOptions& o) {
  // KINSOL (Hindmarsh et al. 2005, ACM TOMS 31:363) with its line search; the Jacobian-vector
  // product is the assembled consistent tangent and the right preconditioner its LU
  // factorisation at the same iterate (setup every iteration), so GMRES is exact in one step.
  SolveSummary s;
  TimedSystem sys(model, lin, o, s);
  Eigen::VectorXd r;
  sys.evaluate(u, r, false);
  s.initial_residual = r.norm();
  s.force_scale = model.force_scale();
  s.history.push_back(s.initial_residual);
  const int n = model.dof_count();
  const double target = o.tolerance * s.force_scale;
  const int start = lin.factorizations();
  SUNContext ctx = nullptr;
  SUNContext_Create(NULL, &ctx);
  N_Vector y = N_VNew_Serial(n, ctx);
  N_Vector scale = N_VNew_Serial(n, ctx);
  view(y) = u;
  N_VConst(1.0, scale);
  KinsolData data{&sys, {}, {}};
  void* mem = KINCreate(ctx);
  KINInit(mem, kin_residual, y);
  KINSetUserData(mem, &data);
  KINSetErrHandlerFn(
      mem, [](int, const char*, const char*, char*, void*) {}, nullptr);
  SUNLinearSolver ls = SUNLinSol_SPGMR(y, SUN_PREC_RIGHT, 5, ctx);
  KINSetLinearSolver(mem, ls, nullptr);
  KINSetPreconditioner(mem, kin_setup, kin_psolve);
  KINSetJacTimesVecFn(mem, kin_jtimes);
  KINSetMaxSetupCalls(mem, 1);
  KINSetNumMaxIters(mem, o.max_iterations);
  // KINSOL tests the max norm; ||r||_2 <= sqrt(n) ||r||_inf, so this implies the Newton test.
  KINSetFuncNormTol(mem, target / std::sqrt(static_cast<double>(n)));
  KINSetScaledStepTol(mem, 1e-16);
  const int flag = KINSol(mem, y, KIN_LINESEARCH, scale, scale);
  long iters = 0;
  KINGetNumNonlinSolvIters(mem, &iters);
  u = view(y);
  sys.evaluate(u, r, false);
  s.final_residual = r.norm();
  s.history.push_back(s.final_residual);
  s.iterations = static_cast<int>(iters);
  s.converged = (flag == KIN_SUCCESS || flag == KIN_INITIAL_GUESS_OK) || s.final_residual <= target;
  if (!s.converged) s.message = "KINSOL returned flag " + std::to_string(flag);
  s.factorizations = lin.factorizations() - start;
  KINFree(&mem);
  SUNLinSolFree(ls);
  N_VDestroy(y);
  N_VDestroy(scale);
  SUNContext_Free(&ctx);
  return s;
}

}  // namespace

SolveSummary solve_step_pseudo_transient(SolidModel& model, SparseDirectSolver& lin, Eigen::VectorXd& u,
                                         const NonlinearOptions& o) {
  // Pseudo-transient continuation (Kelley & Keyes 1998, SIAM J. Numer. Anal. 35:508-523): the
  // backward-Euler steps of the overdamped motion D du/dt = -r(u),
  //   (J(u_k) + D / dt_k) du = -r(u_k),  dt_k+1 = dt_k ||r(u_k-1)|| / ||r(u_k)||
  // (switched evolution relaxation, Mulder & van Leer 1985, J. Comput. Phys. 59:232-246),
  // D = diag of the elastic stiffness of the converged state, dt_0 = 1 (the damping as stiff as
  // the solid). As dt grows the steps become Newton's, so the end point is a static solution,
  // ||r|| <= tolerance * force scale, reached along the damped motion instead of a jump.
  SolveSummary s;
  TimedSystem sys(model, lin, o, s);
  const int n = model.dof_count();
  const CscPattern& pat = model.pattern();
  std::vector<int> diag(n);
  for (int c = 0; c < n; ++c)
    for (int k = pat.outer[c]; k < pat.outer[c + 1]; ++k)
      if (pat.inner[k] == c) diag[c] = k;
  model.assemble_elastic_tangent();
  Eigen::VectorXd d(n);
  for (int c = 0; c < n; ++c) d(c) = std::abs(model.tangent_values()[diag[c]]);
  const int start = lin.factorizations();
  Eigen::VectorXd r, du, u_best = u;
  sys.evaluate(u, r, true);
  double norm = r.norm(), prev = norm, best = norm, dt = 1.0;
  s.initial_residual = norm;
  s.force_scale = model.force_scale();
  s.history.push_back(norm);
  const double target = o.tolerance * s.force_scale;
  std::vector<double> values;
  for (int it = 0; it < o.fallback_iterations; ++it) {
    if (norm <= target) {
      s.converged = true;
      break;
    }
    values = model.tangent_values();
    for (int c = 0; c < n; ++c)
      if (!model.is_held(c)) values[diag[c]] += d(c) / dt;
    if (!sys.factorize(values)) {
      s.message = "singular pseudo-transient matrix at iteration " + std::to_string(it);
      break;
    }
    sys.solve(-r, du);
    u += du;
    sys.evaluate(u, r, true);
    prev = norm;
    norm = r.norm();
    s.iterations = it + 1;
    s.history.push_back(norm);
    if (!std::isfinite(norm)) {
      s.message = "residual not finite";
      break;
    }
    if (norm < best) {
      best = norm;
      u_best = u;
    }
    dt = std::min(dt * prev / norm, 1e12);
  }
  end_iteration(model, lin, start, u, r, norm, target, !(norm <= best), u_best, best,
                "pseudo-transient continuation: ", o.fallback_iterations, s);
  return s;
}

LineSearchStep backtracking_line_search(const std::function<double(double)>& norm_at, double from_norm,
                                        int max_backtracks) {
  LineSearchStep best;
  double alpha = 1.0;
  for (int k = 0; k <= max_backtracks; ++k, alpha *= 0.5) {
    const double n_try = norm_at(alpha);
    best.last_is_best = n_try < best.norm;  // false for a NaN or infinite residual
    if (best.last_is_best) {
      best.norm = n_try;
      best.alpha = alpha;
    }
    if (std::isfinite(n_try) && n_try <= (1.0 - 1e-4 * alpha) * from_norm) break;
  }
  return best;
}

SolveSummary solve_step(SolidModel& model, SparseDirectSolver& lin, Eigen::VectorXd& u,
                        const NonlinearOptions& options) {
  return options.method == NonlinearMethod::kNewton ? newton(model, lin, u, options) : kinsol(model, lin, u, options);
}

}  // namespace silo::fem
