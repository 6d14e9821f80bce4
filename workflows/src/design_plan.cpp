#include "design_plan.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <ostream>
#include <sstream>

#include <fmt/format.h>

#include "pipeline.hpp"
#include "runners.hpp"
#include "silo/calibration/material_io.hpp"
#include "silo/core/error.hpp"
#include "silo/core/lateral_pressure_ratio.hpp"
#include "silo/core/macro_material_io.hpp"
#include "silo/core/outlet_offset.hpp"
#include "silo/core/text_file.hpp"
#include "silo/core/units.hpp"
#include "stage_cache.hpp"

namespace fs = std::filesystem;

namespace silo::cli {

namespace {

// The text of a file named_file() found; refused naming it if it cannot be read.
std::string read_text(const fs::path& p) {
  const auto text = read_text_file(p);
  if (!text) throw InputError(p.string() + ": cannot read the file");
  return *text;
}

// A file the design names, relative to the design scene; refused naming the key if absent.
fs::path named_file(const Scene& s, const std::string& key) {
  const std::string& ref = s.string(key);
  const fs::path p = fs::absolute(s.file_path(key));
  if (ref.empty() || !fs::is_regular_file(p))
    throw s.error(key, fmt::format("'{}' not found (looked for {}); allowed: an existing file", ref, p.string()));
  return p.lexically_normal();
}

const std::vector<double>& sweep(const Scene& s, const std::string& key) {
  const auto& v = s.number_list(key);
  if (v.empty()) throw s.error(key, "the list is empty; allowed: at least one value");
  return v;
}

std::string number_text(double v) { return fmt::format("{:g}", v); }

// e_o / d_c of an outlet of width b in a silo of width w: within the base, and strictly inside
// it over a hopper (each hopper wall needs a run); refused naming the sweep key.
void check_eccentricity(const Scene& s, double e, double w, double b, bool hopper) {
  const double limit = 0.5 * (1.0 - b / w);
  if (!outlet_offset_violation(e * w, w, b, hopper).empty())  // the scenes' rule (core/outlet_offset.hpp)
    throw s.error("design.outlet_eccentricities",
                  fmt::format("e_o/d_c = {:g} puts the outlet (B = {:g} m) past the wall of the d_c = {:g} m silo; "
                              "allowed: 0 <= e_o/d_c {} (1 - B/d_c)/2 = {:g}",
                              e, b, w, hopper ? "<" : "<=", limit));
}

// The grid of the swept lists, widths outermost and outlet positions innermost.
std::vector<DesignCase> design_cases(const Scene& s, const MacroMaterial& m) {
  const bool circular = s.string("design.shape") == "axisymmetric";
  const auto& widths = sweep(s, "design.widths");
  const auto& slender = sweep(s, "design.slenderness");
  const auto& angles = sweep(s, "design.hopper_half_angles");
  const auto& outlets = sweep(s, "design.outlet_widths");
  const auto& eccentricities = sweep(s, "design.outlet_eccentricities");
  if (circular && std::any_of(eccentricities.begin(), eccentricities.end(), [](double e) { return e > 0.0; }))
    throw s.error("design.outlet_eccentricities",
                  "[0] with design.shape = \"axisymmetric\" (a circular silo with an eccentric outlet is not "
                  "axisymmetric)");
  for (double a : angles)
    if (a > 0.0 && a < 5.0)
      throw s.error("design.hopper_half_angles",
                    fmt::format("{:g} deg is neither a flat bottom nor a hopper; allowed: 0 (flat) or 5 <= beta "
                                "<= 70 deg",
                                a));
  std::vector<DesignCase> cases;
  for (double w : widths)
    for (double sl : slender)
      for (double a : angles)
        for (double b : outlets)
          for (double e : eccentricities) {
            if (b >= w)
              throw s.error(
                  "design.outlet_widths",
                  fmt::format("B = {:g} m is not narrower than the width d_c = {:g} m; allowed: 0 < B < d_c", b, w));
            check_eccentricity(s, e, w, b, a > 0.0);
            DesignCase c;
            c.index = cases.size();
            c.width = w;
            c.slenderness = sl;
            c.half_angle = a;
            c.outlet_width = b;
            c.eccentricity = e;
            c.axisymmetric = circular;
            c.hopper_height = a > 0.0 ? 0.5 * (w - b) / std::tan(a * kDeg) : 0.0;
            c.fill_height = c.hopper_height + sl * w;
            // The FEM's heap at the angle of repose has its mean at fill_height and rises
            // (d_c / 2) tan(phi_r) from the wall to its apex: a triangle over the width puts the apex
            // half the rise above the mean, a cone over the circle (mean over its area) two thirds.
            const double rise = 0.5 * w * std::tan(m.phi_repose_deg * kDeg);
            c.wall_height = c.fill_height + (circular ? 2.0 / 3.0 : 0.5) * rise + 0.02 * w;
            c.label = fmt::format("hc/dc {}, {}, B {} m{}, dc {} m", number_text(sl),
                                  a > 0.0 ? fmt::format("hopper {} deg", number_text(a)) : std::string("flat"),
                                  number_text(b), e > 0.0 ? fmt::format(" at e_o {} m", number_text(e * w)) : "",
                                  number_text(w));
            cases.push_back(c);
          }
  return cases;
}

MaterialVariant variant_of(const MacroMaterial& base, const std::string& parameter, int sign, double se,
                           const std::string& origin) {
  MaterialVariant v;
  v.parameter = parameter;
  v.sign = sign;
  v.delta = sign * se;
  v.name = parameter + (sign < 0 ? "-" : "+");
  v.material = base;
  MacroMaterial& m = v.material;
  if (parameter == "phi_i") m.phi_deg += v.delta;
  if (parameter == "phi_w") m.phi_wall_deg += v.delta;
  if (parameter == "janbu_number") m.janbu_n_number += v.delta;
  if (parameter == "k") {
    // The analytic stage's K is k_janssen, else 1.1 k0 (lateral_pressure_ratio.hpp); the FEM's
    // lateral ratio under uniaxial strain is K0 = nu / (1 - nu), so dnu = dK (1 - nu)^2.
    if (m.k_janssen > 0.0)
      m.k_janssen += v.delta;
    else
      m.k0 += v.delta / 1.1;
    m.poisson += v.delta * (1.0 - base.poisson) * (1.0 - base.poisson);
  }
  m.name = base.name + " (" + v.name + " 1 se)";
  v.text = fmt::format("# silo design: {} with {} {} 1 standard error ({:+g})\n", origin, parameter,
                       sign < 0 ? "-" : "+", v.delta) +
           calibration::macro_material_toml(m);
  // Refused here, naming the standard error, if the variation leaves the material's range.
  try {
    parse_macro_material_toml(v.text, origin + " " + v.name);
  } catch (const InputError& e) {
    throw InputError(fmt::format("design.uncertainty.se_{}: {} 1 se leaves the material's range: {}", parameter,
                                 sign < 0 ? "-" : "+", e.what()));
  }
  v.hash = content_hash(v.text);
  return v;
}

std::vector<MaterialVariant> material_variants(const Scene& s, const fs::path& file) {
  MaterialVariant nominal;
  nominal.text = read_text(file);
  nominal.material = parse_macro_material_toml(nominal.text, file.string());
  nominal.hash = content_hash(nominal.text);
  nominal.file = file;
  std::vector<MaterialVariant> out = {nominal};
  if (!s.boolean("design.uncertainty.enabled")) return out;
  for (const char* p : {"phi_i", "phi_w", "k", "janbu_number"}) {
    const std::string key = std::string("design.uncertainty.se_") + p;
    const double se = s.number(key);
    if (se <= 0.0) continue;
    if (std::string(p) == "k" && lateral_pressure_ratio(nominal.material).source == LateralRatioSource::kFrictionAngle)
      throw s.error(key, "the material measured no K (k_janssen = k0 = 0: its K follows phi_i); allowed: 0");
    for (int sign : {-1, +1}) out.push_back(variant_of(nominal.material, p, sign, se, file.string()));
  }
  return out;
}

}  // namespace

DesignMesh design_mesh(const DesignCase& c, const std::string& quality) {
  // Rows of at most 0.9 B (quick) or 0.45 B (full) over the outlet, so that the gate's row stays
  // below fem/'s limit of B at every height the heap reaches.
  const bool full = quality == "full";
  const double row = (full ? 0.45 : 0.9) * c.outlet_width;
  DesignMesh m;
  m.nx = (full ? 20 : 8) * (c.eccentric() ? 2 : 1);
  m.ny = std::max(full ? 60 : 30, static_cast<int>(std::ceil(c.wall_height / row)));
  return m;
}

namespace {

std::vector<std::string> geometry_overrides(const DesignCase& c) {
  std::vector<std::string> o = {
      fmt::format("geometry.shape={}", c.axisymmetric ? "axisymmetric" : "plane"),
      fmt::format("geometry.width={:.17g}", c.width),
      fmt::format("geometry.height={:.17g}", c.wall_height),
      fmt::format("geometry.bottom={}", c.hopper() ? "hopper" : "flat"),
      fmt::format("geometry.outlet_width={:.17g}", c.outlet_width),
      fmt::format("solid.fill_height={:.17g}", c.fill_height),
  };
  if (c.hopper()) o.push_back(fmt::format("geometry.hopper_height={:.17g}", c.hopper_height));
  if (c.eccentric()) o.push_back(fmt::format("geometry.outlet_offset={:.17g}", c.outlet_offset()));
  return o;
}

std::vector<std::string> fem_overrides(const DesignPlan& p, const DesignCase& c, const MaterialVariant& v) {
  auto o = geometry_overrides(c);
  const DesignMesh mesh = design_mesh(c, p.mesh);
  o.push_back("fem.material_file=" + v.file.string());
  o.push_back("fem.loading.method=" + p.loading);
  o.push_back(std::string("fem.analysis=") + (p.discharge ? "fill_discharge" : "fill"));
  o.push_back(fmt::format("fem.mesh.nx={}", mesh.nx));
  o.push_back(fmt::format("fem.mesh.ny={}", mesh.ny));
  if (c.eccentric()) {
    o.push_back("fem.mesh.symmetry=full");  // an off-centre outlet breaks the mirror
    // Backtracking at every Newton iteration: with the calibrated sand's Janbu stiffness the
    // first gravity step of the eccentric 30 deg hopper (d_c = 5 m, B = 1 m, e_o = 1.3-1.5 m,
    // quick mesh) did not converge with the watchdog's full steps, even after 8 cut-backs; with
    // the line search at every iteration it converges in 40 iterations (KINSOL too).
    o.push_back("fem.solver.watchdog=0");
  }
  // The FEM's mesh-objective wall loads over windows of EN 1991-4's patch band, s = pi d_c / 16
  // (EN 5.2.1.2), the height over which EN itself lets a wall pressure vary.
  if (p.discharge) o.push_back(fmt::format("fem.discharge.pressure_window={:.17g}", std::numbers::pi * c.width / 16));
  o.insert(o.end(), p.fem_set.begin(), p.fem_set.end());
  return o;
}

std::vector<std::string> analytic_overrides(const DesignPlan& p, const DesignCase& c, const MaterialVariant& v) {
  auto o = geometry_overrides(c);
  o.push_back("analytic.material_file=" + v.file.string());
  o.push_back(std::string("analytic.discharge=") + (p.discharge ? "true" : "false"));
  // The slice method integrates a symmetric hopper: an asymmetric one is refused there
  // (core/src/analytic_options.cpp), so those cases run Janssen and EN 1991-4 only.
  if (c.eccentric() && c.hopper()) o.push_back("analytic.theories=[\"janssen\", \"en1991_4\"]");
  o.insert(o.end(), p.analytic_set.begin(), p.analytic_set.end());
  return o;
}

std::string analytic_base_text(const DesignPlan& p) {
  return fmt::format(
      "# The analytic runs of the design {} (silo design): every geometry and the material come\n"
      "# from the design's overrides.\n[scene]\nkind = \"analytic\"\nname = \"{}_analytic\"\n\n"
      "[solid]\ndensity = 1000.0  # required by the kind; the material file replaces it\n\n"
      "[analytic]\nplot = false\n",
      p.scene_file.string(), p.name);
}

fs::path analytic_base_file(const DesignPlan& p) { return p.out / "scenes" / "analytic.toml"; }

// Every check `silo check` makes on the case's FEM and analytic scene, nothing run or written.
void check_case(const DesignPlan& p, const DesignCase& c) {
  RunContext check;
  check.check_only = true;
  check.output = "unused.h5";
  const std::string where = fmt::format("{}: case {} ({})", p.scene_file.string(), c.index, c.label);
  try {
    const Scene fem = Scene::from_file(p.fem_scene, full_schema(), fem_overrides(p, c, p.variants.front()));
    if (fem.kind() != "fem")
      throw InputError(fmt::format("design.fem_scene: {} is a scene of kind '{}'; allowed: kind fem",
                                   p.fem_scene.string(), fem.kind()));
    run_scene_of_its_kind(fem, check);
    const Scene analytic = Scene::from_text(analytic_base_text(p), analytic_base_file(p).string(), full_schema(),
                                            analytic_overrides(p, c, p.variants.front()));
    run_scene_of_its_kind(analytic, check);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", where, e.what()));
  }
}

}  // namespace

DesignPlan read_design(const Scene& s, const fs::path& output_dir) {
  DesignPlan p;
  p.scene_file = fs::absolute(s.origin()).lexically_normal();
  p.name = s.string("scene.name");
  const fs::path material = named_file(s, "design.material_file");
  p.fem_scene = named_file(s, "design.fem_scene");
  p.fem_scene_hash = content_hash(read_text(p.fem_scene));
  p.fem_set = s.string_list("design.fem_set");
  p.analytic_set = s.string_list("design.analytic_set");
  p.loading = s.string("design.loading");
  p.mesh = s.string("design.mesh");
  p.shape = s.string("design.shape");
  p.discharge = s.boolean("design.discharge");
  if (p.shape == "axisymmetric" && p.discharge)
    throw s.error("design.discharge",
                  "false with design.shape = \"axisymmetric\" (the FEM of a circular silo fills; its discharge is "
                  "not verified, fem/src/fem_scene.cpp)");
  p.report = s.boolean("design.report");
  p.transition_band = s.number("design.transition_band");
  p.variants = material_variants(s, material);
  p.cases = design_cases(s, p.variants.front().material);
  p.out = fs::absolute(output_dir.empty() ? fs::path("results") / p.name : output_dir).lexically_normal();
  for (const auto& c : p.cases) check_case(p, c);
  return p;
}

void materialise_design(DesignPlan& p, std::ostream& log) {
  for (const char* sub : {"scenes", "cache", "logs", "materials"}) fs::create_directories(p.out / sub);
  for (auto& v : p.variants) {
    if (v.parameter.empty()) continue;
    v.file = p.out / "materials" /
             fmt::format("{}{}-{}.material.toml", v.parameter, v.sign < 0 ? "_minus" : "_plus", v.hash);
    if (!fs::exists(v.file)) write_text_file_atomically(v.file, v.text, "design material");
  }
  // Atomically, like every file a concurrent run into the same folder may be reading.
  write_text_file_atomically(analytic_base_file(p), analytic_base_text(p), "design analytic scene");
  p.jobs.clear();
  p.runs.assign(p.cases.size(), std::vector<CaseRuns>(p.variants.size()));
  std::vector<std::string> keys;
  // A run's key: its effective scene without the material's path, the material's content, the
  // model versions of its kind (stage_cache.hpp). Two cases or variants that need the same run
  // (an analytic run does not see the stiffness) share it.
  const auto add = [&](const std::string& kind, const fs::path& scene_file, const std::vector<std::string>& overrides,
                       const MaterialVariant& v, const std::string& what) {
    const Scene scene = Scene::from_file(scene_file, full_schema(), overrides);
    std::string text;
    std::istringstream lines(scene_key_text(scene));
    for (std::string line; std::getline(lines, line);)
      if (line.rfind("fem.material_file", 0) != 0 && line.rfind("analytic.material_file", 0) != 0) text += line + "\n";
    const MacroMaterial& m = v.material;
    const bool sees_stiffness = kind == "fem";
    MacroMaterial seen = m;
    if (!sees_stiffness) {  // the analytic theories read neither the stiffness nor the name
      seen.janbu_n_number = seen.poisson = 0.0;
      seen.name.clear();
    }
    text += "material=" + content_hash(calibration::macro_material_toml(seen)) + "\n" + model_versions_key(kind);
    const std::string key = content_hash(text);
    const auto it = std::find(keys.begin(), keys.end(), kind + key);
    if (it != keys.end()) return static_cast<std::size_t>(it - keys.begin());
    keys.push_back(kind + key);
    p.jobs.push_back({kind, scene_file, overrides, what, key, p.out / "cache" / fmt::format("{}-{}.h5", kind, key)});
    return p.jobs.size() - 1;
  };
  for (const auto& c : p.cases)
    for (std::size_t vi = 0; vi < p.variants.size(); ++vi) {
      const MaterialVariant& v = p.variants[vi];
      const std::string what = fmt::format("case {} ({}), {}", c.index, c.label, v.name);
      p.runs[c.index][vi].fem = add("fem", p.fem_scene, fem_overrides(p, c, v), v, what + ", fem");
      p.runs[c.index][vi].analytic =
          add("analytic", analytic_base_file(p), analytic_overrides(p, c, v), v, what + ", analytic");
    }
  log << fmt::format("design {}: {} cases x {} material(s), {} distinct runs into {}\n", p.name, p.cases.size(),
                     p.variants.size(), p.jobs.size(), p.out.string());
}

}  // namespace silo::cli
