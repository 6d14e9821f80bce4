#include "pipeline_links.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <ostream>
#include <sstream>

#include "silo/calibration/material_io.hpp"
#include "silo/core/consistency.hpp"
#include "silo/core/error.hpp"
#include "silo/core/macro_material_io.hpp"
#include "silo/core/result_store.hpp"
#include "silo/core/units.hpp"

namespace fs = std::filesystem;

namespace silo::cli {

std::vector<std::string> fill_test_overrides(const Scene& d) {
  const double w = d.number("geometry.width"), mean_d = d.number("dem.particles.diameter");
  const double cov = d.number("dem.particles.cov");
  const double count = static_cast<double>(d.integer("dem.particles.count"));
  // Fill area at the solid fraction of a poured 2D packing of these discs: 0.82 (the DEM silos of
  // bench/pipeline_results.md, stop 15: bulk unit weights 12 830-13 130 N/m^3 of 1607 kg/m^3
  // discs, 0.81-0.83); a hopper's triangles are below the wall's foot.
  const double area = count * std::numbers::pi * mean_d * mean_d / 4.0 * (1.0 + cov * cov) / 0.82;
  double h = area / w;
  if (d.string("geometry.bottom") == "hopper") {
    const double ht = d.number("geometry.hopper_height"), b = d.number("geometry.outlet_width");
    h = (area + (w - b) * ht / 2.0) / w;
  }
  const double slot = d.has("dem.fill.slot_height") ? d.number("dem.fill.slot_height") : d.number("geometry.height");
  const double v_in = d.number("dem.fill.inlet_speed");
  const double slot_width = d.number("dem.fill.slot_fraction") * w;
  // A feed "as fast as the slot allows" passes about half the particle density at v_in.
  const double rate = d.number("dem.fill.feed_rate") > 0 ? d.number("dem.fill.feed_rate")
                                                         : 0.5 * d.number("dem.particles.density") * v_in * slot_width;
  return {fmt::format("calibration.fill_drop_height={:.6g}", std::max(0.0, slot - 0.5 * h)),
          fmt::format("calibration.fill_inlet_speed={:.6g}", v_in),
          fmt::format("calibration.fill_feed_flux={:.6g}", rate / slot_width),
          fmt::format("calibration.fill_silo_height={:.6g}", h)};
}

DemSolid read_dem_solid(const fs::path& file) {
  const ResultReader r(file);
  const auto s = r.scalars();
  auto get = [&](const char* name) {
    const auto it = s.find(name);
    if (it == s.end()) throw RunError(fmt::format("{}: no scalar {} (not a DEM filling result?)", file.string(), name));
    return it->second.value;
  };
  DemSolid d;
  d.surface_height = get("surface_height_mean");
  d.unit_weight = get("bulk_unit_weight");
  d.repose_deg = get("repose_angle_deg");
  if (r.has_attribute("/", "ensemble_members"))
    d.members = static_cast<int>(r.number_attribute("/", "ensemble_members"));
  return d;
}

std::vector<std::string> write_dem_solid_material(const fs::path& material, const DemSolid& solid, const fs::path& out,
                                                  bool is_analytic) {
  MacroMaterial m = material.empty() ? MacroMaterial{} : read_macro_material_toml(material);
  std::vector<std::string> overrides;
  const double density = solid.unit_weight / kGravity;
  const double repose = std::max(0.0, solid.repose_deg);
  if (material.empty()) {
    // No calibrated material: the scene keeps its own, with the DEM's solid.
    overrides = {fmt::format("solid.density={:.8g}", density), fmt::format("solid.phi_r={:.6g}", repose)};
  } else {
    m.density = density;
    m.phi_repose_deg = repose;
    calibration::MaterialKeyNotes notes;
    notes["density"] = fmt::format("the DEM silo's packing: bulk unit weight {:.6g} N/m^3 over {} member(s)",
                                   solid.unit_weight, solid.members);
    notes["phi_r"] = fmt::format("the DEM silo's top surface: mean slope {:.4g} deg{}", solid.repose_deg,
                                 solid.repose_deg < 0 ? " (a crater: the FEM's top is flat)" : "");
    calibration::write_macro_material_toml(out, m, nullptr, notes);
    overrides.push_back((is_analytic ? "analytic.material_file=" : "fem.material_file=") + out.string());
  }
  overrides.push_back(fmt::format("solid.fill_height={:.8g}", solid.surface_height));
  return overrides;
}

namespace {

// One curve z -> value of a result, or nothing if the file lacks it.
std::optional<ProfileSamples> curve(const ResultReader& r, const std::string& group,
                                    const std::string& value = "normal") {
  if (!r.exists(group + "/z") || !r.exists(group + "/" + value)) return std::nullopt;
  ProfileSamples c{r.read_vector(group + "/z"), r.read_vector(group + "/" + value)};
  if (c.z.size() < 2 || c.z.size() != c.value.size()) return std::nullopt;
  return c;
}

// value(a) / value(b) at a's heights (b interpolated; 0 where b is 0).
ProfileSamples ratio(const ProfileSamples& a, const ProfileSamples& b) {
  const ProfileSamples bs = sorted_by_height(b, "the filled profile");
  ProfileSamples out;
  for (std::size_t k = 0; k < a.z.size(); ++k) {
    const double d = interpolate(bs, a.z[k]);
    out.z.push_back(a.z[k]);
    out.value.push_back(d > 0 ? a.value[k] / d : 0.0);
  }
  return out;
}

// True if the DEM discharge under `prefix` (a member, or the single run) had jammed, an arch
// over the outlet having stopped the flow, before time t after the gate opened.
bool jammed_before(const ResultReader& r, const std::string& prefix, double t) {
  const std::string jammed = prefix + "/scalars/jammed", jam_time = prefix + "/scalars/jam_time";
  if (!r.exists(jammed) || !r.exists(jam_time)) return false;
  const auto j = r.read_vector(jammed), tj = r.read_vector(jam_time);
  return !j.empty() && j[0] > 0.5 && !tj.empty() && tj[0] < t;
}

// The members' curves of an ensemble result (or the single run's own curve). With
// `flowing_at` >= 0 the members that had jammed before that time are left out: a jammed silo is
// static, and the FEM it is compared with is at flow initiation. `left_out` counts them.
std::vector<ProfileSamples> member_curves(const ResultReader& r, const std::string& group,
                                          const std::string& divide_by = "", double flowing_at = -1.0,
                                          int* left_out = nullptr) {
  std::vector<ProfileSamples> out;
  std::vector<std::string> prefixes;
  if (r.exists("/members"))
    for (const auto& m : r.members("/members")) prefixes.push_back("/members/" + m);
  else
    prefixes.push_back("");
  for (const auto& p : prefixes) {
    if (flowing_at >= 0.0 && jammed_before(r, p, flowing_at)) {
      if (left_out) ++*left_out;
      continue;
    }
    auto c = curve(r, p + group);
    if (!c) continue;
    if (!divide_by.empty()) {
      const auto d = curve(r, p + divide_by);
      if (!d) continue;
      c = ratio(*c, *d);
    }
    out.push_back(std::move(*c));
  }
  return out;
}

void write_figures(ResultWriter& w, const std::string& name, const std::string& what, const ConsistencyFigures& f) {
  const std::string g = "/consistency/" + name;
  w.write_vector(g + "/z", f.z, "m");
  w.write_vector(g + "/model", f.model);
  w.write_vector(g + "/mean", f.mean);
  w.write_vector(g + "/lower", f.lower);
  w.write_vector(g + "/upper", f.upper);
  w.set_attribute(g, "what", what);
  w.set_attribute(g, "members", static_cast<std::int64_t>(f.members));
  w.set_attribute(g, "band", f.band_kind);
  w.set_attribute(g, "z0", f.z0);
  w.set_attribute(g, "z1", f.z1);
  w.set_attribute(g, "fraction_inside", f.fraction_inside);
  w.set_attribute(g, "rms", f.rms);
  w.set_attribute(g, "mean_half_width", f.mean_half_width);
  w.set_attribute(g, "rms_over_half_width", f.rms_over_half_width);
  w.set_attribute(g, "verdict", to_string(f.verdict));
  w.set_attribute(g, "reason", f.reason);
  // The rule the verdict applied (compare_with_ensemble's defaults, core/consistency.hpp), for the
  // report's verdict table: it states targets, it does not make them.
  w.set_attribute(g, "criterion",
                  fmt::format("at least {:.0f}% of the compared range inside the DEM band and RMS(FEM - DEM mean) at "
                              "most the band's mean half-width; undecided below {} members",
                              100.0 * ConsistencyOptions{}.inside_required, ConsistencyOptions{}.min_band_members));
  w.write_scalar(
      "consistency_" + name + "_fraction_inside",
      {f.fraction_inside, "", "fraction of 10-90% of the fill height where the FEM lies in the DEM band: " + what});
  w.write_scalar("consistency_" + name + "_rms_over_half_width",
                 {f.rms_over_half_width, "", "RMS(FEM - DEM mean) / mean band half-width: " + what});
  w.write_scalar("consistency_" + name + "_rms", {f.rms, "", "RMS(FEM - DEM mean): " + what});
}

}  // namespace

std::string write_consistency(const ConsistencyInputs& in, const fs::path& out, std::ostream& log) {
  if (in.dem_fill.empty() || in.fem_fill.empty()) return "";
  const ResultReader dem(in.dem_fill), fem(in.fem_fill);
  const DemSolid solid = read_dem_solid(in.dem_fill);
  std::string headline;
  {
    ResultWriter w(out);
    w.set_attribute("/", "kind", std::string("consistency"));
    w.set_attribute("/consistency", "same_material", static_cast<std::int64_t>(in.same_material ? 1 : 0));
    auto compare = [&](const std::string& name, const std::string& what, const std::optional<ProfileSamples>& model,
                       const std::vector<ProfileSamples>& members) -> std::string {
      if (!model || members.empty()) {
        log << fmt::format("consistency {}: not compared (no {} profile)\n", name, !model ? "FEM" : "DEM");
        return "";
      }
      const ConsistencyFigures f = compare_with_ensemble(*model, members, in.wall_foot, solid.surface_height);
      write_figures(w, name, what, f);
      log << fmt::format("consistency {} ({}): {}: {}; band: {}\n", name, what, to_string(f.verdict), f.reason,
                         f.band_kind);
      return to_string(f.verdict);
    };
    headline = compare("filled", "wall normal pressure after filling", curve(fem, "/profiles/filled/fem_right"),
                       member_curves(dem, "/profiles/filled/dem_mean_cg"));
    if (!in.fem_discharge.empty() && !in.dem_discharge.empty()) {
      const ResultReader fd(in.fem_discharge), dd(in.dem_discharge);
      const auto flow_initiation = curve(fd, "/profiles/discharge/fem_right");
      struct Instant {
        std::string group, key, label;
        double t;
      };
      for (const auto& [t, key, label, seconds] :
           {Instant{"t_0.2", "t0p2", "0.2", 0.2}, Instant{"t_1", "t1", "1", 1.0}}) {
        int jammed = 0;
        const auto members = member_curves(dd, "/profiles/" + t + "/dem_mean_cg", "", seconds, &jammed);
        const auto member_ratios =
            member_curves(dd, "/profiles/" + t + "/dem_mean_cg", "/profiles/filled/dem_mean_cg", seconds);
        // Said in the comparison's name, so that the log, the result file and the report agree.
        const std::string flowing = jammed == 0 ? ""
                                                : fmt::format(" ({} DEM member{} jammed before t = {} s left out)",
                                                              jammed, jammed == 1 ? "" : "s", label);
        if (members.empty() && jammed > 0) {
          log << fmt::format("consistency discharge_{}: not compared (every DEM member jammed before t = {} s)\n", key,
                             label);
          continue;
        }
        // A dynamic FEM discharge (fem/dynamic_discharge.hpp) has a state at the instant itself,
        // compared like with like; the quasi-static one has its flow initiation only.
        const auto at_instant = curve(fd, "/profiles/" + t + "/fem_right");
        const auto& fem_flow = at_instant ? at_instant : flow_initiation;
        const std::string fem_state = at_instant ? "FEM (dynamic) at t = " + label + " s" : "FEM at flow initiation";
        compare("discharge_" + key, fem_state + " against the DEM at t = " + label + " s" + flowing, fem_flow, members);
        std::optional<ProfileSamples> fem_ratio;
        if (const auto ff = curve(fd, "/profiles/filled/fem_right"); fem_flow && ff) fem_ratio = ratio(*fem_flow, *ff);
        compare("discharge_ratio_" + key,
                "discharge / filled pressure: " + fem_state + ", DEM at t = " + label + " s" + flowing, fem_ratio,
                member_ratios);
      }
    }
    w.set_attribute("/consistency", "verdict", headline);
    w.commit();
  }
  return headline;
}

}  // namespace silo::cli
