// Elastic parameters of a plane-strain biaxial test.
// Plane-strain Hooke's law (eps_zz = 0; e.g. Timoshenko & Goodier 1970, "Theory of
// Elasticity", sec. 8) with both in-plane stress increments:
//   d eps_1 = A d sigma_1 - B d sigma_3,  d eps_3 = A d sigma_3 - B d sigma_1,
//   A = (1 - nu^2)/E,  B = nu (1 + nu)/E,  B/A = nu/(1 - nu).
// Divided by d eps_1 along the loading path (s1 = d sigma_1/d eps_1, s3 = d sigma_3/d eps_1,
// r = d eps_v/d eps_1, so d eps_3/d eps_1 = r - 1) these are two linear equations in A and B:
//   A = (s1 - s3 (r - 1))/(s1^2 - s3^2),  B = (s3 - s1 (r - 1))/(s1^2 - s3^2)   (derived).
// With d sigma_3 = 0 (a perfect servo) they reduce to the textbook reading of the test:
//   E' = E/(1 - nu^2) = dq/d eps_1,  r = (1 - 2 nu)/(1 - nu),  nu = (1 - r)/(2 - r).
// A servo holds sigma_3 only approximately, and at the start of the test, before the lateral
// walls move, the specimen is closer to a rigid box (r = 1, d sigma_3 = nu/(1 - nu) d sigma_1)
// than to a constant confinement; reading that with d sigma_3 = 0 gives nu = 0 or r > 1.
// The initial tangent of q comes from Kondner's (1963) hyperbola q = eps/(a + b eps), initial
// slope 1/a, used by Duncan & Chang (1970, J. Soil Mech. Found. Div. ASCE 96(SM5):1629-1653).
// The Janbu law E = N p_a (sigma_3/p_a)^n is Janbu (1963), as the benchmark's Table 1 writes it.
#include "silo/calibration/elastic_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "least_squares.hpp"
#include "silo/core/error.hpp"

namespace silo::calibration {
namespace {

// Parameters relative to their starting values (e0 = e_ref a, q_ult = q_peak b) so that both
// are of order one for the trust region.
struct HyperbolaResidual {
  double eps, q, q_peak, e_ref;
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    const T e0 = e_ref * a[0];
    r[0] = q / q_peak - e0 * eps / (T(q_peak) + e0 * eps / b[0]);
    return true;
  }
};

struct QuadraticResidual {
  double x, y, scale;
  template <typename T>
  bool operator()(const T* slope, const T* curv, T* r) const {
    r[0] = (y - (slope[0] * x + curv[0] * x * x)) / scale;
    return true;
  }
};

struct JanbuResidual {
  double log_ratio, log_e, weight;
  template <typename T>
  bool operator()(const T* log_n, const T* n, T* r) const {
    r[0] = (log_e - (log_n[0] + n[0] * log_ratio)) * weight;
    return true;
  }
};

void check_sizes(const BiaxialCurve& c, const char* who) {
  const std::size_t n = c.axial_strain.size();
  if (c.deviator.size() != n || c.volumetric_strain.size() != n ||
      (!c.lateral_stress.empty() && c.lateral_stress.size() != n)) {
    std::ostringstream os;
    os << who << ": axial_strain has " << n << " points, deviator " << c.deviator.size() << ", volumetric_strain "
       << c.volumetric_strain.size() << ", lateral_stress " << c.lateral_stress.size()
       << " (allowed: equal sizes; lateral_stress may be empty)";
    throw InputError(os.str());
  }
  if (!c.lateral_stress.empty() && !(c.sigma3 > 0.0)) {
    std::ostringstream os;
    os << who << ": sigma3 = " << c.sigma3 << " Pa with a measured lateral_stress (allowed: > 0)";
    throw InputError(os.str());
  }
}

[[noreturn]] void too_few(const char* who, std::size_t got, double fraction) {
  std::ostringstream os;
  os << who << ": " << got << " points before " << fraction
     << " of the peak deviator (allowed: at least 3; sample the initial part more densely)";
  throw InputError(os.str());
}

// E, nu from the three initial slopes (the equations at the top of the file).
struct ElasticFromSlopes {
  double nu = 0.0, e = 0.0, compliance = 0.0;  // compliance: A = (1 - nu^2)/E
  bool admissible = false;                     // A > 0 and 0 <= nu < 0.5
};

ElasticFromSlopes elastic_from_slopes(double deviator_slope, double lateral_slope, double r) {
  const double s1 = deviator_slope + lateral_slope, s3 = lateral_slope, r3 = r - 1.0;
  const double det = s1 * s1 - s3 * s3;
  ElasticFromSlopes out;
  if (!(det > 0.0)) return out;
  const double a = (s1 - s3 * r3) / det, b = (s3 - s1 * r3) / det;
  if (!(a > 0.0)) return out;
  const double t = b / a;  // nu/(1 - nu)
  out.nu = t / (1.0 + t);
  out.compliance = a;
  out.e = (1.0 - out.nu * out.nu) / a;
  out.admissible = t >= -1e-12 && t < 1.0;  // nu = 0 (r = 1 at a held sigma_3) within rounding
  return out;
}

}  // namespace

