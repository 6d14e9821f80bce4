#include "silo/fem/fill_figures.hpp"

#include <algorithm>
#include <cmath>

#include "silo/fem/layer_ripple.hpp"

namespace silo::fem {
namespace {

// p_max and k_global over the loaded vertical-wall nodes of f.
void lateral_pressure_figures(const FillResult& r, FillWallFigures& f) {
  double sp = 0.0, sv = 0.0, pmax = 0.0;
  if (!f.z.empty()) {
    const double z0 = f.z.front(), z1 = f.z.back();
    for (std::size_t k = 0; k < f.z.size(); ++k) {
      pmax = std::max(pmax, f.pressure[k]);
      if (f.z[k] < z0 + 0.1 * (z1 - z0) || f.z[k] > z1 - 0.1 * (z1 - z0)) continue;
      sp += f.pressure[k];
      sv += mean_vertical_stress(r, f.z[k]);
    }
  }
  if (sv > 0.0) f.k_global = sp / sv;
  f.p_max = pmax;
}

// The transition node belongs to both walls: its pressure on each.
void transition_pressures(const std::vector<WallSample>& right, const SiloMeshOptions& m, FillWallFigures& f) {
  for (const auto& s : right) {
    if (std::abs(s.z - m.hopper_height) > 1e-9 * m.hopper_height) continue;
    if (s.kind == WallKind::kHopper)
      f.hopper_transition_pressure = s.pressure;
    else
      f.vertical_transition_pressure = s.pressure;
  }
}

}  // namespace

FillWallFigures fill_wall_figures(const FillResult& r, const SiloMeshOptions& m) {
  FillWallFigures f;
  const std::vector<WallSample> right = wall_profile(r, 1);
  double sum_shear = 0.0, sum_normal = 0.0;
  for (const auto& s : right)
    if (s.kind == WallKind::kVertical && s.pressure > 0.0) {
      f.z.push_back(s.z);
      f.pressure.push_back(s.pressure);
      sum_shear += s.shear;
      sum_normal += s.pressure;
    }
  if (sum_normal > 0.0) f.wall_friction_mobilised = sum_shear / sum_normal;
  if (r.wall_force > 0.0) f.base_wall_force_ratio = r.base_force / r.wall_force;
  lateral_pressure_figures(r, f);
  if (m.hopper) transition_pressures(right, m, f);
  return f;
}

JanssenFitOptions janssen_fit_options(const FillOptions& o) {
  JanssenFitOptions jo;
  jo.unit_weight = o.unit_weight;
  // A/U: W/2 for a plane silo (two walls per metre of thickness), D/4 = R/2 for a circular one.
  jo.hydraulic_radius = o.mesh.section == Section::kAxisymmetric ? 0.25 * o.mesh.width : 0.5 * o.mesh.width;
  jo.h0 = o.mesh.mean_fill_height;
  jo.mu_initial = o.wall_mu;
  return jo;
}

LayerRipple vertical_wall_layer_ripple(const std::vector<WallSample>& right, const FillOptions& o) {
  std::vector<double> zv, pv;
  for (const auto& s : right)
    if (s.z >= (o.mesh.hopper ? o.mesh.hopper_height : 0.0)) {
      zv.push_back(s.z);
      pv.push_back(s.pressure);
    }
  LayerRipple ripple;
  ripple.layer_height = o.mesh.mean_fill_height / o.layers;
  ripple.rms = layer_ripple_rms(zv, pv, ripple.layer_height);
  return ripple;
}

}  // namespace silo::fem
