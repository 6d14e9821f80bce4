// Dilatancy angle of a plane-strain biaxial test. With compression positive, the plastic
// dilatancy angle is sin(psi) = -(de_1 + de_3)/(de_1 - de_3) (Vermeer & de Borst 1984,
// "Non-associated plasticity for soils, concrete and rock", Heron 29(3), sec. 2; Bolton 1986,
// "The strength and dilatancy of sands", Geotechnique 36(1):65-78, DOI 10.1680/geot.1986.36.1.65;
// the equation numbers are not checked here). With
// eps_v = eps_1 + eps_3 and m = d eps_v/d eps_1, de_3 = (m - 1) de_1, hence
//   sin(psi) = -m / (2 - m)   <=>   m = -2 sin(psi) / (1 - sin(psi)).
// The line eps_v = a + m(psi) eps_1 is fitted with psi itself as the parameter so that
// ceres::Covariance gives its standard error. Total strains are used: past the peak the elastic
// part of the strain increment is small against the plastic one (stated approximation).
#include "silo/calibration/dilatancy_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "least_squares.hpp"
#include "silo/core/error.hpp"
#include "silo/core/units.hpp"

namespace silo::calibration {
namespace {

struct LineResidual {
  double x, y, scale;
  template <typename T>
  bool operator()(const T* a, const T* psi, T* r) const {
    const T sp = sin(psi[0]);
    const T m = T(-2.0) * sp / (T(1.0) - sp);
    r[0] = (y - (a[0] + m * x)) / scale;
    return true;
  }
};

}  // namespace

DilatancyFit fit_dilatancy(const BiaxialCurve& c, const DilatancyFitOptions& o) {
  const std::size_t n = c.axial_strain.size();
  if (c.deviator.size() != n || c.volumetric_strain.size() != n) {
    std::ostringstream os;
    os << "dilatancy_fit: axial_strain has " << n << " points, deviator " << c.deviator.size() << ", volumetric_strain "
       << c.volumetric_strain.size() << " (allowed: equal sizes)";
    throw InputError(os.str());
  }
  if (!(o.peak_window_fraction > 0.0)) {
    std::ostringstream os;
    os << "dilatancy_fit: peak_window_fraction = " << o.peak_window_fraction << " (allowed: > 0)";
    throw InputError(os.str());
  }
  double lo = o.axial_strain_min, hi = o.axial_strain_max;
  if (lo <= 0.0 && hi <= 0.0 && n > 0) {
    const auto peak = std::max_element(c.deviator.begin(), c.deviator.end()) - c.deviator.begin();
    const double ep = c.axial_strain[static_cast<std::size_t>(peak)];
    lo = ep * (1.0 - o.peak_window_fraction);
    hi = ep * (1.0 + o.peak_window_fraction);
  }
  std::vector<double> x, y;
  for (std::size_t i = 0; i < n; ++i)
    if (c.axial_strain[i] >= lo && c.axial_strain[i] <= hi) {
      x.push_back(c.axial_strain[i]);
      y.push_back(c.volumetric_strain[i]);
    }
  if (x.size() < 3) {
    std::ostringstream os;
    os << "dilatancy_fit: " << x.size() << " points with axial strain in [" << lo << ", " << hi
       << "] (allowed: at least 3; widen the window or sample the curve more densely)";
    throw InputError(os.str());
  }
  double scale = 0.0;
  for (double v : y) scale = std::max(scale, std::abs(v));
  if (!(scale > 0.0)) scale = 1.0;
  double a = y.front(), psi = 0.0;
  ceres::Problem problem;
  for (std::size_t i = 0; i < x.size(); ++i)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<LineResidual, 1, 1, 1>(new LineResidual{x[i], y[i], scale}), nullptr, &a, &psi);
  // psi in (-90, 90) deg maps to m in (1, -inf); stay away from sin(psi) = 1 where m is
  // singular (a dilation rate no granular specimen shows).
  problem.SetParameterLowerBound(&psi, 0, -0.5 * std::numbers::pi + 1e-6);
  problem.SetParameterUpperBound(&psi, 0, 0.5 * std::numbers::pi - 1e-3);
  const auto sol = detail::solve_with_covariance(problem, {&a, &psi}, static_cast<int>(x.size()));
  DilatancyFit out;
  out.psi_deg = {psi / kDeg, sol.se(1) / kDeg};
  const double sp = std::sin(psi);
  const double m = -2.0 * sp / (1.0 - sp);
  // dm/dpsi = -2 cos(psi) / (1 - sin(psi))^2 (delta method for the slope's error).
  out.slope = {m, std::abs(2.0 * std::cos(psi) / ((1.0 - sp) * (1.0 - sp))) * sol.se(1)};
  out.window_min = lo;
  out.window_max = hi;
  out.info = detail::fit_info(sol, x.size(), 2, scale);
  return out;
}

}  // namespace silo::calibration
