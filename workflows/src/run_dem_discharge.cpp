// Discharge phase of `silo run` for DEM scenes: see run_dem_discharge.hpp.
#include "run_dem_discharge.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "silo/dem/discharge.hpp"
#include "silo/dem/flow_diagnostics.hpp"
#include "silo/dem/probes.hpp"

namespace silo::cli {

namespace {

constexpr double kPi = 3.141592653589793;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// "t_0.2", "t_1": group names of the instants.
std::string instant_label(double t) { return fmt::format("t_{:g}", t); }
// The same for scalar names: "t0p2", "t1".
std::string instant_key(double t) {
  std::string s = fmt::format("t{:g}", t);
  std::replace(s.begin(), s.end(), '.', 'p');
  return s;
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (x.empty()) return kNaN;
  if (at < x.front() || at > x.back()) return kNaN;
  const auto it = std::lower_bound(x.begin(), x.end(), at);
  const std::size_t k = static_cast<std::size_t>(it - x.begin());
  if (k == 0) return y[0];
  const double f = (at - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + f * (y[k] - y[k - 1]);
}

// Porosity of the fill below its mean surface (as in the filled-state report).
double porosity(const dem::Particles& p, const dem::SiloGeometry& g, const dem::SurfaceProfile& s) {
  double solid = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.y[i] > 0.0) solid += kPi * p.r[i] * p.r[i];
  double area = g.width * s.mean_height;
  if (g.hopper_height > 0) {  // outside the inclined walls below h (see run_dem.cpp)
    const double h = std::min(g.hopper_height, s.mean_height);
    area -= (g.width - g.outlet_width) * (h - h * h / (2.0 * g.hopper_height));
  }
  return area > 0 ? 1.0 - solid / area : 0.0;
}

struct InstantAccumulator {
  double t = 0.0;
  bool done = false;
  int samples = 0;
  std::vector<dem::WallForces> left, right, hl, hr;
  std::vector<double> vx, vz, count;
  dem::VelocityField last;
  dem::SurfaceProfile surface;  ///< top surface at the first sample of the window
};

}  // namespace

bool discharge_enabled(const Scene& scene) { return scene.boolean("dem.discharge.enabled"); }

bool run_dem_discharge(const Scene& scene, const dem::DemOptions& o, dem::Engine& eng, const FilledState& filled,
                       ResultWriter& out, std::ostream& log) {
  dem::DischargeOptions d;
  d.outlet_width = o.silo.outlet_width;
  d.removal_depth = scene.number("dem.discharge.removal_depth");
  d.max_time = scene.number("dem.discharge.max_time");
  d.sample_interval = scene.number("dem.discharge.sample_interval");
  d.stall_time = scene.number("dem.discharge.stall_time");
  if (!scene.boolean("dem.discharge.stop_on_jam")) d.stall_time = std::numeric_limits<double>::infinity();
  if (!(o.silo.outlet_width > 0.0))
    throw scene.error("geometry.outlet_width", "an outlet width > 0 m for a discharge (dem.discharge.enabled)");
  const double v_flow = scene.number("dem.discharge.flowing_speed");
  const double cell = scene.number("dem.discharge.cell");
  const double window = scene.number("dem.discharge.profile_window");
  const double rate_window = scene.number("dem.discharge.rate_window");
  std::vector<double> instants = scene.number_list("dem.discharge.instants");
  std::sort(instants.begin(), instants.end());
  for (double t : instants)
    if (!(t >= 0.0)) throw scene.error("dem.discharge.instants", "times >= 0 s");
  const double solid_fraction = 1.0 - filled.porosity;
  const dem::SiloGeometry& g = o.silo;
  const double wl = -0.5 * g.width, wr = 0.5 * g.width;
  const int nx = std::max(1, static_cast<int>(std::ceil(g.width / cell)));
  const int nz = std::max(1, static_cast<int>(std::ceil(1.1 * std::max(filled.surface_height, cell) / cell)));
  const double x0 = -0.5 * nx * cell;
  const bool hopper = g.hopper_height > 0;

  log << fmt::format(
      "dem: discharge: gate of {} m opens at t = 0; discs removed {} m below the outlet; up to {} s; flowing "
      "cells: mean speed > {} m/s on {} m cells; stall after {} s without a disc leaving\n",
      g.outlet_width, d.removal_depth, d.max_time, v_flow, cell, d.stall_time);

  std::vector<double> s_t, s_mass, s_area, s_count, s_por, s_repose, s_trans, s_flowing, s_wall_n;
  std::vector<double> s_flow_area, s_stag_area;
  std::vector<InstantAccumulator> acc(instants.size());
  for (std::size_t k = 0; k < instants.size(); ++k) acc[k].t = instants[k];

  auto observe = [&](const dem::Engine& e, const dem::DischargeSample& smp) {
    const dem::Particles& p = e.particles();
    const dem::SurfaceProfile sp = dem::surface_profile(p, g.width, o.surface_bin);
    const dem::VelocityField vf = dem::velocity_field(p, x0, 0.0, cell, nx, nz);
    const dem::FlowChannel ch = dem::flow_channel(vf, v_flow, wl, wr);
    const dem::WallForces fl = dem::wall_forces(e, dem::WallTag::kLeft);
    const dem::WallForces fr = dem::wall_forces(e, dem::WallTag::kRight);
    double wn = 0.0;
    for (double f : fl.normal) wn += 0.5 * f;
    for (double f : fr.normal) wn += 0.5 * f;
    s_t.push_back(smp.t);
    // Mass that has passed the outlet plane: removed, or falling between it and the removal
    // line (the removal line lags the outlet by the fall time through removal_depth).
    double below_m = 0.0, below_a = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.y[i] < 0.0) {
        below_m += p.m[i];
        below_a += kPi * p.r[i] * p.r[i];
      }
    s_mass.push_back(smp.removed_mass + below_m);
    s_area.push_back(smp.removed_solid_area + below_a);
    s_count.push_back(static_cast<double>(smp.in_silo));
    s_por.push_back(porosity(p, g, sp));
    s_repose.push_back(sp.repose_deg);
    s_trans.push_back(ch.transition_height);
    s_flowing.push_back(ch.flowing_fraction);
    s_flow_area.push_back(ch.flowing_area);
    s_stag_area.push_back(ch.stagnant_area);
    s_wall_n.push_back(wn);
    if (std::floor(smp.t) > std::floor(s_t.size() > 1 ? s_t[s_t.size() - 2] : -1.0))
      log << fmt::format("dem discharge: t = {:.2f} s, {} discs left, {} in the silo\n", smp.t, smp.removed, smp.in_silo);
    for (auto& a : acc) {
      if (a.done || smp.t < a.t - 1e-9) continue;
      if (smp.t >= a.t + window - 1e-9 && a.samples > 0) { a.done = true; continue; }
      a.left.push_back(fl);
      a.right.push_back(fr);
      if (hopper) {
        a.hl.push_back(dem::wall_forces(e, dem::WallTag::kHopperLeft));
        a.hr.push_back(dem::wall_forces(e, dem::WallTag::kHopperRight));
      }
      if (a.vx.empty()) a.vx.assign(vf.vx.size(), 0.0), a.vz.assign(vf.vx.size(), 0.0), a.count.assign(vf.vx.size(), 0.0);
      for (std::size_t k = 0; k < vf.vx.size(); ++k)
        if (vf.count[k] > 0) {
          a.vx[k] += vf.vx[k];
          a.vz[k] += vf.vz[k];
          a.count[k] += 1.0;
        }
      a.last = vf;
      if (a.samples == 0) a.surface = sp;
      ++a.samples;
    }
  };
  const dem::DischargeSummary sum = dem::discharge(eng, d, observe, &log);

