// DEM virtual tests on small disc specimens (docs/calibration.md): biaxial with a confining servo,
// oedometer, wall shear and poured heap. Walls move between short engine runs; a wall's stress
// is the sum of its contact forces over its length (boundary stress, plane strain per metre).
#include "silo/calibration/dem_virtual_lab.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "silo/core/error.hpp"
#include "silo/core/random.hpp"
#include "silo/core/units.hpp"
#include "silo/dem/engine.hpp"
#include "silo/dem/filled_state.hpp"
#include "silo/dem/filling.hpp"
#include "silo/dem/pair_properties.hpp"
#include "silo/dem/probes.hpp"

namespace silo::calibration {
namespace {

using dem::Engine;
using dem::EngineConfig;
using dem::WallSegment;

struct Micro {
  double mu = 0.5, mu_w = 0.3, mu_r = 0.0, kn = 1e7;
};

Micro micro_of(const std::vector<double>& v) {
  check_disc_micro_parameters(v, "DEM virtual lab");
  return {v[0], v[1], v[2], v[3]};
}

EngineConfig make_config(const DemLabOptions& o, const Micro& m, double wall_mu, double wall_roll, bool gravity,
                         double d_min) {
  EngineConfig c;
  c.gravity = gravity ? kGravity : 0.0;
  c.threads = o.threads;
  c.law = dem::ContactLaw::kLinear;
  // The contacts of the disc material the calibration hands to the DEM silo (disc_material.hpp),
  // with the test's own wall: frictionless platens, a strip of wall friction, a rough floor.
  const dem::DiscMaterial dm = lab_disc_material(o, {m.mu, m.mu_w, m.mu_r, m.kn});
  c.pp = dem::particle_pair(dm);
  c.pw = dem::wall_pair(dm);
  c.pw.mu = wall_mu;
  c.pw.mu_roll = wall_roll;
  c.skin = 0.2 * o.sizes.mean_diameter;
  const double m_min = o.density * std::numbers::pi * d_min * d_min / 4.0;
  c.dt = o.dt_fraction * dem::critical_time_step(c, m_min, 0.5 * d_min);
  c.overlap_stop = 0.3;
  return c;
}

// Four one-sided walls: 0 left, 1 right, 2 bottom, 3 top. Each reaches `ext` beyond the box so
// that a corner disc always touches both.
struct Box {
  double xl = 0, xr = 1, yb = 0, yt = 1;
  double width() const { return xr - xl; }
  double height() const { return yt - yb; }
};

void place_walls(std::vector<WallSegment>& w, const Box& b, double ext, double bottom_ext) {
  w.resize(4);
  w[0] = WallSegment{b.xl, b.yb - ext, b.xl, b.yt + ext};
  w[0].in_x = 1.0;
  w[0].tag = dem::WallTag::kLeft;
  w[1] = WallSegment{b.xr, b.yb - ext, b.xr, b.yt + ext};
  w[1].in_x = -1.0;
  w[1].tag = dem::WallTag::kRight;
  w[2] = WallSegment{b.xl - bottom_ext, b.yb, b.xr + bottom_ext, b.yb};
  w[2].in_y = 1.0;
  w[2].tag = dem::WallTag::kBase;
  w[3] = WallSegment{b.xl - ext, b.yt, b.xr + ext, b.yt};
  w[3].in_y = -1.0;
}

// Compressive stress on each wall (Pa) and its contact count.
struct Loads {
  double s[4] = {0, 0, 0, 0};
  double tau_bottom = 0.0;  // shear stress on the bottom wall, +x, Pa
  double tau_top = 0.0;     // shear stress on the lid, +x, Pa (bench diagnostics)
  int n[4] = {0, 0, 0, 0};
  int sliding_bottom = 0;  // bottom-wall contacts at |f_t| >= 0.98 strip_mu f_n (with strip_mu > 0)
  double sxx() const { return 0.5 * (s[0] + s[1]); }
  double syy() const { return 0.5 * (s[2] + s[3]); }
};

// strip_mu > 0: also count the bottom wall's sliding contacts (the wall shear's diagnostics).
Loads measure(const Engine& e, const Box& b, double strip_mu = 0.0) {
  Loads L;
  double f[4] = {0, 0, 0, 0}, fx_bottom = 0.0, fx_top = 0.0;
  for (const auto& c : e.wall_contacts()) {
    const int k = c.segment;
    if (k < 0 || k > 3) continue;
    ++L.n[k];
    // Force of the particle on the wall, pointing out of the box when compressive.
    if (k == 0) f[0] -= c.fx;
    if (k == 1) f[1] += c.fx;
    if (k == 2) {
      f[2] -= c.fy;
      fx_bottom += c.fx;
      if (strip_mu > 0.0 && std::abs(c.fx) >= 0.98 * strip_mu * std::abs(c.fy)) ++L.sliding_bottom;
    }
    if (k == 3) {
      f[3] += c.fy;
      fx_top += c.fx;
    }
  }
  L.s[0] = f[0] / b.height();
  L.s[1] = f[1] / b.height();
  L.s[2] = f[2] / b.width();
  L.s[3] = f[3] / b.width();
  L.tau_bottom = fx_bottom / b.width();
  L.tau_top = fx_top / b.width();
  return L;
}

// Stress-controlled wall: displacement per update alpha (sigma - target) L / (k_w N_c), the
// wall-contact stiffness form of the PFC servo (Itasca PFC2D manual, "servo-controlled walls";
// alpha < 1 for stability), limited to v_max dt_chunk.
double servo_step(double sigma, double target, double length, double kw, int contacts, double cap) {
  const double du = 0.2 * (sigma - target) * length / (kw * std::max(contacts, 1));
  return std::clamp(du, -cap, cap);
}

struct Specimen {
  std::unique_ptr<Engine> engine;
  Box box;
  Box listed;  // the box when the neighbour lists were last invalidated
  double ext = 0.0, bottom_ext = 0.0;
  double d_mean = 0.0;
};

// Discs on a square lattice of spacing 1.05 d_max with a random jitter and random sizes, in a
// box `aspect` times wider than high (gravity off).
Specimen make_specimen(const DemLabOptions& o, const EngineConfig& c, int n, double aspect, std::uint64_t seed,
                       double bottom_ext) {
  dem::validate(o.sizes);
  const auto d = dem::sample_diameters(o.sizes, static_cast<std::size_t>(n), seed);
  const double dmax = o.sizes.max_diameter(), s = 1.05 * dmax;
  const int cols = std::max(2, static_cast<int>(std::ceil(std::sqrt(n * aspect))));
  const int rows = (n + cols - 1) / cols;
  Specimen sp;
  sp.d_mean = o.sizes.mean_diameter;
  sp.box = Box{0.0, cols * s, 0.0, rows * s};
  sp.ext = 2.0 * dmax;
  sp.bottom_ext = std::max(bottom_ext, sp.ext);
  std::vector<WallSegment> w;
  place_walls(w, sp.box, sp.ext, sp.bottom_ext);
  sp.engine = std::make_unique<Engine>(c, w);
  sp.listed = sp.box;
  sp.engine->reserve(d.size());
  // The jitter's stream is apart from the diameters' (sample_diameters draws from `seed`); the
  // portable generator gives the same specimen on every standard library.
  Random rng(seed * 0x9E3779B97F4A7C15ull + 17);
  for (int k = 0; k < n; ++k) {
    const double gap = 0.5 * (s - d[k]);
    const double x = (k % cols + 0.5) * s + 0.9 * gap * rng.uniform(-1.0, 1.0);
    const double y = (k / cols + 0.5) * s + 0.9 * gap * rng.uniform(-1.0, 1.0);
    sp.engine->add_particle(x, y, d[k], o.density);
  }
  return sp;
}

// Moves the walls to the box. The neighbour lists are kept while every wall has moved less
// than skin/4 since the last rebuild we asked for (Engine::walls_within_skin), else rebuilt.
void set_box(Specimen& sp) {
  const Box& b = sp.box;
  const Box& r = sp.listed;
  const double moved =
      std::max({std::abs(b.xl - r.xl), std::abs(b.xr - r.xr), std::abs(b.yb - r.yb), std::abs(b.yt - r.yt)});
  if (moved < 0.25 * sp.engine->config().skin) {
    place_walls(sp.engine->walls_within_skin(), b, sp.ext, sp.bottom_ext);
  } else {
    place_walls(sp.engine->mutable_walls(), b, sp.ext, sp.bottom_ext);
    sp.listed = b;
  }
}

constexpr int kChunk = 20;  // engine steps between wall updates

// The same discs in an engine with the test's contact law (the specimen was consolidated with
// the preparation friction); the tangential springs restart from zero.
void switch_law(Specimen& sp, const EngineConfig& c, double density) {
  const auto& old = sp.engine->particles();
  auto e = std::make_unique<Engine>(c, sp.engine->walls());
  e->reserve(old.size());
  for (std::size_t i = 0; i < old.size(); ++i)
    e->add_particle(old.x[i], old.y[i], 2.0 * old.r[i], density, old.vx[i], old.vy[i]);
  sp.engine = std::move(e);
  sp.listed = sp.box;
}

// Isotropic consolidation to sigma (all four walls servo-controlled, or the bottom fixed).
void consolidate_once(Specimen& sp, const DemLabOptions& o, double sigma, bool fixed_bottom, std::int64_t& steps) {
  Engine& e = *sp.engine;
  const double kw = e.config().pw.kn, dtc = kChunk * e.config().dt;
  const double cap = o.compaction_speed * sp.d_mean * dtc;
  int ok = 0;
  const std::int64_t max_chunks = 200000;
  for (std::int64_t it = 0; it < max_chunks; ++it) {
    e.run(kChunk);
    steps += kChunk;
    const Loads L = measure(e, sp.box);
    const double ux = servo_step(L.sxx(), sigma, sp.box.height(), kw, std::max(L.n[0], L.n[1]), cap);
    const double uy = servo_step(L.syy(), sigma, sp.box.width(), kw, std::max(L.n[2], L.n[3]), cap);
    sp.box.xl -= ux;
    sp.box.xr += ux;
    if (fixed_bottom) {
      sp.box.yt += 2.0 * uy;
    } else {
      sp.box.yb -= uy;
      sp.box.yt += uy;
    }
    set_box(sp);
    const double ke = e.kinetic_energy() / static_cast<double>(e.particles().size());
    // Settled: stresses on target and the mean kinetic energy per disc below 1e-4 of the
    // elastic work sigma d^2 of one disc (a quiet specimen).
    const bool on = std::abs(L.sxx() / sigma - 1.0) < o.servo_tolerance &&
                    std::abs(L.syy() / sigma - 1.0) < o.servo_tolerance && ke < 1e-4 * sigma * sp.d_mean * sp.d_mean;
    ok = on ? ok + 1 : 0;
    if (ok >= 25) return;
  }
  throw RunError(
      fmt::format("DEM virtual lab: consolidation to {} Pa did not settle in {} steps (limit: wall "
                  "stresses within servo_tolerance = {} of it and a quiet specimen; stiffness number "
                  "k_n / sigma = {:.3g}: a tiny stress on stiff discs may never get there, raise it)",
                  sigma, max_chunks * kChunk, o.servo_tolerance, e.config().pp.kn / sigma));
}

// Consolidation to a tiny stress on stiff discs does not settle: at k_n / sigma = 2e5 (an
// oedometer to 1 kPa seated at 50 Pa, k_n = 1e7 N/m per m) the servo ran 4e6 steps, 90 s,
// before giving up (bench/extremes_report.md), while 1e4 (a biaxial at 1 kPa) consolidates.
// Refused before any step.
constexpr double kMaxStiffnessNumber = 2e4;

void refuse_tiny_stress(const char* test, const char* key, double value, double sigma, double kn,
                        double sigma_per_value) {
  if (kn / sigma <= kMaxStiffnessNumber) return;
  throw InputError(fmt::format(
      "DEM {}: {} = {} Pa consolidates the specimen at {} Pa, a stiffness number k_n / sigma = {:.3g} "
      "(allowed: <= {:.0e}, i.e. {} >= {:.4g} Pa at k_n = {:.4g} N/m per m, or a lower stiffness): "
      "consolidation to so small a stress does not settle",
      test, key, value, sigma, kn / sigma, kMaxStiffnessNumber, key, kn / kMaxStiffnessNumber / sigma_per_value, kn));
}

// Consolidation with the preparation friction (dense specimens, the usual DEM practice of
// compacting with reduced friction), then again with the test's own law.
void consolidate(Specimen& sp, const DemLabOptions& o, const EngineConfig& test, double sigma, bool fixed_bottom,
                 std::int64_t& steps) {
  consolidate_once(sp, o, sigma, fixed_bottom, steps);
  if (sp.engine->config().pp.mu != test.pp.mu || sp.engine->config().pw.mu != test.pw.mu) {
    switch_law(sp, test, o.density);
    consolidate_once(sp, o, sigma, fixed_bottom, steps);
  }
}

EngineConfig preparation(EngineConfig c, const DemLabOptions& o) {
  c.pp.mu = std::min(c.pp.mu, o.preparation_friction);
  return c;
}

// The start of the biaxial and the oedometer: a square specimen of specimen_particles discs
// consolidated to sigma by four servo-controlled walls under the test's law `c`.
Specimen consolidated_square_specimen(const DemLabOptions& o, const EngineConfig& c, double sigma, std::uint64_t seed,
                                      std::int64_t& steps) {
  Specimen sp = make_specimen(o, preparation(c, o), o.specimen_particles, 1.0, seed, 0.0);
  consolidate(sp, o, c, sigma, false, steps);
  return sp;
}

DemLabStats work_stats(std::int64_t steps, std::int64_t particles, double dt, double rate) {
  DemLabStats s;
  s.steps = steps;
  s.particles = particles;
  s.dt = dt;
  s.strain_rate = rate;
  return s;
}

// The consolidated specimen's solid fraction and coordination number (for bench/).
DemLabStats consolidated_stats(const Engine& e, const Box& b) {
  DemLabStats s;
  const auto& p = e.particles();
  double area = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) area += std::numbers::pi * p.r[i] * p.r[i];
  s.solid_fraction = area / (b.width() * b.height());
  s.coordination = 2.0 * static_cast<double>(e.contact_count()) / static_cast<double>(p.size());
  return s;
}

double inertial(double rate, const DemLabOptions& o, double p) {
  return rate * o.sizes.mean_diameter * std::sqrt(o.density / p);  // GDR MiDi (2004)
}

double rate_for(const DemLabOptions& o, double p) {
  return o.inertial_number / (o.sizes.mean_diameter * std::sqrt(o.density / p));
}

}  // namespace

