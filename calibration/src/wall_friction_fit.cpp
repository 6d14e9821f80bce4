// Coulomb wall friction tau = a + sigma_n tan(phi_w) (EN 1991-4 sec. 4 and Annex D: the wall
// friction coefficient mu = tan(phi_w) is measured in a shear test against the wall material;
// Jenike 1964 wall yield locus). phi_w is the parameter so that ceres::Covariance gives its
// standard error directly.
#include "silo/calibration/wall_friction_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "curve_tail.hpp"
#include "least_squares.hpp"
#include "silo/core/error.hpp"
#include "silo/core/units.hpp"

namespace silo::calibration {
namespace {

struct CoulombResidual {
  double sn, tau, scale;
  template <typename T>
  bool operator()(const T* phi, const T* a_hat, T* r) const {
    // adhesion a = a_hat * scale: parameters of order one for the trust region.
    r[0] = tau / scale - (a_hat[0] + sn / scale * tan(phi[0]));
    return true;
  }
};

}  // namespace

WallFrictionLine fit_wall_friction_line(const std::vector<double>& sn, const std::vector<double>& tau,
                                        bool fit_adhesion) {
  if (sn.size() != tau.size()) {
    std::ostringstream os;
    os << "wall_friction_fit: sigma_n has " << sn.size() << " values, tau " << tau.size() << " (allowed: equal sizes)";
    throw InputError(os.str());
  }
  const std::size_t need = fit_adhesion ? 2 : 1;
  if (sn.size() < need) {
    std::ostringstream os;
    os << "wall_friction_fit: " << sn.size() << " normal stresses (allowed: at least " << need << ")";
    throw InputError(os.str());
  }
  double scale = 0.0;
  for (std::size_t i = 0; i < sn.size(); ++i) {
    if (!(sn[i] > 0.0)) {
      std::ostringstream os;
      os << "wall_friction_fit: normal stress " << i << " = " << sn[i] << " Pa (allowed: > 0)";
      throw InputError(os.str());
    }
    scale = std::max(scale, std::abs(tau[i]));
  }
  if (!(scale > 0.0)) scale = 1.0;
  double phi = 20.0 * kDeg, a = 0.0;
  ceres::Problem problem;
  for (std::size_t i = 0; i < sn.size(); ++i)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<CoulombResidual, 1, 1, 1>(new CoulombResidual{sn[i], tau[i], scale}), nullptr,
        &phi, &a);
  const auto s = detail::solve_friction_line(problem, &phi, &a, fit_adhesion, static_cast<int>(sn.size()));
  WallFrictionLine out;
  out.phi_wall_deg = {phi / kDeg, s.se(0) / kDeg};
  out.adhesion = {a * scale, fit_adhesion ? s.se(1) * scale : 0.0};
  out.info = detail::fit_info(s, sn.size(), fit_adhesion ? 2 : 1, scale);
  return out;
}

WallFrictionFit fit_wall_friction(const std::vector<WallShearCurve>& curves, const WallFrictionFitOptions& o) {
  if (!(o.steady_fraction > 0.0 && o.steady_fraction <= 1.0)) {
    std::ostringstream os;
    os << "wall_friction_fit: steady_fraction = " << o.steady_fraction << " (allowed: 0 < value <= 1)";
    throw InputError(os.str());
  }
  WallFrictionFit out;
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const auto& c = curves[k];
    if (c.displacement.size() != c.shear_stress.size() || c.shear_stress.empty()) {
      std::ostringstream os;
      os << "wall_friction_fit: curve " << k << " has " << c.displacement.size() << " displacements and "
         << c.shear_stress.size() << " shear stresses (allowed: equal sizes, at least 1)";
      throw InputError(os.str());
    }
    const double d_end = c.displacement.back();
    const double d_start = c.displacement.front() + (1.0 - o.steady_fraction) * (d_end - c.displacement.front());
    out.normal_stress.push_back(c.normal_stress);
    out.peak_tau.push_back(*std::max_element(c.shear_stress.begin(), c.shear_stress.end()));
    out.steady_tau.push_back(tail_mean(c.displacement, c.shear_stress, d_start));
  }
  out.peak = fit_wall_friction_line(out.normal_stress, out.peak_tau, o.fit_adhesion);
  out.steady = fit_wall_friction_line(out.normal_stress, out.steady_tau, o.fit_adhesion);
  return out;
}

}  // namespace silo::calibration
