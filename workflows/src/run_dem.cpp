// `silo run` for scenes of kind "dem": fill (or load a packing), settle, probe, write the result.
// The physics (the probes' window, the wall-pressure reductions, the Janssen fit, the discharge's
// records) is in dem/; this file reads the options, drives the engine and writes each group.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <optional>
#include <ostream>
#include <sstream>

#include "dem_filled_report.hpp"
#include "dem_result_groups.hpp"
#include "run_dem_discharge.hpp"
#include "runners.hpp"
#include "silo/core/error.hpp"
#include "silo/core/provenance.hpp"
#include "silo/core/result_store.hpp"
#include "silo/dem/checkpoint.hpp"
#include "silo/dem/dem_options.hpp"
#include "silo/dem/discharge_record.hpp"
#include "silo/dem/discharge_run_options.hpp"
#include "silo/dem/engine.hpp"
#include "silo/dem/filled_state.hpp"
#include "silo/dem/filled_walls.hpp"
#include "silo/dem/filling.hpp"
#include "silo/dem/probes.hpp"
#include "silo/dem/size_distribution.hpp"
#include "silo/dem/wall_profiles.hpp"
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

Snapshot take_snapshot(const dem::Engine& eng) { return snapshot_of(eng.particles(), eng.time()); }

double ke_per_particle(const dem::Engine& eng) {
  return eng.kinetic_energy() / std::max<double>(1.0, static_cast<double>(eng.particles().size()));
}

// What a DEM run is asked to do, read and checked before anything runs.
struct DemRun {
  dem::DemOptions o;
  dem::DischargeRunOptions discharge;
  std::uint64_t seed = 0;
  std::vector<PackedDisc> packing;  ///< source = "packing"
};

// One pattern serves every member of an ensemble that resumes the members of another.
std::filesystem::path checkpoint_for_seed(const Scene& scene, const std::filesystem::path& pattern,
                                          std::uint64_t seed) {
  std::string f = pattern.string();
  for (auto at = f.find("{seed}"); at != std::string::npos; at = f.find("{seed}"))
    f.replace(at, 6, std::to_string(seed));
  if (!std::filesystem::exists(f))
    throw scene.error("dem.fill.checkpoint_file", "an existing checkpoint file (" + f + " does not exist)");
  return f;
}

DemRun read_run(const Scene& scene, const RunContext& ctx) {
  DemRun r;
  r.o = dem::dem_options(scene);
  r.discharge = dem::discharge_run_options(scene, r.o.silo);
  if (r.o.source == dem::FillSource::kPacking) r.packing = read_packing(r.o.packing_file);
  r.seed = ctx.seed.value_or(static_cast<std::uint64_t>(scene.integer("scene.seed")));
  if (r.o.source == dem::FillSource::kCheckpoint)
    r.o.checkpoint_file = checkpoint_for_seed(scene, r.o.checkpoint_file, r.seed);
  return r;
}

void choose_threads(dem::DemOptions& o, const RunContext& ctx, int threads, std::ostream& log) {
  o.engine.threads = threads;
  if (!ctx.threads_forced) {
    // Without --threads: a thread per kMinParticlesPerThread particles (at most all cores),
    // chosen again at each list rebuild; a small scene is faster on one thread than paying
    // the synchronisation of two at every step.
    constexpr int kMinParticlesPerThread = 1000;
    o.engine.min_particles_per_thread = kMinParticlesPerThread;
    log << fmt::format(
        "dem: threads chosen by particle count: one per {} particles, at most {} "
        "(--threads N forces N)\n",
        kMinParticlesPerThread, threads);
  }
}