  auto scalar = [&out](const std::string& name, double v, const std::string& unit, const std::string& help) {
    out.write_scalar(name, {v, unit, help});
  };
  // Flow-rate series: removed mass over the last rate_window (backward difference).
  std::vector<double> q_mass(s_t.size(), 0.0), q_area(s_t.size(), 0.0), q_bulk(s_t.size(), 0.0);
  for (std::size_t k = 0; k < s_t.size(); ++k) {
    std::size_t j = k;
    while (j > 0 && s_t[k] - s_t[j - 1] <= rate_window + 1e-9) --j;
    const double dt = s_t[k] - s_t[j];
    if (dt > 0) {
      q_mass[k] = (s_mass[k] - s_mass[j]) / dt;
      q_area[k] = (s_area[k] - s_area[j]) / dt;
      q_bulk[k] = solid_fraction > 0 ? q_area[k] / solid_fraction : 0.0;
    }
  }
  out.write_vector("/series/discharge/t", s_t, "s");
  out.write_vector("/series/discharge/passed_mass", s_mass, "kg/m");
  out.write_vector("/series/discharge/particles", s_count);
  out.write_vector("/series/discharge/flow_rate_mass", q_mass, "kg/s/m");
  out.write_vector("/series/discharge/flow_rate_solid_area", q_area, "m^2/s/m");
  out.write_vector("/series/discharge/flow_rate_bulk_area", q_bulk, "m^2/s/m");
  out.write_vector("/series/discharge/porosity", s_por);
  out.write_vector("/series/discharge/repose_deg", s_repose, "deg");
  out.write_vector("/series/discharge/transition_height", s_trans, "m");
  out.write_vector("/series/discharge/flowing_fraction", s_flowing);
  out.write_vector("/series/discharge/flowing_area", s_flow_area, "m^2/m");
  out.write_vector("/series/discharge/stagnant_area", s_stag_area, "m^2/m");
  out.write_vector("/series/discharge/wall_normal_force", s_wall_n, "N/m");
  out.set_attribute("/series/discharge", "rate_window_s", rate_window);
  out.set_attribute("/series/discharge", "flowing_speed_m_s", v_flow);

