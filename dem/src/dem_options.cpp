#include "silo/dem/dem_options.hpp"

#include "silo/dem/disc_material.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace silo::dem {

double disc_mass(double density, double d) { return density * std::numbers::pi * d * d / 4.0; }

namespace {

// Damping of one pair type: exactly one of cn and restitution; cs or cs_ratio.
void read_pair(const Scene& s, const std::string& t, ContactLaw law, const std::string& damping_mass, double m_eff_mean,
               PairProperties* p, double* e_report, double* cn_report) {
  const std::string k = "dem.contact." + t + ".";
  p->kn = s.number(k + "kn");
  p->ks = s.number(k + "ks");
  p->mu = s.number(k + "mu");
  p->mu_roll = s.number(k + "rolling_friction");
  const bool has_cn = s.has(k + "cn"), has_e = s.has(k + "restitution");
  if (has_cn == has_e)
    throw s.error(has_cn ? k + "restitution" : k + "kn", "give the normal damping of " + t + " contacts either as " +
                                                             k + "cn or as " + k + "restitution, exactly one of them");
  if (s.has(k + "cs") && s.has(k + "cs_ratio"))
    throw s.error(k + "cs_ratio", "give " + k + "cs or " + k + "cs_ratio, not both");
  if (has_e) {
    const double e = s.number(k + "restitution");
    *e_report = e;
    *cn_report = damping_from_restitution(e, m_eff_mean, p->kn);
    if (law == ContactLaw::kHertzMindlin) {
      p->hertz_beta = hertz_beta_from_restitution(e);
    } else if (damping_mass == "pair") {
      p->zeta = damping_ratio_from_restitution(e);
      p->cs_over_cn = s.has(k + "cs_ratio") ? s.number(k + "cs_ratio") : 0.0;
      if (s.has(k + "cs"))
        throw s.error(k + "cs",
                      "with per-pair damping (dem.contact.damping_mass = \"pair\") the "
                      "tangential damping is a ratio: use " +
                          k + "cs_ratio");
    } else {
      p->cn = *cn_report;
    }
    if (p->zeta == 0.0)
      p->cs = s.has(k + "cs") ? s.number(k + "cs") : (s.has(k + "cs_ratio") ? s.number(k + "cs_ratio") * p->cn : 0.0);
  } else {
    if (law == ContactLaw::kHertzMindlin)
      throw s.error(k + "cn", "Hertz-Mindlin damping is given as a restitution: use " + k + "restitution");
    p->cn = s.number(k + "cn");
    p->cs = s.has(k + "cs") ? s.number(k + "cs") : (s.has(k + "cs_ratio") ? s.number(k + "cs_ratio") * p->cn : 0.0);
    *cn_report = p->cn;
    *e_report = restitution_from_damping(p->cn, m_eff_mean, p->kn);
  }
}

// The scene's particles and contacts replaced by a disc material file (dem.discs_file): the law
// of the virtual lab, linear with per-pair restitution (disc_material.hpp).
void apply_disc_material(const Scene& s, DemOptions& o) {
  const std::filesystem::path p = s.file_path("dem.discs_file");
  if (!std::filesystem::exists(p))
    throw s.error("dem.discs_file", "an existing discs file ([discs] table, as silo calibrate writes); " + p.string() +
                                        " does not exist");
  o.discs = read_disc_material_toml(p);
  o.discs_file = p;
  o.density = o.discs.density;
  o.sizes = o.discs.sizes();
  EngineConfig& e = o.engine;
  e.law = ContactLaw::kLinear;
  e.pp = particle_pair(o.discs);
  e.pw = wall_pair(o.discs);
  const double m_mean = disc_mass(o.density, o.sizes.mean_diameter);
  o.pp_restitution = o.pw_restitution = o.discs.restitution;
  o.pp_cn_mean = damping_from_restitution(o.discs.restitution, 0.5 * m_mean, e.pp.kn);
  o.pw_cn_mean = damping_from_restitution(o.discs.restitution, m_mean, e.pw.kn);
}

// The contacts a scene states itself: the law, each pair type's stiffness, friction and damping,
// the rolling resistance, and Hertz-Mindlin's moduli.
void read_scene_contacts(const Scene& s, DemOptions& o) {
  EngineConfig& e = o.engine;
  const std::string law = s.string("dem.contact.law");
  e.law = law == "hertz_mindlin" ? ContactLaw::kHertzMindlin : ContactLaw::kLinear;
  const std::string dm = s.string("dem.contact.damping_mass");
  const double m_mean = disc_mass(o.density, o.sizes.mean_diameter);
  read_pair(s, "pp", e.law, dm, 0.5 * m_mean, &e.pp, &o.pp_restitution, &o.pp_cn_mean);
  read_pair(s, "pw", e.law, dm, m_mean, &e.pw, &o.pw_restitution, &o.pw_cn_mean);
  for (PairProperties* p : {&e.pp, &e.pw}) {
    p->roll_k_factor = s.number("dem.contact.rolling_stiffness_factor");
    p->roll_eta = s.number("dem.contact.rolling_damping");
  }
  if (e.law == ContactLaw::kHertzMindlin) {
    if (!s.has("dem.contact.youngs_modulus"))
      throw s.error("dem.contact.law", "hertz_mindlin needs dem.contact.youngs_modulus");
    const double E = s.number("dem.contact.youngs_modulus"), nu = s.number("dem.contact.poisson_ratio");
    // Equal particles, rigid walls (hertz_mindlin.hpp).
    e.pp.e_star = E / (2.0 * (1.0 - nu * nu));
    e.pw.e_star = E / (1.0 - nu * nu);
    e.pp.g_star = E / (4.0 * (2.0 - nu) * (1.0 + nu));
    e.pw.g_star = E / (2.0 * (2.0 - nu) * (1.0 + nu));
  }
}

}  // namespace