DemVirtualLab::DemVirtualLab(DemLabOptions options) : o_(std::move(options)) {
  dem::validate(o_.sizes);
  auto bad = [](const char* key, double v, const char* range) {
    return InputError(fmt::format("DEM virtual lab: {} = {} (allowed: {})", key, v, range));
  };
  if (o_.specimen_particles < 50) throw bad("specimen_particles", o_.specimen_particles, ">= 50");
  if (o_.shear_particles < 50) throw bad("shear_particles", o_.shear_particles, ">= 50");
  // A small heap is a few discs high and its flanks under-read the angle: for discs that pile at
  // 17-19 deg with 300, 50 read 7-8 deg, 100 read 11-15 deg, 200 read 16-19 deg
  // (bench/extremes_report.md).
  if (o_.heap_particles < 200) throw bad("heap_particles", o_.heap_particles, ">= 200");
  if (!(o_.heap_fit_low >= 0.0 && o_.heap_fit_low < o_.heap_fit_high && o_.heap_fit_high <= 1.0))
    throw InputError(
        fmt::format("DEM virtual lab: heap fit band [{}, {}] of the apex height (allowed: "
                    "0 <= low < high <= 1)",
                    o_.heap_fit_low, o_.heap_fit_high));
  if (!(o_.heap_pour_time > 0.0 && o_.heap_pour_time <= 20.0))
    throw bad("heap_pour_time", o_.heap_pour_time, "(0, 20] s");
  if (!(o_.heap_surface_settle >= 0.0 && o_.heap_surface_settle <= 1.0))
    throw bad("heap_surface_settle", o_.heap_surface_settle, "[0, 1] mean diameters (0: energy criterion)");
  if (!(o_.heap_inlet_speed > 0.0 && o_.heap_inlet_speed <= 10.0))
    throw bad("heap_inlet_speed", o_.heap_inlet_speed, "(0, 10] m/s");
  if (!(o_.heap_slot_clearance >= 1.0 && o_.heap_slot_clearance <= 50.0))
    throw bad("heap_slot_clearance", o_.heap_slot_clearance, "[1, 50] mean diameters");
  if (!(o_.heap_surface_window > 0.0 && o_.heap_surface_window <= 10.0))
    throw bad("heap_surface_window", o_.heap_surface_window, "(0, 10] s");
  if (o_.heaps_per_test < 1 || o_.heaps_per_test > 1000) throw bad("heaps_per_test", o_.heaps_per_test, "1 to 1000");
  if (!(o_.heap_ke_fraction > 0.0 && o_.heap_ke_fraction <= 1e-1))
    throw bad("heap_ke_fraction", o_.heap_ke_fraction, "(0, 0.1]");
  if (!(o_.inertial_number > 0.0 && o_.inertial_number <= 1e-2))
    throw bad("inertial_number", o_.inertial_number, "(0, 0.01]");
  if (!(o_.restitution > 0.0 && o_.restitution <= 1.0)) throw bad("restitution", o_.restitution, "(0, 1]");
  if (!(o_.max_axial_strain > 0.0 && o_.max_axial_strain < 0.5))
    throw bad("max_axial_strain", o_.max_axial_strain, "(0, 0.5)");
  if (o_.threads < 1) throw bad("threads", o_.threads, ">= 1");
  if (!(o_.peak_stop_strain >= 0.0 && o_.peak_stop_strain < 0.5))
    throw bad("peak_stop_strain", o_.peak_stop_strain, "[0, 0.5)");
  if (!(o_.servo_integral >= 0.0 && o_.servo_integral <= 0.5))
    throw bad("servo_integral", o_.servo_integral, "[0, 0.5]");
  if (!(o_.shear_displacement > 0.0)) throw bad("shear_displacement", o_.shear_displacement, "> 0");
}

