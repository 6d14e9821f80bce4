#pragma once
/// Nonlinear solvers of one load step on the same residual and consistent tangent: Newton-
/// Raphson with a backtracking line search under a watchdog (NonlinearOptions::watchdog), and
/// SUNDIALS KINSOL (Newton with its line search, the tangent factorised in KINSOL's
/// preconditioner setup so that its GMRES converges in one iteration). Non-convergence is
/// returned in the summary, never thrown.
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "silo/fem/solid_model.hpp"

namespace silo::fem {

enum class NonlinearMethod { kNewton, kKinsol };

struct NonlinearOptions {
  NonlinearMethod method = NonlinearMethod::kNewton;
  int max_iterations = 40;  ///< typical 40
  double tolerance = 1e-9;  ///< ||r|| <= tolerance * force scale; typical 1e-9
  int max_backtracks = 8;   ///< line-search halvings
  /// Watchdog (Chamberlain, Powell, Lemarechal & Pedersen 1982): full Newton steps are taken
  /// even when ||r|| grows, for up to this many iterations; if none of them brings ||r|| below
  /// its value at the start of the watch, the solver goes back there and backtracks along the
  /// first direction. 0: backtracking at every iteration. Typical 5: a new layer's contacts and
  /// yielding points make ||r|| jump for 2-3 iterations before the quadratic phase
  /// (bench/fem_bench_results.md), where backtracking took 1/8-1/256 steps.
  int watchdog = 5;
  /// Iterations of the fallback solve_step_pseudo_transient. Typical 400: measured, the 5 deg
  /// hopper of bench/extremes_report.md needs 315 in its hardest increment; 0: the discharge
  /// has no such fallback (scene key fem.solver.fallback_iterations).
  int fallback_iterations = 400;
  /// Factorise only the block of the free dofs (SparseDirectSolver::factorize with a mask): the
  /// same solution to round-off, a smaller system where many dofs are held (the unfilled
  /// layers of a layered fill). false: the whole pattern, held dofs as identity rows (the
  /// solver before; bench/fem_bench --speed compares the two).
  bool free_block_only = true;
};

struct SolveSummary {
  bool converged = false;
  int iterations = 0;
  int factorizations = 0;
  double initial_residual = 0.0;  ///< N/m
  double final_residual = 0.0;    ///< N/m
  double force_scale = 0.0;       ///< N/m
  std::vector<double> history;    ///< residual norm per iteration
  std::string message;
  /// Where the step's time went, s (steady clock): residual and tangent assembly (element
  /// loop, material updates, contacts), numeric factorisation (with the symbolic analysis
  /// when the free set changed), triangular solves.
  double assembly_seconds = 0.0;
  double factorization_seconds = 0.0;
  double solve_seconds = 0.0;
};

class SparseDirectSolver;

/// One backtracking line search (Armijo's sufficient decrease with c = 1e-4, the step halved up
/// to `max_backtracks` times; Wriggers 2008, sec. 5.1.4) along a direction from a point whose
/// residual norm is `from_norm`: `norm_at(alpha)` evaluates the residual at step alpha and
/// returns its norm. The answer is the first step that decreases enough, else the best tried;
/// `last_is_best` false means the last evaluation was elsewhere, so a caller whose evaluation
/// sets trial states evaluates `alpha` once more. Newton (solve_step) and the Newmark steps
/// (newmark.hpp) search with it.
struct LineSearchStep {
  double alpha = 1.0;
  double norm = INFINITY;  ///< not finite when no step tried gave a finite residual
  bool last_is_best = false;
};
LineSearchStep backtracking_line_search(const std::function<double(double)>& norm_at, double from_norm,
                                        int max_backtracks);

/// Solve r(u) = 0 from u (in: the converged displacement, out: the solution or last iterate).
/// The trial states of `model` correspond to the returned u. `lin` keeps the symbolic
/// factorisation across calls.
SolveSummary solve_step(SolidModel& model, SparseDirectSolver& lin, Eigen::VectorXd& u,
                        const NonlinearOptions& options);

/// Fallback for a step whose Newton iterates cycle or stall: pseudo-transient continuation
/// (Kelley & Keyes 1998, SIAM J. Numer. Anal. 35:508), the backward-Euler steps of the
/// overdamped motion D du/dt = -r(u) with D the diagonal of the elastic stiffness of the
/// converged state (SolidModel::assemble_elastic_tangent) and the pseudo time step grown as the
/// residual falls (switched evolution relaxation), so that the last steps are Newton's. Why it
/// helps where Newton cycles: when the increment crosses an instability of the quasi-static
/// path (a wall node that sticks and then slips, a plastic zone that unloads as another one
/// yields), no static solution lies near the start and every Newton or line-search iterate
/// jumps between active sets; the damped motion follows the release to the static state
/// beyond it. Same test as Newton's, ||r|| <= tolerance * force scale; on failure u and the
/// trial states are the best iterate. One factorisation per iteration.
SolveSummary solve_step_pseudo_transient(SolidModel& model, SparseDirectSolver& lin, Eigen::VectorXd& u,
                                         const NonlinearOptions& options);

std::string method_name(NonlinearMethod m);

}  // namespace silo::fem