DemOptions dem_options(const Scene& s) {
  DemOptions o;
  o.silo.width = s.number("geometry.width");
  o.silo.height = s.number("geometry.height");
  o.silo.outlet_width = s.number("geometry.outlet_width");
  if (s.string("geometry.bottom") == "hopper") {
    o.silo.hopper_height = s.number("geometry.hopper_height");
    if (o.silo.hopper_height >= o.silo.height) throw s.error("geometry.hopper_height", "below geometry.height");
  }
  if (o.silo.outlet_width >= o.silo.width) throw s.error("geometry.outlet_width", "narrower than geometry.width");
  if (s.number("geometry.outlet_offset") != 0.0)
    throw s.error("geometry.outlet_offset",
                  "0 in a DEM scene (the DEM silo's outlet is centred; an eccentric outlet "
                  "runs in the FEM and the analytic stage)");
  if (s.string("geometry.shape") != "plane") throw s.error("geometry.shape", "\"plane\" for DEM scenes (discs are 2D)");

  o.count = s.integer("dem.particles.count");
  o.density = s.number("dem.particles.density");
  o.sizes.mean_diameter = s.number("dem.particles.diameter");
  o.sizes.cov = s.number("dem.particles.cov");
  o.sizes.truncation = s.number("dem.particles.truncation");
  if (o.sizes.cov * o.sizes.truncation >= 1.0)
    throw s.error("dem.particles.cov", "cov * truncation < 1 (a positive smallest diameter)");

  EngineConfig& e = o.engine;
  e.gravity = s.number("dem.gravity");
  // A discs file replaces the scene's contact keys, so they are not read (nor required) then.
  if (!s.string("dem.discs_file").empty())
    apply_disc_material(s, o);
  else
    read_scene_contacts(s, o);
  o.pp_contact_duration =
      linear_contact_duration(0.5 * disc_mass(o.density, o.sizes.mean_diameter), e.pp.kn, o.pp_cn_mean);

  e.overlap_warn = s.number("dem.safety.overlap_warn");
  e.overlap_stop = s.number("dem.safety.overlap_stop");
  if (e.overlap_stop <= e.overlap_warn) throw s.error("dem.safety.overlap_stop", "above dem.safety.overlap_warn");
  const double v_fall = std::sqrt(2.0 * e.gravity * (o.silo.height + s.number("dem.fill.band_height")));
  e.speed_limit = s.has("dem.safety.speed_limit") ? s.number("dem.safety.speed_limit")
                                                  : 10.0 * (v_fall + s.number("dem.fill.inlet_speed"));
  e.skin = s.number("dem.neighbor.skin") * o.sizes.mean_diameter;
  e.adaptive_skin = s.boolean("dem.neighbor.adaptive_skin");

  const double d_min = o.sizes.min_diameter();
  o.dt_critical = critical_time_step(e, disc_mass(o.density, d_min), 0.5 * d_min);
  const double max_fraction = 0.3;
  if (s.has("dem.time_step.dt")) {
    e.dt = s.number("dem.time_step.dt");
    o.dt_fraction = e.dt / o.dt_critical;
    if (o.dt_fraction > max_fraction) {
      std::ostringstream os;
      os << "at most " << max_fraction << " of the critical step sqrt(m_min/k_max) = " << o.dt_critical
         << " s, i.e. dt <= " << max_fraction * o.dt_critical << " s (this dt is " << o.dt_fraction << " of it)";
      throw s.error("dem.time_step.dt", os.str());
    }
  } else {
    if (!o.discs_file.empty())
      o.dt_fraction = o.discs.time_step_fraction;
    else
      o.dt_fraction = s.number("dem.time_step.fraction");
    e.dt = o.dt_fraction * o.dt_critical;
  }
  // Rolling stiffness also bounds the step: dt < 2 sqrt(I/k_r) (docs/models.md).
  if (e.pp.mu_roll > 0 || e.pw.mu_roll > 0) {
    const double r = 0.5 * d_min, m = disc_mass(o.density, d_min), inertia = 0.5 * m * r * r;
    for (const PairProperties* p : {&e.pp, &e.pw}) {
      const double kr = p->roll_k_factor * p->kn * p->mu_roll * p->mu_roll * r * r;
      if (kr > 0 && e.dt > max_fraction * 2.0 * std::sqrt(inertia / kr))
        throw s.error("dem.contact.rolling_stiffness_factor",
                      "a rolling stiffness whose step 2 sqrt(I/k_r) stays above dt / " + std::to_string(max_fraction));
    }
  }

  const std::string src = s.string("dem.fill.source");
  o.source =
      src == "packing" ? FillSource::kPacking : (src == "checkpoint" ? FillSource::kCheckpoint : FillSource::kFeed);
  if (o.source == FillSource::kCheckpoint) {
    if (s.string("dem.fill.checkpoint_file").empty())
      throw s.error("dem.fill.source", "a dem.fill.checkpoint_file with source = \"checkpoint\"");
    o.checkpoint_file = s.file_path("dem.fill.checkpoint_file");
  }
  o.snapshot_interval = s.number("dem.output.snapshot_interval");
  o.write_checkpoint = s.boolean("dem.output.checkpoint");
  if (o.source == FillSource::kPacking) {
    if (s.string("dem.fill.packing_file").empty())
      throw s.error("dem.fill.source", "a dem.fill.packing_file with source = \"packing\"");
    o.packing_file = s.file_path("dem.fill.packing_file");
  }
  FillOptions& f = o.fill;
  f.slot_width = s.number("dem.fill.slot_fraction") * o.silo.width;
  f.slot_height = s.has("dem.fill.slot_height") ? s.number("dem.fill.slot_height") : o.silo.height;
  f.band_height = s.number("dem.fill.band_height");
  f.inlet_speed = s.number("dem.fill.inlet_speed");
  f.feed_rate = s.number("dem.fill.feed_rate");
  if (s.boolean("dem.fill.feed_hopper")) {
    f.hopper_height =
        s.has("dem.fill.feed_hopper_height") ? s.number("dem.fill.feed_hopper_height") : 2.0 * f.band_height;
    if (f.hopper_height < f.band_height)
      throw s.error("dem.fill.feed_hopper_height", "at least dem.fill.band_height = " + std::to_string(f.band_height) +
                                                       " m (the batches are placed inside the feed hopper)");
    f.hopper_angle_deg = s.number("dem.fill.feed_hopper_angle");
  }
  f.density = o.density;
  f.ke_fraction = s.number("dem.settle.ke_fraction");
  f.check_interval = s.number("dem.settle.check_interval");
  f.min_settle_time = s.number("dem.settle.min_time");
  f.max_time = s.number("dem.settle.max_time");
  o.extra_steps = s.integer("dem.run.steps");

  o.wall_pressure = s.boolean("dem.probes.wall_pressure");
  o.moving_average_count = static_cast<int>(s.integer("dem.probes.moving_average_count"));
  o.kernel_width = s.number("dem.probes.kernel_width") * o.sizes.mean_diameter;
  o.profile_spacing = s.number("dem.probes.profile_spacing") * o.sizes.mean_diameter;
  o.surface_bin = s.number("dem.probes.surface_bin") * o.sizes.mean_diameter;
  o.janssen_fit = s.boolean("dem.probes.janssen_fit");
  o.average_samples = static_cast<int>(s.integer("dem.probes.average_samples"));
  o.average_periods = s.number("dem.probes.average_periods");
  return o;
}

}  // namespace silo::dem