std::vector<bool> DemVirtualLab::parameters_used(LabTest test) const {
  // friction, wall_friction, rolling_resistance, stiffness
  if (test == LabTest::kWallShear || test == LabTest::kFill) return {true, true, true, true};
  return {true, false, true, true};
}

DemLabStats DemVirtualLab::last_stats() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return stats_;
}

void DemVirtualLab::set_stats(const DemLabStats& s) {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  stats_ = s;
}

std::string DemVirtualLab::identity() const {
  // The version in the identity (kDemLabVersion) changes whenever a test's procedure changes, so
  // that cached readings of another procedure are never reused.
  return fmt::format(
      "{} linear d={} cov={} trunc={} rho={} e={} ks/kn={} cs/cn={} kw/kn={} "
      "dtf={} prep_mu={} n={},{},{} I={} eps={} shear={},box_v={},box_mu={} comp={} tol={} unload={} "
      "peak_stop={},{} servo_i={} roll={},{} heap_floor=mu heap={},{},{},{},{},{},{},{},{},{} "
      "fill={},{},{} fill_load={},{}",
      kDemLabVersion, o_.sizes.mean_diameter, o_.sizes.cov, o_.sizes.truncation, o_.density, o_.restitution,
      o_.ks_over_kn, o_.cs_over_cn, o_.wall_stiffness_ratio, o_.dt_fraction, o_.preparation_friction,
      o_.specimen_particles, o_.shear_particles, o_.heap_particles, o_.inertial_number, o_.max_axial_strain,
      o_.shear_displacement, o_.shear_box_velocity ? 1 : 0, o_.shear_box_friction, o_.compaction_speed,
      o_.servo_tolerance, o_.unload_fraction, o_.peak_stop_strain, o_.peak_stop_min_strain, o_.servo_integral,
      o_.roll_k_factor, o_.roll_damping, heap_fit_method_name(o_.heap_fit), o_.heap_fit_low, o_.heap_fit_high,
      o_.heap_pour_time, o_.heap_ke_fraction, o_.heap_surface_settle, o_.heap_surface_window, o_.heaps_per_test,
      o_.heap_inlet_speed, o_.heap_slot_clearance, o_.fill_particles, o_.fill_width, o_.fill_slot_fraction,
      o_.fill_load_steps, o_.fill_in_flight ? "in_flight" : "raised");
}

std::vector<std::string> DemVirtualLab::parameter_names() const { return disc_micro_parameter_names(); }

