// Student's t distribution by the finite series of Abramowitz & Stegun (1964), "Handbook of
// Mathematical Functions", 26.7.3 (odd dof) and 26.7.4 (even dof): with theta = atan(t / sqrt(nu)),
//   A(t|nu) = P(|T| <= t) =
//     nu odd:  (2/pi) [theta + sin theta (cos theta + 2/3 cos^3 theta + ...
//                      + (2 4 ... (nu-3)) / (1 3 ... (nu-2)) cos^(nu-2) theta)]   (nu > 1; 2 theta/pi at nu = 1)
//     nu even: sin theta [1 + 1/2 cos^2 theta + 1 3 / (2 4) cos^4 theta + ...
//                      + (1 3 ... (nu-3)) / (2 4 ... (nu-2)) cos^(nu-2) theta],
// exact for integer dof (the seed counts of a calibration). The quantile inverts the cdf by
// bisection (monotone; 200 halvings of a bracket reach the double's resolution).
#include "silo/core/student_t.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "silo/core/error.hpp"

namespace silo {
namespace {

// A(t|nu) for t >= 0.
double central_probability(double t, int nu) {
  const double theta = std::atan(t / std::sqrt(static_cast<double>(nu)));
  const double c = std::cos(theta), s = std::sin(theta);
  if (nu % 2 == 1) {
    if (nu == 1) return 2.0 * theta / std::numbers::pi;
    double term = c, sum = c;
    for (int k = 3; k <= nu - 2; k += 2) {  // term_k = term_{k-2} (k-1)/k cos^2
      term *= (k - 1.0) / k * c * c;
      sum += term;
    }
    return 2.0 / std::numbers::pi * (theta + s * sum);
  }
  double term = 1.0, sum = 1.0;
  for (int k = 2; k <= nu - 2; k += 2) {  // term_k = term_{k-2} (k-1)/k cos^2
    term *= (k - 1.0) / k * c * c;
    sum += term;
  }
  return s * sum;
}

void check_dof(int dof) {
  if (dof < 1) throw InputError(fmt::format("Student t: {} degrees of freedom (allowed: >= 1)", dof));
}

}  // namespace

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

double student_t_cdf(double t, int dof) {
  check_dof(dof);
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  const double a = central_probability(std::abs(t), dof);
  return t >= 0.0 ? 0.5 + 0.5 * a : 0.5 - 0.5 * a;
}

double student_t_quantile(double p, int dof) {
  check_dof(dof);
  if (!(p > 0.0 && p < 1.0)) throw InputError(fmt::format("Student t quantile: p = {} (allowed: 0 < p < 1)", p));
  if (p < 0.5) return -student_t_quantile(1.0 - p, dof);
  double lo = 0.0, hi = 1.0;
  while (student_t_cdf(hi, dof) < p) hi *= 2.0;  // the Cauchy (dof 1) tail is the slowest: finite for p < 1
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace silo
