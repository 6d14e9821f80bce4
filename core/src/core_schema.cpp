// Keys every scene shares ([scene], [geometry], [solid]) and those of the analytic theories.
#include "silo/core/schema.hpp"

namespace silo {

void add_core_schema(Schema& s) {
  using D = Dimension;
  s.declare({
      string_key("scene.kind", kRequired, "what the scene runs: the engine that reads it"),
      string_key("scene.name", "unnamed", "short name, used in reports and file names"),
      string_key("scene.description", "", "free text, kept with the result"),
      integer_key("scene.seed", 1, "[0, inf)", "random seed: same seed and threads, same result"),

      string_key("geometry.shape", "plane", {"plane", "axisymmetric"},
                 "plane: 2D silo between two walls (per metre of thickness); axisymmetric: circular silo "
                 "(analytic theories and the FEM fill; the DEM is plane), width is the diameter"),
      number_key("geometry.width", 5.0, D::kLength, "(0, 1000]",
                 "inner width W of the vertical section (diameter if axisymmetric); exercises 2-3: 5 m"),
      number_key("geometry.height", 25.0, D::kLength, "(0, 10000]",
                 "height H of the vertical walls above the outlet level (top of the hopper walls included)"),
      string_key("geometry.bottom", "flat", {"flat", "hopper"},
                 "flat bottom, or a plane (wedge) hopper from W at hopper_height down to the outlet"),
      number_key("geometry.hopper_height", 8.0, D::kLength, "(0, inf)",
                 "height h_t of the hopper-to-vertical transition above the outlet (bottom = hopper)"),
      number_key("geometry.outlet_width", 0.0, D::kLength, "[0, inf)",
                 "outlet width B, centred unless geometry.outlet_offset > 0; 0 closes the silo. Exercises 2-3: 1 m"),
      number_key("geometry.outlet_offset", 0.0, D::kLength, "[0, inf)",
                 "horizontal distance e_o of the outlet's centre from the silo axis, towards the right wall: "
                 "0 <= e_o <= (width - outlet_width)/2 (< with a hopper). With a hopper bottom the hopper is "
                 "asymmetric: each hopper wall runs from its wall's foot at hopper_height to its own outlet edge, "
                 "the two at different angles. e_o > 0 needs the full FEM model (fem.mesh.symmetry auto or full) "
                 "and a plane silo (a circular silo with an eccentric outlet is not axisymmetric); the DEM "
                 "centres its outlet and refuses e_o > 0"),

      number_key("solid.unit_weight", kDerived, D::kUnitWeight, "(0, inf)",
                 "bulk unit weight gamma; give this or solid.density"),
      number_key("solid.density", kDerived, D::kDensity, "(0, inf)",
                 "bulk density rho_b (gamma = rho_b g, g = 9.81); give this or solid.unit_weight"),
      number_key("solid.k", kDerived, "(0, 10]",
                 "lateral pressure ratio K = p_h/p_v; if absent, EN 1991-4: K = 1.1 (1 - sin phi_i)"),
      number_key("solid.phi_i", 35.0, D::kAngle, "(0, 90)", "angle of internal friction phi_i (Table 1 sand: 35 deg)"),
      number_key("solid.phi_w", 18.0, D::kAngle, "[0, 90)",
                 "wall friction angle phi_w, mu = tan phi_w (Table 1: 18 deg)"),
      number_key("solid.phi_r", 35.0, D::kAngle, "[0, 90)",
                 "angle of repose phi_r of the top surface (Table 1: 35 deg)"),
      number_key("solid.fill_height", kDerived, D::kLength, "(0, inf)",
                 "height of the equivalent top surface above the outlet; if absent, geometry.height"),
      number_key("solid.surcharge", 0.0, D::kPressure, "[0, inf)", "uniform vertical stress q0 on the top surface"),

      string_list_key("analytic.theories", std::vector<std::string>{"janssen", "en1991_4", "slice"},
                      {"janssen", "en1991_4", "slice"},
                      "closed-form Janssen (vertical section), EN 1991-4 characteristic values (walls and "
                      "hopper), differential slice method over the whole wall polyline (CVODE)"),
      input_file_key("analytic.material_file",
                     "macro material (TOML [material] table, as silo calibrate writes; relative to the scene) "
                     "replacing solid.density, phi_i, phi_w, phi_r and, when measured, k (k_janssen, else 1.1 k0)"),
      integer_key("analytic.points", 201, "[3, 1e6]", "points of each profile over the height"),
      boolean_key("analytic.discharge", true, "also write discharge pressures (EN factors, hopper F_e)"),
      boolean_key("analytic.plot", true, "write a PNG of the profiles beside the result file"),
      number_key("analytic.en.a_k", 1.11, "[1, 3]", "EN 1991-4 Table E.1 factor a_K (sand 1.11)"),
      number_key("analytic.en.a_mu", 1.16, "[1, 3]", "EN 1991-4 Table E.1 factor a_mu (sand 1.16)"),
      number_key("analytic.en.a_phi", 1.09, "[1, 3]", "EN 1991-4 Table E.1 factor a_phi (sand 1.09)"),
      number_key("analytic.en.c_op", 0.4, "[0, 5]",
                 "EN 1991-4 patch-load solid reference factor C_op (sand 0.4; recorded, not applied in 2D)"),
      number_key("analytic.hopper.b", 0.2, "[0, 1]", "EN 1991-4 eq. 6.8 coefficient b"),
      number_key("analytic.hopper.c_b", 1.0, "[1, 2]",
                 "bottom load magnifier C_b: p_vft = C_b p_vf(h_c) (EN 6.1(2): 1.0, or 1.2 for class 3)"),
  });
  s.add_kind({"analytic",
              {"scene", "geometry", "solid", "analytic"},
              "closed-form silo theories (Janssen, EN 1991-4, slice method): the reference"});
}

}  // namespace silo