BiaxialCurve DemVirtualLab::biaxial(const std::vector<double>& micro, double sigma3, std::uint64_t seed) {
  if (!(sigma3 > 0.0)) throw InputError(fmt::format("DEM biaxial: sigma3 = {} Pa (allowed: > 0)", sigma3));
  const Micro m = micro_of(micro);
  refuse_tiny_stress("biaxial", "sigma3 (calibration.confining_stresses)", sigma3, sigma3, m.kn, 1.0);
  const auto c = make_config(o_, m, 0.0, 0.0, false, o_.sizes.min_diameter());
  std::int64_t steps = 0;
  Specimen sp = consolidated_square_specimen(o_, c, sigma3, seed, steps);
  Engine& e = *sp.engine;
  DemLabStats stats = consolidated_stats(e, sp.box);
  const double h0 = sp.box.height(), w0 = sp.box.width();
  const double rate = rate_for(o_, sigma3), dtc = kChunk * c.dt;
  const double cap = o_.compaction_speed * sp.d_mean * dtc;
  BiaxialCurve out;
  out.sigma3 = sigma3;
  out.inertial_number = inertial(rate, o_, sigma3);
  const double dy = 0.5 * rate * h0 * dtc;  // each platen, per chunk
  const int total = static_cast<int>(std::ceil(o_.max_axial_strain / (rate * dtc)));
  const int every = std::max(1, total / 240);
  out.axial_strain.push_back(0.0);
  out.deviator.push_back(0.0);
  out.volumetric_strain.push_back(0.0);
  // The consolidated state's lateral stress: the origin of the elastic fit's lateral increment.
  out.lateral_stress.push_back(measure(e, sp.box).sxx());
  double q_sum = 0.0, q_max = -1e300, e_at_max = 0.0, lateral_sum = 0.0, point_lateral = 0.0;
  double travel = 0.0;  // the integral part of the servo, m per chunk
  int q_n = 0, lateral_n = 0;
  for (int it = 1; it <= total; ++it) {
    sp.box.yb += dy;
    sp.box.yt -= dy;
    set_box(sp);
    e.run(kChunk);
    steps += kChunk;
    const Loads L = measure(e, sp.box);
    // Proportional step plus, with servo_integral > 0, the wall's learned travel per chunk (a
    // PI controller: the integral of the proportional steps, Astrom & Murray 2008, "Feedback
    // Systems", ch. 10), which removes the proportional servo's steady lag behind a wall that
    // must keep moving; both within the speed limit.
    const double dp = servo_step(L.sxx(), sigma3, sp.box.height(), c.pw.kn, std::max(L.n[0], L.n[1]), cap);
    travel = std::clamp(travel + o_.servo_integral * dp, -cap, cap);
    const double ux = std::clamp(travel + dp, -cap, cap);
    sp.box.xl -= ux;
    sp.box.xr += ux;
    // The deviator recorded is the mean over the chunks since the last point: the peak is the
    // largest recorded value, which single-step stick-slip spikes would otherwise inflate. It is
    // the measured stress ratio at the target sigma3, sigma3 (sigma_yy / sigma_xx - 1): the
    // proportional servo lags the dilating specimen by about 5 (lateral wall travel per update) /
    // (wall-contact overlap), which grows as 1/sqrt(sigma3) at a fixed inertial number (a third of
    // sigma3 at 50 kPa, several times it at 1 kPa), and sigma_1 - sigma_xx over the target sigma3
    // would then read as a friction angle far above the specimen's (the wall shear reads tau /
    // sigma_n for the same reason).
    if (L.sxx() > 0.0) {
      q_sum += sigma3 * (L.syy() / L.sxx() - 1.0);
      ++q_n;
      lateral_sum += L.sxx();
      point_lateral += L.sxx();
      ++lateral_n;
    }
    if (it % every == 0 && q_n > 0) {
      const double e1 = 1.0 - sp.box.height() / h0, e3 = 1.0 - sp.box.width() / w0;
      out.axial_strain.push_back(e1);
      out.deviator.push_back(q_sum / q_n);
      out.lateral_stress.push_back(point_lateral / q_n);
      stats.lateral_ratio.push_back(point_lateral / q_n / sigma3);
      point_lateral = 0.0;
      q_sum = 0.0;
      q_n = 0;
      out.volumetric_strain.push_back(e1 + e3);
      if (out.deviator.back() > q_max) {
        q_max = out.deviator.back();
        e_at_max = e1;
      }
      if (o_.peak_stop_strain > 0.0 && e1 >= o_.peak_stop_min_strain && e1 >= e_at_max + o_.peak_stop_strain) break;
    }
  }
  // A specimen sheared at a confinement twice (or half) the one asked is another test: its
  // stress ratio no longer stands for the stress level of the plan (Janbu modulus, dilatancy).
  const double held = lateral_n > 0 ? lateral_sum / lateral_n / sigma3 : 0.0;
  stats.steps = steps;
  stats.particles = static_cast<std::int64_t>(e.particles().size());
  stats.dt = c.dt;
  stats.strain_rate = rate;
  stats.lateral_held = held;
  set_stats(stats);
  // The peak angle reads the stress ratio at the peak, so the confinement there is checked too: at
  // 1 kPa the integral servo holds the mean (1.16 sigma3) but lets sigma_xx fall to 0.03 sigma3 at
  // the peak of a dilating 150-disc specimen.
  const auto ipk =
      static_cast<std::size_t>(std::max_element(out.deviator.begin(), out.deviator.end()) - out.deviator.begin());
  const double at_peak = out.lateral_stress[ipk] / sigma3;
  if (!(held >= 0.5 && held <= 2.0) || !(at_peak >= 0.5 && at_peak <= 2.0))
    throw RunError(fmt::format(
        "DEM biaxial: the confining servo held sigma_xx at {:.3g} sigma3 on average and {:.3g} sigma3 at the "
        "peak at sigma3 = {} Pa (allowed: 0.5 to 2): its lag grows as inertial_number / sqrt(sigma3); lower "
        "inertial_number = {} or raise sigma3",
        held, at_peak, sigma3, o_.inertial_number));
  return out;
}

OedometerCurve DemVirtualLab::oedometer(const std::vector<double>& micro, double sigma_v_max, std::uint64_t seed) {
  if (!(sigma_v_max > 0.0))
    throw InputError(fmt::format("DEM oedometer: sigma_v_max = {} Pa (allowed: > 0)", sigma_v_max));
  const Micro m = micro_of(micro);
  const double seat = 0.05 * sigma_v_max;  // below the fit's seating fraction (0.1)
  refuse_tiny_stress("oedometer", "sigma_v_max (calibration.oedometer_stress)", sigma_v_max, seat, m.kn, 0.05);
  const auto c = make_config(o_, m, 0.0, 0.0, false, o_.sizes.min_diameter());
  std::int64_t steps = 0;
  Specimen sp = consolidated_square_specimen(o_, c, seat, seed, steps);
  Engine& e = *sp.engine;
  const double h0 = sp.box.height();
  const double rate = rate_for(o_, seat), dtc = kChunk * c.dt;
  const double dy = 0.5 * rate * h0 * dtc;
  OedometerCurve out;
  out.inertial_number = inertial(rate, o_, seat);
  // Solid fraction = sum of the disc areas / box area (the bulk density is rho_s times it; the
  // overlaps, below 1e-3 d at the seating stress, are not subtracted).
  out.particle_density = o_.density;
  for (std::size_t i = 0; i < e.particles().size(); ++i)
    out.solids_area += std::numbers::pi * e.particles().r[i] * e.particles().r[i];
  // Loading at constant rate to sigma_v_max, then unloading to unload_fraction of it; the
  // lateral walls stay fixed (rigid box).
  int dir = 1, count = 0;
  const std::int64_t max_chunks = 400000;
  for (std::int64_t it = 0; it < max_chunks; ++it) {
    sp.box.yb += dir * dy;
    sp.box.yt -= dir * dy;
    set_box(sp);
    e.run(kChunk);
    steps += kChunk;
    const Loads L = measure(e, sp.box);
    if (++count % 10 == 0 || (dir > 0 && L.syy() >= sigma_v_max)) {
      out.sigma_v.push_back(L.syy());
      out.sigma_h.push_back(L.sxx());
      out.axial_strain.push_back(1.0 - sp.box.height() / h0);
      out.solid_fraction.push_back(out.solids_area / (sp.box.width() * sp.box.height()));
    }
    if (dir > 0 && L.syy() >= sigma_v_max) dir = -1;
    if (dir < 0 && L.syy() <= o_.unload_fraction * sigma_v_max) break;
    if (it + 1 == max_chunks) throw RunError("DEM oedometer: the load cycle did not finish");
  }
  set_stats(work_stats(steps, static_cast<std::int64_t>(e.particles().size()), c.dt, rate));
  return out;
}