void log_time_step(const dem::DemOptions& o, int threads, std::ostream& log) {
  log << fmt::format(
      "dem: dt = {:.4g} s = {:.3g} of the critical step sqrt(m_min/k_max) = {:.4g} s; "
      "pp: C_n = {:.4g} N s/m/m <-> e = {:.3g}; pw: C_n = {:.4g} <-> e = {:.3g} (mean-size "
      "particles); pp contact duration {:.4g} s = {:.0f} steps\n",
      o.engine.dt, o.dt_fraction, o.dt_critical, o.pp_cn_mean, o.pp_restitution, o.pw_cn_mean, o.pw_restitution,
      o.pp_contact_duration, o.pp_contact_duration / o.engine.dt);
  if (threads > 1) {
    const char* policy = std::getenv("OMP_WAIT_POLICY");
    log << fmt::format("dem: {} threads; OpenMP wait policy {}\n", threads,
                       policy ? policy : "default (spin, then sleep)");
  }
}

// Series and particle snapshots of the filling, recorded after each feed batch and settling check.
struct FillRecord {
  std::vector<double> time, count, ke, overlap;
  std::vector<Snapshot> snapshots;
  double next_snapshot = 0.0;

  void observe(const dem::Engine& e, double snapshot_interval) {
    const double n = static_cast<double>(e.particles().size());
    time.push_back(e.time());
    count.push_back(n);
    ke.push_back(n > 0 ? e.kinetic_energy() / n : 0.0);
    overlap.push_back(e.last_overlap_fraction());
    if (snapshot_interval > 0 && e.time() >= next_snapshot) {
      snapshots.push_back(take_snapshot(e));
      next_snapshot = e.time() + snapshot_interval;
    }
  }
};

// The fill from its source: fed and settled, resumed from a checkpoint, or a packing placed.
dem::FillSummary fill_silo(dem::Engine& eng, DemRun& r, FillRecord& record, std::ostream& log) {
  dem::DemOptions& o = r.o;
  dem::FillSummary fill;
  if (o.source == dem::FillSource::kFeed) {
    o.fill.diameters = dem::sample_diameters(o.sizes, static_cast<std::size_t>(o.count), r.seed);
    o.fill.seed = r.seed;
    const double interval = o.snapshot_interval;
    o.fill.observer = [&record, interval](const dem::Engine& e) { record.observe(e, interval); };
    fill = dem::fill_and_settle(eng, o.fill, &log);
  } else if (o.source == dem::FillSource::kCheckpoint) {
    std::ifstream in(o.checkpoint_file, std::ios::binary);
    dem::load_checkpoint(eng, in);
    fill.inserted = static_cast<std::int64_t>(eng.particles().size());
    fill.settled = true;
    log << fmt::format("dem: resumed from {} at step {} (t = {} s)\n", o.checkpoint_file.string(), eng.step(),
                       eng.time());
  } else {
    eng.reserve(r.packing.size());
    for (const auto& p : r.packing) eng.add_particle(p.x, p.y, p.d, o.density);
    fill.inserted = static_cast<std::int64_t>(r.packing.size());
  }
  return fill;
}

FilledSamples sample_filled_state(dem::Engine& eng, const dem::DemOptions& o, std::ostream& log) {
  FilledSamples s;
  const double h0 = dem::surface_profile(eng.particles(), o.silo.width, o.surface_bin).mean_height;
  s.averaging = dem::probe_averaging(o, h0);
  log << fmt::format("dem: averaging probes over {} snapshots in {:.3g} s ({} column periods of {:.3g} s)\n",
                     s.averaging.samples, s.averaging.window_s(o.engine.dt), o.average_periods,
                     s.averaging.column_period);
  for (int k = 0; k < s.averaging.samples; ++k) {
    if (k > 0) eng.run(s.averaging.every);
    const dem::ProbeState state = dem::probe_state(eng);
    s.checks.push_back(dem::vertical_equilibrium(state));
    s.walls.take(state, o.silo.hopper_height > 0);
  }
  return s;
}

// Wall and CPU time of the time loop (filling, settling, steps, probe window).
struct LoopTiming {
  double wall_s = 0.0, cpu_s = 0.0, ns_per_particle_step = 0.0;
};

