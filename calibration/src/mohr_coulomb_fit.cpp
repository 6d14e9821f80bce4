// Mohr-Coulomb envelope in the s-t plane (MIT stress path): s = (sigma1 + sigma3)/2,
// t = (sigma1 - sigma3)/2; a Mohr circle touches tau = c + sigma tan(phi) iff
//   t = s sin(phi) + c cos(phi)
// (Lambe & Whitman 1969, "Soil Mechanics", Wiley, ch. 11, the K_f line: tan(alpha) = sin(phi),
// a = c cos(phi)). The residual is in t at the measured s; phi and c are the parameters, so
// ceres::Covariance gives their standard errors directly.
#include "silo/calibration/mohr_coulomb_fit.hpp"

#include <ceres/ceres.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "least_squares.hpp"
#include "silo/core/error.hpp"
#include "silo/core/units.hpp"

namespace silo::calibration {
namespace {

struct EnvelopeResidual {
  double s, t, scale;
  template <typename T>
  bool operator()(const T* phi, const T* c_hat, T* r) const {
    // c = c_hat * scale: both parameters of order one, so that the trust region treats them alike.
    r[0] = t / scale - (s / scale * sin(phi[0]) + c_hat[0] * cos(phi[0]));
    return true;
  }
};

}  // namespace

double mohr_coulomb_stress_ratio(double phi_deg) {
  const double s = std::sin(phi_deg * kDeg);
  return (1.0 + s) / (1.0 - s);
}

MohrCoulombFit fit_mohr_coulomb(const std::vector<StressState>& states, const MohrCoulombFitOptions& o) {
  // With c = 0 one state fixes phi (sin phi = t/s, the secant angle; standard error 0 then).
  const std::size_t need = o.fit_cohesion ? 3 : 1;
  if (states.size() < need) {
    std::ostringstream os;
    os << "mohr_coulomb_fit: " << states.size() << " failure states (allowed: at least " << need
       << (o.fit_cohesion ? " when the cohesion is fitted)" : ")");
    throw InputError(os.str());
  }
  double t_max = 0.0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const auto& st = states[i];
    if (!(st.sigma3 >= 0.0) || !(st.sigma1 >= st.sigma3)) {
      std::ostringstream os;
      os << "mohr_coulomb_fit: state " << i << " has sigma1 = " << st.sigma1 << " Pa, sigma3 = " << st.sigma3
         << " Pa (allowed: sigma1 >= sigma3 >= 0, compression positive)";
      throw InputError(os.str());
    }
    t_max = std::max(t_max, 0.5 * (st.sigma1 - st.sigma3));
  }
  if (!(t_max > 0.0)) throw InputError("mohr_coulomb_fit: every state is isotropic (allowed: some sigma1 > sigma3)");

  double phi = o.phi_initial_deg * kDeg, c = 0.0;
  ceres::Problem problem;
  for (const auto& st : states) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<EnvelopeResidual, 1, 1, 1>(new EnvelopeResidual{
                                 0.5 * (st.sigma1 + st.sigma3), 0.5 * (st.sigma1 - st.sigma3), t_max}),
                             nullptr, &phi, &c);
  }
  const auto sol = detail::solve_friction_line(problem, &phi, &c, o.fit_cohesion, static_cast<int>(states.size()));
  MohrCoulombFit out;
  out.phi_deg = {phi / kDeg, sol.se(0) / kDeg};
  // Residuals and c were divided by t_max to keep the problem well scaled.
  out.cohesion = {c * t_max, o.fit_cohesion ? sol.se(1) * t_max : 0.0};
  if (o.fit_cohesion && sol.ok && sol.se(0) > 0 && sol.se(1) > 0)
    out.correlation = sol.cov[1] / (sol.se(0) * sol.se(1));
  out.info = detail::fit_info(sol, states.size(), o.fit_cohesion ? 2 : 1, t_max);
  return out;
}

}  // namespace silo::calibration