WallShearCurve DemVirtualLab::wall_shear(const std::vector<double>& micro, double sigma_n, std::uint64_t seed) {
  if (!(sigma_n > 0.0)) throw InputError(fmt::format("DEM wall shear: sigma_n = {} Pa (allowed: > 0)", sigma_n));
  const Micro m = micro_of(micro);
  refuse_tiny_stress("wall shear", "sigma_n (calibration.wall_normal_stresses)", sigma_n, sigma_n, m.kn, 1.0);
  // The wall strip is the bottom wall (friction mu_w); the box around the specimen (lateral walls
  // and lid) carries the same contact law and is moved along the strip.
  const auto c = make_config(o_, m, m.mu_w, 0.0, false, o_.sizes.min_diameter());
  const double travel = o_.shear_displacement * o_.sizes.mean_diameter;
  Specimen sp = make_specimen(o_, preparation(c, o_), o_.shear_particles, 2.0, seed, 4.0 * travel);
  std::int64_t steps = 0;
  consolidate(sp, o_, c, sigma_n, true, steps);
  Engine& e = *sp.engine;
  const double h = sp.box.height(), dtc = kChunk * c.dt;
  const double cap = o_.compaction_speed * sp.d_mean * dtc;
  // Shear rate v / H over the specimen height (the rate the inertial number is based on).
  const double rate = rate_for(o_, sigma_n), v = rate * h;
  WallShearCurve out;
  out.normal_stress = sigma_n;
  out.inertial_number = inertial(rate, o_, sigma_n);
  const int total = static_cast<int>(std::ceil(travel / (v * dtc)));
  const int every = std::max(1, total / 200);
  // The box moves at v along the strip: the engine sees its walls' contacts relative to that
  // motion, so the lid carries the specimen's top instead of rubbing on it (a lid at rest in the
  // engine's eyes resisted with 0.3-0.47 sigma_n at mu_w = 0.5 and the push to overcome both
  // plates broke the specimen inside; bench/calibration_dem_results.md "Wall shear scatter").
  if (o_.shear_box_velocity)
    for (std::size_t k : {std::size_t{0}, std::size_t{1}, std::size_t{3}}) e.set_wall_velocity(k, v, 0.0);
  if (o_.shear_box_friction >= 0.0)
    for (std::size_t k : {std::size_t{0}, std::size_t{1}, std::size_t{3}})
      e.set_wall_friction(k, o_.shear_box_friction);
  double shift = 0.0, tau_sum = 0.0, sn_sum = 0.0;
  // Diagnostics for bench/ (DemLabStats): they do not enter the curve.
  const std::vector<double> x_start = e.particles().x;
  double lid_sn = 0.0, strip_sn = 0.0, lid_tau = 0.0, strip_tau = 0.0, ratio_sum = 0.0, ratio_sq = 0.0;
  double slide_sum = 0.0, strip_n_sum = 0.0;
  int diag_n = 0;
  for (int it = 1; it <= total; ++it) {
    sp.box.xl += v * dtc;
    sp.box.xr += v * dtc;
    shift += v * dtc;
    set_box(sp);
    e.run(kChunk);
    steps += kChunk;
    const Loads L = measure(e, sp.box, m.mu_w);
    sp.box.yt += servo_step(L.s[3], sigma_n, sp.box.width(), c.pw.kn, L.n[3], cap);
    tau_sum += L.tau_bottom;
    sn_sum += L.s[2];
    lid_sn += L.s[3];
    strip_sn += L.s[2];
    lid_tau += L.tau_top;
    strip_tau += L.tau_bottom;
    slide_sum += L.n[2] > 0 ? static_cast<double>(L.sliding_bottom) / L.n[2] : 0.0;
    strip_n_sum += L.n[2];
    if (L.s[2] > 0.0) {
      ratio_sum += L.tau_bottom / L.s[2];
      ratio_sq += (L.tau_bottom / L.s[2]) * (L.tau_bottom / L.s[2]);
      ++diag_n;
    }
    if (it % every == 0 && sn_sum > 0.0) {
      out.displacement.push_back(shift);
      // The friction mobilised on the strip, tau / sigma_n (means since the last point), at the
      // target normal stress: the servo's small fluctuations of sigma_n are not friction.
      out.shear_stress.push_back(tau_sum / sn_sum * sigma_n);
      tau_sum = sn_sum = 0.0;
    }
  }
  DemLabStats stats = work_stats(steps, static_cast<std::int64_t>(e.particles().size()), c.dt, rate);
  stats.lid_held = lid_sn / total / sigma_n;
  stats.strip_held = strip_sn / total / sigma_n;
  stats.lid_friction = lid_sn > 0.0 ? lid_tau / lid_sn : 0.0;
  stats.strip_friction = strip_sn > 0.0 ? strip_tau / strip_sn : 0.0;
  stats.strip_sliding = slide_sum / total;
  stats.strip_contacts = strip_n_sum / total;
  if (diag_n > 1) {
    const double mean = ratio_sum / diag_n;
    stats.strip_friction_sd = std::sqrt(std::max(0.0, ratio_sq / diag_n - mean * mean));
  }
  {
    const auto& p = e.particles();
    const int bands = std::max(1, static_cast<int>(std::ceil(sp.box.height() / sp.d_mean)));
    std::vector<double> sum(static_cast<std::size_t>(bands), 0.0);
    std::vector<int> count(static_cast<std::size_t>(bands), 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const int b = std::clamp(static_cast<int>((p.y[i] - sp.box.yb) / sp.d_mean), 0, bands - 1);
      sum[b] += p.x[i] - x_start[i];
      ++count[b];
    }
    for (int b = 0; b < bands; ++b)
      stats.slip_profile.push_back(count[b] > 0 && shift > 0.0 ? sum[b] / count[b] / shift : 0.0);
  }
  set_stats(stats);
  return out;
}

double DemVirtualLab::repose_angle_deg(const std::vector<double>& micro, std::uint64_t seed) {
  // heaps_per_test heaps, the first with the seed itself, heap j >= 1 with seed * 1000 + j (its
  // own diameters and inlet positions; distinct from the heaps of the other seeds for up to
  // 1000 heaps per test).
  double sum = 0.0;
  std::int64_t steps = 0;
  for (int j = 0; j < o_.heaps_per_test; ++j) {
    const std::uint64_t s = j == 0 ? seed : seed * 1000ULL + static_cast<std::uint64_t>(j);
    std::int64_t n = 0;
    sum += fit_heap_angle(pour_heap(micro, s, n), o_.heap_fit, o_.heap_fit_low, o_.heap_fit_high).angle_deg;
    steps += n;
  }
  set_stats(work_stats(steps, o_.heap_particles, 0.0, 0.0));
  return sum / o_.heaps_per_test;
}

