// See least_squares.hpp for the covariance formula and its sources.
#include "least_squares.hpp"

#include <cmath>
#include <numbers>

namespace silo::calibration::detail {

double SolveOutcome::se(std::size_t i) const {
  const std::size_t p = static_cast<std::size_t>(std::llround(std::sqrt(double(cov.size()))));
  if (!ok || i >= p) return 0.0;
  return std::sqrt(std::max(0.0, cov[i * p + i]));
}

SolveOutcome solve_with_covariance(ceres::Problem& problem, const std::vector<double*>& params, int n_residuals,
                                   int max_iterations) {
  SolveOutcome out;
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = 1e-15;
  so.gradient_tolerance = 1e-15;
  so.parameter_tolerance = 1e-13;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;  // tiny problems: threads only add scheduling noise
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.iterations = static_cast<int>(summary.iterations.size());
  out.rss = 2.0 * summary.final_cost;
  if (!summary.IsSolutionUsable() || summary.termination_type == ceres::NO_CONVERGENCE) {
    out.message = "Ceres did not converge: " + summary.message;
    return out;
  }
  const int p = static_cast<int>(params.size());
  const int dof = n_residuals - p;
  out.s2 = dof > 0 ? out.rss / dof : 0.0;

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;  // refuse a pseudo-inverse: an unidentifiable parameter is an error
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks;
  for (int i = 0; i < p; ++i)
    for (int j = i; j < p; ++j) blocks.emplace_back(params[i], params[j]);
  if (!covariance.Compute(blocks, &problem)) {
    out.message = "covariance not available (rank-deficient Jacobian: parameters not identifiable)";
    return out;
  }
  out.cov.assign(static_cast<std::size_t>(p * p), 0.0);
  for (int i = 0; i < p; ++i)
    for (int j = i; j < p; ++j) {
      double c = 0.0;
      covariance.GetCovarianceBlock(params[i], params[j], &c);
      out.cov[i * p + j] = out.cov[j * p + i] = out.s2 * c;
    }
  out.ok = true;
  out.message = summary.BriefReport();
  if (dof <= 0) out.message += " (no residual degrees of freedom: standard errors are 0)";
  return out;
}

SolveOutcome solve_friction_line(ceres::Problem& problem, double* angle, double* intercept, bool fit_intercept,
                                 int n_residuals) {
  problem.SetParameterLowerBound(angle, 0, 0.0);
  problem.SetParameterUpperBound(angle, 0, 0.5 * std::numbers::pi - 1e-6);
  std::vector<double*> free = {angle};
  if (fit_intercept)
    free.push_back(intercept);
  else
    problem.SetParameterBlockConstant(intercept);
  return solve_with_covariance(problem, free, n_residuals);
}

FitInfo fit_info(const SolveOutcome& s, std::size_t points, int parameters, double residual_scale) {
  FitInfo info;
  info.ok = s.ok;
  info.points = static_cast<int>(points);
  info.parameters = parameters;
  info.iterations = s.iterations;
  info.rms = residual_scale * std::sqrt(s.rss / static_cast<double>(points));
  info.message = s.message;
  return info;
}

}  // namespace silo::calibration::detail
