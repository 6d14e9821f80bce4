#include "silo/dem/dem_schema.hpp"
#include "silo/dem/discharge_schema.hpp"

#include <string>

namespace silo::dem {

namespace {

void pair_keys(Schema& s, const std::string& t, const std::string& what, double kn, double mu) {
  using D = Dimension;
  const std::string k = "dem.contact." + t + ".";
  s.declare({
      number_key(k + "kn", kn, D::kStiffness, "(0, inf)",
                 "normal contact stiffness K_n, " + what + " (Table 2: 1e6 pp, 1.5e6 pw)"),
      number_key(k + "ks", 0.1 * kn, D::kStiffness, "[0, inf)",
                 "tangential contact stiffness K_s, " + what + " (usually K_n/10)"),
      number_key(k + "mu", mu, "[0, 10]", "Coulomb friction coefficient, " + what),
      number_key(k + "cn", kDerived, D::kDamping, "[0, inf)",
                 "normal damping C_n, constant; give this or restitution (the run reports the other)"),
      number_key(k + "restitution", kDerived, "(0, 1]",
                 "coefficient of restitution e; c_n = 2 zeta sqrt(m_eff K_n), zeta = -ln e/sqrt(pi^2 + ln^2 e)"),
      number_key(k + "cs", kDerived, D::kDamping, "[0, inf)", "tangential damping C_s, constant (default 0)"),
      number_key(k + "cs_ratio", kDerived, "[0, 10]",
                 "tangential damping as a fraction of the normal damping (instead of cs)"),
      number_key(k + "rolling_friction", 0.0, "[0, 1]",
                 "rolling friction mu_r of the EPSD rolling resistance (Ai et al. 2011); 0 = off, no cost"),
  });
}

}  // namespace

void add_dem_schema(Schema& s) {
  using D = Dimension;
  s.declare({
      integer_key("dem.particles.count", 10000, "[1, 5e6]", "number of discs (rods of unit length)"),
      number_key("dem.particles.density", 1607.0, D::kDensity, "(0, inf)",
                 "particle density (Table 2: 1190, Table 3: 1607 kg/m^3)"),
      number_key("dem.particles.diameter", 0.1, D::kLength, "(0, inf)", "mean diameter (1A: 0.01 m)"),
      number_key("dem.particles.cov", 0.0, "[0, 0.5]",
                 "coefficient of variation of the normal diameter distribution (Table 2: 0.05, Table 3: 0.2)"),
      number_key("dem.particles.truncation", 2.0, "[0, 5]",
                 "the distribution is truncated at mean +- truncation standard deviations (redrawn beyond)"),

      input_file_key(
          "dem.discs_file",
          "disc material TOML ([discs] table, as silo calibrate writes beside its macro material), relative to the "
          "scene; replaces dem.particles.density, diameter, cov, truncation, every dem.contact key (linear law, "
          "per-pair restitution) and dem.time_step.fraction, so the silo runs the discs the virtual lab measured"),
      number_key("dem.gravity", 9.81, D::kAcceleration, "[0, inf)", "gravity, along -z"),
      string_key("dem.contact.law", "linear", {"linear", "hertz_mindlin"},
                 "linear spring-dashpot with tangential spring and Coulomb cap, or Hertz-Mindlin (sphere law "
                 "on discs, see hertz_mindlin.hpp)"),
      string_key("dem.contact.damping_mass", "pair", {"pair", "mean"},
                 "with a restitution: pair = each pair's own m_eff (same e for all pairs), mean = one "
                 "constant c_n from the mean-size pair"),
  });
  pair_keys(s, "pp", "particle-particle", 1e6, 0.43);
  pair_keys(s, "pw", "particle-wall", 1.5e6, 0.33);
  s.declare({
      number_key("dem.contact.youngs_modulus", kDerived, D::kPressure, "(0, inf)",
                 "Young's modulus E of the particles (hertz_mindlin); walls rigid"),
      number_key("dem.contact.poisson_ratio", 0.3, "[0, 0.5)", "Poisson's ratio (hertz_mindlin)"),
      number_key("dem.contact.rolling_stiffness_factor", 2.25, "(0, 100]",
                 "k_r = factor K_n mu_r^2 R_r^2 (2.25 is the 3D value of LIGGGHTS; calibrate in 2D)"),
      number_key("dem.contact.rolling_damping", 0.0, "[0, 1]",
                 "rolling damping ratio eta_r (keep small: it weakens the material)"),

      number_key("dem.time_step.fraction", 0.15, "(0, 0.3]",
                 "time step as a fraction of the critical step sqrt(m_min/k_max); refused above 0.3"),
      number_key("dem.time_step.dt", kDerived, D::kTime, "(0, inf)",
                 "explicit time step instead of the fraction; refused above 0.3 sqrt(m_min/k_max)"),
      number_key("dem.neighbor.skin", 0.3, "(0, 5]",
                 "Verlet skin in mean diameters (lists are rebuilt when a particle has moved skin/2)"),
      boolean_key("dem.neighbor.adaptive_skin", true,
                  "true: particles much faster than the median (max(v_max/4, 2 v_median)) get a proportionally "
                  "wider skin, at most 4 times, so that a falling stream does not set off a rebuild every few steps "
                  "(exact either way; halves the rebuilds of a filling)"),

      string_key("dem.fill.source", "feed", {"feed", "packing", "checkpoint"},
                 "feed: central-chute filling through the feed-hopper slot; packing: start at rest from a CSV "
                 "of x, y, d (dem.fill.packing_file); checkpoint: resume a run (dem.fill.checkpoint_file) and "
                 "run dem.run.steps more"),
      input_file_key("dem.fill.packing_file", "CSV with columns x, y, d (m), '#' comments; relative to the scene file"),
      number_key("dem.fill.slot_fraction", 0.3, "(0, 1]",
                 "feed-hopper slot width as a fraction of W (the benchmark's 0.3 W, centred)"),
      number_key("dem.fill.slot_height", kDerived, D::kLength, "(0, inf)",
                 "height of the slot above the outlet level; default: top of the silo walls"),
      number_key("dem.fill.band_height", 0.4, D::kLength, "(0, inf)",
                 "height of the band above the slot into which each batch of particles is placed"),
      number_key("dem.fill.inlet_speed", 2.0, D::kVelocity, "(0, inf)",
                 "downward speed of the particles leaving the slot"),
      number_key("dem.fill.feed_rate", 0.0, D::kMassRate, "[0, inf)",
                 "feed rate; 0 = as fast as the slot passes them at the inlet speed"),
      boolean_key("dem.fill.feed_hopper", true,
                  "model the feed hopper's walls: two straight walls rising outward from the slot edges (the stream "
                  "leaves through the slot); false: the slot alone, without walls"),
      number_key("dem.fill.feed_hopper_height", kDerived, D::kLength, "(0, inf)",
                 "height of the feed hopper's walls above the slot; default 2 band heights; at least the band height"),
      number_key("dem.fill.feed_hopper_angle", 30.0, "[0, 75]",
                 "angle of the feed hopper's walls from the vertical, degrees (0: a vertical chute)"),
      number_key("dem.settle.ke_fraction", 1e-4, "(0, 1]",
                 "settled when kinetic energy per particle < ke_fraction * m_mean g d_mean"),
      number_key("dem.settle.check_interval", 0.02, D::kTime, "(0, inf)", "simulated time between settling checks"),
      number_key("dem.settle.min_time", 0.5, D::kTime, "[0, inf)",
                 "shortest settling time after the last particle entered"),
      number_key("dem.settle.max_time", 300.0, D::kTime, "(0, inf)",
                 "simulated time limit of filling and settling; past it the run reports 'not settled'"),
      integer_key("dem.run.steps", 0, "[0, inf)",
                  "steps to run after filling (source = feed) or from the packing (source = packing)"),

      number_key("dem.safety.overlap_warn", 0.1, "(0, 1]",
                 "overlap / diameter above which the run warns (counted steps are reported)"),
      number_key("dem.safety.overlap_stop", 0.5, "(0, 2]",
                 "overlap / diameter above which the run stops with a message"),
      number_key("dem.safety.speed_limit", kDerived, D::kVelocity, "(0, inf)",
                 "speed that means a blow-up; default 10 (sqrt(2 g (H + band)) + inlet speed)"),

      boolean_key("dem.probes.wall_pressure", true, "wall normal and shear pressure profiles"),
      integer_key("dem.probes.moving_average_count", 10, "[1, 1000]",
                  "wall contacts per moving-average window (the benchmark's measure: 10)"),
      // Default 3 d: the resolution of the benchmark's moving average over ten wall contacts (a
      // boxcar ~10 d long has a standard deviation of 10 / sqrt(12) = 2.9 d); at 1 d the profile
      // resolves single wall contacts and swings by +-40% with the force chains.
      number_key(
          "dem.probes.kernel_width", 3.0, "(0, 100]",
          "standard deviation of the Gaussian coarse-graining kernel of the wall traction, in mean diameters (cut at 3 "
          "standard deviations); 3 matches the resolution of the 10-contact moving average"),
      number_key("dem.probes.profile_spacing", 0.5, "(0, 100]",
                 "spacing of the coarse-grained profile points, in mean diameters"),
      number_key("dem.probes.surface_bin", 2.0, "(0, 100]", "width of the surface-profile bins, in mean diameters"),
      integer_key("dem.probes.average_samples", 50, "[1, 100000]",
                  "snapshots averaged for wall profiles and the equilibrium check (1: the final state only)"),
      number_key("dem.probes.average_periods", 5.0, "[0, 1e4]",
                 "time spanned by the snapshots, in periods T = 4 H0 sqrt(rho/K_n) of the fill column's "
                 "slowest vertical mode (H0 the fill height): the column's ringing averages out"),
      boolean_key("dem.probes.janssen_fit", true, "fit Janssen's k and mu to the mean profile"),

      number_key("dem.output.snapshot_interval", 0.0, D::kTime, "[0, inf)",
                 "simulated time between particle snapshots (XDMF beside the result, for ParaView); "
                 "0 = the final state only"),
      boolean_key("dem.output.checkpoint", true,
                  "write <result>.checkpoint at the end: a run with dem.fill.source = \"checkpoint\" resumes "
                  "from it exactly"),
      string_key("dem.fill.checkpoint_file", "",
                 "checkpoint to resume from (source = \"checkpoint\"), relative to the scene file; {seed} "
                 "stands for the run's seed (an ensemble keeps <result>.seed-<seed>.checkpoint of each member)"),
  });

  add_discharge_schema(s);
  s.add_kind({"dem",
              {"scene", "geometry", "dem"},
              "2D disc DEM of a silo: filling through a central feed slot (or a given packing), "
              "settling, wall pressures and the filled-state report"});
}

}  // namespace silo::dem
