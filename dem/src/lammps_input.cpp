#include "silo/dem/lammps_input.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "silo/core/error.hpp"
#include "silo/core/units.hpp"

namespace silo::dem {

namespace {

[[noreturn]] void refuse(const std::string& key, const std::string& why) {
  throw InputError(fmt::format("{}: not available with --engine lammps: {} (run it with --engine builtin)", key, why));
}

void check_pair(const PairProperties& p, const std::string& key) {
  if (p.mu_roll > 0)
    refuse(key + ".rolling_friction",
           "silo's EPSD rolling resistance (Ai et al. 2011, k_r from k_n mu_r^2 R_r^2) is not LAMMPS' `rolling sds` "
           "(a tangential-style spring on the rolling displacement with its own stiffness); allowed: 0");
  if (p.zeta > 0) {
    tsuji_restitution_for_damping_ratio(p.zeta, key + ".restitution");
  } else if (p.cn <= 0 && p.cs > 0) {
    refuse(key + ".cs", "LAMMPS scales the tangential damping by the normal one (x_gammat), which is 0 here");
  }
}

// Tsuji et al. (1992) as LAMMPS' `damping tsuji` evaluates it: alpha(e) for the restitution e.
double tsuji_alpha(double e) {
  return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * std::pow(e, 3) + 27.467 * std::pow(e, 4) -
         18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
}

std::string wall_fix(const std::string& id, const std::string& model, const std::string& wall) {
  return fmt::format("fix {} all wall/gran granular {} {} contacts\n", id, model, wall);
}

// A thin prism (a parallelogram in 2D) of thickness t whose inner face runs from (x0, y0) up to
// (x0 + dx, y0 + h); `inner_right`: the face is its right side.
std::string feed_wall_region(const std::string& id, double x0, double y0, double dx, double h, bool inner_right) {
  constexpr double t = 1e-3;  // m: thin against any disc; the outer face is never reached
  const double xlo = inner_right ? x0 - t : x0, xhi = inner_right ? x0 : x0 + t;
  return fmt::format("region {} prism {:.17g} {:.17g} {:.17g} {:.17g} -0.5 0.5 {:.17g} 0 0 side out units box\n", id,
                     xlo, xhi, y0, y0 + h, dx);
}

// The walls with contacts in the scene: the base plane's fix is replaced when the gate opens (a
// discharge dump has no base columns), and only a hopper has inclined walls.
std::string dump_columns(bool with_base, bool hopper) {
  std::string c = "id x y vx vy omegaz fx fy radius mass";
  for (const char* w : kLammpsContactWalls) {
    const std::string name = w;
    if (name == "base" && !with_base) continue;
    if (name.rfind("hopper", 0) == 0 && !hopper) continue;
    c += fmt::format(" f_{0}[1] f_{0}[2] f_{0}[3] f_{0}[5] f_{0}[6]", w);
  }
  return c;
}

std::string write_dump(const std::string& file, bool hopper, bool with_base = true) {
  return fmt::format("write_dump all custom {} {} modify sort id format float %.17g\n", file,
                     dump_columns(with_base, hopper));
}

// A hopper's inclined wall from the transition (x_t, h_t) down to the outlet's edge (x_b, 0): a
// parallelogram whose face towards the axis is the wall, `depth` m wide along x (the particles
// never reach its far side), ending at the outlet's edge as the built-in wall ends (a corner, which
// a disc meets as the built-in wall's round end cap).
std::string hopper_wall_region(const std::string& id, double x_b, double x_t, double h_t, bool left, double depth) {
  const double xlo = left ? x_b - depth : x_b, xhi = left ? x_b : x_b + depth;
  return fmt::format("region {} prism {:.17g} {:.17g} 0 {:.17g} -0.5 0.5 {:.17g} 0 0 side out units box\n", id, xlo,
                     xhi, h_t, x_t - x_b);
}

std::string feed_text(const FeedSchedule& s, double density, double inlet_speed) {
  std::string out = "# The feed (dem/src/lammps_feed.cpp): one block a batch.\n";
  std::int64_t next_id = 1;
  for (const auto& batch : s.batches) {
    if (!batch.empty()) {
      for (const FedDisc& f : batch)
        out += fmt::format("create_atoms 1 single {:.17g} {:.17g} 0 units box\n", f.x, f.y);
      const std::int64_t first = next_id;
      for (const FedDisc& f : batch) out += fmt::format("set atom {} diameter {:.17g}\n", next_id++, f.d);
      out += fmt::format("set atom {}*{} density/disc {:.17g}\n", first, next_id - 1, density);
      out += fmt::format("group batch id {}:{}\nvelocity batch set 0 {:.17g} 0 units box\ngroup batch delete\n", first,
                         next_id - 1, -inlet_speed);
    }
    out += fmt::format("run {} post no\n", s.batch_steps);
  }
  return out;
}

std::string header(const DemOptions& o, double top, double bottom) {
  const double dmax = o.sizes.max_diameter();
  const double half = 0.5 * o.silo.width + 2.0 * dmax + 0.1;
  std::string s = "# silo DEM scene for LAMMPS (written by silo, dem/src/lammps_input.cpp)\n";
  s += "dimension 2\nunits si\natom_style sphere\natom_modify map array\nboundary f f p\n";
  s += "comm_modify vel yes\nnewton off\n";
  s += fmt::format("region box block {:.17g} {:.17g} {:.17g} {:.17g} -0.5 0.5 units box\ncreate_box 1 box\n", -half,
                   half, bottom, top);
  return s;
}

std::string walls_text(const DemOptions& o, const std::string& pw) {
  std::string s;
  s += wall_fix("left", pw, fmt::format("xplane {:.17g} NULL", -0.5 * o.silo.width));
  s += wall_fix("right", pw, fmt::format("xplane NULL {:.17g}", 0.5 * o.silo.width));
  s += wall_fix("base", pw, "yplane 0 NULL");  // base and closed gate (told apart by x when read)
  if (o.silo.hopper_height > 0) {
    const double hw = 0.5 * o.silo.width, hb = 0.5 * o.silo.outlet_width, h = o.silo.hopper_height;
    s += hopper_wall_region("hopper_left", -hb, -hw, h, true, hw);
    s += hopper_wall_region("hopper_right", hb, hw, h, false, hw);
    for (const char* id : {"hopper_left", "hopper_right"})
      s += fmt::format("fix {0} all wall/gran/region granular {1} region {0} contacts\n", id, pw);
  }
  const FillOptions& f = o.fill;
  if (f.hopper_height > 0) {
    const double spread = f.hopper_height * std::tan(f.hopper_angle_deg * kDeg);
    const double xl = f.slot_centre - 0.5 * f.slot_width, xr = f.slot_centre + 0.5 * f.slot_width;
    s += feed_wall_region("feed_left", xl, f.slot_height, -spread, f.hopper_height, true);
    s += feed_wall_region("feed_right", xr, f.slot_height, spread, f.hopper_height, false);
    for (const char* id : {"feed_left", "feed_right"})
      s += fmt::format("fix {0} all wall/gran/region granular {1} region {0}\n", id, pw);
  }
  return s;
}

// Settling as fill_and_settle: the criterion is not checked before min_settle_time after the feed.
// dem.safety.speed_limit as the built-in engine applies it (dem/src/engine.cpp): a disc faster
// than the limit means a blow-up, and the run stops with an error. Checked every 100 steps: a
// blow-up grows by orders of magnitude within a few steps, so it is caught long before the
// limit's value matters; fix halt's message names the fix, which run_lammps.cpp reads back.
std::string speed_limit_text(const DemOptions& o) {
  std::string s = "variable disc_speed atom sqrt(vx*vx+vy*vy)\ncompute fastest all reduce max v_disc_speed\n";
  s += "variable fastest equal c_fastest\n";
  s += fmt::format("fix {} all halt 100 v_fastest > {:.17g} error hard message yes\n", kLammpsSpeedLimitFix,
                   o.engine.speed_limit);
  return s;
}

std::string settle_text(const DemOptions& o, std::int64_t feed_steps, double ke_threshold) {
  const double dt = o.engine.dt;
  const std::int64_t check = std::max<std::int64_t>(1, std::llround(o.fill.check_interval / dt));
  const std::int64_t max_steps = static_cast<std::int64_t>(o.fill.max_time / dt);
  const std::int64_t first =
      check * static_cast<std::int64_t>(std::ceil(o.fill.min_settle_time / (static_cast<double>(check) * dt)));
  std::string s = "compute ket all ke\ncompute pa all property/atom radius omegaz\n";
  s += "variable erot_atom atom 0.25*mass*c_pa[1]*c_pa[1]*c_pa[2]*c_pa[2]\n";
  // + 1e-300: a drained silo has no discs left, and the thermo output still asks (the sum is the
  // count itself whenever there is a disc).
  s += "compute erot all reduce sum v_erot_atom\nvariable ke_per equal (c_ket+c_erot)/(count(all)+1e-300)\n";
  s += "thermo_style custom step atoms c_ket v_ke_per\nthermo_modify lost ignore norm no\nthermo 5000\n";
  const std::int64_t before = std::min(first - check, max_steps - feed_steps);
  if (before > 0) s += fmt::format("run {}\n", before);
  const std::int64_t rest = max_steps - feed_steps - std::max<std::int64_t>(0, before);
  if (rest > 0)
    s += fmt::format("fix settle all halt {} v_ke_per < {:.17g} error continue\nrun {}\nunfix settle\n", check,
                     ke_threshold, rest);
  return s;
}

// The filled state's probe window (probe_averaging, with bound(all,ymax) for H0).
std::string probe_text(const DemOptions& o) {
  std::string s;
  if (o.extra_steps > 0) s += fmt::format("run {}\n", o.extra_steps);
  const int samples = std::max(1, o.average_samples);
  const double rattle = std::sqrt(o.sizes.mean_diameter / o.engine.gravity);
  s += "variable h0 equal bound(all,ymax)\n";
  // LAMMPS' max() is a vector reduction and this version has no ternary(): the larger of a and b
  // is written (a + b + |a - b|) / 2.
  s += fmt::format("variable column_period equal 4*v_h0*sqrt({:.17g}/{:.17g})\n", o.density, o.engine.pp.kn);
  s += fmt::format("variable window equal {0:.17g}*0.5*(v_column_period+{1:.17g}+abs(v_column_period-{1:.17g}))\n",
                   o.average_periods, rattle);
  s += fmt::format("variable every_raw equal floor(v_window/{}/{:.17g})\n", std::max(1, samples - 1), o.engine.dt);
  s += "variable every equal 0.5*(v_every_raw+1+abs(v_every_raw-1))\n";
  s += "variable probe_every equal ${every}\n";
  for (int k = 0; k < samples; ++k) {
    if (k > 0) s += "run ${probe_every} post no\n";
    s += write_dump(LammpsFiles::probe(k), o.silo.hopper_height > 0);
  }
  return s;
}

// The discharge (discharge.hpp): the gate opens (the base plane gives way to the two base parts
// beside the opening, blocks whose corners are the opening's edges), a disc is removed when its
// centre leaves the box below the removal depth, and the flow has stopped when no disc has left
// nor is in flight below the outlet for the stall time.
std::string discharge_text(const DemOptions& o, const LammpsDischargePlan& p, const std::string& pw) {
  const double hb = 0.5 * o.silo.outlet_width, rmax = 0.5 * o.sizes.max_diameter();
  const bool hopper = o.silo.hopper_height > 0;
  std::string s = "# The discharge: the gate opens at t = 0.\nunfix base\n";
  if (!hopper) {  // a hopper's inclined walls end at the opening's edges themselves
    s += fmt::format("region base_left block INF {:.17g} INF 0 INF INF side out units box\n", -hb);
    s += fmt::format("region base_right block {:.17g} INF INF 0 INF INF side out units box\n", hb);
    for (const char* id : {"base_left", "base_right"})
      s += fmt::format("fix {0} all wall/gran/region granular {1} region {0}\n", id, pw);
  }
  s += fmt::format("region in_flight block INF INF INF {:.17g} INF INF units box\n", -rmax);
  s += "variable n_prev equal $(count(all))\nvariable last_flow equal 0\nvariable last_exit equal 0\n";
  s += "variable k_last equal 0\nlabel discharge_loop\n";
  s += fmt::format("variable k loop {}\nrun {} post no\nvariable k_last equal ${{k}}\n", p.max_samples, p.sample_steps);
  s += "if \"$(count(all)) < ${n_prev}\" then \"variable last_exit equal ${k}\"\n";
  s += "if \"$(count(all)) < ${n_prev} || $(count(all,in_flight)) > 0\" then \"variable last_flow equal ${k}\"\n";
  s += "variable n_prev equal $(count(all))\n";
  // The sample's number as an equal-style variable: LAMMPS substitutes ${k} into a line before it
  // evaluates $(...), so arithmetic on k goes through named variables.
  s += fmt::format(
      "variable kk equal ${{k}}\nvariable k_mod equal v_kk%{}\nvariable since_flow equal v_kk-v_last_flow\n", p.stride);
  std::string when = "${k_mod} == 0";
  for (const auto& [a, b] : p.windows) when += fmt::format(" || (${{k}} >= {} && ${{k}} < {})", a, b);
  std::string dump = write_dump("discharge_${k}.dump", hopper, false);
  dump.pop_back();
  s += fmt::format("if \"{}\" then \"{}\"\n", when, dump);
  s += fmt::format("if \"$(count(all)) == 0 || ${{since_flow}} >= {}\" then \"jump SELF discharge_end\"\n",
                   p.stall_samples);
  s += "next k\njump SELF discharge_loop\nlabel discharge_end\n";
  std::string last = write_dump("discharge_${k_last}.dump", hopper, false);
  s += last;
  s += fmt::format("print \"${{k_last}} ${{last_exit}}\" file {}\n", LammpsFiles::kDischargeEnd);
  return s;
}

}  // namespace

std::string LammpsFiles::probe(int k) { return fmt::format("probe_{}.dump", k); }
std::string LammpsFiles::discharge(std::int64_t k) { return fmt::format("discharge_{}.dump", k); }

LammpsDischargePlan lammps_discharge_plan(const DischargeRunOptions& d, double dt) {
  LammpsDischargePlan p;
  p.sample_steps = std::max<std::int64_t>(1, std::llround(d.process.sample_interval / dt));
  p.interval = static_cast<double>(p.sample_steps) * dt;
  p.max_samples = static_cast<std::int64_t>(std::ceil(d.process.max_time / p.interval - 1e-9));
  p.stall_samples = static_cast<std::int64_t>(std::ceil(d.process.stall_time / p.interval - 1e-9));
  // Half the rate window between series samples: the flow-rate series differences over the
  // rate window (flow_rate_series), which then spans whole samples as in a built-in run.
  p.stride = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(0.5 * d.rate_window / p.interval)));
  constexpr double kTol = 1e-9;  // s, as the recorder's window test (discharge_record.cpp)
  for (double t : d.instants) {
    // From one rate window before the instant (its flow rate) to the end of its profile window.
    const auto a =
        std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil((t - d.rate_window - kTol) / p.interval)));
    const auto b = static_cast<std::int64_t>(std::ceil((t + d.profile_window - kTol) / p.interval));
    p.windows.push_back({a, std::max(a + 1, b)});
  }
  return p;
}

