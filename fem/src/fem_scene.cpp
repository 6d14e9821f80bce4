#include "silo/fem/fem_scene.hpp"

#include "silo/core/units.hpp"

#include "silo/core/macro_material_io.hpp"
#include "silo/core/outlet_offset.hpp"
#include "silo/fem/lade_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

namespace silo::fem {

namespace {
std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}
// Lade's constants: from the fem.material.lade keys (every constant but the attraction required:
// the benchmark gives them all) or from a [lade] file named by fem.material.lade_file, never
// both; none allowed with another model; the cross-key ranges of lade.hpp.
LadeParameters lade_constants(const Scene& s, bool lade) {
  const std::string model = s.string("fem.material.model");
  const bool from_file = !s.string("fem.material.lade_file").empty();
  if (!lade && from_file)
    throw s.error("fem.material.lade_file", "only with fem.material.model = \"lade\" (it is \"" + model + "\")");
  LadeParameters p;
  if (from_file) p = read_lade_file(s.file_path("fem.material.lade_file"));
  for (const LadeKey& k : lade_keys()) {
    const std::string key = std::string("fem.material.lade.") + k.key;
    if (!lade && s.given(key)) throw s.error(key, "only with fem.material.model = \"lade\" (it is \"" + model + "\")");
    if (lade && from_file && s.given(key))
      throw s.error(key, "not with fem.material.lade_file (the constants come from the file; give one or the other)");
    if (lade && !from_file && k.required && !s.given(key))
      throw s.error(
          key,
          "required with fem.material.model = \"lade\" (Lade 1977's constants have no defaults; "
          "Table 1: data/materials/table1_sand_lade.toml, or the keys of data/exercises/ex2_fill_fem_lade.toml)");
    if (lade && !from_file) p.*(k.field) = s.number(key);  // the attraction has its default
  }
  return p;
}

// Lade's model with its constants checked, and the keys it does not read (a Mohr-Coulomb cohesion
// or dilatancy, a macro material, a cross-anisotropic deposition) refused by name.
LadeParameters lade_parameters(const Scene& s, bool lade) {
  LadeParameters p = lade_constants(s, lade);
  if (!lade) return p;
  const LadeParameterError err = lade_parameter_error(p);
  if (!err.key.empty()) throw s.error("fem.material.lade." + err.key, err.allowed);
  if (s.string("fem.analysis") != "fill")
    throw s.error("fem.analysis",
                  "\"fill\" with fem.material.model = \"lade\" (its discharge is not implemented: "
                  "the discharge switches the material to Mohr-Coulomb or Drucker-Prager)");
  if (!s.string("fem.material_file").empty())
    throw s.error("fem.material_file",
                  "\"\" with fem.material.model = \"lade\" (a calibrated macro material "
                  "carries Mohr-Coulomb constants, not Lade's)");
  if (s.number("fem.material.deposition_ratio") > 0.0)
    throw s.error("fem.material.deposition_ratio",
                  "0 with fem.material.model = \"lade\" (Lade's elasticity is "
                  "isotropic)");
  if (s.number("fem.material.cohesion") > 0.0)
    throw s.error("fem.material.cohesion",
                  "0 with fem.material.model = \"lade\" (Lade's model has no cohesion; its counterpart is "
                  "fem.material.lade.attraction, a shift of the principal stresses)");
  if (s.given("fem.material.psi"))
    throw s.error("fem.material.psi",
                  "absent with fem.material.model = \"lade\" (Lade's dilatancy follows from its plastic "
                  "potential, fem.material.lade.potential_s, _r, _t)");
  return p;
}

// geometry.outlet_offset: checked against the width and outlet width, and against the keys
// that need a silo symmetric about its axis (the half model, the axisymmetric section).
double read_outlet_offset(const Scene& s) {
  const double e = s.number("geometry.outlet_offset");
  if (e == 0.0) return 0.0;
  const bool hopper = s.string("geometry.bottom") == "hopper";
  const std::string bad =
      outlet_offset_violation(e, s.number("geometry.width"), s.number("geometry.outlet_width"), hopper);
  if (!bad.empty()) throw s.error("geometry.outlet_offset", bad);
  if (s.string("geometry.shape") == "axisymmetric") throw s.error("geometry.outlet_offset", kOutletOffsetAxisymmetric);
  if (s.string("fem.mesh.symmetry") == "half")
    throw s.error("fem.mesh.symmetry",
                  "\"auto\" or \"full\" with geometry.outlet_offset = " + num(e) +
                      " m (an off-centre outlet breaks the symmetry about x = 0: the full model is needed)");
  return e;
}

}  // namespace

