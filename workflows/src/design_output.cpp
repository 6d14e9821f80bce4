#include "design_output.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include <fmt/format.h>

#include "design_uncertainty.hpp"
#include "silo/core/provenance.hpp"
#include "silo/core/result_store.hpp"
#include "silo/core/scene_record.hpp"
#include "silo/core/units.hpp"

namespace fs = std::filesystem;

namespace silo::cli {

namespace {

const char* const kStates[] = {"filled", "discharge"};

const StateLoads& state_of(const CaseLoads& l, int s) { return s == 0 ? l.filled : l.discharge; }

double ratio(double a, double b) { return std::isfinite(a) && std::isfinite(b) && b > 0.0 ? a / b : NAN; }

// The table's columns, one vector per numeric column and one list per text column, in order.
struct Table {
  std::vector<std::pair<std::string, std::vector<double>>> numbers;
  std::vector<std::pair<std::string, std::vector<std::string>>> texts;
  std::vector<double>& number(const std::string& name) {
    for (auto& [n, v] : numbers)
      if (n == name) return v;
    numbers.emplace_back(name, std::vector<double>{});
    return numbers.back().second;
  }
  std::vector<std::string>& text(const std::string& name) {
    for (auto& [n, v] : texts)
      if (n == name) return v;
    texts.emplace_back(name, std::vector<std::string>{});
    return texts.back().second;
  }
};

void geometry_columns(Table& t, const DesignPlan& p, const DesignCase& c) {
  const DesignMesh mesh = design_mesh(c, p.mesh);
  t.number("case").push_back(static_cast<double>(c.index));
  t.text("label").push_back(c.label);
  t.number("width_m").push_back(c.width);
  t.number("slenderness_hc_over_dc").push_back(c.slenderness);
  t.number("hopper_half_angle_deg").push_back(c.half_angle);
  t.number("hopper_height_m").push_back(c.hopper_height);
  // Each hopper wall's half-angle from the vertical (the two differ when the outlet is off-centre).
  for (int side : {-1, 1}) {
    const double run = 0.5 * c.width - side * c.outlet_offset() - 0.5 * c.outlet_width;
    t.number(side < 0 ? "hopper_left_half_angle_deg" : "hopper_right_half_angle_deg")
        .push_back(c.hopper() ? (c.eccentric() ? std::atan(run / c.hopper_height) / kDeg : c.half_angle) : 0.0);
  }
  t.number("outlet_width_m").push_back(c.outlet_width);
  t.number("outlet_eccentricity_eo_over_dc").push_back(c.eccentricity);
  t.number("outlet_offset_m").push_back(c.outlet_offset());
  t.number("fill_height_m").push_back(c.fill_height);
  t.number("wall_height_m").push_back(c.wall_height);
  t.number("mesh_nx").push_back(mesh.nx);
  t.number("mesh_ny").push_back(mesh.ny);
}

void load_columns(Table& t, const DesignPlan& p, const DesignCase& c, const std::vector<CaseLoads>& per_variant) {
  const CaseLoads& l = per_variant.front();
  const MacroMaterial& m = p.variants.front().material;
  t.text("en_slenderness_class").push_back(l.en_slenderness);
  // EN 1991-4 5.2.4.1 (e_o > 0.25 d_c, slender): EN's large-eccentricity discharge, not implemented.
  t.number("en_large_eccentricity").push_back(l.en_large_eccentricity ? 1.0 : 0.0);
  // EN's patch loads (C_pf, C_pe times the local p_hf, p_he) are not in the zone maxima: the
  // designer adds them, and an eccentric outlet raises C_pe (E = 2 e / d_c, EN 1991-4 5.2.2.2).
  t.number("en_patch_c_pf").push_back(l.en_patch_c_pf);
  t.number("en_patch_c_pe").push_back(l.en_patch_c_pe);
  t.number("jenike_limit_deg").push_back(jenike_limit_deg(m.phi_deg, m.phi_wall_deg, c.axisymmetric));
  t.text("flow_pattern_jenike").push_back(predicted_flow_pattern(c, m.phi_deg, m.phi_wall_deg));
  t.text("flow_pattern_fem").push_back(std::isnan(l.fem_mass_flow) ? "" : (l.fem_mass_flow == 1.0 ? "mass" : "funnel"));
  t.number("unit_weight_n_per_m3").push_back(l.unit_weight);
  t.number("fem_k_global").push_back(l.fem_k);
  bool exceeds = false;
  for (int s = 0; s < 2; ++s) {
    if (s == 1 && !p.discharge) continue;
    const std::string st = kStates[s];
    for (Zone z : kZones) {
      const auto zi = static_cast<std::size_t>(z);
      const std::string tag = st + "_" + zone_name(z);
      std::vector<double> fem_v, ratio_v;
      for (const auto& v : per_variant) {
        fem_v.push_back(state_of(v, s).fem_max[zi]);
        ratio_v.push_back(ratio(state_of(v, s).fem_max[zi], state_of(v, s).en_max[zi]));
      }
      const double fem = state_of(l, s).fem_max[zi], en = state_of(l, s).en_max[zi];
      t.number("fem_" + tag + "_max_pa").push_back(fem);
      t.number("en_" + tag + "_max_pa").push_back(en);
      t.number("slice_" + tag + "_max_pa").push_back(state_of(l, s).slice_max[zi]);
      t.number("fem_" + tag + "_peak_pa").push_back(state_of(l, s).fem_peak[zi]);
      t.number("en_" + tag + "_peak_pa").push_back(state_of(l, s).en_peak[zi]);
      t.number("ratio_fem_en_" + tag).push_back(ratio(fem, en));
      t.number("fem_" + tag + "_se_pa").push_back(spread_of(p.variants, fem_v).se);
      t.number("ratio_fem_en_" + tag + "_se").push_back(spread_of(p.variants, ratio_v).se);
      exceeds = exceeds || ratio(fem, en) > 1.0;
    }
    t.number("fem_" + st + "_wall_force_n_per_m").push_back(state_of(l, s).fem_wall_force);
    t.number("en_" + st + "_wall_force_n_per_m").push_back(state_of(l, s).en_wall_force);
    t.number("ratio_fem_en_" + st + "_wall_force")
        .push_back(ratio(state_of(l, s).fem_wall_force, state_of(l, s).en_wall_force));
  }
  t.number("fem_exceeds_en").push_back(exceeds ? 1.0 : 0.0);
  t.number("converged").push_back(l.converged ? 1.0 : 0.0);
  std::string note = l.note;
  const auto add_note = [&](const std::string& n) { note += (note.empty() ? "" : "; ") + n; };
  if (l.en_large_eccentricity)
    add_note(
        "EN 1991-4 5.2.4 large eccentricity discharge applies and is not implemented: EN's discharge loads "
        "here are the symmetric ones");
  if (c.eccentric() && !l.en_large_eccentricity && std::isfinite(l.en_patch_c_pe))
    add_note(
        fmt::format("EN's discharge patch load (C_pe = {:.3g}, raised by e_o; EN 1991-4 5.2.2.2) is not in the "
                    "EN zone maxima: a plane section has no circumferential patch",
                    l.en_patch_c_pe));
  if (l.en_hopper_missing)
    add_note("asymmetric hopper: no EN hopper load (EN 1991-4 section 6 is for a symmetric one)");
  for (std::size_t v = 1; v < per_variant.size(); ++v)
    if (!per_variant[v].ok || !per_variant[v].converged)
      note += fmt::format("{}the {} run failed: no se where its loads are missing", note.empty() ? "" : "; ",
                          p.variants[v].name);
  std::replace(note.begin(), note.end(), '\n', ' ');  // one line a case in the table
  t.text("note").push_back(note);
}

Table case_table(const DesignPlan& p, const DesignLoads& loads) {
  Table t;
  for (const auto& c : p.cases) {
    geometry_columns(t, p, c);
    load_columns(t, p, c, loads[c.index]);
    t.text("fem_result").push_back(p.jobs[p.runs[c.index][0].fem].cached.filename().string());
    t.text("analytic_result").push_back(p.jobs[p.runs[c.index][0].analytic].cached.filename().string());
  }
  return t;
}

std::string csv_field(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

void write_csv(const fs::path& file, const Table& t, std::size_t rows) {
  const fs::path tmp = file.string() + ".partial";
  {
    std::ofstream f(tmp);
    std::string head;
    for (const auto& [n, v] : t.numbers) head += (head.empty() ? "" : ",") + n;
    for (const auto& [n, v] : t.texts) head += "," + n;
    f << head << "\n";
    for (std::size_t r = 0; r < rows; ++r) {
      std::string line;
      for (const auto& [n, v] : t.numbers) line += (line.empty() ? "" : ",") + fmt::format("{:.6g}", v[r]);
      for (const auto& [n, v] : t.texts) line += "," + csv_field(v[r]);
      f << line << "\n";
    }
  }
  fs::rename(tmp, file);
}

std::string lines(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += s + "\n";
  return out;
}

// One profile with its normalised form: p / (gamma R) against z / h, R the hydraulic radius
// (DesignCase::hydraulic_radius) and h the height of the equivalent surface above the outlet.
void write_profile(ResultWriter& w, const std::string& g, const PressureProfile& prof, const std::vector<double>& se,
                   const DesignCase& c, double gamma) {
  if (prof.empty()) return;
  const double scale = gamma * c.hydraulic_radius();
  std::vector<double> zh, ph, sh;
  for (std::size_t i = 0; i < prof.z.size(); ++i) {
    zh.push_back(prof.z[i] / c.fill_height);
    ph.push_back(prof.p[i] / scale);
    sh.push_back(se.empty() ? NAN : se[i] / scale);
  }
  w.write_vector(g + "/z", prof.z, "m");
  w.write_vector(g + "/normal", prof.p, "Pa");
  w.write_vector(g + "/z_over_h", zh);
  w.write_vector(g + "/p_over_gamma_r", ph);
  w.write_vector(g + "/p_over_gamma_r_se", sh);
  if (!se.empty()) w.write_vector(g + "/normal_se", se, "Pa");
}

void write_windows(ResultWriter& w, const std::string& g, const WindowProfile& win, const DesignCase& c, double gamma) {
  if (win.empty()) return;
  const double scale = gamma * c.hydraulic_radius();
  std::vector<double> a, b, p;
  for (std::size_t i = 0; i < win.p.size(); ++i) {
    a.push_back(win.z0[i] / c.fill_height);
    b.push_back(win.z1[i] / c.fill_height);
    p.push_back(win.p[i] / scale);
  }
  w.write_vector(g + "/z0_over_h", a);
  w.write_vector(g + "/z1_over_h", b);
  w.write_vector(g + "/p_over_gamma_r", p);
  w.write_vector(g + "/normal", win.p, "Pa");
}

void write_envelopes(ResultWriter& w, const DesignPlan& p, const DesignLoads& loads) {
  for (const auto& c : p.cases) {
    const auto& per = loads[c.index];
    if (!per.front().ok) continue;
    const std::string base = fmt::format("/cases/case_{:03d}", c.index);
    for (int s = 0; s < 2; ++s) {
      if (s == 1 && !p.discharge) continue;
      for (const std::string src : {"fem", "fem_left", "en", "slice"}) {
        const auto pick = [&](const CaseLoads& l) -> const PressureProfile* {
          const StateLoads& st = state_of(l, s);
          return src == "fem" ? &st.fem : src == "fem_left" ? &st.fem_left : src == "en" ? &st.en : &st.slice;
        };
        std::vector<const PressureProfile*> profiles;
        for (const auto& l : per) profiles.push_back(l.ok ? pick(l) : nullptr);
        const auto se = profile_se(p.variants, profiles);
        write_profile(w, base + "/" + kStates[s] + "/" + src, *profiles.front(), se, c, per.front().unit_weight);
      }
      write_windows(w, base + "/" + kStates[s] + "/fem_windows", state_of(per.front(), s).fem_windows, c,
                    per.front().unit_weight);
      write_windows(w, base + "/" + kStates[s] + "/fem_left_windows", state_of(per.front(), s).fem_left_windows, c,
                    per.front().unit_weight);
    }
  }
}

// One row per case, state, zone, source (fem, en) and parameter: its part in the zone maximum.
void write_uncertainty(ResultWriter& w, const DesignPlan& p, const DesignLoads& loads, const fs::path& csv) {
  const auto params = varied_parameters(p.variants);
  w.write_text("/uncertainty/parameters", lines(params));
  std::map<std::string, std::vector<double>> col;
  std::vector<std::string> state_col, zone_col, source_col, param_col;
  std::map<std::string, std::vector<double>> share_sum, share_count;
  for (const auto& c : p.cases)
    for (int s = 0; s < 2; ++s) {
      if (s == 1 && !p.discharge) continue;
      for (Zone z : kZones)
        for (const char* src : {"fem", "en"}) {
          std::vector<double> v;
          for (const auto& l : loads[c.index])
            v.push_back(std::string(src) == "fem" ? state_of(l, s).fem_max[static_cast<std::size_t>(z)]
                                                  : state_of(l, s).en_max[static_cast<std::size_t>(z)]);
          if (std::isnan(v.front())) continue;
          const Spread sp = spread_of(p.variants, v);
          const std::string tag = fmt::format("{}_{}_{}", src, kStates[s], zone_name(z));
          for (std::size_t k = 0; k < sp.parts.size(); ++k) {
            const auto& part = sp.parts[k];
            col["case"].push_back(static_cast<double>(c.index));
            col["nominal_pa"].push_back(v.front());
            col["minus_pa"].push_back(part.minus);
            col["plus_pa"].push_back(part.plus);
            col["half_difference_pa"].push_back(part.half_difference);
            col["se_pa"].push_back(sp.se);
            col["share"].push_back(part.share);
            state_col.push_back(kStates[s]);
            zone_col.push_back(zone_name(z));
            source_col.push_back(src);
            param_col.push_back(part.parameter);
            auto& sum = share_sum[tag];
            auto& cnt = share_count[tag];
            sum.resize(params.size(), 0.0);
            cnt.resize(params.size(), 0.0);
            if (std::isfinite(part.share)) {
              sum[k] += part.share;
              cnt[k] += 1.0;
            }
          }
        }
    }
  for (const auto& [name, v] : col) w.write_vector("/uncertainty/" + name, v, name.ends_with("_pa") ? "Pa" : "");
  w.write_text("/uncertainty/state", lines(state_col));
  w.write_text("/uncertainty/zone", lines(zone_col));
  w.write_text("/uncertainty/source", lines(source_col));
  w.write_text("/uncertainty/parameter", lines(param_col));
  // The mean share of each parameter over the cases, per quantity: what the shares figure draws.
  for (const auto& [tag, sum] : share_sum) {
    std::vector<double> mean(sum.size());
    for (std::size_t k = 0; k < sum.size(); ++k) mean[k] = share_count[tag][k] > 0 ? sum[k] / share_count[tag][k] : NAN;
    w.write_vector("/uncertainty/mean_share/" + tag, mean);
  }
  const fs::path tmp = csv.string() + ".partial";
  {
    std::ofstream f(tmp);
    f << "case,state,zone,source,parameter,nominal_pa,minus_pa,plus_pa,half_difference_pa,se_pa,share\n";
    for (std::size_t r = 0; r < state_col.size(); ++r)
      f << fmt::format("{:.0f},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.4g}\n", col["case"][r], state_col[r],
                       zone_col[r], source_col[r], param_col[r], col["nominal_pa"][r], col["minus_pa"][r],
                       col["plus_pa"][r], col["half_difference_pa"][r], col["se_pa"][r], col["share"][r]);
  }
  fs::rename(tmp, csv);
}

// Jenike's limit of the hopper half-angle (plane flow, or conical for circular silos) over a
// range of wall friction angles, at the material's phi_i: the boundary the flow-pattern map draws.
void write_flow_map(ResultWriter& w, const DesignPlan& p) {
  const MacroMaterial& m = p.variants.front().material;
  const bool conical = p.shape == "axisymmetric";
  std::vector<double> phi_w, limit;
  for (double a = 0.0; a <= 45.0 + 1e-9; a += 0.5) {
    const double l = jenike_limit_deg(m.phi_deg, a, conical);
    if (!(l > 0.0)) break;
    phi_w.push_back(a);
    limit.push_back(l);
  }
  w.write_vector("/flow_map/phi_w_deg", phi_w, "deg");
  w.write_vector("/flow_map/jenike_limit_deg", limit, "deg");
  w.set_attribute("/flow_map", "phi_i_deg", m.phi_deg);
  w.set_attribute("/flow_map", "phi_w_deg", m.phi_wall_deg);
  w.set_attribute("/flow_map", "flow", conical ? "conical" : "plane");
  std::vector<double> phi_w_var;
  for (const auto& v : p.variants) phi_w_var.push_back(v.material.phi_wall_deg);
  w.write_vector("/flow_map/variant_phi_w_deg", phi_w_var, "deg");
}

void write_provenance(ResultWriter& w, const Scene& design, const DesignPlan& p, const JobsSummary& jobs,
                      const std::string& command) {
  write_scene_group(w, design);
  Provenance prov = Provenance::start();
  prov.command = command;
  prov.write(w);
  const std::string g = "/design";
  w.set_attribute(g, "material_file", p.variants.front().file.string());
  w.set_attribute(g, "material_hash", p.variants.front().hash);
  w.set_attribute(g, "material_name", p.variants.front().material.name);
  w.set_attribute(g, "fem_scene", p.fem_scene.string());
  w.set_attribute(g, "fem_scene_hash", p.fem_scene_hash);
  w.set_attribute(g, "mesh", p.mesh);
  w.set_attribute(g, "shape", p.shape);
  w.set_attribute(g, "loading", p.loading);
  w.set_attribute(g, "discharge", static_cast<std::int64_t>(p.discharge ? 1 : 0));
  w.set_attribute(g, "transition_band", p.transition_band);
  w.set_attribute(g, "runs", static_cast<std::int64_t>(p.jobs.size()));
  w.set_attribute(g, "runs_computed", static_cast<std::int64_t>(jobs.ran));
  w.set_attribute(g, "runs_cached", static_cast<std::int64_t>(jobs.cached));
  w.set_attribute(g, "runs_failed", static_cast<std::int64_t>(jobs.failed));
  std::vector<std::string> names, keys;
  for (const auto& v : p.variants) names.push_back(v.name + " " + v.hash);
  for (const auto& j : p.jobs) keys.push_back(j.cached.filename().string() + " " + j.what);
  w.write_text(g + "/materials", lines(names));
  w.write_text(g + "/runs", lines(keys));
}

}  // namespace

void write_design_outputs(const Scene& design, const DesignPlan& p, const DesignLoads& loads, const JobsSummary& jobs,
                          const std::string& command) {
  const Table t = case_table(p, loads);
  write_csv(p.out / "design.csv", t, p.cases.size());
  ResultWriter w(p.out / "design.h5");
  write_provenance(w, design, p, jobs, command);
  for (const auto& [name, v] : t.numbers) w.write_vector("/cases/" + name, v);
  for (const auto& [name, v] : t.texts) w.write_text("/cases/" + name, lines(v));
  write_envelopes(w, p, loads);
  write_uncertainty(w, p, loads, p.out / "uncertainty.csv");
  write_flow_map(w, p);
  w.commit();
}

}  // namespace silo::cli
