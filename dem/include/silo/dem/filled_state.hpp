#pragma once
/// The filled state of a DEM silo, reduced once for every caller (the silo runner, the virtual
/// lab's fill test): the solid's extent and weight, and the lateral pressure ratio and the wall
/// friction the fill developed.
#include <vector>

#include "silo/core/wall_profile.hpp"
#include "silo/dem/particles.hpp"
#include "silo/dem/probes.hpp"
#include "silo/dem/walls.hpp"

namespace silo::dem {

/// What the fill is: its surface, the area below the mean surface, its weight and packing.
struct FillExtent {
  SurfaceProfile surface;
  double fill_area = 0.0;         ///< m^2 per m: W H0 less the hopper's triangles outside its walls
  double mass = 0.0;              ///< kg per m
  double solid_area = 0.0;        ///< disc area, m^2 per m
  double bulk_unit_weight = 0.0;  ///< mass g / fill_area, N/m^3 (0 for an empty fill)
  double porosity = 0.0;          ///< 1 - solid_area / fill_area
};

/// `surface_bin` is the width of the surface bins, m.
FillExtent fill_extent(const Particles& p, const SiloGeometry& g, double surface_bin, double gravity);

/// The lateral pressure ratio K = sum p_h / sum sigma_v over the profile's heights between
/// `low` and `high` of the fill above the foot of the vertical wall (z_base), with sigma_v the
/// slice equilibrium's (profile.vertical). 0 when no height of the profile lies in that range.
double slice_lateral_ratio(const WallPressureProfile& mean_with_vertical, double z_base, double surface,
                           double low = 0.2, double high = 0.8);

/// The friction the walls developed: total shear over total normal force of the walls given
/// (0 without normal force).
double developed_wall_friction(const std::vector<const WallForces*>& walls);

}  // namespace silo::dem
