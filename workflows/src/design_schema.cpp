#include "design_schema.hpp"

namespace silo::cli {

namespace {

std::vector<KeySpec> sweep_keys() {
  return {
      string_key("design.shape", std::string("plane"), {"plane", "axisymmetric"},
                 "plane: silos between two walls (per metre of thickness); axisymmetric: circular silos, d_c the "
                 "diameter and the hoppers cones (geometry.shape; the FEM of a circular silo fills, it does not "
                 "discharge, so design.discharge = false)"),
      number_list_key("design.widths", std::vector<double>{5.0}, Dimension::kLength, "(0, 1000]",
                      "widths d_c of the vertical section swept (plane silo: the distance between the walls)"),
      number_list_key("design.slenderness", kRequired, "(0, 20]",
                      "slenderness ratios h_c/d_c swept: h_c is the height of the equivalent solid surface above the "
                      "transition (EN 1991-4 1.5.44), so squat silos are below 1 and slender ones from 2 on"),
      number_list_key("design.hopper_half_angles", std::vector<double>{0.0}, Dimension::kAngle, "[0, 70]",
                      "bottoms swept: 0 for a flat bottom, else the half-angle beta of a plane (wedge) hopper from the "
                      "vertical, 5 to 70 deg, running from d_c down to the outlet"),
      number_list_key("design.outlet_widths", std::vector<double>{1.0}, Dimension::kLength, "(0, 1000]",
                      "outlet widths B swept"),
      number_list_key("design.outlet_eccentricities", std::vector<double>{0.0}, "[0, 0.5)",
                      "outlet positions swept, as e_o/d_c: the outlet's centre e_o (geometry.outlet_offset) from the "
                      "axis towards the right wall over d_c, 0 centred, at most (1 - B/d_c)/2 (strictly below over "
                      "a hopper). An eccentric case runs the full FEM model (twice the columns), its hopper is "
                      "asymmetric (each wall from its foot at h_t, set by the half-angle of the centred hopper, to "
                      "its own outlet edge), its analytic run leaves out the slice method, and EN's large-"
                      "eccentricity procedure (e_o > 0.25 d_c, slender) is flagged as not implemented"),
  };
}

std::vector<KeySpec> uncertainty_keys() {
  return {
      boolean_key("design.uncertainty.enabled", true,
                  "carry the standard errors below into the loads: one FEM and one analytic run of every case at "
                  "each parameter -1 se and +1 se, the others at their calibrated values"),
      number_key("design.uncertainty.se_phi_i", 0.0, Dimension::kAngle, "[0, 20]",
                 "standard error of the calibrated angle of internal friction phi_i (0: not varied)"),
      number_key("design.uncertainty.se_phi_w", 0.0, Dimension::kAngle, "[0, 20]",
                 "standard error of the calibrated wall friction angle phi_w (0: not varied)"),
      number_key("design.uncertainty.se_k", 0.0, "[0, 2]",
                 "standard error of the calibrated lateral pressure ratio K (material k_janssen, else k0): the "
                 "analytic stage's K and, through nu = K/(1+K), the FEM's Poisson's ratio (0: not varied)"),
      number_key("design.uncertainty.se_janbu_number", 0.0, "[0, 1e6]",
                 "standard error of the Janbu modulus number N of the stiffness (0: not varied)"),
  };
}

}  // namespace

void add_design_schema(Schema& s) {
  const std::vector<std::string> none;
  s.declare({
      string_key("design.material_file", kRequired,
                 "calibrated macro material (a TOML [material] table, as silo calibrate writes), relative to this "
                 "file: every FEM and analytic run of the design uses it"),
      string_key("design.fem_scene", kRequired,
                 "base FEM scene (kind fem), relative to this file: its material model, base, solver and discharge "
                 "keys are kept, its geometry, fill height, loading, analysis and mesh are set case by case"),
      string_list_key("design.fem_set", none, {},
                      "KEY=VALUE overrides of every FEM run (as silo run --set), e.g. fem.base.condition=smooth"),
      string_list_key("design.analytic_set", none, {},
                      "KEY=VALUE overrides of every analytic run, e.g. analytic.en.a_k=1 for EN's mean values"),
  });
  s.declare(sweep_keys());
  s.declare({
      string_key("design.loading", std::string("gravity"), {"gravity", "layers"},
                 "how the FEM fills: gravity switched on over the whole body, or layers (fem.loading.method)"),
      boolean_key("design.discharge", true,
                  "also run the FEM discharge (flow initiated by lowering the outlet gate) and EN's discharge loads"),
      string_key("design.mesh", std::string("quick"), {"quick", "full"},
                 "FEM mesh: quick (8 element columns across the half width, rows of at most 0.9 B and 30 at least) "
                 "or full (20 columns, rows of at most 0.45 B and 60 at least)"),
      number_key("design.transition_band", 0.25, "(0, 2]",
                 "half-height of the transition zone around the hopper-to-wall junction, as a fraction of d_c: the "
                 "zone maxima are taken over the vertical wall above it, the band itself and the hopper below it"),
      boolean_key("design.report", true, "draw the figures and design.html after the table"),
  });
  s.declare(uncertainty_keys());
  s.add_kind({"design", {"scene", "design"}, "a family of silos with one calibrated material (silo design)"});
}

}  // namespace silo::cli
