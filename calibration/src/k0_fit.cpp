// K0 from an oedometer test.
// Loading: sigma_h = K0 sigma_v through the origin (normally consolidated, K0 constant; Jaky
// 1944 for the link with phi, not used here: K0 is measured directly, docs/models.md).
// Unloading: Mayne & Kulhawy (1982), "K0-OCR relationships in soil", J. Geotech. Eng. Div. ASCE
// 108(GT6):851-872 (citation checked against the ASCE record; alpha = sin phi is their proposal,
// as quoted by secondary sources): K0 = K0_nc OCR^alpha with OCR = sigma_v,max/sigma_v, i.e.
// sigma_h = K0_nc sigma_v OCR^alpha, fitted for alpha with K0_nc from the loading branch.
// The incremental unloading ratio d sigma_h/d sigma_v is a straight-line fit; for an elastic
// unloading in 1D compression it equals nu/(1 - nu) (plane strain and 3D alike, eps_h = 0).
#include "silo/calibration/k0_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "least_squares.hpp"
#include "silo/core/error.hpp"

namespace silo::calibration {
namespace {

struct ProportionalResidual {
  double x, y, scale;
  template <typename T>
  bool operator()(const T* k, T* r) const {
    r[0] = (y - k[0] * x) / scale;
    return true;
  }
};

struct LineResidual {
  double x, y, scale;
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    r[0] = (y - (a[0] + b[0] * x)) / scale;
    return true;
  }
};

struct MayneKulhawyResidual {
  double sv, sh, sv_max, k0_nc, scale;
  template <typename T>
  bool operator()(const T* alpha, T* r) const {
    r[0] = (sh - k0_nc * sv * pow(T(sv_max / sv), alpha[0])) / scale;
    return true;
  }
};

// The straight line y = a + b x through the points `at` of (x, y), from the (a, b) given, which
// it overwrites; the solve's outcome has se(0) for a and se(1) for b.
detail::SolveOutcome fit_line(const std::vector<double>& x, const std::vector<double>& y,
                              const std::vector<std::size_t>& at, double scale, double& a, double& b) {
  ceres::Problem problem;
  for (std::size_t i : at)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<LineResidual, 1, 1, 1>(new LineResidual{x[i], y[i], scale}), nullptr, &a, &b);
  return detail::solve_with_covariance(problem, {&a, &b}, static_cast<int>(at.size()));
}

}  // namespace

K0Fit fit_k0(const OedometerCurve& c, const K0FitOptions& o) {
  const std::size_t n = c.sigma_v.size();
  if (c.sigma_h.size() != n || (!c.axial_strain.empty() && c.axial_strain.size() != n)) {
    std::ostringstream os;
    os << "k0_fit: sigma_v has " << n << " points, sigma_h " << c.sigma_h.size() << ", axial_strain "
       << c.axial_strain.size() << " (allowed: equal sizes, axial_strain may be empty)";
    throw InputError(os.str());
  }
  if (!(o.seating_fraction >= 0.0 && o.seating_fraction < 1.0)) {
    std::ostringstream os;
    os << "k0_fit: seating_fraction = " << o.seating_fraction << " (allowed: 0 <= value < 1)";
    throw InputError(os.str());
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!(c.sigma_v[i] >= 0.0) || !(c.sigma_h[i] >= 0.0)) {
      std::ostringstream os;
      os << "k0_fit: point " << i << " has sigma_v = " << c.sigma_v[i] << " Pa, sigma_h = " << c.sigma_h[i]
         << " Pa (allowed: >= 0, compression positive)";
      throw InputError(os.str());
    }
  const std::size_t ipk =
      n == 0 ? 0 : static_cast<std::size_t>(std::max_element(c.sigma_v.begin(), c.sigma_v.end()) - c.sigma_v.begin());
  const double sv_max = n == 0 ? 0.0 : c.sigma_v[ipk];
  std::vector<std::size_t> load;
  for (std::size_t i = 0; i < n && i <= ipk; ++i)
    if (c.sigma_v[i] > o.seating_fraction * sv_max && c.sigma_v[i] > 0.0) load.push_back(i);
  if (load.size() < 3) {
    std::ostringstream os;
    os << "k0_fit: " << load.size() << " loading points above " << o.seating_fraction
       << " of the largest sigma_v (allowed: at least 3)";
    throw InputError(os.str());
  }
  K0Fit out;
  {
    double k = c.sigma_h[load.back()] / c.sigma_v[load.back()];
    ceres::Problem problem;
    for (std::size_t i : load)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ProportionalResidual, 1, 1>(
                                   new ProportionalResidual{c.sigma_v[i], c.sigma_h[i], sv_max}),
                               nullptr, &k);
    const auto s = detail::solve_with_covariance(problem, {&k}, static_cast<int>(load.size()));
    out.k0_loading = {k, s.se(0)};
    out.loading_info = detail::fit_info(s, load.size(), 1, sv_max);
  }
  if (!c.axial_strain.empty()) {
    double a = 0.0, m = c.sigma_v[load.back()] / std::max(c.axial_strain[load.back()], 1e-300);
    const auto s = fit_line(c.axial_strain, c.sigma_v, load, sv_max, a, m);
    out.constrained_modulus = {m, s.se(1)};
  }
  std::vector<std::size_t> unload;
  for (std::size_t i = ipk + 1; i < n; ++i)
    if (c.sigma_v[i] > 0.0) unload.push_back(i);
  if (unload.size() >= 2) {
    out.has_unloading = true;
    // Include the reversal point: the unloading branch starts there.
    unload.insert(unload.begin(), ipk);
    double a = c.sigma_h[ipk] - out.k0_loading.value * c.sigma_v[ipk], b = out.k0_loading.value;
    const auto sl = fit_line(c.sigma_v, c.sigma_h, unload, sv_max, a, b);
    out.unloading_slope = {b, sl.se(1)};
    double alpha = 0.5;
    ceres::Problem mk;
    for (std::size_t i : unload)
      mk.AddResidualBlock(new ceres::AutoDiffCostFunction<MayneKulhawyResidual, 1, 1>(new MayneKulhawyResidual{
                              c.sigma_v[i], c.sigma_h[i], sv_max, out.k0_loading.value, sv_max}),
                          nullptr, &alpha);
    const auto sm = detail::solve_with_covariance(mk, {&alpha}, static_cast<int>(unload.size()));
    out.mayne_kulhawy_alpha = {alpha, sm.se(0)};
    out.unloading_info = detail::fit_info(sm, unload.size(), 1, sv_max);
    out.k0_unloaded_end = c.sigma_h[unload.back()] / c.sigma_v[unload.back()];
  }
  return out;
}

}  // namespace silo::calibration
