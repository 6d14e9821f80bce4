#include "silo/fem/discharge_pressures.hpp"

#include <algorithm>
#include <cmath>

#include "silo/core/assert.hpp"

namespace silo::fem {
namespace {

// Largest rise and largest ratio of the nodal pressures (the ratio on the vertical wall where
// the filled pressure exceeds `floor`).
void pointwise_figures(const std::vector<WallSample>& pf, const std::vector<WallSample>& pd, double floor,
                       DischargePressures& out) {
  for (std::size_t k = 0; k < pd.size(); ++k) {
    const double change = pd[k].pressure - pf[k].pressure;
    if (change > out.change_max) {
      out.change_max = change;
      out.change_max_z = pd[k].z;
    }
    if (pd[k].kind == WallKind::kVertical && pf[k].pressure > floor &&
        pd[k].pressure / pf[k].pressure > out.ratio_max) {
      out.ratio_max = pd[k].pressure / pf[k].pressure;
      out.ratio_max_z = pd[k].z;
    }
  }
}

// Largest rise and largest ratio of the window means on the vertical wall.
void window_figures(double floor, DischargePressures& out) {
  if (out.windows_filled.size() != out.windows_discharge.size()) return;
  bool first = true;
  for (std::size_t k = 0; k < out.windows_filled.size(); ++k) {
    const WallWindow& a = out.windows_filled[k];
    const WallWindow& b = out.windows_discharge[k];
    if (a.kind != WallKind::kVertical) continue;
    const double change = b.pressure() - a.pressure();
    if (first || change > out.window_change_max) {
      out.window_change_max = change;
      out.window_change_z0 = b.z0;
      out.window_change_z1 = b.z1;
      first = false;
    }
    if (a.pressure() > floor && b.pressure() / a.pressure() > out.window_ratio_max) {
      out.window_ratio_max = b.pressure() / a.pressure();
      out.window_ratio_z0 = b.z0;
      out.window_ratio_z1 = b.z1;
    }
  }
}

// Mean of the first (or, with `last`, the last) window of a wall part; 0 when it has none.
double window_of(const std::vector<WallWindow>& ws, WallKind kind, bool last) {
  double v = 0.0;
  bool found = false;
  for (const auto& w : ws)
    if (w.kind == kind && (last || !found)) {
      v = w.pressure();
      found = true;
    }
  return v;
}

// Largest nodal pressure within h_t/4 of the hopper transition, Pa.
double transition_peak(const std::vector<WallSample>& ps, const SiloMeshOptions& m) {
  double v = 0.0;
  for (const auto& s : ps)
    if (std::abs(s.z - m.hopper_height) <= 0.25 * m.hopper_height) v = std::max(v, s.pressure);
  return v;
}

// Mean nodal pressure on the hopper wall over its lowest quarter, Pa.
double outlet_pressure(const std::vector<WallSample>& ps, const SiloMeshOptions& m) {
  double sum = 0.0;
  int n = 0;
  for (const auto& s : ps)
    if (s.kind == WallKind::kHopper && s.z <= 0.25 * m.hopper_height) {
      sum += s.pressure;
      ++n;
    }
  return n ? sum / n : 0.0;
}

// A hopper's figures beside its transition and at its outlet, windowed and pointwise.
void hopper_figures(const std::vector<WallSample>& pf, const std::vector<WallSample>& pd, const SiloMeshOptions& m,
                    DischargePressures& out) {
  out.transition_vertical_filled = window_of(out.windows_filled, WallKind::kVertical, false);
  out.transition_vertical_discharge = window_of(out.windows_discharge, WallKind::kVertical, false);
  out.transition_hopper_filled = window_of(out.windows_filled, WallKind::kHopper, false);
  out.transition_hopper_discharge = window_of(out.windows_discharge, WallKind::kHopper, false);
  out.outlet_window_filled = window_of(out.windows_filled, WallKind::kHopper, true);
  out.outlet_window_discharge = window_of(out.windows_discharge, WallKind::kHopper, true);
  out.transition_peak_filled = transition_peak(pf, m);
  out.transition_peak_discharge = transition_peak(pd, m);
  out.outlet_pressure_filled = outlet_pressure(pf, m);
  out.outlet_pressure_discharge = outlet_pressure(pd, m);
}

// The change of the wall normal pressure from `filled` to `discharged` (both sampled at the same
// sites: wall samples or windows), at the height z(site), with p(site) the pressure there: the
// change p_discharge - p_filled and the ratio p_discharge / p_filled (0 where p_filled <= 0).
template <class Site, class Height, class Pressure>
WallPressureChange normal_change(const std::vector<Site>& filled, const std::vector<Site>& discharged, Height z,
                                 Pressure p) {
  SILO_ASSERT(filled.size() == discharged.size(), "filled and discharged pressures at different sites");
  WallPressureChange c;
  for (std::size_t k = 0; k < discharged.size(); ++k) {
    const double p_filled = p(filled[k]), p_discharge = p(discharged[k]);
    c.z.push_back(z(discharged[k]));
    c.normal_change.push_back(p_discharge - p_filled);
    c.ratio.push_back(p_filled > 0.0 ? p_discharge / p_filled : 0.0);
  }
  return c;
}

}  // namespace

DischargePressures discharge_pressures(const FillResult& filled, const FillResult& discharged,
                                       const SiloMeshOptions& wall_mesh, double window, int side) {
  DischargePressures out;
  // The left wall is the right wall of the mirrored silo (wall_windows.hpp).
  const SiloMeshOptions m = side > 0 ? wall_mesh : mirrored(wall_mesh);
  const auto pf = side > 0 ? wall_profile(filled, 1) : mirrored_samples(wall_profile(filled, -1));
  const auto pd = side > 0 ? wall_profile(discharged, 1) : mirrored_samples(wall_profile(discharged, -1));
  if (pf.size() != pd.size() || pf.empty()) return out;
  // A ratio needs a filled pressure that is not noise: 1% of the mean weight per height and per
  // metre of thickness, gamma W/2 on a half model; gamma R in a circular silo, whose weight is
  // the whole ring's, gamma pi R^2 per metre of height.
  const double plane_floor = 0.01 * filled.weight / m.mean_fill_height;
  const double floor = m.section == Section::kAxisymmetric ? plane_floor / (M_PI * 0.5 * m.width) : plane_floor;
  pointwise_figures(pf, pd, floor, out);
  // Window means and resultants (wall_windows.hpp).
  out.window = window;
  out.windows_filled = wall_windows(pf, m, window);
  out.windows_discharge = wall_windows(pd, m, window);
  out.resultants_filled = wall_resultants(pf, m);
  out.resultants_discharge = wall_resultants(pd, m);
  window_figures(floor, out);
  if (m.hopper) hopper_figures(pf, pd, m, out);
  return out;
}

WallPressureChange wall_pressure_change(const std::vector<WallSample>& filled,
                                        const std::vector<WallSample>& discharged) {
  WallPressureChange c = normal_change(
      filled, discharged, [](const WallSample& w) { return w.z; }, [](const WallSample& w) { return w.pressure; });
  for (std::size_t k = 0; k < discharged.size(); ++k) c.shear_change.push_back(discharged[k].shear - filled[k].shear);
  return c;
}

WallPressureChange window_pressure_change(const std::vector<WallWindow>& filled,
                                          const std::vector<WallWindow>& discharged) {
  return normal_change(
      filled, discharged, [](const WallWindow& w) { return 0.5 * (w.z0 + w.z1); },
      [](const WallWindow& w) { return w.pressure(); });
}

}  // namespace silo::fem
