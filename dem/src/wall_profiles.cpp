#include "silo/dem/wall_profiles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "silo/dem/filled_state.hpp"

namespace silo::dem {

void WallSnapshots::take(const Engine& engine, bool hopper) { take(probe_state(engine), hopper); }

void WallSnapshots::take(const ProbeState& state, bool hopper) {
  left.push_back(wall_forces(state, WallTag::kLeft));
  right.push_back(wall_forces(state, WallTag::kRight));
  if (hopper) {
    hopper_left.push_back(wall_forces(state, WallTag::kHopperLeft));
    hopper_right.push_back(wall_forces(state, WallTag::kHopperRight));
  }
}

WallTotals wall_totals(const WallForces& w) {
  WallTotals t;
  for (double f : w.normal) t.normal += f;
  for (double f : w.shear) t.shear += f;
  return t;
}

double normal_force_asymmetry(double left, double right) {
  return (left + right) > 0 ? (left - right) / (0.5 * (left + right)) : 0.0;
}

std::vector<double> pointwise_ratio(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> r;
  r.reserve(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) r.push_back(b[k] > 0 ? a[k] / b[k] : 0.0);
  return r;
}

double interpolate_or_nan(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (x.empty() || at < x.front() || at > x.back()) return std::numeric_limits<double>::quiet_NaN();
  const auto it = std::lower_bound(x.begin(), x.end(), at);
  const std::size_t k = static_cast<std::size_t>(it - x.begin());
  if (k == 0) return y[0];
  const double f = (at - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + f * (y[k] - y[k - 1]);
}

std::vector<double> pressure_change(const WallPressureProfile& now, const WallPressureProfile& then) {
  std::vector<double> c(now.size(), 0.0);
  for (std::size_t k = 0; k < now.size(); ++k) {
    const double p0 = interpolate_or_nan(then.z, then.normal, now.z[k]);
    c[k] = std::isnan(p0) ? 0.0 : now.normal[k] - p0;
  }
  return c;
}

VerticalWallPressure vertical_wall_pressure(const WallSnapshots& s, const DemOptions& o) {
  VerticalWallPressure v;
  v.left = merge_snapshots(s.left);
  v.right = merge_snapshots(s.right);
  v.left_cg = coarse_grained_profile(v.left, o.kernel_width, o.profile_spacing, "dem_left_cg");
  v.right_cg = coarse_grained_profile(v.right, o.kernel_width, o.profile_spacing, "dem_right_cg");
  v.mean_cg = mean_profile(v.left_cg.z, v.left_cg, v.right_cg, "dem_mean_cg");
  std::vector<WallPressureProfile> per_snapshot_left, per_snapshot_right;
  for (std::size_t k = 0; k < s.left.size(); ++k) {
    per_snapshot_left.push_back(moving_average_profile(s.left[k], o.moving_average_count, "l"));
    per_snapshot_right.push_back(moving_average_profile(s.right[k], o.moving_average_count, "r"));
  }
  const std::vector<double>& z = v.left_cg.z;
  v.left_moving_average = average_profiles(z, per_snapshot_left, "dem_left_moving_average");
  v.right_moving_average = average_profiles(z, per_snapshot_right, "dem_right_moving_average");
  v.mean_moving_average = mean_profile(z, v.left_moving_average, v.right_moving_average, "dem_mean_moving_average");
  const double snapshots = static_cast<double>(std::max<std::size_t>(1, s.left.size()));
  v.contacts_left = static_cast<double>(v.left.s.size()) / snapshots;
  v.contacts_right = static_cast<double>(v.right.s.size()) / snapshots;
  v.left_total = wall_totals(v.left);
  v.right_total = wall_totals(v.right);
  v.asymmetry = normal_force_asymmetry(v.left_total.normal, v.right_total.normal);
  v.friction_global = developed_wall_friction({&v.left, &v.right});
  return v;
}

HopperWallPressure hopper_wall_pressure(const WallSnapshots& s, const WallPressureProfile& vertical_mean_cg,
                                        const DemOptions& o) {
  HopperWallPressure h;
  h.left_cg =
      coarse_grained_profile(merge_snapshots(s.hopper_left), o.kernel_width, o.profile_spacing, "dem_hopper_left_cg");
  h.right_cg =
      coarse_grained_profile(merge_snapshots(s.hopper_right), o.kernel_width, o.profile_spacing, "dem_hopper_right_cg");
  // A hopper profile runs up its wall, so its last point is at the transition.
  if (h.left_cg.size() && h.right_cg.size()) h.transition = 0.5 * (h.left_cg.normal.back() + h.right_cg.normal.back());
  if (vertical_mean_cg.size()) h.vertical_wall_transition = vertical_mean_cg.normal.front();
  double sum = 0.0;
  int points = 0;
  for (const WallPressureProfile* p : {&h.left_cg, &h.right_cg})
    for (double v : p->normal) {
      sum += v;
      ++points;
    }
  h.mean = points ? sum / points : 0.0;
  return h;
}

}  // namespace silo::dem
