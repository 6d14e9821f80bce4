#include "silo/dem/discharge_record.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

namespace silo::dem {

namespace {
// Sample times are sums of sample_interval: compare them with an instant to within 1e-9 s.
constexpr double kTimeTolerance = 1e-9;
}  // namespace

double porosity_above_outlet(const Particles& p, const FillExtent& extent) {
  double solid = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.y[i] > 0.0) solid += std::numbers::pi * p.r[i] * p.r[i];
  return extent.fill_area > 0 ? 1.0 - solid / extent.fill_area : 0.0;
}

DischargeRecorder::DischargeRecorder(const DischargeRunOptions& d, const DemOptions& o, double filled_surface_height)
    : d_(d), silo_(o.silo), surface_bin_(o.surface_bin) {
  const double cell = d.cell;
  nx_ = std::max(1, static_cast<int>(std::ceil(silo_.width / cell)));
  nz_ = std::max(1, static_cast<int>(std::ceil(1.1 * std::max(filled_surface_height, cell) / cell)));
  x0_ = -0.5 * nx_ * cell;
  for (double fraction : {0.25, 0.5, 0.75}) {
    series_.probe_fractions.push_back(fraction);
    series_.probe_heights.push_back(fraction * filled_surface_height);
  }
  series_.centre_descent.resize(series_.probe_heights.size());
  windows_.resize(d.instants.size());
  for (std::size_t k = 0; k < d.instants.size(); ++k) windows_[k].t = d.instants[k];
}

void DischargeRecorder::record(const Engine& engine, const DischargeSample& sample) {
  record(probe_state(engine), sample);
}

void DischargeRecorder::record(const ProbeState& state, const DischargeSample& sample) {
  const Particles& p = *state.particles;
  const FillExtent extent = fill_extent(p, silo_, surface_bin_, state.gravity);
  const VelocityField field = velocity_field(p, x0_, 0.0, d_.cell, nx_, nz_);
  const FlowChannel channel = flow_channel(field, d_.flowing_speed, -0.5 * silo_.width, 0.5 * silo_.width);
  const WallForces left = wall_forces(state, WallTag::kLeft);
  const WallForces right = wall_forces(state, WallTag::kRight);
  double wall_normal = 0.0;
  for (double f : left.normal) wall_normal += 0.5 * f;
  for (double f : right.normal) wall_normal += 0.5 * f;
  // Mass that has passed the outlet plane: removed, or falling between it and the removal
  // line (the removal line lags the outlet by the fall time through removal_depth).
  double below_mass = 0.0, below_area = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.y[i] < 0.0) {
      below_mass += p.m[i];
      below_area += std::numbers::pi * p.r[i] * p.r[i];
    }
  DischargeSeries& s = series_;
  s.t.push_back(sample.t);
  s.passed_mass.push_back(sample.removed_mass + below_mass);
  s.passed_solid_area.push_back(sample.removed_solid_area + below_area);
  s.particles.push_back(static_cast<double>(sample.in_silo));
  s.porosity.push_back(porosity_above_outlet(p, extent));
  s.repose_deg.push_back(extent.surface.repose_deg);
  s.transition_height.push_back(channel.transition_height);
  s.transition_height_relative.push_back(
      relative_flow_channel(field, d_.channel_fraction, -0.5 * silo_.width, 0.5 * silo_.width).transition_height);
  record_centre_descent(field);
  s.flowing_fraction.push_back(channel.flowing_fraction);
  s.flowing_area.push_back(channel.flowing_area);
  s.stagnant_area.push_back(channel.stagnant_area);
  s.wall_normal_force.push_back(wall_normal);
  add_to_windows(state, left, right, field, extent, sample.t);
}

// The centre-line cell's downward speed at each probe height (0 where it holds no disc).
void DischargeRecorder::record_centre_descent(const VelocityField& field) {
  const int ic = centre_column(field, -0.5 * silo_.width, 0.5 * silo_.width);
  for (std::size_t j = 0; j < series_.probe_heights.size(); ++j) {
    const int iz = static_cast<int>(std::floor((series_.probe_heights[j] - field.z0) / field.cell));
    double v = 0.0;
    if (iz >= 0 && iz < field.nz) {
      const std::size_t k =
          static_cast<std::size_t>(iz) * static_cast<std::size_t>(field.nx) + static_cast<std::size_t>(ic);
      if (field.count[k] > 0) v = -field.vz[k];
    }
    series_.centre_descent[j].push_back(v);
  }
}

void DischargeRecorder::add_to_windows(const ProbeState& state, const WallForces& left, const WallForces& right,
                                       const VelocityField& field, const FillExtent& extent, double t) {
  const bool hopper = silo_.hopper_height > 0;
  for (InstantWindow& w : windows_) {
    if (w.done || t < w.t - kTimeTolerance) continue;
    if (t >= w.t + d_.profile_window - kTimeTolerance && w.samples > 0) {
      w.done = true;
      continue;
    }
    w.walls.left.push_back(left);
    w.walls.right.push_back(right);
    if (hopper) {
      w.walls.hopper_left.push_back(wall_forces(state, WallTag::kHopperLeft));
      w.walls.hopper_right.push_back(wall_forces(state, WallTag::kHopperRight));
    }
    if (w.vx_sum.empty()) {
      w.vx_sum.assign(field.vx.size(), 0.0);
      w.vz_sum.assign(field.vx.size(), 0.0);
      w.samples_with_discs.assign(field.vx.size(), 0.0);
    }
    for (std::size_t k = 0; k < field.vx.size(); ++k)
      if (field.count[k] > 0) {
        w.vx_sum[k] += field.vx[k];
        w.vz_sum[k] += field.vz[k];
        w.samples_with_discs[k] += 1.0;
      }
    w.last = field;
    if (w.samples == 0) {
      w.surface = extent.surface;
      w.extent = extent;
      w.discs = *state.particles;
    }
    ++w.samples;
  }
}

