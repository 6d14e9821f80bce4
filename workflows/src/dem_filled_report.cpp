#include "dem_filled_report.hpp"

#include <fmt/format.h>

#include <ostream>
#include <string>

#include "dem_result_groups.hpp"
#include "silo/dem/filled_state.hpp"

namespace silo::cli {

Snapshot snapshot_of(const dem::Particles& p, double time) {
  Snapshot s;
  s.time = time;
  s.x = p.x;
  s.y = p.y;
  s.vx = p.vx;
  s.vy = p.vy;
  s.w = p.w;
  s.d.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) s.d[i] = 2.0 * p.r[i];
  return s;
}

namespace {

void write_filled_extent(ResultWriter& out, const dem::FillExtent& extent) {
  const dem::SurfaceProfile& surf = extent.surface;
  scalar(out, "surface_height_mean", surf.mean_height, "m", "H0: mean height of the top surface");
  scalar(out, "repose_angle_deg", surf.repose_deg, "deg",
         "mean slope of the two sides of the top surface (convex > 0)");
  scalar(out, "bulk_unit_weight", extent.bulk_unit_weight, "N/m^3", "weight of the fill / area below the mean surface");
  scalar(out, "porosity", extent.porosity, "", "1 - disc area / fill area");
  out.write_vector("/profiles/filled/surface/x", surf.x, "m");
  out.write_vector("/profiles/filled/surface/z", surf.z, "m");
}

void write_equilibrium(ResultWriter& out, const FilledSamples& s, double dt, std::ostream& log) {
  const dem::EquilibriumCheck eq = dem::average(s.checks);
  out.set_attribute("/scalars", "average_samples", static_cast<std::int64_t>(s.averaging.samples));
  out.set_attribute("/scalars", "average_interval_s", s.averaging.interval_s(dt));
  scalar(out, "weight", eq.weight, "N/m", "weight of the fill");
  scalar(out, "base_force", eq.base_force, "N/m", "vertical force on the base (and closed gate)");
  scalar(out, "wall_vertical_force", eq.wall_force, "N/m",
         "vertical force on the walls (friction; hopper walls also normal)");
  scalar(out, "equilibrium_error", eq.error, "", "|weight - base force - wall force| / weight");
  scalar(out, "base_to_wall_force_ratio", eq.base_to_wall, "", "base force / wall vertical force");
  scalar(out, "equilibrium_net_force", eq.net_force, "N/m",
         "time-averaged sum of net particle forces (inertia left in the check)");
  log << fmt::format("dem: vertical equilibrium: weight {:.4g} N/m, base {:.4g}, walls {:.4g}: error {:.2e}\n",
                     eq.weight, eq.base_force, eq.wall_force, eq.error);
}

void write_filled_wall_scalars(ResultWriter& out, const dem::FilledWallPressure& f, int moving_average_count) {
  const dem::VerticalWallPressure& w = f.walls;
  scalar(out, "wall_contacts_left", w.contacts_left, "", "contacts on the left wall (mean over the snapshots)");
  scalar(out, "wall_contacts_right", w.contacts_right, "", "contacts on the right wall (mean over the snapshots)");
  scalar(out, "moving_average_count", static_cast<double>(moving_average_count), "",
         "contacts per moving-average window (no moving-average profile for a wall with fewer)");
  scalar(out, "wall_normal_force_left", w.left_total.normal, "N/m", "total normal force on the left wall");
  scalar(out, "wall_normal_force_right", w.right_total.normal, "N/m", "total normal force on the right wall");
  scalar(out, "asymmetry", w.asymmetry, "", "(left - right) / mean of the total normal wall forces");
  scalar(out, "wall_friction_left", f.friction_left, "", "developed wall friction, left: shear / normal force");
  scalar(out, "wall_friction_right", f.friction_right, "", "developed wall friction, right");
  scalar(out, "wall_friction_global", w.friction_global, "", "developed wall friction, both walls");
}

void write_filled_hopper(ResultWriter& out, const dem::HopperWallPressure& h) {
  write_hopper_profiles(out, h, "/profiles/filled");
  if (h.transition)
    scalar(out, "hopper_transition_pressure", *h.transition, "Pa",
           "normal pressure on the hopper walls at the transition (coarse-grained, mean of both)");
  if (h.vertical_wall_transition)
    scalar(out, "vertical_wall_transition_pressure", *h.vertical_wall_transition, "Pa",
           "normal pressure on the vertical walls at the transition (coarse-grained, mean)");
  scalar(out, "hopper_mean_pressure", h.mean, "Pa",
         "mean normal pressure on the inclined hopper walls (coarse-grained, both walls)");
}

void write_filled_walls(ResultWriter& out, const dem::FilledWallPressure& f, const dem::DemOptions& o) {
  write_filled_wall_scalars(out, f, o.moving_average_count);
  const dem::VerticalWallPressure& w = f.walls;
  out.write_vector("/profiles/filled/dem_mean_cg/lateral_ratio", f.lateral_ratio);
  scalar(out, "lateral_pressure_ratio", f.lateral_pressure_ratio, "",
         "sum p_h / sum sigma_v (slice equilibrium) between 20% and 80% of the fill height");
  write_wall_profiles(out, w, "/profiles/filled");
  if (w.mean_cg.size()) {
    for (const char* g :
         {"/profiles/filled/dem_left_cg", "/profiles/filled/dem_right_cg", "/profiles/filled/dem_mean_cg"})
      out.set_attribute(g, "kernel_width_m", o.kernel_width);
    out.set_attribute("/profiles/filled/dem_mean_cg", "kernel", std::string("gaussian, cut at 3 sigma"));
    out.write_vector("/profiles/filled/dem_mean_cg/friction_ratio", f.friction_ratio);
  }
  if (f.hopper) write_filled_hopper(out, *f.hopper);
}

void write_janssen_fit(ResultWriter& out, const dem::FilledJanssenFit& j, std::ostream& log) {
  if (!j.failure.empty()) {
    log << "dem: no Janssen fit: " << j.failure << "\n";
    return;
  }
  const JanssenFitResult& f = j.fit;
  scalar(out, "janssen_k", f.k, "", "Janssen k fitted to the mean coarse-grained profile");
  scalar(out, "janssen_mu", f.mu, "", "Janssen mu fitted to the mean coarse-grained profile");
  scalar(out, "janssen_k_se", f.k_se, "", "standard error of janssen_k");
  scalar(out, "janssen_mu_se", f.mu_se, "", "standard error of janssen_mu");
  scalar(out, "janssen_rms", f.rms_pa, "Pa", "rms residual of the Janssen fit");
  write_profile(out, j.curve, "/profiles/filled/dem_janssen_fit");
  log << fmt::format("dem: Janssen fit of the mean profile: k = {:.3f} +- {:.3f}, mu = {:.3f} +- {:.3f}{}\n", f.k,
                     f.k_se, f.mu, f.mu_se, f.ok ? "" : " (" + f.message + ")");
}

}  // namespace