HeapSurface DemVirtualLab::heap_surface(const std::vector<double>& micro, std::uint64_t seed) {
  std::int64_t steps = 0;
  auto s = pour_heap(micro, seed, steps);
  set_stats(work_stats(steps, o_.heap_particles, 0.0, 0.0));
  return s;
}

HeapSurface DemVirtualLab::pour_heap(const std::vector<double>& micro, std::uint64_t seed, std::int64_t& steps) const {
  const Micro m = micro_of(micro);
  const double d = o_.sizes.mean_diameter;
  // The floor is a rough base of the particle material (friction mu, rolling resistance mu_r),
  // as a heap poured on a bed of glued grains: the angle of repose is then a property of the
  // material alone, independent of the wall friction mu_w.
  auto c = make_config(o_, m, m.mu, m.mu_r, true, o_.sizes.min_diameter());
  // A rough floor (saw teeth of height 0.3 d every d: discs cannot roll away on it) wide enough
  // for a heap of 10 deg, closed by walls at its ends.
  const double area = o_.heap_particles * std::numbers::pi * d * d / 4.0 / 0.8;
  const double half = std::sqrt(area / std::tan(10.0 * std::numbers::pi / 180.0)) + 5.0 * d;
  std::vector<dem::Point2> pts;
  const int teeth = static_cast<int>(std::ceil(2.0 * half / d));
  const double x0 = -0.5 * teeth * d;
  pts.push_back({x0, 3.0 * d});
  for (int k = 0; k <= teeth; ++k) {
    pts.push_back({x0 + k * d, 0.0});
    if (k < teeth) pts.push_back({x0 + (k + 0.5) * d, -0.3 * d});
  }
  pts.push_back({-x0, 3.0 * d});
  auto walls = dem::polyline(pts, dem::WallTag::kBase);
  Engine e(c, walls);
  dem::FillOptions f;
  f.slot_centre = 0.0;
  f.slot_width = 3.0 * o_.sizes.max_diameter();
  f.slot_height = std::sqrt(area) + o_.heap_slot_clearance * d;
  f.band_height = 2.0 * o_.sizes.max_diameter();
  // The slot passes about rho nu w v_in = 1607 x 0.5 x 0.42 x v_in kg/s per m: at 0.5 m/s
  // (170 kg/s per m) a quarter of the 5-s feed rate, and the pour of 300 discs took 25 s, most
  // of the test; at 2 m/s the pour is slot-limited at about 7 s, the heap costs a third and its
  // flank reading scatters less (bench/calibration_heap_results.md).
  f.inlet_speed = o_.heap_inlet_speed;
  f.density = o_.density;
  f.diameters = dem::sample_diameters(o_.sizes, static_cast<std::size_t>(o_.heap_particles), seed);
  f.seed = seed;
  // Pour slowly (about 5 s for the heap) so that the heap grows from its apex.
  f.feed_rate = o_.heap_particles * o_.density * std::numbers::pi * d * d / 4.0 / o_.heap_pour_time;
  f.max_time = 40.0;
  auto surface = [&] {
    const auto& p = e.particles();
    HeapSurface surf;
    surf.x0 = x0;
    surf.bin_width = d;
    surf.top.assign(static_cast<std::size_t>(teeth), -1.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const int b = static_cast<int>(std::floor((p.x[i] - x0) / d));
      if (b >= 0 && b < teeth) surf.top[b] = std::max(surf.top[b], p.y[i] + p.r[i]);
    }
    return surf;
  };
  // The largest move of the surface over one heap_surface_window (in metres); `surf` becomes the
  // surface at the window's end.
  const auto window = static_cast<std::int64_t>(std::ceil(o_.heap_surface_window / c.dt));
  auto move_over_window = [&](HeapSurface& surf) {
    e.run(window);
    auto next = surface();
    double moved = 0.0;
    for (std::size_t b = 0; b < next.top.size(); ++b) moved = std::max(moved, std::abs(next.top[b] - surf.top[b]));
    surf = std::move(next);
    return moved;
  };
  HeapSurface surf;
  if (o_.heap_surface_settle > 0.0) {
    // Settled when the measured quantity is: the surface (highest disc top per bin) moves by
    // less than heap_surface_settle d in any bin over heap_surface_window seconds. A poured heap
    // of discs with rolling resistance keeps a small kinetic energy (rocking discs on their
    // rolling springs, eta_r = 0) long after its surface has stopped moving, so the energy
    // criterion spends most of the test waiting (bench/calibration_heap_results.md).
    f.ke_fraction = 1e30;  // fill_and_settle returns min_settle_time after the last disc entered
    const auto sum = dem::fill_and_settle(e, f, nullptr);
    if (sum.inserted != o_.heap_particles) throw RunError("DEM heap: the pour did not finish in 40 s");
    surf = surface();
    for (;;) {
      if (e.time() > f.max_time) throw RunError("DEM heap: the poured heap's surface did not come to rest in 40 s");
      if (move_over_window(surf) < o_.heap_surface_settle * d) break;
    }
  } else {
    f.ke_fraction = o_.heap_ke_fraction;
    const auto sum = dem::fill_and_settle(e, f, nullptr);
    if (sum.inserted != o_.heap_particles) throw RunError("DEM heap: the pour did not finish in 40 s");
    surf = surface();
    if (!sum.settled) {
      // The energy criterion is a proxy for a surface at rest: a few discs rocking on their
      // rolling springs (eta_r = 0) can keep the heap above it for the whole 40 s (one heap of
      // 12 ended a Table 1 calibration that way). The angle is a surface property, so a heap
      // whose surface moves by less than 0.05 d in any bin over heap_surface_window is read.
      const double moved = move_over_window(surf);
      if (!(moved < 0.05 * d))
        throw RunError(
            fmt::format("DEM heap: the poured heap did not settle in 40 s (mean kinetic energy per disc above "
                        "{:g} m g d, and its surface still moved {:.3g} d in {} s)",
                        o_.heap_ke_fraction, moved / d, o_.heap_surface_window));
    }
  }
  steps = e.step();
  return surf;
}

dem::DiscMaterial lab_disc_material(const DemLabOptions& o, const std::vector<double>& micro) {
  const Micro m = micro_of(micro);
  dem::DiscMaterial d;
  d.density = o.density;
  d.diameter = o.sizes.mean_diameter;
  d.cov = o.sizes.cov;
  d.truncation = o.sizes.truncation;
  d.kn = m.kn;
  d.ks_over_kn = o.ks_over_kn;
  d.friction = m.mu;
  d.wall_friction = m.mu_w;
  d.rolling_friction = m.mu_r;
  d.wall_rolling_friction = 0.0;  // the lab's walls of wall_friction (shear strip, fill test) have none
  d.wall_stiffness_ratio = o.wall_stiffness_ratio;
  d.restitution = o.restitution;
  d.cs_ratio = o.cs_over_cn;
  d.rolling_stiffness_factor = o.roll_k_factor;
  d.rolling_damping = o.roll_damping;
  d.time_step_fraction = o.dt_fraction;
  return d;
}

