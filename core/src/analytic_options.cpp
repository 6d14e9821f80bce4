#include "silo/core/analytic_options.hpp"

#include "silo/core/outlet_offset.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include <fmt/format.h>

#include "silo/core/lateral_pressure_ratio.hpp"
#include "silo/core/macro_material_io.hpp"
#include "silo/core/units.hpp"

namespace silo {
namespace {

// geometry.outlet_offset within the base (strictly, over a hopper: its wall needs a run), in a
// plane silo only.
void read_outlet_offset(const Scene& s, AnalyticOptions& o) {
  o.outlet_offset = s.number("geometry.outlet_offset");
  if (o.outlet_offset == 0.0) return;
  const std::string bad = outlet_offset_violation(o.outlet_offset, o.width, o.outlet_width, o.hopper);
  if (!bad.empty()) throw s.error("geometry.outlet_offset", bad);
  if (o.axisymmetric) throw s.error("geometry.outlet_offset", kOutletOffsetAxisymmetric);
}

void read_geometry(const Scene& s, AnalyticOptions& o) {
  o.axisymmetric = s.string("geometry.shape") == "axisymmetric";
  o.width = s.number("geometry.width");
  o.wall_height = s.number("geometry.height");
  o.hopper = s.string("geometry.bottom") == "hopper";
  o.hopper_height = s.number("geometry.hopper_height");
  o.outlet_width = s.number("geometry.outlet_width");
  if (o.outlet_width >= o.width)
    throw s.error("geometry.outlet_width", fmt::format("the outlet must be narrower than the silo "
                                                       "(allowed: 0 <= outlet_width < width = {} m)",
                                                       o.width));
  read_outlet_offset(s, o);
  if (o.hopper) {
    if (o.outlet_width <= 0.0)
      throw s.error("geometry.outlet_width", "a hopper needs an outlet (allowed: 0 < outlet_width < width)");
    if (o.hopper_height >= o.wall_height)
      throw s.error("geometry.hopper_height",
                    fmt::format("the hopper must end below the top of the walls (allowed: 0 < hopper_height < "
                                "height = {} m)",
                                o.wall_height));
  }
}

// The [solid] table; the fill height is checked against the geometry read before.
void read_solid(const Scene& s, AnalyticOptions& o) {
  const bool has_gamma = s.has("solid.unit_weight"), has_rho = s.has("solid.density");
  if (has_gamma == has_rho)
    throw s.error(has_gamma ? "solid.unit_weight" : "solid.density",
                  "give exactly one of solid.unit_weight (N/m^3) and solid.density (kg/m^3)");
  o.unit_weight = has_gamma ? s.number("solid.unit_weight") : s.number("solid.density") * kGravity;
  o.phi_i_deg = s.number("solid.phi_i");
  o.phi_w_deg = s.number("solid.phi_w");
  o.phi_r_deg = s.number("solid.phi_r");
  o.mu = std::tan(o.phi_w_deg * kDeg);
  o.k_from_phi = !s.has("solid.k");
  o.k = o.k_from_phi ? en_lateral_pressure_ratio(o.phi_i_deg) : s.number("solid.k");
  o.fill_height = s.has("solid.fill_height") ? s.number("solid.fill_height") : o.wall_height;
  if (o.fill_height > o.wall_height)
    throw s.error("solid.fill_height", fmt::format("the surface must lie within the walls (allowed: "
                                                   "0 < fill_height <= height = {} m)",
                                                   o.wall_height));
  if (o.fill_height <= o.transition_height())
    throw s.error("solid.fill_height", fmt::format("the fill must reach above the hopper transition "
                                                   "(allowed: {} m < fill_height <= {} m)",
                                                   o.transition_height(), o.wall_height));
}

// A calibrated macro material replaces the scene's solid, so that the analytic reference of a
// pipeline describes the same material as its FEM stages (fem.material_file does the same there).
void apply_material_file(const Scene& s, AnalyticOptions& o) {
  const std::filesystem::path p = s.file_path("analytic.material_file");
  if (!std::filesystem::exists(p))
    throw s.error("analytic.material_file",
                  "no such material file (" + p.string() +
                      "); allowed: a TOML file with a [material] table, as silo calibrate writes");
  const MacroMaterial m = read_macro_material_toml(p);
  o.unit_weight = m.density * kGravity;
  o.phi_i_deg = m.phi_deg;
  o.phi_w_deg = m.phi_wall_deg;
  o.phi_r_deg = m.phi_repose_deg;
  o.mu = std::tan(o.phi_w_deg * kDeg);
  const LateralPressureRatio k = lateral_pressure_ratio(m);
  o.k_from_phi = k.source == LateralRatioSource::kFrictionAngle;
  o.k = k.k;
}

void read_theory_settings(const Scene& s, AnalyticOptions& o) {
  o.surcharge = s.number("solid.surcharge");
  o.theories = s.string_list("analytic.theories");
  o.points = static_cast<int>(s.integer("analytic.points"));
  o.discharge = s.boolean("analytic.discharge");
  o.plot = s.boolean("analytic.plot");
  o.a_k = s.number("analytic.en.a_k");
  o.a_mu = s.number("analytic.en.a_mu");
  o.a_phi = s.number("analytic.en.a_phi");
  o.c_op = s.number("analytic.en.c_op");
  o.hopper_b = s.number("analytic.hopper.b");
  o.c_b = s.number("analytic.hopper.c_b");
}

// What the theories ask of the solid, checked once the material file has replaced it.
void check_theory_preconditions(const Scene& s, const AnalyticOptions& o) {
  if (o.hopper && o.k >= 1.0) {
    // EN's steep/shallow rule and the shallow effective friction use 1 - K.
    throw o.k_from_phi ? s.error("solid.phi_i", fmt::format("a hopper needs K = 1.1 (1 - sin phi_i) < 1, here {:.4f} "
                                                            "(allowed: phi_i > 5.2 deg, or give solid.k < 1)",
                                                            o.k))
                       : s.error("solid.k", "a hopper needs K < 1 (EN 1991-4 eq. 6.1 uses 1 - K; allowed: 0 < k < 1)");
  }
  if (o.asymmetric_hopper() && o.wants("slice"))
    throw s.error("analytic.theories",
                  "without \"slice\" over a hopper with geometry.outlet_offset > 0 (the slice method integrates a "
                  "symmetric hopper; its asymmetric form is not implemented)");
  if (o.mu == 0.0 && o.wants("en1991_4"))
    throw s.error("solid.phi_w",
                  "EN 1991-4 needs wall friction (allowed: phi_w > 0 with theory en1991_4; a "
                  "frictionless wall is hydrostatic: use theories = [\"janssen\", \"slice\"])");
  if (o.hopper && o.discharge && o.phi_w_deg >= o.phi_i_deg)
    throw s.error("solid.phi_w", fmt::format("hopper discharge pressures need a wall smoother than the solid "
                                             "(allowed: phi_w < phi_i = {} deg)",
                                             o.phi_i_deg));
}

}  // namespace

bool AnalyticOptions::wants(const std::string& theory) const {
  return std::find(theories.begin(), theories.end(), theory) != theories.end();
}

bool AnalyticOptions::en_large_eccentricity() const {
  const EnGeometry g = en_geometry(*this);
  return g.eccentricity_outlet > 0.25 * g.d_c && classify_slenderness(g.h_c, g.d_c) == SlendernessClass::kSlender;
}

AnalyticOptions analytic_options(const Scene& s) {
  AnalyticOptions o;
  read_geometry(s, o);
  read_solid(s, o);
  if (!s.string("analytic.material_file").empty()) apply_material_file(s, o);
  read_theory_settings(s, o);
  check_theory_preconditions(s, o);
  return o;
}

JanssenParams janssen_params(const AnalyticOptions& o) {
  return {o.unit_weight, o.k, o.mu, o.hydraulic_radius(), o.surcharge};
}

EnSolid en_solid(const AnalyticOptions& o) {
  EnSolid solid;
  solid.unit_weight = o.unit_weight;
  solid.phi_im_deg = o.phi_i_deg;
  solid.phi_r_deg = o.phi_r_deg;
  solid.k_m = o.k_from_phi ? 0.0 : o.k;
  solid.mu_m = o.mu;
  solid.a_k = o.a_k;
  solid.a_mu = o.a_mu;
  solid.a_phi = o.a_phi;
  solid.c_op = o.c_op;
  return solid;
}

EnGeometry en_geometry(const AnalyticOptions& o) {
  EnGeometry geo;
  geo.h_c = o.fill_height - o.transition_height();
  geo.d_c = o.width;
  geo.hydraulic_radius = o.hydraulic_radius();
  geo.eccentricity_outlet = o.outlet_offset;
  return geo;
}

HopperParams en_hopper_params(const AnalyticOptions& o, const EnCharacteristic& cv, double p_vft) {
  HopperParams h;
  h.shape = o.axisymmetric ? HopperShape::kCone : HopperShape::kWedge;
  const double tan_beta = (o.width - o.outlet_width) / 2.0 / o.hopper_height;
  h.half_angle = std::atan(tan_beta);
  h.height = (o.width / 2.0) / tan_beta;
  h.mu = cv.mu;
  h.k = cv.k;
  h.phi_i_deg = o.phi_i_deg;
  h.b = o.hopper_b;
  h.unit_weight = o.unit_weight;
  h.p_vft = p_vft;
  return h;
}

std::vector<WallVertex> wall_polyline(const AnalyticOptions& o) {
  std::vector<WallVertex> wall;
  if (o.hopper) wall.push_back({0.0, o.outlet_width / 2.0});
  wall.push_back({o.transition_height(), o.width / 2.0});
  wall.push_back({std::max(o.wall_height, o.fill_height), o.width / 2.0});
  return wall;
}

SliceOptions slice_options(const AnalyticOptions& o, SliceMode mode) {
  SliceOptions so;
  so.shape = o.axisymmetric ? SliceShape::kAxisymmetric : SliceShape::kPlane;
  so.mode = mode;
  so.wall = wall_polyline(o);
  so.surface_height = o.fill_height;
  so.surcharge = o.surcharge;
  so.unit_weight = o.unit_weight;
  so.k = o.k;
  so.mu = o.mu;
  so.phi_i_deg = o.phi_i_deg;
  so.b = o.hopper_b;
  // EN 1991-4 5.2.2.1 (slender) and 5.3.2.1 (intermediate, squat): the discharge factors follow
  // h_c/d_c; the slice method takes them from discharge_factors as EN's own profiles do, so that
  // both discharge references magnify the same filling pressures alike.
  const EnGeometry geo = en_geometry(o);
  const EnDischargeFactors factors = discharge_factors(geo.h_c, geo.d_c);
  so.discharge_ch = factors.c_h;
  so.discharge_cw = factors.c_w;
  so.points = o.points;
  return so;
}

}  // namespace silo