dem::FilledReference report_filled_state(ResultWriter& out, const dem::Particles& particles, const dem::DemOptions& o,
                                         const FilledSamples& samples, std::ostream& log) {
  const dem::FillExtent extent = dem::fill_extent(particles, o.silo, o.surface_bin, o.engine.gravity);
  write_filled_extent(out, extent);
  write_equilibrium(out, samples, o.engine.dt, log);
  dem::FilledReference filled;
  filled.porosity = extent.porosity;
  filled.surface_height = extent.surface.mean_height;
  if (!o.wall_pressure) return filled;
  const dem::FilledWallPressure walls = dem::filled_wall_pressure(samples.walls, particles, o, extent);
  write_filled_walls(out, walls, o);
  if (o.janssen_fit)
    if (const auto j = dem::fit_janssen_to_fill(walls.walls.mean_cg, extent, o.silo.width))
      write_janssen_fit(out, *j, log);
  filled.mean_cg = walls.walls.mean_cg;
  filled.left_cg = walls.walls.left_cg;
  filled.right_cg = walls.walls.right_cg;
  return filled;
}

std::vector<dem::XdmfSnapshot> write_particle_fields(ResultWriter& out, const std::vector<Snapshot>& snaps) {
  std::vector<dem::XdmfSnapshot> xs;
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    const Snapshot& sn = snaps[k];
    const std::string g =
        k + 1 == snaps.size() ? std::string("/fields/particles") : fmt::format("/fields/snapshots/{:04d}", k);
    out.write_vector(g + "/x", sn.x, "m");
    out.write_vector(g + "/y", sn.y, "m");
    out.write_vector(g + "/z", std::vector<double>(sn.x.size(), 0.0), "m");
    out.write_vector(g + "/d", sn.d, "m");
    out.write_vector(g + "/vx", sn.vx, "m/s");
    out.write_vector(g + "/vy", sn.vy, "m/s");
    out.write_vector(g + "/w", sn.w, "rad/s");
    out.set_attribute(g, "time_s", sn.time);
    xs.push_back({g, sn.time, sn.x.size()});
  }
  return xs;
}

void write_contact_law_scalars(ResultWriter& out, const dem::DemOptions& o) {
  scalar(out, "dt", o.engine.dt, "s", "time step");
  scalar(out, "dt_critical", o.dt_critical, "s", "sqrt(m_min/k_max)");
  scalar(out, "dt_fraction", o.dt_fraction, "", "dt / dt_critical");
  scalar(out, "pp_restitution", o.pp_restitution, "",
         "particle-particle restitution (input or implied, mean-size pair)");
  scalar(out, "pw_restitution", o.pw_restitution, "",
         "particle-wall restitution (input or implied, mean-size particle)");
  scalar(out, "pp_cn", o.pp_cn_mean, "N s/m/m", "particle-particle normal damping (input or implied, mean-size pair)");
  scalar(out, "pw_cn", o.pw_cn_mean, "N s/m/m", "particle-wall normal damping (input or implied, mean-size particle)");
}

void write_fill_end_scalars(ResultWriter& out, const dem::FillSummary& fill) {
  scalar(out, "settled", fill.settled ? 1.0 : 0.0, "", "1 if the settling criterion was met");
  scalar(out, "fill_time", fill.fill_time, "s", "simulated time when the last particle entered");
  scalar(out, "settle_time", fill.settle_time, "s", "simulated time when settled (or stopped)");
  scalar(out, "ke_threshold", fill.ke_threshold, "J/m", "settling threshold ke_fraction m_mean g d_mean");
  scalar(out, "feed_rate", fill.achieved_feed_rate, "kg/s/m", "achieved mean feed rate");
}

}  // namespace silo::cli