namespace {

// The settled column's wall forces averaged over 20 snapshots spanning 5 `period`s, read by the
// slice equilibrium between 20 % and 80 % of `surface` (dem/filled_state.hpp, as the DEM silo
// runner reads its fill) at gravity factor x g.
FillLoadLevel read_fill_column(Engine& e, const dem::SiloGeometry& geo, double d, double surface, double period,
                               double factor) {
  constexpr int kSamples = 20;
  const auto every =
      std::max<std::int64_t>(1, static_cast<std::int64_t>(5.0 * period / (kSamples - 1) / e.config().dt));
  std::vector<dem::WallForces> left, right;
  for (int k = 0; k < kSamples; ++k) {
    if (k > 0) e.run(every);
    left.push_back(dem::wall_forces(e, dem::WallTag::kLeft));
    right.push_back(dem::wall_forces(e, dem::WallTag::kRight));
  }
  const auto wl = dem::merge_snapshots(left), wr = dem::merge_snapshots(right);
  // The silo runner's probes: a Gaussian kernel of 3 d, points 0.5 d apart.
  const auto cgl = dem::coarse_grained_profile(wl, 3.0 * d, 0.5 * d, "left");
  const auto cgr = dem::coarse_grained_profile(wr, 3.0 * d, 0.5 * d, "right");
  auto mean = dem::mean_profile(cgl.z, cgl, cgr, "mean");
  mean.vertical = dem::slice_vertical_stress(e.particles(), e.config().gravity, geo.width, {&wl, &wr}, mean.z);
  FillLoadLevel lv;
  lv.gravity_factor = factor;
  lv.lateral_ratio = dem::slice_lateral_ratio(mean, 0.0, surface);
  lv.wall_friction = dem::developed_wall_friction({&wl, &wr});
  lv.surface_height = dem::fill_extent(e.particles(), geo, 2.0 * d, e.config().gravity).surface.mean_height;
  int n = 0;
  for (std::size_t i = 0; i < mean.z.size(); ++i) {
    if (mean.z[i] < 0.2 * surface || mean.z[i] > 0.8 * surface) continue;
    lv.vertical_stress += mean.vertical[i];
    lv.wall_pressure += mean.normal[i];
    ++n;
  }
  if (n > 0) {
    lv.vertical_stress /= n;
    lv.wall_pressure /= n;
  }
  return lv;
}

// Gravity from g0 to g1 in 50 equal steps over 10 periods (slow against the column's vertical
// mode, so the load is quasi-static), then held until the kinetic energy per disc is below
// 1e-4 m g1 d (the fill's settling rule, dem/filling.hpp), at least 2 periods, at most 100.
void raise_gravity(Engine& e, double g0, double g1, double period) {
  constexpr int kSteps = 50;
  const auto per_step = std::max<std::int64_t>(1, static_cast<std::int64_t>(10.0 * period / kSteps / e.config().dt));
  for (int k = 1; k <= kSteps; ++k) {
    e.set_gravity(g0 + (g1 - g0) * k / kSteps);
    e.run(per_step);
  }
  const auto& p = e.particles();
  double md = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) md += p.m[i] * 2.0 * p.r[i] / static_cast<double>(p.size());
  const double threshold = 1e-4 * md * g1 * static_cast<double>(p.size());
  const auto chunk = std::max<std::int64_t>(1, static_cast<std::int64_t>(period / e.config().dt));
  for (int k = 0; k < 100; ++k) {
    e.run(chunk);
    if (k >= 1 && e.kinetic_energy() < threshold) return;
  }
  throw RunError(
      fmt::format("DEM fill test: the column did not settle at {:.3g} m/s^2 within 100 periods "
                  "(kinetic energy {:.3g} J/m above {:.3g})",
                  g1, e.kinetic_energy(), threshold));
}

}  // namespace

double fill_test_height(const DemLabOptions& o) {
  const double d = o.sizes.mean_diameter;
  const double disc_area = o.fill_particles * std::numbers::pi * d * d / 4.0 * (1.0 + o.sizes.cov * o.sizes.cov);
  return disc_area / 0.8 / (o.fill_width * d);
}

FillReading DemVirtualLab::fill(const std::vector<double>& micro, const FillConditions& fc, std::uint64_t seed) {
  const Micro m = micro_of(micro);
  const double d = o_.sizes.mean_diameter, g = kGravity;
  FillReading r;
  struct Column {
    std::unique_ptr<Engine> engine;
    dem::SiloGeometry geo;
    double period = 0.0;
  };
  // The test column filled at gravity factor x g, settled, read (r.loaded).
  auto fill_at = [&](double factor) {
    // The silo's walls and base: particle-wall contacts of wall friction mu_w (disc_material.hpp).
    auto c = make_config(o_, m, m.mu_w, 0.0, true, o_.sizes.min_diameter());
    c.gravity = factor * g;
    dem::SiloGeometry geo;
    geo.width = o_.fill_width * d;
    const double h_fill = fill_test_height(o_);
    dem::FillOptions f;
    f.slot_width = std::max(o_.fill_slot_fraction * geo.width, 3.0 * o_.sizes.max_diameter());
    f.band_height = 2.0 * o_.sizes.max_diameter();
    f.slot_height = h_fill + f.band_height;
    // The stream reaches the surface at the silo's speed v^2 = v_in^2 + 2 g drop at the middle of
    // this fill: it leaves the slot at v_s^2 = v^2 - 2 g' (slot - h_fill / 2) under this gravity g'.
    const double v_impact2 = fc.inlet_speed * fc.inlet_speed + 2.0 * g * fc.drop_height;
    // Under a raised gravity the test's own drop can exceed that: the stream then leaves at the
    // silo's inlet speed (so the batches still pass the slot at the silo's feed rate), and
    // meets the surface a little faster than the silo's stream.
    const double v2 = v_impact2 - 2.0 * c.gravity * (f.slot_height - 0.5 * h_fill);
    f.inlet_speed = std::sqrt(std::max({v2, factor > 1.0 ? fc.inlet_speed * fc.inlet_speed : 0.0, 0.25}));
    // Walls tall enough that even an elastic rebound at the impact speed, v^2 / (2 g') above the
    // surface, stays inside (the silo's own walls rise far above its fill).
    geo.height = f.slot_height + std::max(2.0 * f.band_height, v_impact2 / (2.0 * c.gravity));
    f.feed_rate = fc.feed_flux * f.slot_width;
    f.density = o_.density;
    f.diameters = dem::sample_diameters(o_.sizes, static_cast<std::size_t>(o_.fill_particles), seed);
    f.seed = seed;
    f.ke_fraction = 1e-4;
    f.min_settle_time = 0.5;
    f.max_time = 60.0;
    c.speed_limit = 10.0 * (std::sqrt(2.0 * c.gravity * geo.height) + f.inlet_speed);
    auto engine = std::make_unique<Engine>(c, dem::build_silo_walls(geo));
    Engine& e = *engine;
    const auto sum = dem::fill_and_settle(e, f, nullptr);
    if (sum.inserted != o_.fill_particles)
      throw RunError(
          fmt::format("DEM fill test: {} of {} discs entered in {} s", sum.inserted, o_.fill_particles, f.max_time));
    if (!sum.settled)
      throw RunError(
          fmt::format("DEM fill test: the fill did not settle in {} s (kinetic energy per disc {:.3g} J/m "
                      "above {:.3g})",
                      f.max_time, sum.ke_per_particle, sum.ke_threshold));
    // Wall forces averaged over 20 snapshots spanning 5 periods of the column's slowest vertical
    // mode, T = 4 H sqrt(rho / k_n), or of a disc's rattle sqrt(d / g) if longer (as the silo
    // runner averages them, workflows/src/run_dem.cpp).
    const double period = std::max(4.0 * h_fill * std::sqrt(o_.density / m.kn), std::sqrt(d / c.gravity));
    if (factor == 1.0) {
      const dem::FillExtent extent = dem::fill_extent(e.particles(), geo, 2.0 * d, g);
      r.surface_height = extent.surface.mean_height;
      r.column_width = o_.fill_width * d;
      r.bulk_density = extent.bulk_unit_weight / g;
    }
    r.loaded.push_back(read_fill_column(e, geo, d, r.surface_height, period, factor));
    set_stats(work_stats(e.step(), o_.fill_particles, c.dt, 0.0));
    return Column{std::move(engine), geo, period};
  };
  Column base = fill_at(1.0);
  r.lateral_ratio = r.loaded.front().lateral_ratio;
  r.wall_friction = r.loaded.front().wall_friction;
  // Loading: the silo's deeper slices are the test's slices under the weight of a taller fill
  // that kept being poured. A column filled at n g is the silo n times taller in stress (the
  // similarity of a centrifuge model filled in flight, e.g. Schofield 1980, Geotechnique
  // 30(3):227) with the same impacts all along its filling; n = H_silo / H_test brings the
  // test's foot to the silo's foot's stress without wall friction. A settled column loaded by
  // raising gravity (fill_in_flight = false) reads the quasi-static ratio instead, close to
  // the oedometer's K0 (bench/fill_test_results.md).
  const double n_max = fc.silo_fill_height / r.surface_height;
  if (n_max > 1.0 + 1e-9) {
    double factor = 1.0;
    for (int k = 1; k <= o_.fill_load_steps; ++k) {
      const double next = std::pow(n_max, static_cast<double>(k) / o_.fill_load_steps);
      if (o_.fill_in_flight) {
        fill_at(next);
      } else {
        raise_gravity(*base.engine, g * factor, g * next, base.period);
        r.loaded.push_back(read_fill_column(*base.engine, base.geo, d, r.surface_height, base.period, next));
      }
      factor = next;
    }
  }
  return r;
}