InitialStiffnessFit fit_initial_stiffness(const BiaxialCurve& c, const InitialStiffnessOptions& o) {
  const char* who = "initial_stiffness_fit";
  check_sizes(c, who);
  for (double f : {o.hyperbola_fraction_of_peak, o.volumetric_fraction_of_peak})
    if (!(f > 0.0 && f <= 1.0)) {
      std::ostringstream os;
      os << who << ": fraction of peak = " << f << " (allowed: 0 < value <= 1)";
      throw InputError(os.str());
    }
  if (c.axial_strain.empty()) too_few(who, 0, o.hyperbola_fraction_of_peak);
  const auto ipk =
      static_cast<std::size_t>(std::max_element(c.deviator.begin(), c.deviator.end()) - c.deviator.begin());
  const double q_peak = c.deviator[ipk];
  const bool lateral = !c.lateral_stress.empty();
  // With a measured lateral stress the hyperbola is fitted to the stress deviator's increment
  // sigma_1 - sigma_xx = q sigma_xx / sigma3 (curves.hpp; q = 0 at the start), and the lateral
  // stress's increment gets its own initial slope.
  auto stress_deviator = [&](std::size_t i) {
    return lateral ? c.deviator[i] * c.lateral_stress[i] / c.sigma3 : c.deviator[i];
  };
  const double d_peak = stress_deviator(ipk);
  std::vector<double> eh, qh, ev, vv, sv;
  for (std::size_t i = 0; i <= ipk; ++i) {
    if (c.axial_strain[i] <= 0.0) continue;  // the origin carries no slope information
    if (c.deviator[i] <= o.hyperbola_fraction_of_peak * q_peak) {
      eh.push_back(c.axial_strain[i]);
      qh.push_back(stress_deviator(i));
    }
    if (c.deviator[i] <= o.volumetric_fraction_of_peak * q_peak) {
      ev.push_back(c.axial_strain[i]);
      vv.push_back(c.volumetric_strain[i]);
      if (lateral) sv.push_back(c.lateral_stress[i] - c.lateral_stress.front());
    }
  }
  if (eh.size() < 3) too_few(who, eh.size(), o.hyperbola_fraction_of_peak);
  if (ev.size() < 3) too_few(who, ev.size(), o.volumetric_fraction_of_peak);

  InitialStiffnessFit out;
  {
    // Start from the secant of the first point and twice the peak (a hyperbola stays below
    // its asymptote).
    double e_ref = qh.front() / eh.front();
    // A measured curve starts with the noise of its consolidation (q of either sign): take the
    // secant at the first point that carries a clear deviator instead.
    if (!(qh.front() >= 0.05 * d_peak))
      for (std::size_t i = 0; i < eh.size(); ++i)
        if (qh[i] >= 0.05 * d_peak) {
          e_ref = qh[i] / eh[i];
          break;
        }
    double a = 1.0, b = 2.0;
    ceres::Problem problem;
    for (std::size_t i = 0; i < eh.size(); ++i)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<HyperbolaResidual, 1, 1, 1>(
                                   new HyperbolaResidual{eh[i], qh[i], d_peak, e_ref}),
                               nullptr, &a, &b);
    problem.SetParameterLowerBound(&a, 0, 1e-12);
    problem.SetParameterLowerBound(&b, 0, 1e-12);
    const auto s = detail::solve_with_covariance(problem, {&a, &b}, static_cast<int>(eh.size()));
    out.deviator_slope = {e_ref * a, e_ref * s.se(0)};
    out.q_ultimate = {d_peak * b, d_peak * s.se(1)};
    out.deviator_info = detail::fit_info(s, eh.size(), 2, d_peak);
  }
  // Initial slope of a series by y = slope x + curv x^2 over the volumetric window.
  auto initial_slope = [&](const std::vector<double>& y, FitInfo& info) {
    double scale = 0.0;
    for (double v : y) scale = std::max(scale, std::abs(v));
    if (!(scale > 0.0)) scale = 1.0;
    double slope = y.back() / ev.back(), curv = 0.0;
    ceres::Problem problem;
    for (std::size_t i = 0; i < ev.size(); ++i)
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<QuadraticResidual, 1, 1, 1>(new QuadraticResidual{ev[i], y[i], scale}),
          nullptr, &slope, &curv);
    const auto s = detail::solve_with_covariance(problem, {&slope, &curv}, static_cast<int>(ev.size()));
    info = detail::fit_info(s, ev.size(), 2, scale);
    return Estimate{slope, s.se(0)};
  };
  out.volumetric_slope = initial_slope(vv, out.volumetric_info);
  if (lateral) out.lateral_slope = initial_slope(sv, out.lateral_info);

  const double x[3] = {out.deviator_slope.value, out.lateral_slope.value, out.volumetric_slope.value};
  const double se[3] = {out.deviator_slope.se, out.lateral_slope.se, out.volumetric_slope.se};
  const ElasticFromSlopes el = elastic_from_slopes(x[0], x[1], x[2]);
  if (!el.admissible) {
    std::ostringstream os;
    os << who << ": initial slopes dq/d eps_1 = " << x[0] << " Pa, d eps_v/d eps_1 = " << x[2];
    if (lateral) os << ", d sigma_xx/d eps_1 = " << x[1] << " Pa";
    os << " give nu = " << el.nu << " (allowed: a plane-strain elastic solid with 0 <= nu < 0.5";
    if (!lateral) os << ", i.e. 0 < d eps_v/d eps_1 <= 1 at a constant sigma_3";
    os << "; the initial window is probably not elastic: lower volumetric_fraction_of_peak)";
    throw InputError(os.str());
  }
  // Delta method with the three slopes taken as independent (they come from different data
  // series), by central differences.
  double var_nu = 0.0, var_e = 0.0, var_ep = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (!(se[k] > 0.0)) continue;
    const double h = 1e-4 * se[k];
    double lo[3] = {x[0], x[1], x[2]}, hi[3] = {x[0], x[1], x[2]};
    lo[k] -= h;
    hi[k] += h;
    const ElasticFromSlopes a = elastic_from_slopes(lo[0], lo[1], lo[2]);
    const ElasticFromSlopes b = elastic_from_slopes(hi[0], hi[1], hi[2]);
    var_nu += std::pow((b.nu - a.nu) / (2.0 * h) * se[k], 2);
    var_e += std::pow((b.e - a.e) / (2.0 * h) * se[k], 2);
    var_ep += std::pow((1.0 / b.compliance - 1.0 / a.compliance) / (2.0 * h) * se[k], 2);
  }
  out.poisson = {el.nu, std::sqrt(var_nu)};
  out.youngs_modulus = {el.e, std::sqrt(var_e)};
  out.plane_strain_modulus = {1.0 / el.compliance, std::sqrt(var_ep)};
  return out;
}

