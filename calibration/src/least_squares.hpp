#pragma once
// Private helper of calibration/ (not installed): solve a small Ceres problem whose parameter
// blocks are single scalars, then the asymptotic covariance of the estimate
//   Cov = s^2 (J^T J)^-1,  s^2 = 2 cost / (n - p) = RSS / (n - p),
// the Gauss-Newton covariance of a nonlinear least-squares estimate scaled by the residual
// variance (Seber & Wild 1989, "Nonlinear Regression", Wiley, sec. 2.1; Ceres documentation,
// "Covariance Estimation": ceres::Covariance returns (J^T J)^-1 at the solution).
#include <ceres/ceres.h>

#include <string>
#include <vector>

#include "silo/calibration/fit_types.hpp"

namespace silo::calibration::detail {

struct SolveOutcome {
  bool ok = false;  // converged and covariance computed
  int iterations = 0;
  double rss = 0.0;         // residual sum of squares at the solution (2 * cost)
  double s2 = 0.0;          // residual variance RSS / (n - p); 0 when n == p
  std::vector<double> cov;  // p x p row-major, scaled by s2 (empty when !ok)
  std::string message;
  double se(std::size_t i) const;  // standard error of parameter i (0 when unavailable)
};

// `params` lists the free scalar parameter blocks, in the order of `cov`. `n_residuals` is the
// number of scalar residuals. Throws nothing; a failure is reported in the outcome.
SolveOutcome solve_with_covariance(ceres::Problem& problem, const std::vector<double*>& params, int n_residuals,
                                   int max_iterations = 200);

// A friction line's fit: an angle held in [0, pi/2) and an intercept (a cohesion, an adhesion)
// fitted only when `fit_intercept`, else held at its start value. The angle is parameter 0 of the
// outcome, the intercept parameter 1 when fitted.
SolveOutcome solve_friction_line(ceres::Problem& problem, double* angle, double* intercept, bool fit_intercept,
                                 int n_residuals);

// The fit's report from the solver's outcome: `points` residuals, `parameters` estimated, the
// residuals scaled by 1 / `residual_scale` in the problem (so the rms is in their own unit).
FitInfo fit_info(const SolveOutcome& s, std::size_t points, int parameters, double residual_scale);

}  // namespace silo::calibration::detail