FillOptions fill_options(const Scene& s) {
  FillOptions o;
  o.mesh.width = s.number("geometry.width");
  const double wall_height = s.number("geometry.height");
  o.mesh.hopper = s.string("geometry.bottom") == "hopper";
  o.mesh.hopper_height = s.number("geometry.hopper_height");
  o.mesh.outlet_width = s.number("geometry.outlet_width");
  // A circular silo is modelled by its meridian half-plane, the axis on the left (section.hpp).
  if (s.string("geometry.shape") == "axisymmetric") {
    o.mesh.section = Section::kAxisymmetric;
    if (s.string("fem.analysis") != "fill")
      throw s.error("geometry.shape",
                    "\"plane\" with fem.analysis = \"" + s.string("fem.analysis") +
                        "\" (the FEM discharge of a circular silo is not verified: its solid hangs as a dome over the "
                        "gate, bench/fem_axisym_results.md; allowed with \"axisymmetric\": fem.analysis = \"fill\")");
    if (s.string("fem.mesh.symmetry") == "full")
      throw s.error("fem.mesh.symmetry",
                    "\"auto\" or \"half\" with geometry.shape = \"axisymmetric\" (the model is "
                    "the meridian half-plane 0 <= r <= width/2, the axis held at u_r = 0)");
  }
  if (o.mesh.outlet_width >= o.mesh.width)
    throw s.error("geometry.outlet_width", "0 <= outlet_width < width = " + num(o.mesh.width) + " m");
  o.mesh.outlet_offset = read_outlet_offset(s);
  if (o.mesh.hopper) {
    if (o.mesh.outlet_width <= 0.0)
      throw s.error("geometry.outlet_width", "a hopper needs an outlet: 0 < outlet_width < width");
    if (o.mesh.hopper_height >= wall_height)
      throw s.error("geometry.hopper_height", "0 < hopper_height < height = " + num(wall_height) + " m");
  }
  const bool has_gamma = s.has("solid.unit_weight"), has_rho = s.has("solid.density");
  if (has_gamma == has_rho)
    throw s.error(has_gamma ? "solid.unit_weight" : "solid.density",
                  "give exactly one of solid.unit_weight (N/m^3) and solid.density (kg/m^3)");
  o.unit_weight = has_gamma ? s.number("solid.unit_weight") : s.number("solid.density") * kGravity;
  o.mesh.mean_fill_height = s.has("solid.fill_height") ? s.number("solid.fill_height") : wall_height;
  const bool repose = s.string("fem.mesh.top") == "repose";
  o.mesh.repose = repose ? s.angle_rad("solid.phi_r") : 0.0;
  const double apex = silo_top(o.mesh, 0.0);
  if (apex > wall_height + 1e-9)
    throw s.error("solid.fill_height", "the top surface (apex " + num(apex) +
                                           " m with the heap at solid.phi_r) must lie within the "
                                           "walls: fill_height <= " +
                                           num(wall_height - (apex - o.mesh.mean_fill_height)) + " m");
  const double lowest_top = silo_top(o.mesh, 0.5 * o.mesh.width);
  const double transition = o.mesh.hopper ? o.mesh.hopper_height : 0.0;
  if (lowest_top <= transition)
    throw s.error("solid.fill_height", "the top surface must stay above the " +
                                           std::string(o.mesh.hopper ? "hopper transition" : "base") +
                                           " at the walls (it reaches " + num(lowest_top) + " m)");

  const std::string model = s.string("fem.material.model");
  o.model = model == "elastic"          ? MaterialModel::kElastic
            : model == "drucker_prager" ? MaterialModel::kDruckerPrager
            : model == "lade"           ? MaterialModel::kLade
                                        : MaterialModel::kMohrCoulomb;
  o.lade = lade_parameters(s, o.model == MaterialModel::kLade);
  o.elastic.janbu = s.string("fem.material.elasticity") == "janbu";
  o.elastic.young = s.number("fem.material.young");
  o.elastic.poisson = s.number("fem.material.poisson");
  o.elastic.poisson_transition_stress = s.number("fem.material.poisson_transition_stress");
  o.elastic.poisson_loaded = s.number("fem.material.poisson_loaded");
  o.elastic.deposition_ratio = s.number("fem.material.deposition_ratio");
  o.elastic.janbu_number = s.number("fem.material.janbu_number");
  o.elastic.janbu_exponent = s.number("fem.material.janbu_exponent");
  o.elastic.p_atm = s.number("fem.material.p_atm");
  o.elastic.sigma3_floor = s.number("fem.material.sigma3_floor");
  o.phi = s.angle_rad("solid.phi_i");
  o.psi = s.has("fem.material.psi") ? s.angle_rad("fem.material.psi") : o.phi;
  if (o.psi > o.phi + 1e-12)
    throw s.error("fem.material.psi", "0 <= psi <= phi_i = " + num(s.number("solid.phi_i")) + " deg");
  o.cohesion = s.number("fem.material.cohesion");
  o.wall_mu = std::tan(s.angle_rad("solid.phi_w"));

  const std::string base = s.string("fem.base.condition");
  o.base = base == "smooth"       ? BaseCondition::kSmooth
           : base == "frictional" ? BaseCondition::kFrictional
                                  : BaseCondition::kRough;
  o.base_mu = s.has("fem.base.phi") ? std::tan(s.angle_rad("fem.base.phi")) : o.wall_mu;

  o.method = s.string("fem.loading.method") == "layers" ? FillMethod::kLayers : FillMethod::kGravity;
  o.gravity_steps = static_cast<int>(s.integer("fem.loading.gravity_steps"));
  o.layers = static_cast<int>(s.integer("fem.loading.layers"));

  // A centred outlet makes the scene symmetric about x = 0, so "auto" takes the half model; an
  // off-centre one needs the full model (read_outlet_offset refuses "half").
  o.mesh.half = s.string("fem.mesh.symmetry") != "full" && o.mesh.outlet_offset == 0.0;
  o.mesh.nx = static_cast<int>(s.integer("fem.mesh.nx"));
  o.mesh.ny = static_cast<int>(s.integer("fem.mesh.ny"));
  if (!o.mesh.half && o.mesh.nx % 2 != 0)
    throw s.error("fem.mesh.nx", "an even number of elements for a full model (it is mirrored about x = 0)");
  o.mesh.grading = s.number("fem.mesh.grading");
  o.bbar = s.boolean("fem.mesh.bbar");
  o.penalty_factor = s.number("fem.wall.penalty_factor");
  o.wall_elastic_slip = s.number("fem.wall.elastic_slip");
  o.wall_agitated_depth = s.number("fem.loading.agitated_depth");
  o.solver.method = s.string("fem.solver.method") == "kinsol" ? NonlinearMethod::kKinsol : NonlinearMethod::kNewton;
  const std::string linear = s.string("fem.solver.linear");
  o.linear = linear == "klu"         ? LinearBackend::kKlu
             : linear == "umfpack"   ? LinearBackend::kUmfpack
             : linear == "sparse_lu" ? LinearBackend::kSparseLu
                                     : LinearBackend::kAuto;
  o.solver.tolerance = s.number("fem.solver.tolerance");
  o.solver.max_iterations = static_cast<int>(s.integer("fem.solver.max_iterations"));
  o.solver.watchdog = static_cast<int>(s.integer("fem.solver.watchdog"));
  o.solver.fallback_iterations = static_cast<int>(s.integer("fem.solver.fallback_iterations"));
  if (!s.string("fem.material_file").empty()) {
    // A calibrated macro material replaces the scene's solid and material keys unchanged;
    // the scene's cohesion stays as a floor, since it is the numerical cohesion that layered
    // filling needs (see the exercise scenes).
    const std::filesystem::path p = s.file_path("fem.material_file");
    if (!std::filesystem::exists(p))
      throw s.error("fem.material_file", "no such material file (" + p.string() +
                                             "); allowed: a TOML file "
                                             "with a [material] table, as silo calibrate writes");
    const double numerical_cohesion = o.cohesion;
    const MacroMaterial m = read_macro_material_toml(p);
    apply_macro_material(m, o);
    o.cohesion = std::max(o.cohesion, numerical_cohesion);
    if (s.string("fem.loading.agitated_depth_from") == "fill_test") {
      if (!(m.fill_test_height > 0.0 && m.fill_test_width > 0.0 && m.mu_fill > 0.0))
        throw s.error("fem.loading.agitated_depth_from",
                      "\"none\" for a material without a fill test (" + p.string() +
                          " needs fill_test_height, fill_test_width and mu_fill > 0: silo calibrate with "
                          "calibration.fill_test = true writes them)");
      o.agitated_depth_from_fill_test = FillTestColumn{m.fill_test_width, m.fill_test_height, m.mu_fill};
    }
  }
  // Without a material file the readings are missing; a pipeline checks its FEM stage before the
  // calibration writes the file, so that case is refused when the fill runs (check_fill_test_source).
  const bool from_fill_test = s.string("fem.loading.agitated_depth_from") == "fill_test";
  if (o.wall_agitated_depth > 0.0 && o.method != FillMethod::kLayers)
    throw s.error("fem.loading.agitated_depth",
                  "0 with fem.loading.method = \"gravity\" (the agitated zone follows the surface of a layered fill)");
  if (from_fill_test && o.method != FillMethod::kLayers)
    throw s.error("fem.loading.agitated_depth_from",
                  "\"none\" with fem.loading.method = \"gravity\" (the "
                  "agitated zone follows the surface of a layered fill)");
  if (from_fill_test && o.wall_agitated_depth > 0.0)
    throw s.error("fem.loading.agitated_depth",
                  "0 with fem.loading.agitated_depth_from = \"fill_test\" (one or "
                  "the other)");
  return o;
}