LoopTiming log_time_loop(const dem::Engine& eng, const dem::DemOptions& o, const RunContext& ctx, double wall_s,
                         double cpu_s, std::ostream& log) {
  LoopTiming t{wall_s, cpu_s, 0.0};
  if (eng.particle_steps() > 0) t.ns_per_particle_step = wall_s * 1e9 / static_cast<double>(eng.particle_steps());
  log << fmt::format(
      "dem: {} steps, {} particle-steps in {:.2f} s: {:.1f} ns per particle-step on {} thread(s){}; "
      "{} list rebuilds; largest overlap {:.3g} d\n",
      eng.step(), eng.particle_steps(), wall_s, t.ns_per_particle_step, eng.threads_for(eng.particles().size()),
      ctx.threads_forced ? "" : " (chosen by particle count, at the end)", eng.rebuilds(),
      eng.largest_overlap_fraction());
  if (eng.warning_steps() > 0)
    log << fmt::format("dem: WARNING overlap above dem.safety.overlap_warn = {} d in {} steps (first at step {})\n",
                       o.engine.overlap_warn, eng.warning_steps(), eng.first_warning_step());
  return t;
}

void write_run_scalars(ResultWriter& out, const dem::Engine& eng, const dem::DemOptions& o,
                       const dem::FillSummary& fill, const LoopTiming& t) {
  scalar(out, "particles", static_cast<double>(eng.particles().size()), "", "discs in the silo");
  scalar(out, "steps", static_cast<double>(eng.step()), "", "time steps run");
  scalar(out, "particle_steps", static_cast<double>(eng.particle_steps()), "", "sum over steps of the particle count");
  scalar(out, "simulation_time_s", t.wall_s, "s", "wall time of the time loop (filling, settling, steps)");
  scalar(out, "ns_per_particle_step", t.ns_per_particle_step, "ns", "wall time of the time loop per particle-step");
  scalar(out, "simulation_cpu_s", t.cpu_s, "s", "CPU time of all threads in the time loop (filling, settling, steps)");
  scalar(out, "rebuilds", static_cast<double>(eng.rebuilds()), "", "Verlet-list rebuilds");
  write_contact_law_scalars(out, o);
  scalar(out, "pp_contact_duration", o.pp_contact_duration, "s", "linear contact duration, mean-size pair");
  scalar(out, "largest_overlap_fraction", eng.largest_overlap_fraction(), "",
         "largest overlap / diameter over the run");
  scalar(out, "overlap_warning_steps", static_cast<double>(eng.warning_steps()), "",
         "steps with an overlap above overlap_warn");
  write_fill_end_scalars(out, fill);
  scalar(out, "ke_per_particle", ke_per_particle(eng), "J/m", "kinetic energy per particle at the end");
  out.set_attribute("/scalars", "state_hash", fmt::format("{:016x}", eng.state_hash()));
}

void write_fill_series(ResultWriter& out, const FillRecord& r) {
  if (r.time.empty()) return;
  out.write_vector("/series/fill/time", r.time, "s");
  out.write_vector("/series/fill/particles", r.count);
  out.write_vector("/series/fill/ke_per_particle", r.ke, "J/m");
  out.write_vector("/series/fill/largest_overlap_fraction", r.overlap);
}

// The files beside the result: its XDMF description, the checkpoint (written before the
// probes, renamed into place with the result) and the discharge plots.
void write_beside_result(const RunContext& ctx, const std::vector<dem::XdmfSnapshot>& xs, bool checkpoint,
                         bool discharge, std::ostream& log) {
  std::filesystem::path xmf = ctx.output;
  xmf.replace_extension(".xmf");
  dem::write_xdmf(xmf, ctx.output.filename().string(), xs);
  log << "wrote " << xmf.string() << " (particles for ParaView)\n";
  if (checkpoint) {
    const std::filesystem::path ckpt_path = ctx.output.string() + ".checkpoint";
    std::filesystem::rename(ctx.output.string() + ".checkpoint.tmp", ckpt_path);
    log << "wrote " << ckpt_path.string() << "\n";
  }
  if (discharge && !ctx.no_plot) plot_discharge(ctx.output, log);
}

