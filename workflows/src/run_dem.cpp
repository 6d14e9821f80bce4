// `silo run` for scenes of kind "dem": fill (or load a packing), settle, probe, write the result.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <ostream>
#include <sstream>

#include "run_dem_discharge.hpp"
#include "runners.hpp"
#include "silo/core/error.hpp"
#include "silo/core/janssen_fit.hpp"
#include "silo/core/provenance.hpp"
#include "silo/core/result_store.hpp"
#include "silo/dem/dem_options.hpp"
#include "silo/dem/engine.hpp"
#include "silo/dem/filled_state.hpp"
#include "silo/dem/filling.hpp"
#include "silo/dem/probes.hpp"
#include "silo/dem/checkpoint.hpp"
#include "silo/dem/size_distribution.hpp"
#include "silo/dem/xdmf.hpp"

namespace silo::cli {

namespace {

struct PackedDisc {
  double x, y, d;
};

// CSV with columns x, y, d (m); '#' lines are comments, a header line is skipped.
std::vector<PackedDisc> read_packing(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("dem.fill.packing_file: cannot read '{}'", file.string()));
  std::vector<PackedDisc> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ls(line);
    PackedDisc p{};
    if (!(ls >> p.x >> p.y >> p.d)) {
      if (out.empty()) continue;  // header
      throw InputError(fmt::format("{}:{}: expected x, y, d", file.string(), n));
    }
    if (!(p.d > 0) || !std::isfinite(p.x) || !std::isfinite(p.y))
      throw InputError(fmt::format("{}:{}: diameter must be > 0 and positions finite", file.string(), n));
    out.push_back(p);
  }
  if (out.empty()) throw InputError(fmt::format("{}: no particles", file.string()));
  return out;
}

struct Snapshot {
  double time = 0;
  std::vector<double> x, y, d, vx, vy, w;
};

Snapshot take_snapshot(const dem::Engine& eng) {
  const auto& p = eng.particles();
  Snapshot s;
  s.time = eng.time();
  s.x = p.x; s.y = p.y; s.vx = p.vx; s.vy = p.vy; s.w = p.w;
  s.d.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) s.d[i] = 2.0 * p.r[i];
  return s;
}

void write_profile(ResultWriter& out, const WallPressureProfile& p, const std::string& group) {
  if (p.size() == 0) return;
  p.write(out, group);
}

}  // namespace