JanbuFit fit_janbu(const std::vector<double>& sigma3, const std::vector<double>& modulus, double p_atm,
                   const std::vector<double>& modulus_se) {
  const char* who = "janbu_fit";
  if (sigma3.size() != modulus.size() || (!modulus_se.empty() && modulus_se.size() != modulus.size())) {
    std::ostringstream os;
    os << who << ": sigma3 has " << sigma3.size() << " values, modulus " << modulus.size() << ", modulus_se "
       << modulus_se.size() << " (allowed: equal sizes, modulus_se may be empty)";
    throw InputError(os.str());
  }
  if (sigma3.size() < 3) {
    std::ostringstream os;
    os << who << ": " << sigma3.size() << " confining stresses (allowed: at least 3)";
    throw InputError(os.str());
  }
  if (!(p_atm > 0.0)) {
    std::ostringstream os;
    os << who << ": p_atm = " << p_atm << " Pa (allowed: > 0)";
    throw InputError(os.str());
  }
  for (std::size_t i = 0; i < sigma3.size(); ++i)
    if (!(sigma3[i] > 0.0) || !(modulus[i] > 0.0) || (!modulus_se.empty() && !(modulus_se[i] > 0.0))) {
      std::ostringstream os;
      os << who << ": point " << i << " has sigma3 = " << sigma3[i] << " Pa, E = " << modulus[i] << " Pa"
         << (modulus_se.empty() ? "" : ", se = " + std::to_string(modulus_se[i])) << " (allowed: all > 0)";
      throw InputError(os.str());
    }
  double log_n = std::log(modulus.front() / p_atm), n = 0.5;
  ceres::Problem problem;
  for (std::size_t i = 0; i < sigma3.size(); ++i) {
    const double w = modulus_se.empty() ? 1.0 : modulus[i] / modulus_se[i];
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<JanbuResidual, 1, 1, 1>(
                                 new JanbuResidual{std::log(sigma3[i] / p_atm), std::log(modulus[i] / p_atm), w}),
                             nullptr, &log_n, &n);
  }
  const auto s = detail::solve_with_covariance(problem, {&log_n, &n}, static_cast<int>(sigma3.size()));
  JanbuFit out;
  const double big_n = std::exp(log_n);
  out.modulus_number = {big_n, big_n * s.se(0)};  // delta method: se(N) = N se(ln N)
  out.exponent = {n, s.se(1)};
  if (s.ok && s.se(0) > 0 && s.se(1) > 0) out.correlation = s.cov[1] / (s.se(0) * s.se(1));
  out.info = detail::fit_info(s, sigma3.size(), 2, 1.0);
  return out;
}

}  // namespace silo::calibration
