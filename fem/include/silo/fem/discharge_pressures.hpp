#pragma once
/// The wall pressures of a discharge read at its two instants, the filled state and flow
/// initiation (fem/silo_discharge.hpp), on the right wall: the pointwise and window figures of
/// the one against the other, the resultants per wall part, and the change profiles that
/// `silo run` writes (workflows/src/run_fem.cpp).
#include <vector>

#include "silo/fem/mesh.hpp"
#include "silo/fem/silo_fill.hpp"
#include "silo/fem/wall_windows.hpp"

namespace silo::fem {

/// Wall-pressure figures of a discharge against its filled state (right wall). The pointwise
/// figures (ratio_max, change_max, the transition peaks) are nodal values, which next to a
/// stress singularity (the hopper's re-entrant transition corner, the outlet edge, a shear band
/// meeting the wall) do not converge with the mesh; the window figures (wall_windows.hpp,
/// windows of DischargeOptions::pressure_window) and the resultants do.
struct DischargePressures {
  double ratio_max = 0.0;               ///< largest p_discharge / p_filled on the vertical wall (where
                                        ///< p_filled > 1% of the mean weight per height), - (pointwise)
  double ratio_max_z = 0.0;             ///< where, m
  double change_max = 0.0;              ///< largest rise p_discharge - p_filled, Pa (pointwise)
  double change_max_z = 0.0;            ///< where, m
  double transition_peak_filled = 0.0;  ///< hopper: largest p within h_t/4 of the transition, Pa (pointwise, singular)
  double transition_peak_discharge = 0.0;     ///< the same at flow initiation, Pa
  double outlet_pressure_filled = 0.0;        ///< hopper: mean p over the lowest h_t/4, Pa
  double outlet_pressure_discharge = 0.0;     ///< the same at flow initiation, Pa
  double window = 0.0;                        ///< window length, m
  std::vector<WallWindow> windows_filled;     ///< right wall, vertical part then hopper
  std::vector<WallWindow> windows_discharge;  ///< the same windows at flow initiation
  /// Largest rise of a window mean on the vertical wall, p_discharge - p_filled, Pa (typical
  /// 20-40 kPa on ex2), and the window's ends, m.
  double window_change_max = 0.0, window_change_z0 = 0.0, window_change_z1 = 0.0;
  /// Largest ratio of the window means on the vertical wall (windows with p_filled > 1% of the
  /// mean weight per height), and where.
  double window_ratio_max = 0.0, window_ratio_z0 = 0.0, window_ratio_z1 = 0.0;
  /// Hopper: window means beside the transition (the vertical wall's first window above it,
  /// the hopper wall's first below it) and at the outlet (the hopper's last window), Pa.
  double transition_vertical_filled = 0.0, transition_vertical_discharge = 0.0;
  double transition_hopper_filled = 0.0, transition_hopper_discharge = 0.0;
  double outlet_window_filled = 0.0, outlet_window_discharge = 0.0;
  std::vector<WallResultant> resultants_filled;     ///< per wall part (vertical, hopper)
  std::vector<WallResultant> resultants_discharge;  ///< the same at flow initiation
};

/// The figures of `discharged` against `filled` (both of one mesh); `window` is the length of
/// the wall windows, m (DischargeOptions::pressure_window), on the right (side = 1) or, on a
/// full model, the left (side = -1) wall. All zero when the wall's two profiles do not have
/// the same points.
DischargePressures discharge_pressures(const FillResult& filled, const FillResult& discharged,
                                       const SiloMeshOptions& mesh, double window, int side = 1);

/// A right-wall profile at flow initiation against the filled one, point by point.
struct WallPressureChange {
  std::vector<double> z;              ///< heights of the points, m
  std::vector<double> normal_change;  ///< p_discharge - p_filled, Pa
  std::vector<double> shear_change;   ///< the same of the friction, Pa (empty for window means)
  std::vector<double> ratio;          ///< p_discharge / p_filled, 0 where p_filled <= 0
};

/// The change of the nodal profiles (wall_profile of the two states); both must hold the same
/// points (same size), z is the discharge profile's.
WallPressureChange wall_pressure_change(const std::vector<WallSample>& filled,
                                        const std::vector<WallSample>& discharged);

/// The change of the window means (wall_windows of the two states, same windows); z is the
/// middle of each discharge window, and no friction change is given.
WallPressureChange window_pressure_change(const std::vector<WallWindow>& filled,
                                          const std::vector<WallWindow>& discharged);

}  // namespace silo::fem