bool discharge_requested(const Scene& s) { return s.string("fem.analysis") == "fill_discharge"; }

DischargeOptions discharge_options(const Scene& s) {
  DischargeOptions d;
  d.outlet_displacement = s.number("fem.discharge.outlet_displacement");
  d.steps = static_cast<int>(s.integer("fem.discharge.steps"));
  d.flow_threshold = s.number("fem.discharge.flow_threshold");
  d.residual_tolerance = s.number("fem.discharge.residual_tolerance");
  d.psi = s.angle_rad("fem.discharge.psi");
  d.stop_on_gate_tension = s.boolean("fem.discharge.stop_on_gate_tension");
  d.pressure_window = s.number("fem.discharge.pressure_window");
  d.unilateral_gate = s.string("fem.discharge.gate") == "compression_only";
  if (s.has("fem.discharge.cohesion")) d.cohesion = s.number("fem.discharge.cohesion");
  if (d.psi > s.angle_rad("solid.phi_i") + 1e-12)
    throw s.error("fem.discharge.psi", "0 <= psi <= phi_i = " + num(s.number("solid.phi_i")) + " deg");
  if (discharge_requested(s)) {
    if (s.number("geometry.outlet_width") <= 0.0)
      throw s.error("geometry.outlet_width", "a discharge needs an outlet: 0 < outlet_width < width");
    if (s.string("fem.base.condition") == "frictional")
      throw s.error("fem.base.condition",
                    "the discharge lowers a held gate (allowed with fem.analysis = "
                    "\"fill_discharge\": \"rough\", \"smooth\")");
  }
  return d;
}