int run_dem_scene(const Scene& scene, const RunContext& ctx) {
  std::ostream& log = *ctx.log;
  dem::DemOptions o = dem::dem_options(scene);
  std::vector<PackedDisc> packing;
  if (o.source == dem::FillSource::kPacking) packing = read_packing(o.packing_file);
  const std::uint64_t seed = ctx.seed.value_or(static_cast<std::uint64_t>(scene.integer("scene.seed")));
  if (o.source == dem::FillSource::kCheckpoint) {
    // One pattern serves every member of an ensemble that resumes the members of another.
    std::string f = o.checkpoint_file.string();
    for (auto at = f.find("{seed}"); at != std::string::npos; at = f.find("{seed}"))
      f.replace(at, 6, std::to_string(seed));
    o.checkpoint_file = f;
    if (!std::filesystem::exists(o.checkpoint_file))
      throw scene.error("dem.fill.checkpoint_file", "an existing checkpoint file (" + o.checkpoint_file.string() +
                                                        " does not exist)");
  }
  if (ctx.check_only) return 0;

  Provenance prov = Provenance::start();
  prov.seed = seed;
  prov.threads = std::max(1, ctx.threads);
  prov.command = ctx.command;
  o.engine.threads = prov.threads;
  if (!ctx.threads_forced) {
    // Without --threads: a thread per kMinParticlesPerThread particles (at most all cores),
    // chosen again at each list rebuild; a small scene is faster on one thread than paying
    // the synchronisation of two at every step.
    constexpr int kMinParticlesPerThread = 1000;
    o.engine.min_particles_per_thread = kMinParticlesPerThread;
    log << fmt::format("dem: threads chosen by particle count: one per {} particles, at most {} "
                       "(--threads N forces N)\n", kMinParticlesPerThread, prov.threads);
  }
  o.engine.failure_dump = ctx.output.string() + ".failed.csv";

  log << fmt::format(
      "dem: dt = {:.4g} s = {:.3g} of the critical step sqrt(m_min/k_max) = {:.4g} s; "
      "pp: C_n = {:.4g} N s/m/m <-> e = {:.3g}; pw: C_n = {:.4g} <-> e = {:.3g} (mean-size "
      "particles); pp contact duration {:.4g} s = {:.0f} steps\n",
      o.engine.dt, o.dt_fraction, o.dt_critical, o.pp_cn_mean, o.pp_restitution, o.pw_cn_mean,
      o.pw_restitution, o.pp_contact_duration, o.pp_contact_duration / o.engine.dt);
  if (prov.threads > 1) {
    const char* policy = std::getenv("OMP_WAIT_POLICY");
    log << fmt::format("dem: {} threads; OpenMP wait policy {}\n", prov.threads,
                       policy ? policy : "default (spin, then sleep)");
  }

  ResultWriter out(ctx.output);
  write_scene_group(out, scene);

  dem::Engine eng(o.engine, dem::build_silo_walls(o.silo));
  WallClock clock;
  const std::clock_t cpu_start = std::clock();  // CPU time of all threads: A/B on a busy machine
  dem::FillSummary fill;
  // Series and snapshots, recorded after each feed batch and settling check.
  std::vector<double> s_time, s_count, s_ke, s_overlap;
  std::vector<Snapshot> snaps;
  double next_snapshot = 0.0;
  auto observe = [&](const dem::Engine& e) {
    const double n = static_cast<double>(e.particles().size());
    s_time.push_back(e.time());
    s_count.push_back(n);
    s_ke.push_back(n > 0 ? e.kinetic_energy() / n : 0.0);
    s_overlap.push_back(e.last_overlap_fraction());
    if (o.snapshot_interval > 0 && e.time() >= next_snapshot) {
      snaps.push_back(take_snapshot(e));
      next_snapshot = e.time() + o.snapshot_interval;
    }
  };
  if (o.source == dem::FillSource::kFeed) {
    o.fill.diameters = dem::sample_diameters(o.sizes, static_cast<std::size_t>(o.count), prov.seed);
    o.fill.seed = prov.seed;
    o.fill.observer = observe;
    fill = dem::fill_and_settle(eng, o.fill, &log);
  } else if (o.source == dem::FillSource::kCheckpoint) {
    std::ifstream in(o.checkpoint_file, std::ios::binary);
    dem::load_checkpoint(eng, in);
    fill.inserted = static_cast<std::int64_t>(eng.particles().size());
    fill.settled = true;
    log << fmt::format("dem: resumed from {} at step {} (t = {} s)\n", o.checkpoint_file.string(), eng.step(), eng.time());
  } else {
    eng.reserve(packing.size());
    for (const auto& p : packing) eng.add_particle(p.x, p.y, p.d, o.density);
    fill.inserted = static_cast<std::int64_t>(packing.size());
  }
  if (o.extra_steps > 0) eng.run(o.extra_steps);
  // A checkpoint of the state the probes start from: resuming it with more steps equals having
  // asked for them here (the averaging below does not change the saved state).
  const std::filesystem::path ckpt_path = ctx.output.string() + ".checkpoint";
  const std::filesystem::path ckpt_tmp = ctx.output.string() + ".checkpoint.tmp";
  if (o.write_checkpoint) {
    std::ofstream ck(ckpt_tmp, std::ios::binary);
    dem::save_checkpoint(eng, ck);
    if (!ck) throw RunError("cannot write " + ckpt_tmp.string());
  }
  // Snapshots for the time-averaged probes (the last one is the final state).
  std::vector<dem::WallForces> snap_left, snap_right, snap_hl, snap_hr;
  std::vector<dem::EquilibriumCheck> checks;
  // Window: a few periods of the fill column's slowest vertical mode, estimated as a bar of
  // height H0 and wave speed sqrt(K_n / rho) (K_n per metre of rod acts as a modulus):
  // T = 4 H0 sqrt(rho / K_n).
  const double h0 = dem::surface_profile(eng.particles(), o.silo.width, o.surface_bin).mean_height;
  const double t_column = 4.0 * h0 * std::sqrt(o.density / o.engine.pp.kn);
  // With very stiff contacts that period is far shorter than the rattle of a particle under
  // gravity, sqrt(d/g); a window shorter than that catches a few particles in flight and the
  // check misses their weight (6% on 40 rods at K_n = 1e10). The window covers both.
  const double t_rattle = std::sqrt(o.sizes.mean_diameter / o.engine.gravity);
  const double window = o.average_periods * std::max(t_column, t_rattle);
  const std::int64_t every = std::max<std::int64_t>(
      1, static_cast<std::int64_t>(window / std::max(1, o.average_samples - 1) / o.engine.dt));
  log << fmt::format("dem: averaging probes over {} snapshots in {:.3g} s ({} column periods of {:.3g} s)\n",
                     o.average_samples, static_cast<double>(every * (o.average_samples - 1)) * o.engine.dt,
                     o.average_periods, t_column);
  for (int k = 0; k < o.average_samples; ++k) {
    if (k > 0) eng.run(every);
    checks.push_back(dem::vertical_equilibrium(eng));
    snap_left.push_back(dem::wall_forces(eng, dem::WallTag::kLeft));
    snap_right.push_back(dem::wall_forces(eng, dem::WallTag::kRight));
    if (o.silo.hopper_height > 0) {
      snap_hl.push_back(dem::wall_forces(eng, dem::WallTag::kHopperLeft));
      snap_hr.push_back(dem::wall_forces(eng, dem::WallTag::kHopperRight));
    }
  }
  const double sim_wall = clock.seconds();
  const double sim_cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  const double ns_pps = eng.particle_steps() > 0 ? sim_wall * 1e9 / static_cast<double>(eng.particle_steps()) : 0.0;
  log << fmt::format("dem: {} steps, {} particle-steps in {:.2f} s: {:.1f} ns per particle-step on {} thread(s){}; "
                     "{} list rebuilds; largest overlap {:.3g} d\n",
                     eng.step(), eng.particle_steps(), sim_wall, ns_pps, eng.threads_for(eng.particles().size()),
                     ctx.threads_forced ? "" : " (chosen by particle count, at the end)", eng.rebuilds(),
                     eng.largest_overlap_fraction());
  if (eng.warning_steps() > 0)
    log << fmt::format("dem: WARNING overlap above dem.safety.overlap_warn = {} d in {} steps (first at step {})\n",
                       o.engine.overlap_warn, eng.warning_steps(), eng.first_warning_step());

  auto scalar = [&out](const std::string& name, double v, const std::string& unit, const std::string& help) {
    out.write_scalar(name, {v, unit, help});
  };
  scalar("particles", static_cast<double>(eng.particles().size()), "", "discs in the silo");
  scalar("steps", static_cast<double>(eng.step()), "", "time steps run");
  scalar("particle_steps", static_cast<double>(eng.particle_steps()), "", "sum over steps of the particle count");
  scalar("simulation_time_s", sim_wall, "s", "wall time of the time loop (filling, settling, steps)");
  scalar("ns_per_particle_step", ns_pps, "ns", "wall time of the time loop per particle-step");
  scalar("simulation_cpu_s", sim_cpu, "s", "CPU time of all threads in the time loop (filling, settling, steps)");
  scalar("rebuilds", static_cast<double>(eng.rebuilds()), "", "Verlet-list rebuilds");
  scalar("dt", o.engine.dt, "s", "time step");
  scalar("dt_critical", o.dt_critical, "s", "sqrt(m_min/k_max)");
  scalar("dt_fraction", o.dt_fraction, "", "dt / dt_critical");
  scalar("pp_restitution", o.pp_restitution, "", "particle-particle restitution (input or implied, mean-size pair)");
  scalar("pw_restitution", o.pw_restitution, "", "particle-wall restitution (input or implied, mean-size particle)");
  scalar("pp_cn", o.pp_cn_mean, "N s/m/m", "particle-particle normal damping (input or implied, mean-size pair)");
  scalar("pw_cn", o.pw_cn_mean, "N s/m/m", "particle-wall normal damping (input or implied, mean-size particle)");
  scalar("pp_contact_duration", o.pp_contact_duration, "s", "linear contact duration, mean-size pair");
  scalar("largest_overlap_fraction", eng.largest_overlap_fraction(), "", "largest overlap / diameter over the run");
  scalar("overlap_warning_steps", static_cast<double>(eng.warning_steps()), "", "steps with an overlap above overlap_warn");
  scalar("settled", fill.settled ? 1.0 : 0.0, "", "1 if the settling criterion was met");
  scalar("fill_time", fill.fill_time, "s", "simulated time when the last particle entered");
  scalar("settle_time", fill.settle_time, "s", "simulated time when settled (or stopped)");
  scalar("ke_per_particle", eng.kinetic_energy() / std::max<double>(1.0, static_cast<double>(eng.particles().size())),
         "J/m", "kinetic energy per particle at the end");
  scalar("ke_threshold", fill.ke_threshold, "J/m", "settling threshold ke_fraction m_mean g d_mean");
  scalar("feed_rate", fill.achieved_feed_rate, "kg/s/m", "achieved mean feed rate");
  out.set_attribute("/scalars", "state_hash", fmt::format("{:016x}", eng.state_hash()));

  // Filled-state report.
  const auto& p = eng.particles();
  const double w = o.silo.width;
  const dem::FillExtent extent = dem::fill_extent(p, o.silo, o.surface_bin, o.engine.gravity);
  const dem::SurfaceProfile& surf = extent.surface;
  const double gamma = extent.bulk_unit_weight;
  scalar("surface_height_mean", surf.mean_height, "m", "H0: mean height of the top surface");
  scalar("repose_angle_deg", surf.repose_deg, "deg", "mean slope of the two sides of the top surface (convex > 0)");
  scalar("bulk_unit_weight", gamma, "N/m^3", "weight of the fill / area below the mean surface");
  scalar("porosity", extent.porosity, "", "1 - disc area / fill area");
  out.write_vector("/profiles/filled/surface/x", surf.x, "m");
  out.write_vector("/profiles/filled/surface/z", surf.z, "m");

  const dem::EquilibriumCheck eq = dem::average(checks);
  out.set_attribute("/scalars", "average_samples", static_cast<std::int64_t>(o.average_samples));
  out.set_attribute("/scalars", "average_interval_s", static_cast<double>(every) * o.engine.dt);
  scalar("weight", eq.weight, "N/m", "weight of the fill");
  scalar("base_force", eq.base_force, "N/m", "vertical force on the base (and closed gate)");
  scalar("wall_vertical_force", eq.wall_force, "N/m", "vertical force on the walls (friction; hopper walls also normal)");
  scalar("equilibrium_error", eq.error, "", "|weight - base force - wall force| / weight");
  scalar("base_to_wall_force_ratio", eq.base_to_wall, "", "base force / wall vertical force");
  scalar("equilibrium_net_force", eq.net_force, "N/m", "time-averaged sum of net particle forces (inertia left in the check)");
  log << fmt::format("dem: vertical equilibrium: weight {:.4g} N/m, base {:.4g}, walls {:.4g}: error {:.2e}\n",
                     eq.weight, eq.base_force, eq.wall_force, eq.error);

  FilledState filled_state;  // for the discharge
  filled_state.porosity = extent.porosity;
  filled_state.surface_height = surf.mean_height;
  if (o.wall_pressure) {
    const dem::WallForces left = dem::merge_snapshots(snap_left);
    const dem::WallForces right = dem::merge_snapshots(snap_right);
    double nl = 0, nr = 0, sl = 0, sr = 0;
    for (double f : left.normal) nl += f;
    for (double f : right.normal) nr += f;
    for (double f : left.shear) sl += f;
    for (double f : right.shear) sr += f;
    const double ns = static_cast<double>(std::max<std::size_t>(1, snap_left.size()));
    scalar("wall_contacts_left", static_cast<double>(left.s.size()) / ns, "", "contacts on the left wall (mean over the snapshots)");
    scalar("wall_contacts_right", static_cast<double>(right.s.size()) / ns, "", "contacts on the right wall (mean over the snapshots)");
    scalar("moving_average_count", static_cast<double>(o.moving_average_count), "",
           "contacts per moving-average window (no moving-average profile for a wall with fewer)");
    scalar("wall_normal_force_left", nl, "N/m", "total normal force on the left wall");
    scalar("wall_normal_force_right", nr, "N/m", "total normal force on the right wall");
    scalar("asymmetry", (nl + nr) > 0 ? (nl - nr) / (0.5 * (nl + nr)) : 0.0, "",
           "(left - right) / mean of the total normal wall forces");
    scalar("wall_friction_left", nl > 0 ? sl / nl : 0.0, "", "developed wall friction, left: shear / normal force");
    scalar("wall_friction_right", nr > 0 ? sr / nr : 0.0, "", "developed wall friction, right");
    scalar("wall_friction_global", dem::developed_wall_friction({&left, &right}), "", "developed wall friction, both walls");

    const int nma = o.moving_average_count;
    const auto cgl = dem::coarse_grained_profile(left, o.kernel_width, o.profile_spacing, "dem_left_cg");
    const auto cgr = dem::coarse_grained_profile(right, o.kernel_width, o.profile_spacing, "dem_right_cg");
    auto cgm = dem::mean_profile(cgl.z, cgl, cgr, "dem_mean_cg");
    // Lateral pressure ratio K = p_h / sigma_v with sigma_v from the slice equilibrium.
    cgm.vertical = dem::slice_vertical_stress(p, o.engine.gravity, w, {&left, &right}, cgm.z);
    {
      std::vector<double> kz;
      for (std::size_t k = 0; k < cgm.size(); ++k)
        kz.push_back(cgm.vertical[k] > 0 ? cgm.normal[k] / cgm.vertical[k] : 0.0);
      out.write_vector("/profiles/filled/dem_mean_cg/lateral_ratio", kz);
      scalar("lateral_pressure_ratio", dem::slice_lateral_ratio(cgm, o.silo.hopper_height, surf.mean_height), "",
             "sum p_h / sum sigma_v (slice equilibrium) between 20% and 80% of the fill height");
    }
    // Moving average over nma contacts in each snapshot, then averaged over the snapshots on
    // the coarse-grained heights.
    std::vector<WallPressureProfile> mal_s, mar_s;
    for (std::size_t k = 0; k < snap_left.size(); ++k) {
      mal_s.push_back(dem::moving_average_profile(snap_left[k], nma, "l"));
      mar_s.push_back(dem::moving_average_profile(snap_right[k], nma, "r"));
    }
    const auto mal = dem::average_profiles(cgl.z, mal_s, "dem_left_moving_average");
    const auto mar = dem::average_profiles(cgl.z, mar_s, "dem_right_moving_average");
    const auto ma_mean = dem::mean_profile(cgl.z, mal, mar, "dem_mean_moving_average");
    write_profile(out, mal, "/profiles/filled/dem_left_moving_average");
    write_profile(out, mar, "/profiles/filled/dem_right_moving_average");
    write_profile(out, ma_mean, "/profiles/filled/dem_mean_moving_average");
    write_profile(out, cgl, "/profiles/filled/dem_left_cg");
    write_profile(out, cgr, "/profiles/filled/dem_right_cg");
    write_profile(out, cgm, "/profiles/filled/dem_mean_cg");
    filled_state.mean_cg = cgm;
    filled_state.left_cg = cgl;
    filled_state.right_cg = cgr;
    for (const char* g : {"/profiles/filled/dem_left_cg", "/profiles/filled/dem_right_cg", "/profiles/filled/dem_mean_cg"})
      if (cgm.size()) out.set_attribute(g, "kernel_width_m", o.kernel_width);
    if (cgm.size()) {
      out.set_attribute("/profiles/filled/dem_mean_cg", "kernel", std::string("gaussian, cut at 3 sigma"));
      std::vector<double> ratio;
      for (std::size_t k = 0; k < cgm.size(); ++k)
        ratio.push_back(cgm.normal[k] > 0 ? cgm.shear[k] / cgm.normal[k] : 0.0);
      out.write_vector("/profiles/filled/dem_mean_cg/friction_ratio", ratio);
    }
    if (o.silo.hopper_height > 0) {
      const auto hl = dem::merge_snapshots(snap_hl);
      const auto hr = dem::merge_snapshots(snap_hr);
      const auto hpl = dem::coarse_grained_profile(hl, o.kernel_width, o.profile_spacing, "dem_hopper_left_cg");
      const auto hpr = dem::coarse_grained_profile(hr, o.kernel_width, o.profile_spacing, "dem_hopper_right_cg");
      write_profile(out, hpl, "/profiles/filled/dem_hopper_left_cg");
      write_profile(out, hpr, "/profiles/filled/dem_hopper_right_cg");
      // At the transition: the hopper walls' pressure at their top, the vertical walls' at their foot.
      if (hpl.size() && hpr.size())
        scalar("hopper_transition_pressure", 0.5 * (hpl.normal.back() + hpr.normal.back()), "Pa",
               "normal pressure on the hopper walls at the transition (coarse-grained, mean of both)");
      if (cgm.size())
        scalar("vertical_wall_transition_pressure", cgm.normal.front(), "Pa",
               "normal pressure on the vertical walls at the transition (coarse-grained, mean)");
      double mh = 0;
      int nh = 0;
      for (const auto* hp : {&hpl, &hpr})
        for (double v : hp->normal) { mh += v; ++nh; }
      scalar("hopper_mean_pressure", nh ? mh / nh : 0.0, "Pa",
             "mean normal pressure on the inclined hopper walls (coarse-grained, both walls)");
    }

    if (o.janssen_fit && cgm.size() >= 3 && gamma > 0) {
      JanssenFitOptions jo;
      jo.unit_weight = gamma;
      jo.hydraulic_radius = 0.5 * w;
      jo.h0 = surf.mean_height;
      std::vector<double> z, pn;
      for (std::size_t k = 0; k < cgm.size(); ++k)
        if (cgm.z[k] < surf.mean_height) { z.push_back(cgm.z[k]); pn.push_back(cgm.normal[k]); }
      try {
        const JanssenFitResult f = fit_janssen(z, pn, jo);
        scalar("janssen_k", f.k, "", "Janssen k fitted to the mean coarse-grained profile");
        scalar("janssen_mu", f.mu, "", "Janssen mu fitted to the mean coarse-grained profile");
        scalar("janssen_k_se", f.k_se, "", "standard error of janssen_k");
        scalar("janssen_mu_se", f.mu_se, "", "standard error of janssen_mu");
        scalar("janssen_rms", f.rms_pa, "Pa", "rms residual of the Janssen fit");
        WallPressureProfile jf;
        jf.label = "dem_janssen_fit";
        for (double zz : z) {
          jf.z.push_back(zz);
          jf.normal.push_back(janssen_fit_curve(f, jo, zz));
        }
        write_profile(out, jf, "/profiles/filled/dem_janssen_fit");
        log << fmt::format("dem: Janssen fit of the mean profile: k = {:.3f} +- {:.3f}, mu = {:.3f} +- {:.3f}{}\n",
                           f.k, f.k_se, f.mu, f.mu_se, f.ok ? "" : " (" + f.message + ")");
      } catch (const InputError& e) {
        log << "dem: no Janssen fit: " << e.what() << "\n";
      }
    }
  }

  const bool jammed = discharge_enabled(scene) && run_dem_discharge(scene, o, eng, filled_state, out, log);

  // Series of the filling and particle snapshots (the final state always), with an XDMF file.
  if (!s_time.empty()) {
    out.write_vector("/series/fill/time", s_time, "s");
    out.write_vector("/series/fill/particles", s_count);
    out.write_vector("/series/fill/ke_per_particle", s_ke, "J/m");
    out.write_vector("/series/fill/largest_overlap_fraction", s_overlap);
  }
  snaps.push_back(take_snapshot(eng));
  std::vector<dem::XdmfSnapshot> xs;
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    const Snapshot& sn = snaps[k];
    const std::string g = k + 1 == snaps.size() ? std::string("/fields/particles") : fmt::format("/fields/snapshots/{:04d}", k);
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

  prov.wall_time_s = clock.seconds();
  prov.write(out);
  scalar("wall_time_s", prov.wall_time_s, "s", "wall time of the run");
  out.commit();
  log << "wrote " << ctx.output.string() << "\n";
  std::filesystem::path xmf = ctx.output;
  xmf.replace_extension(".xmf");
  dem::write_xdmf(xmf, ctx.output.filename().string(), xs);
  log << "wrote " << xmf.string() << " (particles for ParaView)\n";
  if (o.write_checkpoint) {
    std::filesystem::rename(ckpt_tmp, ckpt_path);
    log << "wrote " << ckpt_path.string() << "\n";
  }
  if (discharge_enabled(scene) && !ctx.no_plot) plot_discharge(ctx.output, log);
  // A jam is a physical outcome of a valid scene (an ensemble or a Beverloo study needs it as a
  // result): the run ends normally, exit 0, and its last line says so; `jammed` = 1 in the result.
  if (jammed)
    log << "silo: run finished: the outlet JAMMED (see the arch above; scalars jammed, jam_time, arch_size); "
        << ctx.output.string() << " holds the discharge up to the jam\n";
  if (o.source == dem::FillSource::kFeed && !fill.settled) {
    // The result is complete and says settled = 0, but its pressures are not those of a
    // settled fill: a run that looks fine and is not must not exit 0.
    throw RunError(fmt::format(
        "the fill did not settle by dem.settle.max_time = {} s (kinetic energy per particle {:.3g} J/m, threshold "
        "{:.3g}); {} was written with settled = 0 but is not a settled state: raise dem.settle.max_time, or lower "
        "the restitution (no damping, e = 1, never settles)",
        o.fill.max_time, eng.kinetic_energy() / std::max<double>(1.0, static_cast<double>(eng.particles().size())),
        fill.ke_threshold, ctx.output.string()));
  }
  return 0;
}

}  // namespace silo::cli
