// Discharge phase of `silo run` for DEM scenes: see run_dem_discharge.hpp.
#include "run_dem_discharge.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

#include "dem_result_groups.hpp"
#include "silo/dem/discharge.hpp"
#include "silo/dem/flow_diagnostics.hpp"

namespace silo::cli {

namespace {

void write_discharge_series(ResultWriter& out, const dem::DischargeSeries& s, const dem::FlowRateSeries& q,
                            const dem::DischargeRunOptions& d) {
  out.write_vector("/series/discharge/t", s.t, "s");
  out.write_vector("/series/discharge/passed_mass", s.passed_mass, "kg/m");
  out.write_vector("/series/discharge/particles", s.particles);
  out.write_vector("/series/discharge/flow_rate_mass", q.mass, "kg/s/m");
  out.write_vector("/series/discharge/flow_rate_solid_area", q.solid_area, "m^2/s/m");
  out.write_vector("/series/discharge/flow_rate_bulk_area", q.bulk_area, "m^2/s/m");
  out.write_vector("/series/discharge/porosity", s.porosity);
  out.write_vector("/series/discharge/repose_deg", s.repose_deg, "deg");
  out.write_vector("/series/discharge/transition_height", s.transition_height, "m");
  out.write_vector("/series/discharge/transition_height_relative", s.transition_height_relative, "m");
  for (std::size_t j = 0; j < s.probe_heights.size(); ++j) {
    const std::string name = fmt::format("/series/discharge/centre_descent_{:.0f}pct", 100.0 * s.probe_fractions[j]);
    out.write_vector(name, s.centre_descent[j], "m/s");
    out.set_attribute(name, "height_m", s.probe_heights[j]);
  }
  out.write_vector("/series/discharge/flowing_fraction", s.flowing_fraction);
  out.write_vector("/series/discharge/flowing_area", s.flowing_area, "m^2/m");
  out.write_vector("/series/discharge/stagnant_area", s.stagnant_area, "m^2/m");
  out.write_vector("/series/discharge/wall_normal_force", s.wall_normal_force, "N/m");
  out.set_attribute("/series/discharge", "rate_window_s", d.rate_window);
  out.set_attribute("/series/discharge", "flowing_speed_m_s", d.flowing_speed);
  out.set_attribute("/series/discharge", "channel_fraction", d.channel_fraction);
  out.set_attribute("/series/discharge", "centre_descent",
                    "centre_descent_<p>pct: downward speed of the centre line's velocity cell at p% of the filled "
                    "surface height (its height_m), the velocity waves of the discharge");
}

// The discs of the arch that holds a jammed outlet, as a field.
void write_arch(ResultWriter& out, const dem::Arch& arch, const dem::Particles& p, double time) {
  std::vector<double> x, y, d;
  for (std::size_t i : arch.discs) {
    x.push_back(p.x[i]);
    y.push_back(p.y[i]);
    d.push_back(2.0 * p.r[i]);
  }
  out.write_vector("/fields/arch/x", x, "m");
  out.write_vector("/fields/arch/y", y, "m");
  out.write_vector("/fields/arch/d", d, "m");
  out.set_attribute("/fields/arch", "time_s", time);
}

void write_jam(ResultWriter& out, const dem::DischargeSummary& sum, const dem::Particles& p) {
  scalar(out, "jam_time", sum.last_exit_time, "s", "when the outlet jammed: the last disc left then, none after");
  const dem::Arch& arch = sum.arch;
  scalar(out, "arch_size", static_cast<double>(arch.discs.size()), "",
         "discs in the arch: shortest chain of touching discs from wall to wall across the opening (0: none found)");
  if (arch.discs.empty()) return;
  scalar(out, "arch_x_left", arch.x_left, "m", "centre of the arch's left end disc");
  scalar(out, "arch_x_right", arch.x_right, "m", "centre of the arch's right end disc");
  scalar(out, "arch_apex_height", arch.apex, "m", "highest disc centre of the arch above the outlet");
  write_arch(out, arch, p, sum.end_time);
}

void write_discharge_scalars(ResultWriter& out, const dem::DischargeSummary& sum, const dem::SteadyFlowRate& q,
                             const dem::Particles& p) {
  scalar(out, "discharge_initial_particles", static_cast<double>(sum.initial), "", "discs when the gate opened");
  scalar(out, "discharge_removed_particles", static_cast<double>(sum.removed), "",
         "discs that left through the outlet");
  scalar(out, "discharge_remaining_particles", static_cast<double>(sum.remaining), "", "discs in the silo at the end");
  scalar(out, "discharge_count_balance", static_cast<double>(sum.initial - sum.removed - sum.remaining), "",
         "initial - removed - remaining discs (must be 0)");
  scalar(out, "discharge_removed_mass", sum.removed_mass, "kg/m", "mass that left");
  scalar(out, "discharge_end_time", sum.end_time, "s", "time after the gate opened when the run stopped");
  scalar(out, "discharge_last_exit_time", sum.last_exit_time, "s", "when the last disc left");
  scalar(out, "jammed", sum.jammed ? 1.0 : 0.0, "", "1 if the outlet jammed (an arch held the discs above it)");
  scalar(out, "drained", sum.stalled && !sum.jammed ? 1.0 : 0.0, "",
         "1 if the flow stopped with nothing above the outlet");
  scalar(out, "arch_particles", static_cast<double>(sum.arch_particles), "", "discs above the opening when jammed");
  if (sum.jammed) write_jam(out, sum, p);
  scalar(out, "flow_rate_mass", q.mass, "kg/s/m",
         "steady discharge rate through the outlet plane: slope of the mass that passed it, 10-60% of the final");
  scalar(out, "flow_rate_solid_area", q.solid_area, "m^2/s/m", "steady rate of solid (disc) area");
  scalar(out, "flow_rate_bulk_area", q.bulk_area, "m^2/s/m",
         "steady rate of bulk area: solid area / (1 - filled porosity)");
}

// The wall-pressure profiles of an instant under `group` (/profiles/t_<t>, and
// /profiles/discharge for t = 1 s).
void write_instant_profiles(ResultWriter& out, const dem::InstantReport& r, const std::string& group, double window) {
  const dem::VerticalWallPressure& w = r.walls;
  write_wall_profiles(out, w, group);
  if (w.left_cg.size()) out.write_vector(group + "/dem_left_cg/normal_change", r.left_change, "Pa");
  if (w.right_cg.size()) out.write_vector(group + "/dem_right_cg/normal_change", r.right_change, "Pa");
  out.write_vector(group + "/surface/x", r.surface.x, "m");
  out.write_vector(group + "/surface/z", r.surface.z, "m");
  if (w.mean_cg.size()) {
    out.write_vector(group + "/dem_mean_cg/normal_change", r.mean_change, "Pa");
    out.write_vector(group + "/dem_mean_cg/friction_ratio", r.friction_ratio);
    out.write_vector(group + "/dem_mean_cg/lateral_ratio", r.lateral_ratio);
    out.set_attribute(group + "/dem_mean_cg", "vertical",
                      "the slice equilibrium's mean vertical stress (dem/probes.hpp), quasi-static: without the "
                      "column's inertia");
    if (r.janssen && r.janssen->failure.empty()) write_profile(out, r.janssen->curve, group + "/dem_janssen_fit");
    out.set_attribute(group + "/dem_mean_cg", "time_s", r.t);
    out.set_attribute(group + "/dem_mean_cg", "window_s", window);
  }
}

void write_instant_hopper(ResultWriter& out, const dem::HopperWallPressure& h, const std::vector<std::string>& groups,
                          double t, const std::string& key) {
  for (const auto& gr : groups) write_hopper_profiles(out, h, gr);
  if (h.transition)
    scalar(out, "hopper_transition_pressure_" + key, *h.transition, "Pa",
           fmt::format("hopper wall normal pressure at the transition, t = {} s", t));
  if (h.vertical_wall_transition)
    scalar(out, "vertical_wall_transition_pressure_" + key, *h.vertical_wall_transition, "Pa",
           fmt::format("vertical wall normal pressure at the transition, t = {} s", t));
  scalar(out, "hopper_mean_pressure_" + key, h.mean, "Pa",
         fmt::format("mean normal pressure on the inclined walls, t = {} s", t));
}

void write_instant_velocity(ResultWriter& out, const dem::InstantReport& r, const dem::SiloGeometry& g, double cell,
                            const std::string& label) {
  const dem::VelocityField& vf = r.velocity;
  const std::string fg = "/fields/velocity/" + label;
  std::vector<double> xc, zc;
  for (int iz = 0; iz < vf.nz; ++iz)
    for (int ix = 0; ix < vf.nx; ++ix) {
      xc.push_back(vf.xc(ix));
      zc.push_back(vf.zc(iz));
    }
  const auto rows = static_cast<std::size_t>(vf.nz), cols = static_cast<std::size_t>(vf.nx);
  out.write_matrix(fg + "/x", rows, cols, xc, "m");
  out.write_matrix(fg + "/z", rows, cols, zc, "m");
  out.write_matrix(fg + "/vx", rows, cols, vf.vx, "m/s");
  out.write_matrix(fg + "/vz", rows, cols, vf.vz, "m/s");
  out.write_matrix(fg + "/speed", rows, cols, vf.speed, "m/s");
  out.write_matrix(fg + "/samples", rows, cols, vf.count);
  out.write_matrix(fg + "/zone", rows, cols, r.zone);
  out.set_attribute(fg, "time_s", r.t);
  out.set_attribute(fg, "cell_m", cell);
  out.set_attribute(fg, "silo_width_m", g.width);
  out.set_attribute(fg, "silo_height_m", g.height);
  out.set_attribute(fg, "hopper_height_m", g.hopper_height);
  out.set_attribute(fg, "outlet_width_m", g.outlet_width);
}

void write_instant_channel(ResultWriter& out, const dem::FlowChannel& ch, double t, double flowing_speed,
                           const std::string& label, const std::string& key) {
  const std::string cg = "/fields/flow_channel/" + label;
  out.write_vector(cg + "/z", ch.z, "m");
  out.write_vector(cg + "/x_left", ch.x_left, "m");
  out.write_vector(cg + "/x_right", ch.x_right, "m");
  out.write_vector(cg + "/flowing", ch.flowing);
  out.set_attribute(cg, "flowing_speed_m_s", flowing_speed);
  out.set_attribute(cg, "transition_height_m", ch.transition_height);
  scalar(out, "transition_height_" + key, ch.transition_height, "m",
         fmt::format("effective transition at t = {} s: lowest height where the flowing zone spans wall to wall "
                     "(NaN: none)",
                     t));
  scalar(out, "flowing_fraction_" + key, ch.flowing_fraction, "", "flowing cells / occupied cells");
  scalar(out, "stagnant_fraction_" + key, ch.stagnant_fraction, "", "stagnant cells / occupied cells");
  scalar(out, "flowing_area_" + key, ch.flowing_area, "m^2/m",
         fmt::format("area of the flowing zone at t = {} s (cells with mean speed > {} m/s)", t, flowing_speed));
  scalar(out, "stagnant_area_" + key, ch.stagnant_area, "m^2/m",
         fmt::format("area of the stagnant zone at t = {} s (occupied cells not flowing)", t));
}

// The relative flow channel and the wall-against-centre descent (dem/flow_diagnostics.hpp).
void write_instant_flow_pattern(ResultWriter& out, const dem::InstantReport& r, double fraction,
                                const std::string& label, const std::string& key) {
  const std::string cg = "/fields/flow_channel_relative/" + label;
  out.write_vector(cg + "/z", r.relative_channel.z, "m");
  out.write_vector(cg + "/x_left", r.relative_channel.x_left, "m");
  out.write_vector(cg + "/x_right", r.relative_channel.x_right, "m");
  out.write_vector(cg + "/flowing", r.relative_channel.flowing);
  out.set_attribute(cg, "channel_fraction", fraction);
  out.set_attribute(cg, "transition_height_m", r.relative_channel.transition_height);
  const std::string dg = "/fields/descent/" + label;
  out.write_vector(dg + "/z", r.descent.z, "m");
  out.write_vector(dg + "/centre", r.descent.centre, "m/s");
  out.write_vector(dg + "/wall", r.descent.wall, "m/s");
  out.write_vector(dg + "/ratio", r.descent.ratio);
  scalar(out, "transition_height_relative_" + key, r.relative_channel.transition_height, "m",
         fmt::format("effective transition at t = {} s of the relative channel (cells descending at least {} of "
                     "their row's centre-line speed): lowest height where it spans wall to wall (NaN: none)",
                     r.t, fraction));
  scalar(out, "flowing_fraction_relative_" + key, r.relative_channel.flowing_fraction, "",
         "cells of the relative channel / occupied cells");
}

// The discs at the instant (the window's first sample): positions and velocities.
void write_instant_particles(ResultWriter& out, const dem::Particles& p, double t, const std::string& label) {
  const std::string g = "/fields/instant_particles/" + label;
  std::vector<double> d(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) d[i] = 2.0 * p.r[i];
  out.write_vector(g + "/x", p.x, "m");
  out.write_vector(g + "/y", p.y, "m");
  out.write_vector(g + "/d", d, "m");
  out.write_vector(g + "/vx", p.vx, "m/s");
  out.write_vector(g + "/vy", p.vy, "m/s");
  out.set_attribute(g, "time_s", t);
}

// Rate, porosity and repose at the instant: the first sample at or after it.
void write_instant_sample(ResultWriter& out, std::size_t k, const dem::DischargeSeries& s, const dem::FlowRateSeries& q,
                          double rate_window, const std::string& key) {
  scalar(out, "flow_rate_mass_" + key, q.mass[k], "kg/s/m",
         fmt::format("flow rate through the outlet plane over the {} s before t", rate_window));
  scalar(out, "flow_rate_bulk_area_" + key, q.bulk_area[k], "m^2/s/m", "bulk area rate at t");
  scalar(out, "porosity_" + key, s.porosity[k], "", "porosity of the fill below its mean surface at t");
  scalar(out, "repose_angle_deg_" + key, s.repose_deg[k], "deg", "angle of the top surface at t (crater < 0)");
}

// The Janssen curve refitted at the instant (the benchmark asks for k and mu at every instant).
void write_instant_janssen(ResultWriter& out, const dem::FilledJanssenFit& j, double t, const std::string& key,
                           std::ostream& log) {
  if (!j.failure.empty()) {
    log << fmt::format("dem: t = {} s: no Janssen fit: {}\n", t, j.failure);
    return;
  }
  const JanssenFitResult& f = j.fit;
  scalar(out, "janssen_k_" + key, f.k, "", fmt::format("Janssen k refitted to the mean profile at t = {} s", t));
  scalar(out, "janssen_mu_" + key, f.mu, "", fmt::format("Janssen mu refitted to the mean profile at t = {} s", t));
  scalar(out, "janssen_k_se_" + key, f.k_se, "", "standard error of janssen_k at the instant");
  scalar(out, "janssen_mu_se_" + key, f.mu_se, "", "standard error of janssen_mu at the instant");
  scalar(out, "janssen_rms_" + key, f.rms_pa, "Pa", "rms residual of the instant's Janssen fit");
}

void write_instant_walls(ResultWriter& out, const dem::VerticalWallPressure& w, double t, const std::string& key) {
  scalar(out, "wall_contacts_left_" + key, w.contacts_left, "",
         fmt::format("contacts on the left wall at t = {} s (mean over the window's samples)", t));
  scalar(out, "wall_contacts_right_" + key, w.contacts_right, "",
         fmt::format("contacts on the right wall at t = {} s (mean over the window's samples)", t));
  scalar(out, "wall_friction_global_" + key, w.friction_global, "",
         fmt::format("developed wall friction at t = {} s: wall shear / normal force, both walls", t));
  scalar(out, "asymmetry_" + key, w.asymmetry, "",
         fmt::format("(left - right) / mean total normal wall force at t = {} s", t));
}

void write_instant(ResultWriter& out, const dem::InstantReport& r, const dem::DischargeSeries& s,
                   const dem::FlowRateSeries& q, const dem::DischargeRunOptions& d, const dem::DemOptions& o,
                   std::ostream& log) {
  const std::string label = dem::instant_label(r.t), key = dem::instant_key(r.t);
  std::vector<std::string> groups{"/profiles/" + label};
  // The benchmark's discharge profile is the one at t = 1 s (docs/benchmark.md).
  if (std::abs(r.t - 1.0) < 1e-9) groups.push_back("/profiles/discharge");
  write_instant_walls(out, r.walls, r.t, key);
  for (const auto& gr : groups) write_instant_profiles(out, r, gr, d.profile_window);
  scalar(out, "mean_pressure_change_" + key, r.mean_pressure_change, "Pa",
         fmt::format("mean over the fill height of p(t = {} s) - p(filled), mean of both walls", r.t));
  scalar(out, "pressure_ratio_" + key, r.pressure_ratio, "",
         fmt::format("mean wall pressure at t = {} s / filled", r.t));
  if (r.hopper) write_instant_hopper(out, *r.hopper, groups, r.t, key);
  if (r.janssen) write_instant_janssen(out, *r.janssen, r.t, key, log);
  write_instant_velocity(out, r, o.silo, d.cell, label);
  write_instant_channel(out, r.channel, r.t, d.flowing_speed, label, key);
  write_instant_flow_pattern(out, r, d.channel_fraction, label, key);
  write_instant_particles(out, r.discs, r.t, label);
  if (r.sample) write_instant_sample(out, *r.sample, s, q, d.rate_window, key);
  log << fmt::format(
      "dem: t = {} s: flow rate {:.4g} kg/s/m, effective transition {:.3g} m (relative channel {:.3g} m), mean "
      "wall pressure change {:.4g} Pa ({:.3g} of filled), flowing fraction {:.2f}\n",
      r.t, r.sample ? q.mass[*r.sample] : 0.0, r.channel.transition_height, r.relative_channel.transition_height,
      r.mean_pressure_change, r.pressure_ratio, r.channel.flowing_fraction);
}

}  // namespace

void report_discharge(const dem::DischargeRunOptions& d, const dem::DemOptions& o,
                      const dem::DischargeRecorder& recorder, const dem::DischargeSummary& sum,
                      const dem::FilledReference& filled, const dem::Particles& end, ResultWriter& out,
                      std::ostream& log) {
  const dem::DischargeSeries& s = recorder.series();
  const double solid_fraction = 1.0 - filled.porosity;
  const dem::FlowRateSeries q = dem::flow_rate_series(s, d.rate_window, solid_fraction);
  write_discharge_series(out, s, q, d);
  const dem::SteadyFlowRate steady = dem::steady_flow_rates(s, solid_fraction);
  write_discharge_scalars(out, sum, steady, end);
  for (const dem::InstantWindow& w : recorder.windows()) {
    if (w.samples == 0) {
      log << fmt::format("dem: no sample at t = {} s (the discharge stopped at {:.3f} s)\n", w.t, sum.end_time);
      continue;
    }
    write_instant(out, dem::reduce_instant(w, s, filled, d, o), s, q, d, o, log);
  }
  log << fmt::format(
      "dem: steady flow rate {:.4g} kg/s/m = {:.4g} m^2/s/m of bulk (solid fraction {:.3f}); "
      "{} removed + {} remaining = {} initial\n",
      steady.mass, steady.bulk_area, solid_fraction, sum.removed, sum.remaining, sum.initial);
}

bool discharge_enabled(const Scene& scene) { return scene.boolean("dem.discharge.enabled"); }

bool run_dem_discharge(const dem::DischargeRunOptions& d, const dem::DemOptions& o, dem::Engine& eng,
                       const dem::FilledReference& filled, ResultWriter& out, std::ostream& log) {
  log << fmt::format(
      "dem: discharge: gate of {} m opens at t = 0; discs removed {} m below the outlet; up to {} s; flowing "
      "cells: mean speed > {} m/s on {} m cells; stall after {} s without a disc leaving\n",
      o.silo.outlet_width, d.process.removal_depth, d.process.max_time, d.flowing_speed, d.cell, d.process.stall_time);
  dem::DischargeRecorder recorder(d, o, filled.surface_height);
  auto observe = [&](const dem::Engine& e, const dem::DischargeSample& smp) {
    recorder.record(e, smp);
    const std::vector<double>& t = recorder.series().t;
    if (std::floor(smp.t) > std::floor(t.size() > 1 ? t[t.size() - 2] : -1.0))  // once a simulated second
      log << fmt::format("dem discharge: t = {:.2f} s, {} discs left, {} in the silo\n", smp.t, smp.removed,
                         smp.in_silo);
  };
  const dem::DischargeSummary sum = dem::discharge(eng, d.process, observe, &log);
  report_discharge(d, o, recorder, sum, filled, eng.particles(), out, log);
  return sum.jammed;
}

}  // namespace silo::cli