bool dynamic_discharge_requested(const Scene& s) {
  return discharge_requested(s) && s.string("fem.discharge.mode") == "dynamic";
}

DynamicDischargeOptions dynamic_discharge_options(const Scene& s) {
  DynamicDischargeOptions d;
  d.dt = s.number("fem.discharge.dynamic.dt");
  d.end_time = s.number("fem.discharge.dynamic.end_time");
  d.t_open = s.number("fem.discharge.dynamic.t_open");
  d.report_times = s.number_list("fem.discharge.dynamic.report_times");
  d.profile_window = s.number("fem.discharge.dynamic.profile_window");
  d.max_outlet_drop = s.number("fem.discharge.dynamic.max_outlet_drop");
  d.stop_on_large_drop = s.boolean("fem.discharge.dynamic.stop_on_large_drop");
  d.integrator.alpha = s.number("fem.discharge.dynamic.alpha");
  d.integrator.rayleigh_mass = s.number("fem.discharge.dynamic.rayleigh_mass");
  d.integrator.rayleigh_stiffness = s.number("fem.discharge.dynamic.rayleigh_stiffness");
  if (s.string("fem.discharge.mode") != "dynamic") return d;
  if (!discharge_requested(s))
    throw s.error("fem.discharge.mode",
                  "\"quasi_static\" unless fem.analysis = \"fill_discharge\" (a dynamic "
                  "discharge follows a filling)");
  if (d.dt > d.end_time)
    throw s.error("fem.discharge.dynamic.dt", "0 < dt <= fem.discharge.dynamic.end_time = " + num(d.end_time) + " s");
  if (d.t_open > d.end_time)
    throw s.error("fem.discharge.dynamic.t_open",
                  "0 <= t_open <= fem.discharge.dynamic.end_time = " + num(d.end_time) + " s");
  if (s.string("fem.discharge.gate") != "held")
    throw s.error("fem.discharge.gate",
                  "\"held\" with fem.discharge.mode = \"dynamic\" (the dynamic discharge releases the gate's "
                  "supports; there is no gate to lower)");
  return d;
}