double tsuji_restitution_for_damping_ratio(double zeta, const std::string& key) {
  const double target = 2.0 * zeta;
  if (!(target > 0) || target > tsuji_alpha(0.0))
    refuse(key, fmt::format("its damping ratio {:.4g} is above what LAMMPS' `damping tsuji` reaches ({:.4g}, a "
                            "linear-spring restitution of about 0.075); allowed: restitution >= 0.075",
                            zeta, 0.5 * tsuji_alpha(0.0)));
  double lo = 0.0, hi = 1.0;  // alpha falls from 1.2728 at e = 0 to about 0 at e = 1
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double mid = 0.5 * (lo + hi);
    (tsuji_alpha(mid) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::string lammps_contact_model(const PairProperties& p, const std::string& key) {
  check_pair(p, key);
  if (p.zeta > 0)
    return fmt::format(
        "hooke {:.17g} {:.17g} tangential linear_history {:.17g} {:.17g} {:.17g} damping tsuji "
        "limit_damping",
        p.kn, tsuji_restitution_for_damping_ratio(p.zeta, key + ".restitution"), p.ks, p.cs_over_cn, p.mu);
  const double x_gammat = p.cn > 0 ? p.cs / p.cn : 0.0;
  return fmt::format(
      "hooke {:.17g} {:.17g} tangential linear_history {:.17g} {:.17g} {:.17g} damping velocity "
      "limit_damping",
      p.kn, p.cn, p.ks, x_gammat, p.mu);
}

void check_lammps_scene(const DemOptions& o, const DischargeRunOptions& d) {
  if (d.enabled && !(o.silo.outlet_width > 0))
    refuse("geometry.outlet_width", "a discharge needs an outlet; allowed: > 0");
  if (o.engine.law != ContactLaw::kLinear)
    refuse("dem.contact.law", "only the linear spring-dashpot is mapped to LAMMPS' granular models; allowed: linear");
  // A disc material (dem.discs_file) is the linear law with per-pair restitution: its pairs are checked here too.
  check_pair(o.engine.pp, "dem.contact.pp");
  check_pair(o.engine.pw, "dem.contact.pw");
  if (o.source != FillSource::kFeed) refuse("dem.fill.source", "a LAMMPS run starts from silo's feed; allowed: feed");
  if (o.snapshot_interval > 0)
    refuse("dem.output.snapshot_interval", "the LAMMPS run writes the final state only; allowed: 0");
}

LammpsDeck lammps_deck(const DemOptions& o, const DischargeRunOptions& d) {
  check_lammps_scene(o, d);
  LammpsDeck deck;
  const std::string pp = lammps_contact_model(o.engine.pp, "dem.contact.pp");
  const std::string pw = lammps_contact_model(o.engine.pw, "dem.contact.pw");
  deck.schedule = feed_schedule(o.fill, o.engine.dt);
  deck.feed_steps = deck.schedule.batch_steps * static_cast<std::int64_t>(deck.schedule.batches.size());
  deck.feed = feed_text(deck.schedule, o.density, o.fill.inlet_speed);
  const double top = std::max(o.silo.height, o.fill.slot_height + std::max(o.fill.band_height, o.fill.hopper_height)) +
                     2.0;  // m above the feed: room for a rebound before a disc is lost
  double dmean = 0.0;      // of the discs drawn, as fill_and_settle's threshold
  for (double dd : o.fill.diameters) dmean += dd;
  dmean /= static_cast<double>(std::max<std::size_t>(1, o.fill.diameters.size()));
  const double ke_threshold = o.fill.ke_fraction * disc_mass(o.density, dmean) * o.engine.gravity * dmean;
  std::string& s = deck.input;
  s = header(o, top, d.enabled ? -d.process.removal_depth : -2.0 * o.sizes.max_diameter());
  s += "pair_style granular\npair_coeff * * " + pp + "\n";
  s += walls_text(o, pw);
  s += fmt::format("fix grav all gravity {:.17g} vector 0 -1 0\n", o.engine.gravity);
  s += "fix nve all nve/sphere disc\nfix flat all enforce2d\n";
  s += fmt::format("neighbor {:.17g} bin\nneigh_modify delay 0 every 1 check yes\n", o.engine.skin);
  s += fmt::format("timestep {:.17g}\nthermo_modify lost ignore norm no\n", o.engine.dt);
  s += speed_limit_text(o);
  s += fmt::format("include {}\n", LammpsFiles::kFeed);
  s += settle_text(o, deck.feed_steps, ke_threshold);
  s += write_dump(LammpsFiles::kSettled, o.silo.hopper_height > 0);
  s += probe_text(o);
  if (d.enabled) {
    deck.discharge = lammps_discharge_plan(d, o.engine.dt);
    s += discharge_text(o, *deck.discharge, pw);
  }
  return deck;
}

}  // namespace silo::dem