void apply_dem_scene(const Scene& d, DemLabOptions& o) {
  if (d.kind() != "dem")
    throw InputError(
        fmt::format("{}: scene kind '{}' (allowed: dem, for calibration.dem_scene)", d.origin(), d.kind()));
  if (d.string("dem.contact.law") != "linear")
    throw d.error("dem.contact.law", "linear (the virtual lab drives the linear spring-dashpot law)");
  o.sizes = dem::SizeDistribution{d.number("dem.particles.diameter"), d.number("dem.particles.cov"),
                                  d.number("dem.particles.truncation")};
  o.density = d.number("dem.particles.density");
  const double kn = d.number("dem.contact.pp.kn");
  o.ks_over_kn = d.number("dem.contact.pp.ks") / kn;
  o.wall_stiffness_ratio = d.number("dem.contact.pw.kn") / kn;
  if (d.has("dem.contact.pp.restitution")) {
    o.restitution = d.number("dem.contact.pp.restitution");
  } else if (d.has("dem.contact.pp.cn")) {
    // The restitution of the mean-size pair (m_eff = m/2) under the constant c_n: the inverse
    // of c_n = 2 zeta sqrt(m_eff k_n), e = exp(-pi zeta / sqrt(1 - zeta^2)) (linear
    // spring-dashpot, e.g. Schafer, Dippel & Wolf 1996, J. Phys. I France 6:5).
    const double dm = o.sizes.mean_diameter;
    const double m_eff = 0.5 * o.density * std::numbers::pi * dm * dm / 4.0;
    const double zeta = d.number("dem.contact.pp.cn") / (2.0 * std::sqrt(m_eff * kn));
    if (!(zeta < 1.0))
      throw d.error("dem.contact.pp.cn", fmt::format("below critical damping of the mean pair (zeta = {:.3g}; "
                                                     "allowed: < 1, or give a restitution)",
                                                     zeta));
    o.restitution = std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta));
  }
  if (d.has("dem.contact.pp.cs_ratio")) o.cs_over_cn = d.number("dem.contact.pp.cs_ratio");
  o.roll_k_factor = d.number("dem.contact.rolling_stiffness_factor");
  o.roll_damping = d.number("dem.contact.rolling_damping");
  o.dt_fraction = d.number("dem.time_step.fraction");
}

DemLabOptions dem_lab_options_from_scene(const Scene& sc, const SceneLoader& load) {
  DemLabOptions o;
  const auto& name = sc.string("calibration.dem_scene");
  if (!name.empty()) {
    if (!load) throw sc.error("calibration.dem_scene", "empty (this caller cannot load a DEM scene)");
    const std::filesystem::path p = sc.file_path("calibration.dem_scene");
    if (!std::filesystem::exists(p))
      throw sc.error("calibration.dem_scene", fmt::format("an existing DEM scene file ({} not found)", p.string()));
    apply_dem_scene(load(p), o);
  }
  o.specimen_particles = static_cast<int>(sc.integer("calibration.specimen_particles"));
  o.shear_particles = static_cast<int>(sc.integer("calibration.shear_particles"));
  o.heap_particles = static_cast<int>(sc.integer("calibration.heap_particles"));
  o.max_axial_strain = sc.number("calibration.max_axial_strain");
  o.peak_stop_strain = sc.number("calibration.peak_stop_strain");
  o.servo_integral = sc.number("calibration.servo_integral");
  o.shear_displacement = sc.number("calibration.shear_displacement");
  o.heap_fit = parse_heap_fit_method(sc.string("calibration.heap_fit"));
  const auto& band = sc.number_list("calibration.heap_fit_band");
  if (band.size() != 2 || !(band[0] < band[1]))
    throw sc.error("calibration.heap_fit_band", "two fractions [low, high] of the apex height, 0 <= low < high <= 1");
  o.heaps_per_test = static_cast<int>(sc.integer("calibration.heaps_per_test"));
  o.heap_fit_low = band[0];
  o.heap_fit_high = band[1];
  o.fill_particles = static_cast<int>(sc.integer("calibration.fill_particles"));
  o.fill_width = sc.number("calibration.fill_width");
  const double silo_height = sc.number("calibration.fill_silo_height");
  if (sc.boolean("calibration.fill_test") && silo_height > 0.0 && silo_height < 1.5 * fill_test_height(o))
    throw sc.error("calibration.fill_silo_height",
                   fmt::format("0, or at least {:.3g} m: 1.5 times the fill test's own column of {:.3g} m, since a "
                               "shorter silo has no deeper stresses to load the test to (silo pipeline sets it from "
                               "dem_fill; add calibration.fill_silo_height=0 to calibration_set for a silo this short)",
                               1.5 * fill_test_height(o), fill_test_height(o)));
  return o;
}

VirtualLabFactory dem_virtual_lab_factory(int threads, SceneLoader load) {
  return [threads, load](const Scene& sc) {
    DemLabOptions o = dem_lab_options_from_scene(sc, load);
    o.threads = threads;
    return std::unique_ptr<VirtualLab>(std::make_unique<DemVirtualLab>(o));
  };
}

}  // namespace silo::calibration