  // Steady flow rate (discharge.hpp).
  const double q_m = dem::steady_flow_rate(s_t, s_mass, s_mass), q_a = dem::steady_flow_rate(s_t, s_mass, s_area);
  scalar("discharge_initial_particles", static_cast<double>(sum.initial), "", "discs when the gate opened");
  scalar("discharge_removed_particles", static_cast<double>(sum.removed), "", "discs that left through the outlet");
  scalar("discharge_remaining_particles", static_cast<double>(sum.remaining), "", "discs in the silo at the end");
  scalar("discharge_count_balance", static_cast<double>(sum.initial - sum.removed - sum.remaining), "",
         "initial - removed - remaining discs (must be 0)");
  scalar("discharge_removed_mass", sum.removed_mass, "kg/m", "mass that left");
  scalar("discharge_end_time", sum.end_time, "s", "time after the gate opened when the run stopped");
  scalar("discharge_last_exit_time", sum.last_exit_time, "s", "when the last disc left");
  scalar("jammed", sum.jammed ? 1.0 : 0.0, "", "1 if the outlet jammed (an arch held the discs above it)");
  scalar("drained", sum.stalled && !sum.jammed ? 1.0 : 0.0, "", "1 if the flow stopped with nothing above the outlet");
  scalar("arch_particles", static_cast<double>(sum.arch_particles), "", "discs above the opening when jammed");
  if (sum.jammed) {
    scalar("jam_time", sum.last_exit_time, "s", "when the outlet jammed: the last disc left then, none after");
    const dem::Arch& arch = sum.arch;
    scalar("arch_size", static_cast<double>(arch.discs.size()), "",
           "discs in the arch: shortest chain of touching discs from wall to wall across the opening (0: none found)");
    if (!arch.discs.empty()) {
      scalar("arch_x_left", arch.x_left, "m", "centre of the arch's left end disc");
      scalar("arch_x_right", arch.x_right, "m", "centre of the arch's right end disc");
      scalar("arch_apex_height", arch.apex, "m", "highest disc centre of the arch above the outlet");
      const dem::Particles& p = eng.particles();
      std::vector<double> ax, ay, ad;
      for (std::size_t i : arch.discs) {
        ax.push_back(p.x[i]);
        ay.push_back(p.y[i]);
        ad.push_back(2.0 * p.r[i]);
      }
      out.write_vector("/fields/arch/x", ax, "m");
      out.write_vector("/fields/arch/y", ay, "m");
      out.write_vector("/fields/arch/d", ad, "m");
      out.set_attribute("/fields/arch", "time_s", sum.end_time);
    }
  }
  scalar("flow_rate_mass", q_m, "kg/s/m", "steady discharge rate through the outlet plane: slope of the mass that passed it, 10-60% of the final");
  scalar("flow_rate_solid_area", q_a, "m^2/s/m", "steady rate of solid (disc) area");
  scalar("flow_rate_bulk_area", solid_fraction > 0 ? q_a / solid_fraction : 0.0, "m^2/s/m",
         "steady rate of bulk area: solid area / (1 - filled porosity)");

