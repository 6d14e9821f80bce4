#pragma once
/// Figures of a filled state read from its right wall (fem/silo_fill.hpp), the ones `silo run`
/// reports for a fem scene (workflows/src/run_fem.cpp): the mobilised wall friction, the share
/// of the weight the base carries against the walls, the global lateral pressure ratio, the
/// largest wall pressure, the pressures at a hopper's transition, the points and parameters
/// of the Janssen fit, and the ripple a layered filling leaves (layer_ripple.hpp).
#include <optional>
#include <vector>

#include "silo/core/janssen_fit.hpp"
#include "silo/fem/mesh.hpp"
#include "silo/fem/silo_fill.hpp"

namespace silo::fem {

struct FillWallFigures {
  /// The vertical wall's loaded nodes (p > 0) by height, m and Pa: what the Janssen fit takes.
  std::vector<double> z, pressure;
  /// Sum of the wall shear over the sum of the wall pressure at those nodes, -; none when
  /// they carry no pressure.
  std::optional<double> wall_friction_mobilised;
  /// Vertical base force over vertical wall support, -; none without wall support.
  std::optional<double> base_wall_force_ratio;
  /// Global lateral pressure ratio: the sum of p over the sum of the mean vertical stress
  /// (mean_vertical_stress) at those nodes within the middle 80% of their height range, away
  /// from the base corner and the surface, -; none when the stresses sum to 0 or less.
  std::optional<double> k_global;
  double p_max = 0.0;  ///< largest p on the vertical wall, Pa
  /// Hopper: the pressure of the transition node on the hopper wall and on the vertical wall
  /// (a re-entrant corner: mesh dependent), Pa.
  std::optional<double> hopper_transition_pressure, vertical_transition_pressure;
};

/// The figures of the filled state r, whose mesh is described by m.
FillWallFigures fill_wall_figures(const FillResult& r, const SiloMeshOptions& m);

/// The Janssen fit's parameters for a silo filled as o: its unit weight, the hydraulic radius
/// A/U (W/2 of a plane silo, per unit thickness and two walls; D/4 of a circular one), the mean
/// fill height as the surface, and the wall friction as the start of mu.
JanssenFitOptions janssen_fit_options(const FillOptions& o);

/// The ripple of a layered filling on the vertical wall.
struct LayerRipple {
  double rms = 0.0;           ///< layer_ripple_rms of the vertical wall's pressures, Pa
  double layer_height = 0.0;  ///< mean height of one layer, m
};

/// `right`: the right wall's samples by height (wall_profile); the vertical wall is those at
/// or above the transition (z >= h_t) on a hopper, all of them on a flat bottom. o.layers
/// layers over the mean fill height.
LayerRipple vertical_wall_layer_ripple(const std::vector<WallSample>& right, const FillOptions& o);

}  // namespace silo::fem
