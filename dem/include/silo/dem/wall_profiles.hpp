#pragma once
/// Wall pressure of a silo averaged over a window of snapshots, reduced the same way for the
/// filled state and for each instant of a discharge (docs/benchmark.md "What every run
/// reports"): the coarse-grained traction of each vertical wall and their mean, the benchmark's
/// moving average over a number of contacts, the totals of each wall (developed friction,
/// asymmetry) and the hopper walls' pressure.
#include <cstddef>
#include <optional>
#include <vector>

#include "silo/core/wall_profile.hpp"
#include "silo/dem/dem_options.hpp"
#include "silo/dem/engine.hpp"
#include "silo/dem/probes.hpp"

namespace silo::dem {

/// The wall forces of every snapshot of an averaging window, one entry per snapshot and wall.
struct WallSnapshots {
  std::vector<WallForces> left, right;
  std::vector<WallForces> hopper_left, hopper_right;  ///< empty for a flat-bottomed silo
  /// Appends the engine's current wall forces (the hopper walls' only if `hopper`).
  void take(const Engine& engine, bool hopper);
  void take(const ProbeState& state, bool hopper);
  std::size_t size() const { return left.size(); }
};

/// Sums of the forces on one wall, N per m.
struct WallTotals {
  double normal = 0.0;
  double shear = 0.0;
};
WallTotals wall_totals(const WallForces& w);

/// (left - right) / mean of two total normal forces; 0 when their sum is not positive.
double normal_force_asymmetry(double left, double right);

/// Ratio a / b at each height of a profile (0 where b is not positive): shear / normal is the
/// developed wall friction, normal / vertical the lateral pressure ratio.
std::vector<double> pointwise_ratio(const std::vector<double>& a, const std::vector<double>& b);

/// p(z) - p_then(z) at each height of `now`, with p_then interpolated linearly; 0 outside the
/// range of `then`.
std::vector<double> pressure_change(const WallPressureProfile& now, const WallPressureProfile& then);

/// Linear interpolation of y(x) at `at` (x ascending); NaN outside [x.front(), x.back()].
double interpolate_or_nan(const std::vector<double>& x, const std::vector<double>& y, double at);

/// The two vertical walls over a window: the merged forces (each divided by the number of
/// snapshots), the coarse-grained traction (linear in the forces, so taken on the merged
/// forces) and the moving average (taken per snapshot, then averaged on the coarse-grained
/// heights), each wall and their mean.
struct VerticalWallPressure {
  WallForces left, right;  ///< merged over the snapshots
  WallPressureProfile left_cg, right_cg, mean_cg;
  WallPressureProfile left_moving_average, right_moving_average, mean_moving_average;
  double contacts_left = 0.0, contacts_right = 0.0;  ///< contacts per snapshot, mean
  WallTotals left_total, right_total;
  double asymmetry = 0.0;        ///< of the total normal forces
  double friction_global = 0.0;  ///< developed wall friction, both walls (developed_wall_friction)
};
VerticalWallPressure vertical_wall_pressure(const WallSnapshots& s, const DemOptions& o);

/// The inclined walls of a hopper over a window, coarse-grained, and the pressures at the
/// transition (the hopper walls' at their top, the vertical walls' at their foot).
struct HopperWallPressure {
  WallPressureProfile left_cg, right_cg;
  std::optional<double> transition;                ///< mean of both hopper walls at their top, Pa
  std::optional<double> vertical_wall_transition;  ///< the vertical walls' mean at their foot, Pa
  double mean = 0.0;                               ///< mean over both hopper profiles' points, Pa (0 without points)
};
HopperWallPressure hopper_wall_pressure(const WallSnapshots& s, const WallPressureProfile& vertical_mean_cg,
                                        const DemOptions& o);

}  // namespace silo::dem
