#pragma once
/// Student's t distribution for an integer number of degrees of freedom: the verdict on a seed
/// mean whose standard error is estimated from the same few seeds (target_verdict.hpp).
namespace silo {

/// P(T <= t) for T ~ Student t with `dof` >= 1 degrees of freedom. Throws InputError for dof < 1.
double student_t_cdf(double t, int dof);

/// The t with P(T <= t) = p, 0 < p < 1 (e.g. p = 0.975, dof = 2: 4.303). Throws InputError
/// outside those ranges.
double student_t_quantile(double p, int dof);

/// The standard normal P(Z <= z).
double normal_cdf(double z);

}  // namespace silo