void check_fill_test_source(const Scene& s, const FillOptions& o) {
  if (s.string("fem.loading.agitated_depth_from") == "fill_test" && !o.agitated_depth_from_fill_test)
    throw s.error("fem.loading.agitated_depth_from",
                  "\"none\" without fem.material_file (the fill test's readings come from a calibrated material)");
}

void apply_macro_material(const MacroMaterial& m, FillOptions& o) {
  o.unit_weight = m.density * kGravity;
  o.phi = m.phi_deg * kDeg;
  o.psi = m.psi_deg * kDeg;
  o.cohesion = m.cohesion;
  o.wall_mu = std::tan(m.phi_wall_deg * kDeg);
  if (o.mesh.repose > 0.0) o.mesh.repose = m.phi_repose_deg * kDeg;
  o.elastic.janbu = true;
  o.elastic.janbu_number = m.janbu_n_number;
  o.elastic.janbu_exponent = m.janbu_exponent;
  o.elastic.p_atm = m.p_atm;
  o.elastic.poisson = m.poisson;
  o.elastic.poisson_transition_stress = m.poisson_transition_stress;
  o.elastic.poisson_loaded = m.poisson_transition_stress > 0.0 ? m.poisson_loaded : m.poisson;
  o.elastic.deposition_ratio = m.deposition_ratio;
}

}  // namespace silo::fem
