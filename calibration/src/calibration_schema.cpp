// Keys of a calibration scene, one function per group. The defaults are the benchmark's Table 1
// targets (Rotter et al. 1998: phi_i = 35 deg, phi_w = 18 deg, phi_r = 35 deg; K0 only if given,
// Jaky's 1 - sin 35 deg = 0.426 being the usual value), tolerances of 1 deg and 0.02 and a budget
// of 60 runs (docs/calibration.md).
#include "silo/calibration/calibration_schema.hpp"

#include <cmath>

#include <fmt/format.h>

#include "silo/calibration/sequential_confirmation.hpp"

namespace silo::calibration {

const std::vector<std::string>& dem_micro_parameter_names() {
  static const std::vector<std::string> names = {"friction", "wall_friction", "rolling_resistance", "stiffness"};
  return names;
}

namespace {

// The kind of calibration: its direction, its forward model and its search.
void add_run_keys(Schema& s) {
  s.declare({
      string_key("calibration.direction", "inverse", {"inverse", "forward"},
                 "inverse: search micro parameters reaching [targets]; forward: measure the macro "
                 "parameters of the [parameters] lower bounds"),
      string_key("calibration.model", "dem_virtual_lab", {"dem_virtual_lab", "disc_surrogate"},
                 "forward model: the DEM virtual tests, or the cheap disc surrogate (pipeline tests)"),
      input_file_key("calibration.dem_scene",
                     "DEM scene (kind dem, path relative to this file) whose particles (dem.particles: "
                     "diameter, cov, truncation, density) and contact law (dem.contact: pp restitution, "
                     "ks/kn, pw kn/pp kn, rolling factor and damping; dem.time_step.fraction) the virtual "
                     "lab uses; its friction and kn are the [parameters]. Empty: the Table 3 particles"),
      string_key("calibration.search", "joint", {"joint", "decoupled"},
                 "inverse search: joint (all parameters and targets at once, the full lab plan of the "
                 "targets), or decoupled (friction and rolling_resistance for phi_i, phi_r and k0 on "
                 "biaxial, heap, oedometer; then wall_friction for phi_w on the wall shear alone)"),
  });
}

// The loading of the biaxial and oedometer tests and the material they write.
void add_lab_loading_keys(Schema& s) {
  using D = Dimension;
  s.declare({
      number_list_key("calibration.confining_stresses", std::vector<double>{50e3, 100e3, 200e3}, D::kPressure,
                      "(0, inf)", "biaxial confining stresses sigma_3 (at least 3 with fit_cohesion, else at least 1)"),
      number_key("calibration.oedometer_stress", 200e3, D::kPressure, "[0, inf)",
                 "oedometer: largest vertical stress (0: no oedometer)"),
      number_key("calibration.density_stress", 0.0, D::kPressure, "[0, inf)",
                 "oedometer stress at which the material's bulk density (particle density x solid fraction) is "
                 "measured, at most oedometer_stress (0: the first loading point, about 0.05 oedometer_stress: "
                 "a poured silo fill is loose, its low-stress state is the honest one)"),
      number_key("calibration.bulk_density", kDerived, D::kDensity, "(0, 2.0e4]",
                 "a measured bulk density that replaces the virtual lab's in the material written (kg/m^3; "
                 "unset: the oedometer's value)"),
      string_key(
          "calibration.poisson_from", "k_fill", {"k_fill", "k_fill_loaded", "k0", "biaxial", "deposition"},
          "Poisson's ratio of the material written: k_fill = K_fill / (1 + K_fill) from the fill test (when it "
          "ran; else as k0), so that the FEM's elastic uniaxial strain reproduces the lateral ratio a silo fill "
          "locks in (docs/calibration.md); k0 = K0 / (1 + K0) from the oedometer (when it ran); biaxial = the "
          "initial volumetric slope of the biaxial tests; k_fill_loaded = as k_fill below the loaded fill test's "
          "transition stress and k_fill_loaded / (1 + k_fill_loaded) above it (needs calibration.fill_silo_height > 0; "
          "on exercise 2 it left the FEM lower than the DEM silo, bench/fill_test_results.md); deposition = the "
          "biaxial's nu, and K_fill (else K0) written as the material's deposition_ratio: the FEM's cross-anisotropic "
          "elasticity then has the discs' constrained and shear moduli and the fill's lateral ratio "
          "(docs/calibration.md)"),
  });
}

// The fill test: a small silo filled as the silo is (fill_loading.hpp).
void add_fill_test_keys(Schema& s) {
  using D = Dimension;
  s.declare({
      boolean_key(
          "calibration.fill_test", false,
          "run the fill test: a small silo of the silo's walls filled at the silo's impact speed and feed flux, "
          "settled; outputs k_fill (lateral pressure ratio, slice equilibrium), mu_fill (developed wall friction), "
          "fill_density, fill_height and fill_width (the settled column, for the FEM's "
          "fem.loading.agitated_depth_from)"),
      number_key("calibration.fill_drop_height", 15.0, D::kLength, "[0, 1000]",
                 "fill test: the silo's drop from the filling slot to the surface at mid-filling (exercise 2: slot at "
                 "25 m, a 20 m fill: 15 m); silo pipeline sets it from its dem_fill scene"),
      number_key("calibration.fill_inlet_speed", 5.0, D::kVelocity, "[0, 100]",
                 "fill test: the silo's inlet speed (dem.fill.inlet_speed)"),
      number_key("calibration.fill_feed_flux", 2667.0, "(0, 1e6]",
                 "fill test: the silo's feed rate per slot width, kg/s per m of slot per m of thickness "
                 "(exercise 2: 4000 kg/s/m through 1.5 m)"),
      number_key(
          "calibration.fill_silo_height", 0.0, D::kLength, "[0, 1000]",
          "fill test: the silo's fill height; above the test's own, the settled test is loaded further by gravity "
          "steps up to this height's weight, outputs k_fill_loaded (incremental lateral ratio), "
          "fill_transition_stress and mu_fill_loaded, and the material's Poisson's ratio steps to "
          "k_fill_loaded / (1 + k_fill_loaded) above that stress; 0: no loading. silo pipeline sets it from its "
          "dem_fill scene"),
      integer_key("calibration.fill_particles", 2000, "[100, 100000]",
                  "fill test: discs of the small silo (2000 fill about 0.8 widths of 50 d at 0.8 solid fraction)"),
      number_key(
          "calibration.fill_width", 50.0, "[6, 1000]",
          "fill test: width of the small silo, mean diameters (the lateral ratio falls with it: 1.00 / 0.96 / 0.92 at "
          "15 / 30 / 50 d for the Table 3 cobbles, bench/fill_test_results.md; 50 d: the benchmark silos' W / d)"),
  });
}

// The specimens of the virtual tests and how each test is read.
void add_specimen_keys(Schema& s) {
  using D = Dimension;
  s.declare({
      number_list_key("calibration.wall_normal_stresses", std::vector<double>{25e3, 50e3, 100e3}, D::kPressure,
                      "(0, inf)", "wall shear: normal stresses on the strip (at least 1)"),
      boolean_key("calibration.heap", true, "run the heap (angle of repose) test"),
      boolean_key("calibration.fit_cohesion", false,
                  "Mohr-Coulomb envelope of the biaxial series: false fits phi with c = 0 (cohesionless, the "
                  "material the FEM gets); true fits c too (a check: see bench/calibration_envelope_results.md)"),
      integer_key("calibration.specimen_particles", 400, "[50, 100000]",
                  "discs of the biaxial and oedometer specimens"),
      integer_key("calibration.shear_particles", 300, "[50, 100000]", "discs of the wall-shear specimen"),
      integer_key("calibration.heap_particles", 300, "[200, 100000]",
                  "discs of the poured heap (fewer than 200 under-read the angle of repose)"),
      string_key("calibration.heap_fit", "flanks", {"flanks", "combined"},
                 "heap: reading of the settled surface; flanks: each flank fitted on its own over the band, the "
                 "two angles averaged; combined: both flanks against |x - x_apex| (the reading before "
                 "bench/calibration_heap_results.md)"),
      number_list_key("calibration.heap_fit_band", std::vector<double>{0.2, 0.8}, "[0, 1]",
                      "heap: [low, high] fractions of the apex height between which the flanks are fitted (the apex "
                      "cap and the toe excluded)"),
      integer_key("calibration.heaps_per_test", 1, "[1, 1000]",
                  "heap: heaps poured per seed, their mean angle is the seed's reading (the scatter of one heap of a "
                  "few hundred discs is 2-3 deg, bench/calibration_heap_results.md)"),
      number_key("calibration.max_axial_strain", 0.12, "(0, 0.5)", "biaxial: end of the test"),
      number_key("calibration.peak_stop_strain", 0.0, "[0, 0.5)",
                 "biaxial: stop this much strain past the largest deviator (at least 3 % strain); 0: run to "
                 "max_axial_strain (only phi_i is meaningful when stopped early)"),
      number_key("calibration.servo_integral", 0.05, "[0, 0.5]",
                 "biaxial: integral gain of the confining servo (0.05 holds sigma_xx within a few % of sigma3; 0: "
                 "proportional only, the servo of dem-lab/4, which lets sigma_xx rise to 1.5-2 sigma3 with the "
                 "specimen's width, bench/calibration_table1_results.md \"Specimen size\")"),
      number_key("calibration.shear_displacement", 6.0, "(0, 100]",
                 "wall shear: travel along the strip, mean diameters"),
  });
}

// The inverse search: its budget, its local method, its confirmation and its stop rules.
void add_search_keys(Schema& s) {
  using D = Dimension;
  s.declare({
      integer_key("calibration.seeds_per_point", 3, "[1, 100]",
                  "K: runs averaged per point, seeds scene.seed .. scene.seed + K - 1 (common random numbers)"),
      integer_key("calibration.max_forward_runs", 60, "[1, 1e6]", "budget of new (uncached) forward runs"),
      integer_key("calibration.global_points", -1, "[-1, 1e5]",
                  "Latin-hypercube start points; -1: 2 d + 1 for d free parameters; 0: none"),
      string_key("calibration.local_method", "bobyqa", {"bobyqa", "neldermead", "sbplx", "cobyla", "response_surface"},
                 "local method: NLopt derivative-free (LN_BOBYQA, LN_NELDERMEAD, LN_SBPLX, LN_COBYLA) or the "
                 "noise-aware response-surface search (seed-level linear fits, trust region; inverse_calibration.hpp)"),
      integer_key("calibration.surface_max_points", 0, "[0, 1000]",
                  "response_surface: at most this many points per search (each seeds_per_point runs); 0: 3 d + 2"),
      integer_key("calibration.confirm_seeds", 0, "[0, 1000]",
                  "after the search, the chosen point is re-run over this many seeds (0 or <= seeds_per_point: none); "
                  "with confirm_step > 0 it is the most a sequential confirmation adds up to"),
      integer_key(
          "calibration.confirm_step", 0, "[0, 100]",
          "> 0: sequential confirmation, this many seeds added per look until every target is decided "
          "(reached: |miss| + z se <= tol; not reached: |miss| - z se > tol), confirm_seeds are in, or the budget "
          "or max_wall_seconds runs out; 0: a fixed confirmation over confirm_seeds"),
      number_key("calibration.max_wall_seconds", 0.0, D::kTime, "[0, inf)",
                 "wall-clock limit of the search and confirmation: a confirmation look that would pass it is not "
                 "started; 0: none"),
      number_key("calibration.xtol", 1e-3, "(0, 0.5]",
                 "local convergence: step below this fraction of each parameter range"),
      integer_key("calibration.stall_points", 10, "[2, 1000]",
                  "noise stop: best objective improved less than its seed-scatter error over this many points"),
      boolean_key("calibration.stop_when_reached", true, "stop as soon as every target is within tolerance"),
  });
}

// The files a calibration writes.
void add_output_keys(Schema& s) {
  s.declare({
      string_key("calibration.cache_file", "calibration_cache.jsonl",
                 "every forward run, keyed by a hash of its inputs; reruns read it (relative to the output folder)"),
      string_key("calibration.material_output", "material.toml",
                 "the calibrated macro material ([material] table for the FEM)"),
  });
}

// The micro parameters' ranges (dem_micro_parameter_names).
void add_parameter_keys(Schema& s) {
  using D = Dimension;
  s.declare({
      number_list_key("parameters.friction", std::vector<double>{0.1, 1.0}, "[0, 10]",
                      "particle-particle sliding friction mu: [lower, upper]"),
      number_list_key("parameters.wall_friction", std::vector<double>{0.05, 1.0}, "[0, 10]",
                      "particle-wall sliding friction mu_w: [lower, upper]"),
      number_list_key("parameters.rolling_resistance", std::vector<double>{0.0, 0.0}, "[0, 1]",
                      "rolling resistance coefficient mu_r: [lower, upper]; [0, 0]: none"),
      number_list_key("parameters.stiffness", std::vector<double>{1e6, 1e6}, D::kStiffness, "(0, inf)",
                      "normal contact stiffness k_n: [lower, upper], searched in log space; equal: fixed"),
  });
}

// The macroscopic targets of an inverse calibration.
void add_target_keys(Schema& s) {
  using D = Dimension;
  s.declare({
      number_key("targets.phi_i", kDerived, D::kAngle, "(0, 90)",
                 "target angle of internal friction (Table 1: 35 deg)"),
      number_key("targets.phi_w", kDerived, D::kAngle, "(0, 90)", "target wall friction angle (Table 1: 18 deg)"),
      number_key("targets.phi_r", kDerived, D::kAngle, "(0, 90)", "target angle of repose (Table 1: 35 deg)"),
      number_key("targets.k0", kDerived, "(0, 10]", "target K0 (oedometer)"),
      number_key(
          "targets.k_fill", kDerived, "(0, 10]",
          "target lateral pressure ratio of the fill test (needs calibration.fill_test = true; the test depends on "
          "every micro parameter, wall friction included, so not with calibration.search = \"decoupled\")"),
  });
}

// When a target counts as reached: tolerances and the seed-scatter interval.
void add_verdict_keys(Schema& s) {
  using D = Dimension;
  s.declare({
      number_key("targets.angle_tolerance", 1.0, D::kAngle, "(0, inf)",
                 "a friction-angle target is reached within this"),
      number_key("targets.k_tolerance", 0.02, "(0, inf)", "a K target is reached within this"),
      number_key(
          "targets.se_multiple", 2.0, "[0, 10]",
          "a target is reached when |mean - target| + se_multiple x (standard error of the seed mean) is "
          "within its tolerance (2: the whole 2-se interval inside the band; 0: the plain |mean - target| rule); "
          "with targets.interval = \"student_t\" the normal level of a t multiple, and with a sequential "
          "confirmation the one-look level its per-look z is raised to (calibration.confirm_boundary)"),
      string_key("targets.interval", "student_t", {"student_t", "normal"},
                 "student_t: the se of a seed mean is estimated from its seeds, so se_multiple is taken as the normal "
                 "level of a Student t multiple at seeds - 1 dof (2.52 for z = 2 at 7 seeds; Student 1908); normal: "
                 "se_multiple itself"),
      string_key(
          "calibration.confirm_boundary", "pocock", {"pocock", "repeated"},
          "sequential confirmation: pocock raises the per-look z so that a wrong verdict over all the looks is as "
          "likely as one look at targets.se_multiple (2.70 for z = 2 and looks 3, 5, ..., 29, 30; Pocock 1977); "
          "repeated: se_multiple at every look (a true mean on the band's edge is then read as reached 10-18 % of "
          "the time, bench/calibration_sequential_results.md)"),
  });
}

}  // namespace

// Key order is the order `silo schema` and `silo check` print.
void add_calibration_schema(Schema& s) {
  add_run_keys(s);
  add_lab_loading_keys(s);
  add_fill_test_keys(s);
  add_specimen_keys(s);
  add_search_keys(s);
  add_output_keys(s);
  add_parameter_keys(s);
  add_target_keys(s);
  add_verdict_keys(s);

  s.add_kind({"calibration",
              {"scene", "calibration", "parameters", "targets"},
              "DEM virtual lab and calibration of macroscopic parameters (Ceres fits, NLopt search)"});
}

InverseCalibrationOptions inverse_options_from_scene(const Scene& sc) {
  InverseCalibrationOptions o;
  for (const auto& name : dem_micro_parameter_names()) {
    const std::string key = "parameters." + name;
    const auto& b = sc.number_list(key);
    if (b.size() != 2 || !(b[0] <= b[1])) throw sc.error(key, "two numbers [lower, upper] with lower <= upper");
    MicroParameter p;
    p.name = name;
    p.lower = b[0];
    p.upper = b[1];
    p.log_scale = name == "stiffness";
    o.parameters.push_back(p);
  }
  const double at = sc.number("targets.angle_tolerance");
  const double kt = sc.number("targets.k_tolerance");
  for (const char* t : {"phi_i", "phi_w", "phi_r"})
    if (sc.has(std::string("targets.") + t)) o.targets.push_back({t, sc.number(std::string("targets.") + t), at, at});
  if (sc.has("targets.k0")) o.targets.push_back({"k0", sc.number("targets.k0"), kt, kt});
  if (sc.has("targets.k_fill")) {
    if (!sc.boolean("calibration.fill_test"))
      throw sc.error("targets.k_fill", "a k_fill target needs calibration.fill_test = true");
    if (sc.string("calibration.search") == "decoupled")
      throw sc.error("targets.k_fill",
                     "no k_fill target with calibration.search = \"decoupled\" (the fill test "
                     "depends on the wall friction, which the decoupled search sets last)");
    o.targets.push_back({"k_fill", sc.number("targets.k_fill"), kt, kt});
  }
  for (auto& t : o.targets) t.se_multiple = sc.number("targets.se_multiple");
  // A wall rougher than the solid is sheared inside the solid, next to the wall: the wall
  // friction a wall shear test measures is at most phi_i, so such a pair cannot be reached (and
  // the hopper theories downstream refuse it, core/hopper.cpp).
  if (sc.has("targets.phi_w") && sc.has("targets.phi_i") && sc.number("targets.phi_w") > sc.number("targets.phi_i"))
    throw sc.error("targets.phi_w", fmt::format("at most targets.phi_i = {} deg (allowed: phi_w <= phi_i: a wall "
                                                "rougher than the solid shears inside the solid)",
                                                sc.number("targets.phi_i")));
  if (o.targets.empty() && sc.string("calibration.direction") == "inverse")
    throw sc.error("targets.phi_i", "at least one of targets.phi_i, phi_w, phi_r, k0 for an inverse calibration");
  o.seeds_per_point = static_cast<int>(sc.integer("calibration.seeds_per_point"));
  o.base_seed = static_cast<std::uint64_t>(sc.integer("scene.seed"));
  o.max_forward_runs = static_cast<int>(sc.integer("calibration.max_forward_runs"));
  o.global_points = static_cast<int>(sc.integer("calibration.global_points"));
  o.design_seed = o.base_seed;
  o.local_method = parse_local_method(sc.string("calibration.local_method"));
  o.xtol = sc.number("calibration.xtol");
  o.stall_points = static_cast<int>(sc.integer("calibration.stall_points"));
  o.stop_when_reached = sc.boolean("calibration.stop_when_reached");
  o.surface_max_points = static_cast<int>(sc.integer("calibration.surface_max_points"));
  o.confirm_seeds = static_cast<int>(sc.integer("calibration.confirm_seeds"));
  o.confirm_step = static_cast<int>(sc.integer("calibration.confirm_step"));
  o.max_wall_seconds = sc.number("calibration.max_wall_seconds");
  const bool student_t = sc.string("targets.interval") == "student_t";
  for (auto& t : o.targets) t.student_t = student_t;
  // Every look of a sequential confirmation is a chance to stop on a lucky mean: the targets' z is
  // raised once, here, so that the search's own verdicts, the confirmation and the report judge
  // with the same number. The looks are those of one confirmation from K seeds (a later block's
  // confirmation starts at its cached seeds: fewer looks, so this z is conservative there).
  const auto looks = confirmation_looks(o.seeds_per_point, o.confirm_step, o.confirm_seeds);
  // Every target has the scene's one se_multiple and interval: one Monte Carlo (about 0.1 s).
  const double z = sc.number("targets.se_multiple");
  if (o.confirm_step > 0 && o.confirm_seeds > o.seeds_per_point && looks.size() > 1 && z > 0.0 &&
      sc.string("calibration.confirm_boundary") == "pocock") {
    const double z_look = pocock_look_z(looks, z, student_t);
    for (auto& t : o.targets) t.se_multiple = z_look;
  }
  return o;
}

}  // namespace silo::calibration