  // Instants: profiles, fields, channel, scalars.
  for (auto& a : acc) {
    if (a.samples == 0) {
      log << fmt::format("dem: no sample at t = {} s (the discharge stopped at {:.3f} s)\n", a.t, sum.end_time);
      continue;
    }
    const std::string lab = instant_label(a.t), key = instant_key(a.t);
    const auto ml = dem::merge_snapshots(a.left), mr = dem::merge_snapshots(a.right);
    const auto cgl = dem::coarse_grained_profile(ml, o.kernel_width, o.profile_spacing, "dem_left_cg");
    const auto cgr = dem::coarse_grained_profile(mr, o.kernel_width, o.profile_spacing, "dem_right_cg");
    auto cgm = dem::mean_profile(cgl.z, cgl, cgr, "dem_mean_cg");
    std::vector<std::string> groups{"/profiles/" + lab};
    if (std::abs(a.t - 1.0) < 1e-9) groups.push_back("/profiles/discharge");
    // Change from the filled state at the filled profile's heights inside the fill.
    double sum_change = 0, sum_p0 = 0, sum_pt = 0;
    int nchange = 0;
    std::vector<double> change(cgm.size(), 0.0);
    for (std::size_t k = 0; k < cgm.size(); ++k) {
      const double p0 = interpolate(filled.mean_cg.z, filled.mean_cg.normal, cgm.z[k]);
      change[k] = std::isnan(p0) ? 0.0 : cgm.normal[k] - p0;
      if (!std::isnan(p0) && cgm.z[k] < filled.surface_height) {
        sum_change += change[k]; sum_p0 += p0; sum_pt += cgm.normal[k]; ++nchange;
      }
    }
    // Each wall's change from its filled profile (0 outside the filled profile's range).
    auto change_of = [](const WallPressureProfile& now, const WallPressureProfile& then) {
      std::vector<double> c(now.size(), 0.0);
      for (std::size_t k = 0; k < now.size(); ++k) {
        const double p0 = interpolate(then.z, then.normal, now.z[k]);
        c[k] = std::isnan(p0) ? 0.0 : now.normal[k] - p0;
      }
      return c;
    };
    // The benchmark's measure as well: a moving average over nma contacts in each snapshot of
    // the window, averaged on the coarse-grained heights (as for the filled state).
    std::vector<WallPressureProfile> mal_s, mar_s;
    for (std::size_t k = 0; k < a.left.size(); ++k) {
      mal_s.push_back(dem::moving_average_profile(a.left[k], o.moving_average_count, "l"));
      mar_s.push_back(dem::moving_average_profile(a.right[k], o.moving_average_count, "r"));
    }
    WallPressureProfile mal, mar, mam;
    if (cgl.size()) {
      mal = dem::average_profiles(cgl.z, mal_s, "dem_left_moving_average");
      mar = dem::average_profiles(cgl.z, mar_s, "dem_right_moving_average");
      mam = dem::mean_profile(cgl.z, mal, mar, "dem_mean_moving_average");
    }
    // Developed wall friction and asymmetry at the instant (as for the filled state).
    double nl = 0, nr = 0, sl = 0, sr = 0;
    for (double f : ml.normal) nl += f;
    for (double f : mr.normal) nr += f;
    for (double f : ml.shear) sl += f;
    for (double f : mr.shear) sr += f;
    const double nsn = static_cast<double>(std::max<std::size_t>(1, a.left.size()));
    scalar("wall_contacts_left_" + key, static_cast<double>(ml.s.size()) / nsn, "",
           fmt::format("contacts on the left wall at t = {} s (mean over the window's samples)", a.t));
    scalar("wall_contacts_right_" + key, static_cast<double>(mr.s.size()) / nsn, "",
           fmt::format("contacts on the right wall at t = {} s (mean over the window's samples)", a.t));
    scalar("wall_friction_global_" + key, (nl + nr) > 0 ? (sl + sr) / (nl + nr) : 0.0, "",
           fmt::format("developed wall friction at t = {} s: wall shear / normal force, both walls", a.t));
    scalar("asymmetry_" + key, (nl + nr) > 0 ? (nl - nr) / (0.5 * (nl + nr)) : 0.0, "",
           fmt::format("(left - right) / mean total normal wall force at t = {} s", a.t));
    for (const auto& gr : groups) {
      if (cgl.size()) {
        cgl.write(out, gr + "/dem_left_cg");
        out.write_vector(gr + "/dem_left_cg/normal_change", change_of(cgl, filled.left_cg), "Pa");
      }
      if (cgr.size()) {
        cgr.write(out, gr + "/dem_right_cg");
        out.write_vector(gr + "/dem_right_cg/normal_change", change_of(cgr, filled.right_cg), "Pa");
      }
      if (mal.size()) mal.write(out, gr + "/dem_left_moving_average");
      if (mar.size()) mar.write(out, gr + "/dem_right_moving_average");
      if (mam.size()) mam.write(out, gr + "/dem_mean_moving_average");
      out.write_vector(gr + "/surface/x", a.surface.x, "m");
      out.write_vector(gr + "/surface/z", a.surface.z, "m");
      if (cgm.size()) {
        cgm.write(out, gr + "/dem_mean_cg");
        out.write_vector(gr + "/dem_mean_cg/normal_change", change, "Pa");
        std::vector<double> ratio;  // developed wall friction, local
        for (std::size_t k = 0; k < cgm.size(); ++k)
          ratio.push_back(cgm.normal[k] > 0 ? cgm.shear[k] / cgm.normal[k] : 0.0);
        out.write_vector(gr + "/dem_mean_cg/friction_ratio", ratio);
        out.set_attribute(gr + "/dem_mean_cg", "time_s", a.t);
        out.set_attribute(gr + "/dem_mean_cg", "window_s", window);
      }
    }
    scalar("mean_pressure_change_" + key, nchange ? sum_change / nchange : 0.0, "Pa",
           fmt::format("mean over the fill height of p(t = {} s) - p(filled), mean of both walls", a.t));
    scalar("pressure_ratio_" + key, sum_p0 > 0 ? sum_pt / sum_p0 : 0.0, "",
           fmt::format("mean wall pressure at t = {} s / filled", a.t));
    if (hopper) {
      const auto hpl = dem::coarse_grained_profile(dem::merge_snapshots(a.hl), o.kernel_width, o.profile_spacing,
                                                   "dem_hopper_left_cg");
      const auto hpr = dem::coarse_grained_profile(dem::merge_snapshots(a.hr), o.kernel_width, o.profile_spacing,
                                                   "dem_hopper_right_cg");
      for (const auto& gr : groups) {
        if (hpl.size()) hpl.write(out, gr + "/dem_hopper_left_cg");
        if (hpr.size()) hpr.write(out, gr + "/dem_hopper_right_cg");
      }
      if (hpl.size() && hpr.size())
        scalar("hopper_transition_pressure_" + key, 0.5 * (hpl.normal.back() + hpr.normal.back()), "Pa",
               fmt::format("hopper wall normal pressure at the transition, t = {} s", a.t));
      if (cgm.size())
        scalar("vertical_wall_transition_pressure_" + key, cgm.normal.front(), "Pa",
               fmt::format("vertical wall normal pressure at the transition, t = {} s", a.t));
      double mh = 0;
      int nh = 0;
      for (const auto* h : {&hpl, &hpr})
        for (double v : h->normal) { mh += v; ++nh; }
      scalar("hopper_mean_pressure_" + key, nh ? mh / nh : 0.0, "Pa",
             fmt::format("mean normal pressure on the inclined walls, t = {} s", a.t));
    }
    // Velocity field averaged over the window, and its flow channel.
    dem::VelocityField vf = a.last;
    for (std::size_t k = 0; k < vf.vx.size(); ++k) {
      vf.vx[k] = a.count[k] > 0 ? a.vx[k] / a.count[k] : 0.0;
      vf.vz[k] = a.count[k] > 0 ? a.vz[k] / a.count[k] : 0.0;
      vf.speed[k] = std::hypot(vf.vx[k], vf.vz[k]);
      vf.count[k] = a.count[k];
    }
    const dem::FlowChannel ch = dem::flow_channel(vf, v_flow, wl, wr);
    const std::string fg = "/fields/velocity/" + lab;
    std::vector<double> xc, zc;
    for (int iz = 0; iz < vf.nz; ++iz)
      for (int ix = 0; ix < vf.nx; ++ix) { xc.push_back(vf.xc(ix)); zc.push_back(vf.zc(iz)); }
    out.write_matrix(fg + "/x", static_cast<std::size_t>(vf.nz), static_cast<std::size_t>(vf.nx), xc, "m");
    out.write_matrix(fg + "/z", static_cast<std::size_t>(vf.nz), static_cast<std::size_t>(vf.nx), zc, "m");
    out.write_matrix(fg + "/vx", static_cast<std::size_t>(vf.nz), static_cast<std::size_t>(vf.nx), vf.vx, "m/s");
    out.write_matrix(fg + "/vz", static_cast<std::size_t>(vf.nz), static_cast<std::size_t>(vf.nx), vf.vz, "m/s");
    out.write_matrix(fg + "/speed", static_cast<std::size_t>(vf.nz), static_cast<std::size_t>(vf.nx), vf.speed, "m/s");
    out.write_matrix(fg + "/samples", static_cast<std::size_t>(vf.nz), static_cast<std::size_t>(vf.nx), vf.count);
    // Zones: 1 flowing (mean speed above the criterion), 0 stagnant, -1 no discs.
    std::vector<double> zone(vf.vx.size());
    for (std::size_t k = 0; k < zone.size(); ++k) zone[k] = vf.count[k] <= 0 ? -1.0 : (vf.speed[k] > v_flow ? 1.0 : 0.0);
    out.write_matrix(fg + "/zone", static_cast<std::size_t>(vf.nz), static_cast<std::size_t>(vf.nx), zone);
    out.set_attribute(fg, "time_s", a.t);
    out.set_attribute(fg, "cell_m", cell);
    out.set_attribute(fg, "silo_width_m", g.width);
    out.set_attribute(fg, "silo_height_m", g.height);
    out.set_attribute(fg, "hopper_height_m", g.hopper_height);
    out.set_attribute(fg, "outlet_width_m", g.outlet_width);
    const std::string cg = "/fields/flow_channel/" + lab;
    out.write_vector(cg + "/z", ch.z, "m");
    out.write_vector(cg + "/x_left", ch.x_left, "m");
    out.write_vector(cg + "/x_right", ch.x_right, "m");
    out.write_vector(cg + "/flowing", ch.flowing);
    out.set_attribute(cg, "flowing_speed_m_s", v_flow);
    out.set_attribute(cg, "transition_height_m", ch.transition_height);
    scalar("transition_height_" + key, ch.transition_height, "m",
           fmt::format("effective transition at t = {} s: lowest height where the flowing zone spans wall to wall "
                       "(NaN: none)", a.t));
    scalar("flowing_fraction_" + key, ch.flowing_fraction, "", "flowing cells / occupied cells");
    scalar("stagnant_fraction_" + key, ch.stagnant_fraction, "", "stagnant cells / occupied cells");
    scalar("flowing_area_" + key, ch.flowing_area, "m^2/m",
           fmt::format("area of the flowing zone at t = {} s (cells with mean speed > {} m/s)", a.t, v_flow));
    scalar("stagnant_area_" + key, ch.stagnant_area, "m^2/m",
           fmt::format("area of the stagnant zone at t = {} s (occupied cells not flowing)", a.t));
    // Rate, porosity and repose at the instant: the first sample at or after it.
    for (std::size_t k = 0; k < s_t.size(); ++k)
      if (s_t[k] >= a.t - 1e-9) {
        scalar("flow_rate_mass_" + key, q_mass[k], "kg/s/m", fmt::format("flow rate through the outlet plane over the {} s before t", rate_window));
        scalar("flow_rate_bulk_area_" + key, q_bulk[k], "m^2/s/m", "bulk area rate at t");
        scalar("porosity_" + key, s_por[k], "", "porosity of the fill below its mean surface at t");
        scalar("repose_angle_deg_" + key, s_repose[k], "deg", "angle of the top surface at t (crater < 0)");
        break;
      }
    log << fmt::format("dem: t = {} s: flow rate {:.4g} kg/s/m, effective transition {:.3g} m, mean wall pressure "
                       "change {:.4g} Pa ({:.3g} of filled), flowing fraction {:.2f}\n",
                       a.t, [&] { for (std::size_t k = 0; k < s_t.size(); ++k) if (s_t[k] >= a.t - 1e-9) return q_mass[k]; return 0.0; }(),
                       ch.transition_height, nchange ? sum_change / nchange : 0.0, sum_p0 > 0 ? sum_pt / sum_p0 : 0.0,
                       ch.flowing_fraction);
  }
  log << fmt::format("dem: steady flow rate {:.4g} kg/s/m = {:.4g} m^2/s/m of bulk (solid fraction {:.3f}); "
                     "{} removed + {} remaining = {} initial\n",
                     q_m, solid_fraction > 0 ? q_a / solid_fraction : 0.0, solid_fraction, sum.removed, sum.remaining,
                     sum.initial);
  return sum.jammed;
}

}  // namespace silo::cli
