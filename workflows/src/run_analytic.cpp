// `silo analytic` / `silo run` for scenes of kind "analytic": every closed-form theory of core
// over the scene's geometry, written as wall-pressure profiles with a vertical-equilibrium check.
// The options and what each theory takes from them are core's (silo/core/analytic_options.hpp).
#include <filesystem>
#include <ostream>

#include <fmt/format.h>

#include "runners.hpp"
#include "silo/core/analytic_options.hpp"
#include "silo/core/en1991_4.hpp"
#include "silo/core/hopper.hpp"
#include "silo/core/janssen.hpp"
#include "silo/core/provenance.hpp"
#include "silo/core/result_store.hpp"
#include "silo/core/slice_equilibrium.hpp"
#include "silo/core/slice_method.hpp"

namespace silo::cli {
namespace {

// Heights from the surface down to `bottom`, `n` points, top first.
std::vector<double> heights(double top, double bottom, int n) {
  std::vector<double> z(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) z[static_cast<std::size_t>(i)] = top - (top - bottom) * i / (n - 1);
  return z;
}

void write_solid_scalars(ResultWriter& out, const AnalyticOptions& o) {
  out.write_scalar("unit_weight", {o.unit_weight, "N/m^3", "bulk unit weight gamma used by every theory"});
  out.write_scalar("k", {o.k, "",
                         o.k_from_phi ? "lateral pressure ratio, EN 1.1 (1 - sin phi_i)"
                                      : "lateral pressure ratio (scene or material file)"});
  out.write_scalar("mu", {o.mu, "", "wall friction coefficient tan(phi_w)"});
}

// `zs`: the heights of the vertical section's profiles, from the surface to the transition.
void write_janssen(ResultWriter& out, const AnalyticOptions& o, const std::vector<double>& zs, std::ostream& log) {
  const JanssenParams jp = janssen_params(o);
  WallPressureProfile prof;
  prof.label = "Janssen (closed form)";
  for (double z : zs) {
    const double depth = o.fill_height - z;
    prof.z.push_back(z);
    prof.normal.push_back(janssen_wall_pressure(jp, depth));
    prof.shear.push_back(janssen_wall_shear(jp, depth));
    prof.vertical.push_back(janssen_vertical_stress(jp, depth));
  }
  prof.write(out, "/profiles/filled/janssen");
  out.write_scalar("janssen_z0", {janssen_depth_scale(jp), "m", "Janssen depth scale R/(K mu)"});
  out.write_scalar("janssen_p_asymptote", {janssen_asymptotic_pressure(jp), "Pa", "gamma R / mu"});
  out.write_scalar("janssen_p_bottom",
                   {prof.normal.back(), "Pa", "Janssen wall pressure at the bottom of the vertical walls"});
  log << fmt::format("janssen: z0 = {:.3f} m, p_h at z = {:.2f} m: {:.1f} kPa (asymptote {:.1f} kPa)\n",
                     janssen_depth_scale(jp), o.transition_height(), prof.normal.back() / 1e3,
                     janssen_asymptotic_pressure(jp) / 1e3);
}

void write_en_factors(ResultWriter& out, const EnSolid& solid, const EnGeometry& geo) {
  const auto cls = classify_slenderness(geo.h_c, geo.d_c);
  out.set_attribute("/profiles/filled", "en_slenderness", slenderness_name(cls));
  out.write_scalar("en_slenderness_ratio", {geo.h_c / geo.d_c, "", "h_c/d_c (EN 1991-4 classes: slender >= 2)"});
  const auto factors = discharge_factors(geo.h_c, geo.d_c);
  out.write_scalar("en_c_h", {factors.c_h, "", "EN discharge factor on normal pressure"});
  out.write_scalar("en_c_w", {factors.c_w, "", "EN discharge factor on wall friction"});
  const auto patch = en_patch_load(solid, geo);
  out.write_scalar("en_patch_c_pf", {patch.c_pf, "", "EN filling patch-load factor (recorded, not applied in 2D)"});
  out.write_scalar("en_patch_c_pe", {patch.c_pe, "", "EN discharge patch-load factor (recorded, not applied in 2D)"});
}

// EN 1991-4 5.2.4.1: an outlet eccentricity above 0.25 d_c in a slender silo calls for EN's
// large-eccentricity discharge (a flow channel against the wall, 5.2.4.2-5.2.4.3), which is not
// implemented: the result says so rather than pass the symmetric profiles off as EN's answer.
// Written for an off-centre outlet only: a centred one's result stays what it was before the
// key existed (and so does core's model version, which keys every cached run).
void write_en_eccentricity_notes(ResultWriter& out, const AnalyticOptions& o, std::ostream& log) {
  if (o.outlet_offset == 0.0) return;
  const EnGeometry geo = en_geometry(o);
  out.write_scalar("en_outlet_eccentricity",
                   {geo.eccentricity_outlet / geo.d_c, "", "e_o/d_c (EN 1991-4 5.2.4.1: large above 0.25)"});
  const bool large = o.en_large_eccentricity();
  out.write_scalar(
      "en_large_eccentricity",
      {large ? 1.0 : 0.0, "", "1: e_o > 0.25 d_c in a slender silo, EN 1991-4 5.2.4 applies and is not implemented"});
  if (large && o.discharge) {
    const std::string note =
        "EN 1991-4 5.2.4 (large eccentricity discharge, e_o > 0.25 d_c in a slender silo) applies and is not "
        "implemented: these discharge profiles are EN's symmetric ones and do not cover the flow channel's pressures";
    out.set_attribute("/profiles/discharge", "en_large_eccentricity", note);
    log << "en1991_4: WARNING: " << note << "\n";
  }
  if (o.asymmetric_hopper()) {
    const std::string note =
        "the hopper is asymmetric (geometry.outlet_offset > 0): EN 1991-4's hopper loads (section 6, a symmetric "
        "hopper) are not computed";
    out.set_attribute("/profiles/filled", "en_hopper_not_computed", note);
    log << "en1991_4: " << note << "\n";
  }
}

// The filling (and discharge) profiles of one load case of EN 1991-4 Table 3.1 on the vertical walls.
void write_en_load_case(ResultWriter& out, const AnalyticOptions& o, const EnSolid& solid, const EnGeometry& geo,
                        EnLoadCase c, const std::vector<double>& zs) {
  const bool plane = !o.axisymmetric;
  const std::string name = load_case_name(c);
  const auto cv = characteristic_values(solid, c);
  WallPressureProfile fill, dis;
  fill.label = "EN 1991-4 filling, " + name;
  dis.label = "EN 1991-4 discharge, " + name;
  for (double z : zs) {
    const auto f = en_filling_pressures(solid, geo, c, o.fill_height - z, plane);
    fill.z.push_back(z);
    fill.normal.push_back(f.p_h);
    fill.shear.push_back(f.p_w);
    fill.vertical.push_back(f.p_v);
    if (o.discharge) {
      const auto d = en_discharge_pressures(solid, geo, c, o.fill_height - z, plane);
      dis.z.push_back(z);
      dis.normal.push_back(d.p_h);
      dis.shear.push_back(d.p_w);
      dis.vertical.push_back(d.p_v);
    }
  }
  fill.write(out, "/profiles/filled/en1991_4_" + name);
  out.set_attribute("/profiles/filled/en1991_4_" + name, "k", cv.k);
  out.set_attribute("/profiles/filled/en1991_4_" + name, "mu", cv.mu);
  if (o.discharge) dis.write(out, "/profiles/discharge/en1991_4_" + name);
}

// The hopper wall's pressures p_n = F p_v, p_t = mu_eff F p_v from the transition to the outlet.
WallPressureProfile hopper_profile(const AnalyticOptions& o, const HopperParams& h, double f,
                                   const std::string& label) {
  const double x_out = h.height - o.hopper_height;  // apex to outlet
  WallPressureProfile p;
  p.label = label;
  for (double z : heights(o.hopper_height, 0.0, o.points)) {
    const double pv = hopper_vertical_stress(h, f, x_out + z);
    p.z.push_back(z);
    p.vertical.push_back(pv);
    p.normal.push_back(f * pv);
    p.shear.push_back(hopper_effective_friction(h) * f * pv);
  }
  return p;
}

// Walters (1973) switch on the vertical wall just above the transition, from the mean-value
// Janssen stress there (see hopper.hpp).
void write_walters_switch(ResultWriter& out, const AnalyticOptions& o) {
  const JanssenParams jp = janssen_params(o);
  const double ratio = walters_switch_ratio(o.phi_i_deg, o.mu);
  const double sigma_t = janssen_vertical_stress(jp, o.fill_height - o.transition_height());
  out.write_scalar("walters_switch_ratio", {ratio, "", "passive wall ratio at the switch (Walters 1973)"});
  out.write_scalar("walters_switch_pressure",
                   {ratio * sigma_t, "Pa", "vertical-wall normal pressure at the transition after the switch"});
}

// EN 6.1(2) and Table 3.1: hopper loads with the "max vertical load" values at the transition
// (K_l, mu_l) and the lower hopper wall friction.
void write_en_hopper(ResultWriter& out, const AnalyticOptions& o, const EnSolid& solid, const EnGeometry& geo) {
  const bool plane = !o.axisymmetric;
  const auto cv = characteristic_values(solid, EnLoadCase::kMaxVerticalLoad);
  const double p_vf_hc = en_filling_pressures(solid, geo, EnLoadCase::kMaxVerticalLoad, geo.h_c, plane).p_v;
  const double p_vft = o.c_b * p_vf_hc;
  const HopperParams h = en_hopper_params(o, cv, p_vft);
  const bool steep = hopper_is_steep(h);
  const double f_fill = hopper_filling_f(h);
  out.write_scalar("en_hopper_steep", {steep ? 1.0 : 0.0, "", "1: steep hopper (EN 6.1), 0: shallow"});
  out.write_scalar("en_hopper_f_fill", {f_fill, "", "hopper filling F = p_n/p_v"});
  out.write_scalar("en_p_vft", {p_vft, "Pa", "mean vertical stress at the transition C_b p_vf(h_c)"});
  hopper_profile(o, h, f_fill, "EN 1991-4 hopper filling").write(out, "/profiles/filled/en1991_4_hopper");
  if (!o.discharge) return;
  const double f_dis = steep ? hopper_discharge_f(h) : f_fill;
  out.write_scalar("en_hopper_f_discharge", {f_dis, "", "hopper discharge F_e (Walker/Jenike passive state)"});
  const auto p = hopper_profile(o, h, f_dis, "EN 1991-4 hopper discharge");
  p.write(out, "/profiles/discharge/en1991_4_hopper");
  out.write_scalar("en_hopper_transition_pressure_discharge",
                   {p.normal.front(), "Pa", "hopper wall normal pressure at the transition in discharge (switch)"});
  write_walters_switch(out, o);
}

void write_en1991_4(ResultWriter& out, const AnalyticOptions& o, const std::vector<double>& zs, std::ostream& log) {
  const EnSolid solid = en_solid(o);
  const EnGeometry geo = en_geometry(o);
  write_en_factors(out, solid, geo);
  for (EnLoadCase c : {EnLoadCase::kMaxNormalPressure, EnLoadCase::kMaxWallFriction, EnLoadCase::kMaxVerticalLoad})
    write_en_load_case(out, o, solid, geo, c, zs);
  if (o.hopper && !o.asymmetric_hopper()) write_en_hopper(out, o, solid, geo);
  write_en_eccentricity_notes(out, o, log);
}

void write_slice_equilibrium(ResultWriter& out, const AnalyticOptions& o, const SliceOptions& filling,
                             std::ostream& log) {
  const SliceEquilibrium eq = check_slice_equilibrium(filling);
  if (!eq.ok) throw RunError("slice method (equilibrium check): " + eq.message);
  out.write_scalar("equilibrium_error",
                   {eq.relative_error, "", "|weight - base force - wall support| / weight (slice, filled)"});
  out.write_scalar("weight", {eq.weight, o.axisymmetric ? "N" : "N/m", "weight of the fill"});
  log << fmt::format("slice: vertical equilibrium error {:.2e} (weight {:.1f} kN{})\n", eq.relative_error,
                     eq.weight / 1e3, o.axisymmetric ? "" : "/m");
}

void write_slice(ResultWriter& out, const AnalyticOptions& o, std::ostream& log) {
  for (bool dis : {false, true}) {
    if (dis && !o.discharge) continue;
    const SliceOptions so = slice_options(o, dis ? SliceMode::kDischarge : SliceMode::kFilling);
    const SliceResult sr = solve_slice(so);
    if (!sr.ok) throw RunError("slice method: " + sr.message);
    const std::string group = std::string(dis ? "/profiles/discharge" : "/profiles/filled") + "/slice";
    sr.profile.write(out, group);
    out.set_attribute(group, "cvode_steps", static_cast<std::int64_t>(sr.steps));
    if (!dis) write_slice_equilibrium(out, o, so, log);
  }
}

}  // namespace

int run_analytic_scene(const Scene& scene, const RunContext& ctx) {
  std::ostream& log = *ctx.log;
  const AnalyticOptions o = analytic_options(scene);
  if (ctx.check_only) return 0;
  WallClock clock;
  Provenance prov = Provenance::start();
  prov.seed = ctx.seed.value_or(static_cast<std::uint64_t>(scene.integer("scene.seed")));
  prov.threads = 1;
  prov.command = ctx.command;

  ResultWriter out(ctx.output);
  write_scene_group(out, scene);
  const auto zs = heights(o.fill_height, o.transition_height(), o.points);
  write_solid_scalars(out, o);
  if (o.wants("janssen")) write_janssen(out, o, zs, log);
  if (o.wants("en1991_4")) write_en1991_4(out, o, zs, log);
  if (o.wants("slice")) write_slice(out, o, log);

  prov.wall_time_s = clock.seconds();
  prov.write(out);
  out.write_scalar("wall_time_s", {prov.wall_time_s, "s", "wall time of the run"});
  out.commit();
  log << "wrote " << ctx.output.string() << "\n";
  if (o.plot && !ctx.no_plot) {
    std::filesystem::path png = ctx.output;
    png.replace_extension(".png");
    if (plot_profiles(ctx.output, png, log)) log << "wrote " << png.string() << "\n";
  }
  return 0;
}

}  // namespace silo::cli
