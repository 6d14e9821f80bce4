#pragma once
/// Least-squares fit of a Janssen curve to a wall-pressure profile (Ceres, hidden in the .cpp):
///   p(z) = gamma R / mu (1 - exp(-mu k (H0 - z) / R)),  R = A/U (W/2 plane)
/// (docs/benchmark.md "What every run reports"). Fits k and mu, optionally H0; standard
/// errors from the covariance scaled by the residual variance.
#include <string>
#include <vector>

namespace silo {

enum class RobustLoss { kNone, kHuber, kCauchy };

struct JanssenFitOptions {
  double unit_weight = 15e3;      ///< gamma, N/m^3 (known: measured bulk unit weight)
  double hydraulic_radius = 2.5;  ///< R = A/U, m
  double h0 = 25.0;               ///< surface height, m (initial value when fit_h0)
  bool fit_h0 = false;
  double k_initial = 0.5;
  double mu_initial = 0.3;
  /// Weight each residual by 1/p_model (iteratively reweighted: the weights come from the
  /// previous pass and are not differentiated, so the estimate stays consistent). Right for
  /// noise that scales with the pressure (multiplicative), as DEM wall-pressure scatter does;
  /// the standard errors then assume sd(p_i) proportional to p_model(z_i).
  bool relative_weights = false;
  int reweight_passes = 3;  ///< passes after the first (unweighted) one when relative_weights
  RobustLoss loss = RobustLoss::kNone;
  /// Robust-loss scale: <= 0 gives 10% of the largest |p| (absolute residuals) or 10%
  /// (relative residuals); with relative_weights a value > 0 is divided by the largest |p|.
  double loss_scale_pa = 0.0;
  int max_iterations = 200;
};

struct JanssenFitResult {
  double k = 0.0, mu = 0.0, h0 = 0.0;
  double k_se = 0.0, mu_se = 0.0, h0_se = 0.0;  ///< standard errors (0 if not fitted)
  double correlation_k_mu = 0.0;
  double rms_pa = 0.0;  ///< root-mean-square residual
  int points = 0;       ///< usable points (z < H0 initial)
  int iterations = 0;   ///< Levenberg-Marquardt iterations, all passes
  bool ok = false;      ///< converged and covariance available
  std::string message;
};

/// Points with z >= H0 (above the surface) are ignored. Throws InputError for fewer than
/// 3 usable points or mismatched sizes.
JanssenFitResult fit_janssen(const std::vector<double>& z, const std::vector<double>& p,
                             const JanssenFitOptions& options);

/// The fitted curve evaluated at z.
double janssen_fit_curve(const JanssenFitResult& fit, const JanssenFitOptions& options, double z);

}  // namespace silo