// A checkpoint of the state the probes start from: resuming it with more steps equals having
// asked for them here (the averaging does not change the saved state).
void write_checkpoint_tmp(const dem::Engine& eng, const RunContext& ctx) {
  const std::filesystem::path tmp = ctx.output.string() + ".checkpoint.tmp";
  std::ofstream ck(tmp, std::ios::binary);
  dem::save_checkpoint(eng, ck);
  if (!ck) throw RunError("cannot write " + tmp.string());
}

// The result is complete and says settled = 0, but its pressures are not those of a settled
// fill: a run that looks fine and is not must not exit 0.
void refuse_unsettled(const dem::DemOptions& o, const dem::FillSummary& fill, const dem::Engine& eng,
                      const RunContext& ctx) {
  if (o.source != dem::FillSource::kFeed || fill.settled) return;
  throw RunError(fmt::format(
      "the fill did not settle by dem.settle.max_time = {} s (kinetic energy per particle {:.3g} J/m, threshold "
      "{:.3g}); {} was written with settled = 0 but is not a settled state: raise dem.settle.max_time, or lower "
      "the restitution (no damping, e = 1, never settles)",
      o.fill.max_time, ke_per_particle(eng), fill.ke_threshold, ctx.output.string()));
}

}  // namespace

int run_dem_scene(const Scene& scene, const RunContext& ctx) {
  if (ctx.engine == "lammps") return run_lammps_scene(scene, ctx);
  std::ostream& log = *ctx.log;
  DemRun run = read_run(scene, ctx);
  if (ctx.check_only) return 0;
  dem::DemOptions& o = run.o;

  Provenance prov = Provenance::start();
  prov.seed = run.seed;
  prov.threads = std::max(1, ctx.threads);
  prov.command = ctx.command;
  choose_threads(o, ctx, prov.threads, log);
  o.engine.failure_dump = ctx.output.string() + ".failed.csv";
  log_time_step(o, prov.threads, log);

  ResultWriter out(ctx.output);
  write_scene_group(out, scene);

  dem::Engine eng(o.engine, dem::build_silo_walls(o.silo));
  WallClock clock;
  const std::clock_t cpu_start = std::clock();  // CPU time of all threads: A/B on a busy machine
  FillRecord record;
  const dem::FillSummary fill = fill_silo(eng, run, record, log);
  if (o.extra_steps > 0) eng.run(o.extra_steps);
  if (o.write_checkpoint) write_checkpoint_tmp(eng, ctx);
  const FilledSamples samples = sample_filled_state(eng, o, log);
  const LoopTiming timing =
      log_time_loop(eng, o, ctx, clock.seconds(), static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC, log);

  write_run_scalars(out, eng, o, fill, timing);
  const dem::FilledReference filled = report_filled_state(out, eng.particles(), o, samples, log);
  const bool jammed = run.discharge.enabled && run_dem_discharge(run.discharge, o, eng, filled, out, log);

  write_fill_series(out, record);
  record.snapshots.push_back(take_snapshot(eng));
  const std::vector<dem::XdmfSnapshot> xs = write_particle_fields(out, record.snapshots);
  prov.wall_time_s = clock.seconds();
  prov.write(out);
  out.set_attribute("/provenance", "engine", std::string("builtin"));
  scalar(out, "wall_time_s", prov.wall_time_s, "s", "wall time of the run");
  out.commit();
  log << "wrote " << ctx.output.string() << "\n";
  write_beside_result(ctx, xs, o.write_checkpoint, run.discharge.enabled, log);
  // A jam is a physical outcome of a valid scene (an ensemble or a Beverloo study needs it as a
  // result): the run ends normally, exit 0, and its last line says so; `jammed` = 1 in the result.
  if (jammed)
    log << "silo: run finished: the outlet JAMMED (see the arch above; scalars jammed, jam_time, arch_size); "
        << ctx.output.string() << " holds the discharge up to the jam\n";
  refuse_unsettled(o, fill, eng, ctx);
  return 0;
}

}  // namespace silo::cli
