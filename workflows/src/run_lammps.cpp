// `silo run SCENE --engine lammps` for scenes of kind "dem": the scene written as a LAMMPS input
// (dem/lammps_input.hpp), Debian's lmp run on it (run_lammps_process.hpp), and its dumps read
// back (dem/lammps_dump.hpp) and reduced by the same probes and writers as the built-in engine's
// run (dem_filled_report.hpp), into the same result layout.
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <numbers>
#include <ostream>

#include "dem_filled_report.hpp"
#include "dem_result_groups.hpp"
#include "pipeline.hpp"
#include "run_dem_discharge.hpp"
#include "run_lammps_process.hpp"
#include "runners.hpp"
#include "silo/core/error.hpp"
#include "silo/core/provenance.hpp"
#include "silo/core/result_store.hpp"
#include "silo/core/text_file.hpp"
#include "silo/dem/dem_options.hpp"
#include "silo/dem/discharge.hpp"
#include "silo/dem/discharge_record.hpp"
#include "silo/dem/discharge_run_options.hpp"
#include "silo/dem/lammps_dump.hpp"
#include "silo/dem/lammps_input.hpp"
#include "silo/dem/size_distribution.hpp"
#include "silo/dem/xdmf.hpp"

namespace silo::cli {

namespace {

namespace fs = std::filesystem;

double kinetic_energy(const dem::Particles& p) {
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += 0.5 * p.m[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) + 0.5 * p.w[i] * p.w[i] / p.inv_i[i];
  return e;
}

// The fill as LAMMPS ended it: when the feed ended, when the settling stopped and whether it met
// fill_and_settle's criterion there.
dem::FillSummary read_fill_summary(const dem::LammpsDeck& deck, const dem::DemOptions& o,
                                   const dem::LammpsSnapshot& settled) {
  dem::FillSummary f;
  const dem::Particles& p = settled.particles;
  f.inserted = deck.schedule.placed;
  f.fill_time = static_cast<double>(deck.feed_steps) * o.engine.dt;
  f.settle_time = static_cast<double>(settled.step) * o.engine.dt;
  double dmean = 0.0, mass = 0.0;
  for (double d : o.fill.diameters) dmean += d;
  dmean /= static_cast<double>(std::max<std::size_t>(1, o.fill.diameters.size()));
  for (double m : p.m) mass += m;
  f.ke_threshold = o.fill.ke_fraction * dem::disc_mass(o.density, dmean) * o.engine.gravity * dmean;
  f.ke_per_particle = kinetic_energy(p) / static_cast<double>(std::max<std::size_t>(1, p.size()));
  f.settled = f.ke_per_particle < f.ke_threshold && f.inserted == static_cast<std::int64_t>(o.fill.diameters.size());
  f.achieved_feed_rate = f.fill_time > 0 ? mass / f.fill_time : 0.0;
  return f;
}

void write_lammps_scalars(ResultWriter& out, const dem::DemOptions& o, const dem::FillSummary& fill,
                          const dem::LammpsSnapshot& last, std::int64_t lost, double lammps_wall_s) {
  scalar(out, "particles", static_cast<double>(last.particles.size()), "", "discs in the silo");
  scalar(out, "steps", static_cast<double>(last.step), "", "time steps run");
  scalar(out, "simulation_time_s", lammps_wall_s, "s", "wall time of the LAMMPS run (filling, settling, probes)");
  scalar(out, "lammps_lost_particles", static_cast<double>(lost), "",
         "discs fed that LAMMPS lost (left its box); 0 in a sound run");
  write_contact_law_scalars(out, o);
  write_fill_end_scalars(out, fill);
  scalar(out, "ke_per_particle", fill.ke_per_particle, "J/m", "kinetic energy per particle when settled");
}

// The probe window's snapshots as the built-in run samples its own.
FilledSamples read_probe_window(const fs::path& work, const dem::DemOptions& o,
                                const std::vector<dem::WallSegment>& walls, dem::LammpsSnapshot& last) {
  FilledSamples s;
  s.averaging.samples = std::max(1, o.average_samples);
  std::int64_t first_step = 0;
  for (int k = 0; k < s.averaging.samples; ++k) {
    last = dem::read_lammps_dump(work / dem::LammpsFiles::probe(k), walls, o.silo.outlet_width);
    if (k == 0) first_step = last.step;
    if (k == 1) s.averaging.every = last.step - first_step;
    dem::ProbeState state;
    state.particles = &last.particles;
    state.walls = &walls;
    state.contacts = last.contacts;
    state.gravity = o.engine.gravity;
    s.checks.push_back(dem::vertical_equilibrium(state));
    s.walls.take(state, o.silo.hopper_height > 0);
  }
  return s;
}

// Mass and disc area of the discs, for what has left since the gate opened.
struct Contents {
  double mass = 0.0, area = 0.0;
};
Contents contents(const dem::Particles& p) {
  Contents c;
  for (std::size_t i = 0; i < p.size(); ++i) {
    c.mass += p.m[i];
    c.area += std::numbers::pi * p.r[i] * p.r[i];
  }
  return c;
}

dem::ProbeState state_of(const dem::LammpsSnapshot& s, const std::vector<dem::WallSegment>& walls, double g) {
  dem::ProbeState st;
  st.particles = &s.particles;
  st.walls = &walls;
  st.contacts = s.contacts;
  st.gravity = g;
  return st;
}

// How the discharge ended, from its last sample and LAMMPS' record of the last exit.
dem::DischargeSummary discharge_summary(const fs::path& work, const dem::LammpsDischargePlan& plan,
                                        const dem::LammpsSnapshot& start, const dem::LammpsSnapshot& end,
                                        const std::vector<dem::WallSegment>& open_walls, double outlet_width) {
  std::ifstream in(work / dem::LammpsFiles::kDischargeEnd);
  double k_last = 0, last_exit = 0;
  if (!(in >> k_last >> last_exit))
    throw RunError("LAMMPS did not record the end of the discharge in " +
                   (work / dem::LammpsFiles::kDischargeEnd).string());
  dem::DischargeSummary sum;
  sum.initial = static_cast<std::int64_t>(start.particles.size());
  sum.remaining = static_cast<std::int64_t>(end.particles.size());
  sum.removed = sum.initial - sum.remaining;
  const Contents c0 = contents(start.particles), c1 = contents(end.particles);
  sum.removed_mass = c0.mass - c1.mass;
  sum.removed_solid_area = c0.area - c1.area;
  sum.end_time = k_last * plan.interval;
  sum.last_exit_time = last_exit * plan.interval;
  sum.stalled = static_cast<std::int64_t>(k_last) < plan.max_samples && sum.remaining > 0;
  if (sum.stalled) {
    sum.arch_particles = dem::particles_above_outlet(end.particles, outlet_width);
    sum.jammed = sum.arch_particles > 0;
    if (sum.jammed) sum.arch = dem::find_arch(end.particles, open_walls, outlet_width);
  }
  return sum;
}

// The discharge's samples fed to the built-in recorder in order (t = 0: the end of the probe
// window), then reported by the built-in discharge's writer. Returns true if the outlet jammed.
bool report_lammps_discharge(const fs::path& work, const dem::LammpsDischargePlan& plan,
                             const dem::DischargeRunOptions& d, const dem::DemOptions& o,
                             const dem::LammpsSnapshot& start, const dem::FilledReference& filled, ResultWriter& out,
                             std::ostream& log) {
  std::vector<dem::WallSegment> walls = dem::build_silo_walls(o.silo);
  for (auto& w : walls)
    if (w.tag == dem::WallTag::kGate) w.active = false;
  dem::DischargeRecorder recorder(d, o, filled.surface_height);
  const auto n0 = static_cast<std::int64_t>(start.particles.size());
  const Contents c0 = contents(start.particles);
  dem::DischargeSample smp;
  smp.in_silo = n0;
  recorder.record(state_of(start, walls, o.engine.gravity), smp);
  dem::LammpsSnapshot end = start;
  for (std::int64_t k = 1; k <= plan.max_samples; ++k) {
    const fs::path f = work / dem::LammpsFiles::discharge(k);
    if (!fs::exists(f)) continue;
    dem::LammpsSnapshot s = dem::read_lammps_dump(f, walls, o.silo.outlet_width);
    const Contents c = contents(s.particles);
    smp.t = static_cast<double>(k) * plan.interval;
    smp.in_silo = static_cast<std::int64_t>(s.particles.size());
    smp.removed = n0 - smp.in_silo;
    smp.removed_mass = c0.mass - c.mass;
    smp.removed_solid_area = c0.area - c.area;
    recorder.record(state_of(s, walls, o.engine.gravity), smp);
    end = std::move(s);
    fs::remove(f);  // read once; a full-size discharge writes hundreds of them
  }
  const dem::DischargeSummary sum = discharge_summary(work, plan, start, end, walls, o.silo.outlet_width);
  log << fmt::format("lammps: discharge {} at t = {:.3f} s: {} of {} discs left, {} remain\n",
                     sum.jammed ? "JAMMED" : (sum.stalled ? "drained" : "stopped"), sum.end_time, sum.removed,
                     sum.initial, sum.remaining);
  report_discharge(d, o, recorder, sum, filled, end.particles, out, log);
  return sum.jammed;
}

}  // namespace

namespace {

// Keys the LAMMPS input does not apply: refused where the scene gives them, said in the log
// where they hold their defaults (a scene models only what it asks for, and what it asks
// for is either done or refused).
void refuse_unapplied_keys(const Scene& scene, std::ostream& log) {
  if (scene.given("dem.safety.overlap_stop"))
    throw InputError(fmt::format(
        "{}: dem.safety.overlap_stop: not available with --engine lammps: LAMMPS has no limit on a contact's "
        "overlap (a blow-up stops the run by dem.safety.speed_limit or as lost discs); remove the key or run it "
        "with --engine builtin",
        scene.origin()));
  if (scene.given("dem.output.checkpoint") && scene.boolean("dem.output.checkpoint"))
    throw InputError(fmt::format(
        "{}: dem.output.checkpoint: not available with --engine lammps: a LAMMPS run writes no silo checkpoint; "
        "allowed: false",
        scene.origin()));
  log << "lammps: not applied: dem.safety.overlap_stop (LAMMPS has no overlap limit; dem.safety.speed_limit and "
         "the lost-disc check stop a blow-up) and dem.output.checkpoint (no checkpoint is written)\n";
}

// LAMMPS' own failure, or the speed limit's stop told as the built-in engine tells it.
void run_lammps_checked(const fs::path& work, int ranks, double speed_limit, std::ostream& log) {
  try {
    run_lammps_process(work, dem::LammpsFiles::kInput, dem::LammpsFiles::kLog, ranks, log);
  } catch (const RunError& e) {
    const std::string what = e.what();
    if (what.find(dem::kLammpsSpeedLimitFix) == std::string::npos) throw;
    throw RunError(
        fmt::format("lammps: a disc exceeded dem.safety.speed_limit = {} m/s (a blow-up: lower "
                    "dem.time_step.fraction or check the contact stiffness); {}",
                    speed_limit, what));
  }
}

}  // namespace

int run_lammps_scene(const Scene& scene, const RunContext& ctx) {
  std::ostream& log = *ctx.log;
  dem::DemOptions o = dem::dem_options(scene);
  const dem::DischargeRunOptions d = dem::discharge_run_options(scene, o.silo);
  try {
    dem::check_lammps_scene(o, d);
  } catch (const InputError& e) {
    throw InputError(scene.origin() + ": " + e.what());
  }
  refuse_unapplied_keys(scene, log);
  if (ctx.check_only) return 0;
  const std::uint64_t seed = ctx.seed.value_or(static_cast<std::uint64_t>(scene.integer("scene.seed")));
  o.fill.diameters = dem::sample_diameters(o.sizes, static_cast<std::size_t>(o.count), seed);
  o.fill.seed = seed;
  const dem::LammpsDeck deck = dem::lammps_deck(o, d);

  // The folder is this run's alone: a dump left by an earlier run of the same result (a longer
  // discharge, an interrupted run) would otherwise be read as a sample of this one.
  const fs::path work = ctx.output.string() + ".lammps";
  fs::remove_all(work);
  fs::create_directories(work);
  write_text_file_atomically(work / dem::LammpsFiles::kInput, deck.input, "LAMMPS input");
  write_text_file_atomically(work / dem::LammpsFiles::kFeed, deck.feed, "LAMMPS feed");
  log << fmt::format("lammps: {} discs in {} feed batches of {} steps, dt = {:.4g} s; input in {}\n",
                     deck.schedule.placed, deck.schedule.batches.size(), deck.schedule.batch_steps, o.engine.dt,
                     work.string());
  Provenance prov = Provenance::start();
  prov.seed = seed;
  prov.threads = 1;
  prov.command = ctx.command;
  WallClock clock;
  run_lammps_checked(work, ctx.ranks, o.engine.speed_limit, log);
  const double lammps_wall_s = clock.seconds();

  const std::vector<dem::WallSegment> walls = dem::build_silo_walls(o.silo);
  const dem::LammpsSnapshot settled =
      dem::read_lammps_dump(work / dem::LammpsFiles::kSettled, walls, o.silo.outlet_width);
  const dem::FillSummary fill = read_fill_summary(deck, o, settled);
  dem::LammpsSnapshot last;
  const FilledSamples samples = read_probe_window(work, o, walls, last);
  const std::int64_t lost = deck.schedule.placed - static_cast<std::int64_t>(last.particles.size());
  log << fmt::format(
      "lammps: {} at t = {:.4g} s (kinetic energy per disc {:.3g} J/m, threshold {:.3g}); {} discs lost\n",
      fill.settled ? "settled" : "NOT settled", fill.settle_time, fill.ke_per_particle, fill.ke_threshold, lost);
  // A disc LAMMPS lost (it left the box through a wall: a time step or stiffness the contacts
  // cannot hold) leaves a silo that is not the scene's; the built-in engine stops on the same
  // failure (dem.safety).
  if (lost > 0)
    throw RunError(
        fmt::format("lammps: {} of {} discs were lost before the discharge (they left the box through a "
                    "wall; see {}): lower dem.time_step.fraction or raise the wall stiffness",
                    lost, deck.schedule.placed, (work / dem::LammpsFiles::kLog).string()));

  ResultWriter out(ctx.output);
  write_scene_group(out, scene);
  write_lammps_scalars(out, o, fill, last, lost, lammps_wall_s);
  const dem::FilledReference filled = report_filled_state(out, last.particles, o, samples, log);
  const bool jammed = deck.discharge && report_lammps_discharge(work, *deck.discharge, d, o, last, filled, out, log);
  const std::vector<dem::XdmfSnapshot> xs =
      write_particle_fields(out, {snapshot_of(last.particles, static_cast<double>(last.step) * o.engine.dt)});
  prov.wall_time_s = clock.seconds();
  prov.write(out);
  out.set_attribute("/provenance", "engine", std::string("lammps"));
  out.set_attribute("/provenance", "lammps_version", lammps_version(work / dem::LammpsFiles::kLog));
  out.set_attribute("/provenance", "lammps_input_hash", content_hash(deck.input + deck.feed));
  out.set_attribute("/provenance", "lammps_ranks", static_cast<std::int64_t>(ctx.ranks));
  scalar(out, "wall_time_s", prov.wall_time_s, "s", "wall time of the run");
  out.commit();
  log << "wrote " << ctx.output.string() << "\n";
  fs::path xmf = ctx.output;
  xmf.replace_extension(".xmf");
  dem::write_xdmf(xmf, ctx.output.filename().string(), xs);
  if (d.enabled && !ctx.no_plot) plot_discharge(ctx.output, log);
  if (jammed)
    log << "silo: run finished: the outlet JAMMED; " << ctx.output.string() << " holds the discharge up to the jam\n";
  if (!fill.settled)
    throw RunError(
        fmt::format("the fill did not settle by dem.settle.max_time = {} s in LAMMPS; {} was written with "
                    "settled = 0 but is not a settled state",
                    o.fill.max_time, ctx.output.string()));
  return 0;
}

}  // namespace silo::cli