FlowRateSeries flow_rate_series(const DischargeSeries& s, double rate_window, double solid_fraction) {
  const std::size_t n = s.t.size();
  FlowRateSeries q;
  q.mass.assign(n, 0.0);
  q.solid_area.assign(n, 0.0);
  q.bulk_area.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t j = k;
    while (j > 0 && s.t[k] - s.t[j - 1] <= rate_window + kTimeTolerance) --j;
    const double dt = s.t[k] - s.t[j];
    if (dt > 0) {
      q.mass[k] = (s.passed_mass[k] - s.passed_mass[j]) / dt;
      q.solid_area[k] = (s.passed_solid_area[k] - s.passed_solid_area[j]) / dt;
      q.bulk_area[k] = solid_fraction > 0 ? q.solid_area[k] / solid_fraction : 0.0;
    }
  }
  return q;
}

SteadyFlowRate steady_flow_rates(const DischargeSeries& s, double solid_fraction) {
  SteadyFlowRate q;
  q.mass = steady_flow_rate(s.t, s.passed_mass, s.passed_mass);
  q.solid_area = steady_flow_rate(s.t, s.passed_mass, s.passed_solid_area);
  q.bulk_area = solid_fraction > 0 ? q.solid_area / solid_fraction : 0.0;
  return q;
}

namespace {

// Mean change from the filled profile and ratio of the sums, over the heights that lie inside
// the filled profile's range and below the filled surface.
void change_from_filled(const WallPressureProfile& now, const std::vector<double>& change,
                        const FilledReference& filled, InstantReport& r) {
  double sum_change = 0, sum_filled = 0, sum_now = 0;
  int n = 0;
  for (std::size_t k = 0; k < now.size(); ++k) {
    const double p0 = interpolate_or_nan(filled.mean_cg.z, filled.mean_cg.normal, now.z[k]);
    if (!std::isnan(p0) && now.z[k] < filled.surface_height) {
      sum_change += change[k];
      sum_filled += p0;
      sum_now += now.normal[k];
      ++n;
    }
  }
  r.mean_pressure_change = n ? sum_change / n : 0.0;
  r.pressure_ratio = sum_filled > 0 ? sum_now / sum_filled : 0.0;
}

// The window's mean velocity per cell (over the samples in which the cell held discs).
VelocityField mean_velocity(const InstantWindow& w) {
  VelocityField f = w.last;
  for (std::size_t k = 0; k < f.vx.size(); ++k) {
    const double n = w.samples_with_discs[k];
    f.vx[k] = n > 0 ? w.vx_sum[k] / n : 0.0;
    f.vz[k] = n > 0 ? w.vz_sum[k] / n : 0.0;
    f.speed[k] = std::hypot(f.vx[k], f.vz[k]);
    f.count[k] = n;
  }
  return f;
}

}  // namespace

InstantReport reduce_instant(const InstantWindow& w, const DischargeSeries& s, const FilledReference& filled,
                             const DischargeRunOptions& d, const DemOptions& o) {
  InstantReport r;
  r.t = w.t;
  r.walls = vertical_wall_pressure(w.walls, o);
  const WallPressureProfile& mean = r.walls.mean_cg;
  r.left_change = pressure_change(r.walls.left_cg, filled.left_cg);
  r.right_change = pressure_change(r.walls.right_cg, filled.right_cg);
  r.mean_change = pressure_change(mean, filled.mean_cg);
  change_from_filled(mean, r.mean_change, filled, r);
  r.friction_ratio = pointwise_ratio(mean.shear, mean.normal);
  r.walls.mean_cg.vertical =
      slice_vertical_stress(w.discs, o.engine.gravity, o.silo.width, {&r.walls.left, &r.walls.right}, mean.z);
  r.lateral_ratio = pointwise_ratio(mean.normal, mean.vertical);
  if (o.janssen_fit) r.janssen = fit_janssen_to_fill(mean, w.extent, o.silo.width);
  r.discs = w.discs;
  if (o.silo.hopper_height > 0) r.hopper = hopper_wall_pressure(w.walls, mean, o);
  r.velocity = mean_velocity(w);
  r.zone.resize(r.velocity.vx.size());
  for (std::size_t k = 0; k < r.zone.size(); ++k)
    r.zone[k] = r.velocity.count[k] <= 0 ? -1.0 : (r.velocity.speed[k] > d.flowing_speed ? 1.0 : 0.0);
  r.channel = flow_channel(r.velocity, d.flowing_speed, -0.5 * o.silo.width, 0.5 * o.silo.width);
  r.relative_channel = relative_flow_channel(r.velocity, d.channel_fraction, -0.5 * o.silo.width, 0.5 * o.silo.width);
  r.descent = descent_profile(r.velocity, -0.5 * o.silo.width, 0.5 * o.silo.width);
  r.surface = w.surface;
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (s.t[k] >= w.t - kTimeTolerance) {
      r.sample = k;
      break;
    }
  return r;
}

std::string instant_label(double t) { return fmt::format("t_{:g}", t); }

std::string instant_key(double t) {
  std::string s = fmt::format("t{:g}", t);
  std::replace(s.begin(), s.end(), '.', 'p');
  return s;
}

}  // namespace silo::dem
