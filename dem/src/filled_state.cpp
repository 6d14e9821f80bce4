#include "silo/dem/filled_state.hpp"

#include <algorithm>
#include <numbers>

namespace silo::dem {

FillExtent fill_extent(const Particles& p, const SiloGeometry& g, double surface_bin, double gravity) {
  FillExtent f;
  f.surface = surface_profile(p, g.width, surface_bin);
  for (std::size_t i = 0; i < p.size(); ++i) {
    f.solid_area += std::numbers::pi * p.r[i] * p.r[i];
    f.mass += p.m[i];
  }
  // Area of the fill below the mean surface; the hopper's two triangles are not silo volume.
  // Outside the inclined walls below h = min(H0, h_t): (W - B)/2 (1 - z/h_t) wide on each side
  // at height z, i.e. (W - B)(h - h^2/(2 h_t)) in all (the two triangles when h = h_t).
  f.fill_area = g.width * f.surface.mean_height;
  if (g.hopper_height > 0) {
    const double hh = std::min(g.hopper_height, f.surface.mean_height);
    f.fill_area -= (g.width - g.outlet_width) * (hh - hh * hh / (2.0 * g.hopper_height));
  }
  if (f.fill_area > 0) {
    f.bulk_unit_weight = f.mass * gravity / f.fill_area;
    f.porosity = 1.0 - f.solid_area / f.fill_area;
  }
  return f;
}

double slice_lateral_ratio(const WallPressureProfile& m, double z_base, double surface, double low, double high) {
  double sum_p = 0.0, sum_v = 0.0;
  const double hr = surface - z_base;
  for (std::size_t k = 0; k < m.size() && k < m.vertical.size(); ++k) {
    const double zr = m.z[k] - z_base;
    if (zr >= low * hr && zr <= high * hr) {
      sum_p += m.normal[k];
      sum_v += m.vertical[k];
    }
  }
  return sum_v > 0 ? sum_p / sum_v : 0.0;
}

double developed_wall_friction(const std::vector<const WallForces*>& walls) {
  double n = 0.0, s = 0.0;
  for (const WallForces* w : walls) {  // per wall, then over the walls
    double wn = 0.0, ws = 0.0;
    for (double f : w->normal) wn += f;
    for (double f : w->shear) ws += f;
    n += wn;
    s += ws;
  }
  return n > 0 ? s / n : 0.0;
}

}  // namespace silo::dem
