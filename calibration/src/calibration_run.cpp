// The calibration runner behind `silo calibrate` (docs/calibration.md).
#include "silo/calibration/calibration_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <ostream>

#include "silo/calibration/calibration_schema.hpp"
#include "silo/calibration/decoupled_calibration.hpp"
#include "silo/calibration/dem_virtual_lab.hpp"
#include "silo/calibration/material_io.hpp"
#include "silo/calibration/synthetic_models.hpp"
#include "silo/core/error.hpp"
#include "silo/core/scene_record.hpp"
#include "silo/dem/disc_material.hpp"

namespace silo::calibration {
namespace {

// Macro material from the forward model's outputs (mean over seeds) where no fit summary
// exists (the surrogate): each named output replaces its material value.
MacroMaterial material_from_outputs(const std::vector<std::string>& names, const std::vector<double>& y,
                                    MacroMaterial m) {
  for (std::size_t i = 0; i < names.size() && i < y.size(); ++i) {
    const auto& n = names[i];
    if (n == "phi_i") m.phi_deg = y[i];
    if (n == "phi_w") m.phi_wall_deg = y[i];
    if (n == "phi_r") m.phi_repose_deg = y[i];
    if (n == "k0") m.k0 = y[i];
    if (n == "density" && y[i] > 0.0) m.density = y[i];  // 0: the lab's curve had no solid fraction
    if (n == "psi") m.psi_deg = std::max(0.0, y[i]);
    if (n == "poisson") m.poisson = y[i];
    if (n == "janbu_number") m.janbu_n_number = y[i];
    // A linear contact law gives n near 0 (a stiffness independent of the stress level for a fixed
    // fabric), so a seed mean can fall just below 0 by scatter (cobbles, dem-lab/5: 0.08 +- 0.12
    // between seeds); the material's range is 0 <= n <= 1 (core/src/macro_material_io.cpp).
    if (n == "janbu_exponent") m.janbu_exponent = std::clamp(y[i], 0.0, 1.0);
    // The fill test measures the lateral ratio and wall friction a silo fill develops, and the
    // bulk density of a poured fill (after the oedometer's in the output order, so it wins).
    if (n == "k_fill") m.k_janssen = y[i];
    if (n == "mu_fill") m.mu_fill = y[i];
    if (n == "fill_height") m.fill_test_height = y[i];
    if (n == "fill_width") m.fill_test_width = y[i];
    if (n == "fill_density" && y[i] > 0.0) m.density = y[i];
  }
  return m;
}

// Poisson's ratio of the material: the FEM fills with an elastic-plastic solid whose lateral
// ratio below yield is the elastic uniaxial-strain one, K = nu / (1 - nu) (plane strain, e.g.
// Timoshenko & Goodier 1970), so nu = K / (1 + K) carries a measured K into the FEM. The
// biaxial's initial slopes (nu 0.25 for the cobbles) are the discs' small-strain stiffness, not
// the ratio a fill locks in (docs/calibration.md). K >= 1 has no elastic nu below 0.5: the
// largest nu the FEM accepts, 0.49 (K = 0.96), is written and said.
void apply_measured_lateral_ratio(const Scene& sc, const std::vector<std::string>& names,
                                  const std::vector<double>& means, MacroMaterial& m, std::ostream* log) {
  const std::string from = sc.string("calibration.poisson_from");
  const bool has_fill = std::find(names.begin(), names.end(), "k_fill") != names.end();
  const bool has_k0 = m.k0 > 0.0;
  std::string source;
  double k = 0.0;
  if ((from == "k_fill" || from == "k_fill_loaded" || from == "deposition") && has_fill && m.k_janssen > 0.0) {
    source = "K_fill";
    k = m.k_janssen;
  } else if (from != "biaxial" && has_k0) {
    source = "K0";
    k = m.k0;
  }
  constexpr double kMaxNu = 0.49;
  // The loaded fill test's incremental ratio above its transition stress (fill_loading.hpp):
  // the second branch of a stepped nu. Only beside K_fill, whose branch is below it.
  auto mean_of = [&](const char* name) {
    const auto at = std::find(names.begin(), names.end(), name);
    return at == names.end() ? 0.0 : means[static_cast<std::size_t>(at - names.begin())];
  };
  const double k_loaded = mean_of("k_fill_loaded"), transition = mean_of("fill_transition_stress");
  const bool stepped = from == "k_fill_loaded" && source == "K_fill" && k_loaded > 0.0 && transition > 0.0;
  m.poisson_loaded = 0.0;
  m.poisson_transition_stress = 0.0;
  m.deposition_ratio = 0.0;
  if (source.empty()) return;
  const double biaxial_nu = m.poisson;
  if (from == "deposition") {
    // nu stays the biaxial's: with it the FEM's constrained modulus (lambda + 2 G) and shear
    // modulus are the discs' own; the fill's lateral ratio enters as the deposition coupling.
    constexpr double kMaxRatio = 0.99;  // the coupling must leave the plane matrix positive definite
    m.deposition_ratio = std::min(k, kMaxRatio);
    if (log)
      *log << fmt::format(
          "deposition ratio {:.4g} from {} = {:.4g}{}; Poisson's ratio {:.4g} from the biaxial's "
          "initial slope\n",
          m.deposition_ratio, source, k, k > kMaxRatio ? fmt::format(", capped at {}", kMaxRatio) : std::string(),
          biaxial_nu);
    return;
  }
  m.poisson = std::min(k / (1.0 + k), kMaxNu);
  if (stepped) {
    m.poisson_transition_stress = transition;
    m.poisson_loaded = std::min(k_loaded / (1.0 + k_loaded), kMaxNu);
  }
  if (!log) return;
  auto capped = [&](double kk) {
    return kk / (1.0 + kk) > kMaxNu ? fmt::format(", capped at {} (K = {:.3g})", kMaxNu, kMaxNu / (1 - kMaxNu))
                                    : std::string();
  };
  *log << fmt::format(
      "Poisson's ratio {:.4g} = {} / (1 + {}) from {} = {:.4g}{}{} (the biaxial's initial slope gave "
      "{:.4g}; calibration.poisson_from = \"biaxial\" keeps that)\n",
      m.poisson, source, source, source, k, capped(k),
      stepped ? fmt::format(" below the fill test's transition stress {:.4g} kPa", m.poisson_transition_stress / 1e3)
              : std::string(),
      biaxial_nu);
  if (stepped)
    *log << fmt::format(
        "Poisson's ratio {:.4g} = K_fill_loaded / (1 + K_fill_loaded) from K_fill_loaded = {:.4g}{} "
        "at and above it\n",
        m.poisson_loaded, k_loaded, capped(k_loaded));
}

VirtualLabPlan plan_from_scene(const Scene& sc, int parallel_tests) {
  VirtualLabPlan p;
  p.confining_stresses = sc.number_list("calibration.confining_stresses");
  p.oedometer_stress = sc.number("calibration.oedometer_stress");
  p.density_stress = sc.number("calibration.density_stress");
  if (p.oedometer_stress > 0.0 && p.density_stress > p.oedometer_stress)
    throw sc.error("calibration.density_stress",
                   fmt::format("at most calibration.oedometer_stress = {} Pa", p.oedometer_stress));
  p.wall_normal_stresses = sc.number_list("calibration.wall_normal_stresses");
  p.heap = sc.boolean("calibration.heap");
  p.fill = sc.boolean("calibration.fill_test");
  p.fill_conditions = {sc.number("calibration.fill_drop_height"), sc.number("calibration.fill_inlet_speed"),
                       sc.number("calibration.fill_feed_flux"), sc.number("calibration.fill_silo_height")};
  p.biaxial.mohr_coulomb.fit_cohesion = sc.boolean("calibration.fit_cohesion");
  if (p.biaxial.mohr_coulomb.fit_cohesion && p.confining_stresses.size() < 3)
    throw sc.error("calibration.confining_stresses", "at least 3 stresses when calibration.fit_cohesion = true");
  if (p.confining_stresses.empty()) throw sc.error("calibration.confining_stresses", "at least 1 stress");
  if (p.wall_normal_stresses.empty()) throw sc.error("calibration.wall_normal_stresses", "at least 1 stress");
  p.parallel_tests = std::max(1, parallel_tests);
  return p;
}

std::vector<std::string> target_names(const std::vector<MacroTarget>& ts) {
  std::vector<std::string> n;
  for (const auto& t : ts) n.push_back(t.output);
  return n;
}

bool is_wall_output(const std::string& n) { return n == "phi_w" || n == "phi_w_peak"; }

// The forward models of a calibration: full() measures everything the material needs (the
// full plan); the search uses models reduced to the tests its targets need (plan_for_outputs),
// one per block when decoupled. Without a lab (the surrogate) every search uses full().
class CalibrationModels {
 public:
  CalibrationModels(const Scene& sc, const CalibrationRunSettings& st) : plan_(plan_from_scene(sc, st.parallel_tests)) {
    if (sc.string("calibration.model") == "disc_surrogate") {
      model_ = std::make_unique<DiscSurrogateModel>(1.0);
      return;
    }
    if (!st.dem_lab)
      throw RunError(
          fmt::format("{}: calibration.model = \"dem_virtual_lab\" needs the DEM virtual "
                      "lab, which this build does not have yet (use model = "
                      "\"disc_surrogate\" to try the pipeline)",
                      sc.origin()));
    lab_ = st.dem_lab(sc);
    auto vm = std::make_unique<VirtualLabModel>(*lab_, plan_);
    lab_model_ = vm.get();
    model_ = std::move(vm);
  }

  ForwardModel& full() const { return *model_; }
  // The lab model of the full plan (null for the surrogate).
  VirtualLabModel* lab_model() const { return lab_model_; }
  const DemVirtualLab* dem_lab() const { return dynamic_cast<const DemVirtualLab*>(lab_.get()); }

  ForwardModel* for_outputs(const std::vector<std::string>& outputs) {
    if (!lab_) return model_.get();
    search_models_.push_back(std::make_unique<VirtualLabModel>(*lab_, plan_for_outputs(plan_, outputs)));
    return search_models_.back().get();
  }

 private:
  VirtualLabPlan plan_;
  std::unique_ptr<VirtualLab> lab_;
  std::unique_ptr<ForwardModel> model_;
  std::vector<std::unique_ptr<ForwardModel>> search_models_;
  VirtualLabModel* lab_model_ = nullptr;
};

// Block 0: the material's own angles (and K0) from friction, rolling resistance, stiffness;
// block 1: the wall friction angle from the wall friction, at block 0's material. A block
// without a target is left out.
std::vector<SearchBlock> decoupled_blocks(const InverseCalibrationOptions& o, CalibrationModels& models) {
  std::vector<SearchBlock> blocks(2);
  blocks[0].parameters = {"friction", "rolling_resistance", "stiffness"};
  blocks[1].parameters = {"wall_friction"};
  for (const auto& t : o.targets) blocks[is_wall_output(t.output) ? 1 : 0].targets.push_back(t.output);
  std::vector<SearchBlock> used;
  for (auto& b : blocks)
    if (!b.targets.empty()) {
      b.model = models.for_outputs(b.targets);
      used.push_back(b);
    }
  return used;
}

// The point the material is measured at: the inverse search's best point (its report into
// `report`), or for the forward direction the parameters' lower bounds.
std::vector<double> calibrated_point(const Scene& sc, const InverseCalibrationOptions& o, CalibrationModels& models,
                                     EvaluationCache& cache, std::optional<CalibrationReport>& report,
                                     std::ostream* log) {
  std::vector<double> point;
  if (sc.string("calibration.direction") != "inverse") {
    for (const auto& p : o.parameters) point.push_back(p.lower);
  } else {
    if (sc.string("calibration.search") == "decoupled")
      report = calibrate_decoupled(decoupled_blocks(o, models), cache, o);
    else
      report = calibrate_nlopt(*models.for_outputs(target_names(o.targets)), cache, o);
    if (log) *log << report->text();
    point = report->best_parameters;
  }
  if (point.empty()) throw RunError("calibration: the search evaluated no point (budget too small?)");
  return point;
}

// The full model's outputs at the calibrated point over the K seeds, with their mean and
// standard deviation.
struct PointMeasurement {
  std::vector<std::string> names;
  std::vector<std::vector<double>> runs;  // per seed, the outputs in the order of names
  std::vector<double> all;                // runs row after row
  std::vector<double> mean, sd;
};

// Cached runs are free; the seeds not in the cache run in one call (their tests in parallel).
PointMeasurement measure_point(ForwardModel& model, EvaluationCache& cache, const std::vector<double>& point,
                               const InverseCalibrationOptions& o) {
  PointMeasurement m;
  m.names = model.output_names();
  const int k_seeds = o.seeds_per_point;
  m.mean.assign(m.names.size(), 0.0);
  m.sd.assign(m.names.size(), 0.0);
  std::vector<std::uint64_t> missing;
  for (int k = 0; k < k_seeds; ++k) {
    const auto seed = o.base_seed + static_cast<std::uint64_t>(k);
    if (!cache.find(model.identity(), model.cache_parameters(point), seed)) missing.push_back(seed);
  }
  const auto fresh = missing.empty() ? std::vector<std::vector<double>>{} : model.evaluate_seeds(point, missing);
  for (std::size_t k = 0; k < missing.size(); ++k)
    cache.insert(model.identity(), model.cache_parameters(point), missing[k], fresh[k]);
  for (int k = 0; k < k_seeds; ++k) {
    const auto seed = o.base_seed + static_cast<std::uint64_t>(k);
    const auto y = cache.find(model.identity(), model.cache_parameters(point), seed);
    m.runs.push_back(*y);
    m.all.insert(m.all.end(), y->begin(), y->end());
  }
  for (std::size_t i = 0; i < m.names.size(); ++i) {
    for (const auto& y : m.runs) m.mean[i] += y[i] / k_seeds;
    double ss = 0.0;
    for (const auto& y : m.runs) ss += (y[i] - m.mean[i]) * (y[i] - m.mean[i]);
    m.sd[i] = k_seeds > 1 ? std::sqrt(ss / (k_seeds - 1)) : 0.0;
  }
  return m;
}

// The material at the calibrated point from the seed means, Poisson's ratio and the bulk density.
MacroMaterial material_at_point(const Scene& sc, const PointMeasurement& m,
                                const std::optional<CalibrationReport>& report, int k_seeds, std::ostream* log) {
  MacroMaterial base;
  base.name = sc.string("scene.name");
  MacroMaterial material = material_from_outputs(m.names, m.mean, base);
  // A confirmed target (more seeds than K at this point) is known better than the K-seed mean
  // of the full lab: the material takes the confirmed mean (the same tests, the same seeds first).
  if (report && (report->best_seeds > k_seeds || !report->confirmation.empty()) &&
      report->best_outputs.size() == report->targets.size()) {
    material = material_from_outputs(target_names(report->targets), report->best_outputs, material);
    if (log) *log << "material: the target outputs are the confirmed seed means (" << report->confirmation << ")\n";
  }
  apply_measured_lateral_ratio(sc, m.names, m.mean, material, log);
  // The weight the FEM gets: a measured bulk density of the user's wins over the lab's.
  if (sc.has("calibration.bulk_density")) {
    material.density = sc.number("calibration.bulk_density");
    if (log) *log << fmt::format("bulk density {} kg/m^3 from calibration.bulk_density\n", material.density);
  } else if (std::find(m.names.begin(), m.names.end(), "density") == m.names.end()) {
    if (log)
      *log << fmt::format(
          "warning: the bulk density is not measured (no oedometer) and calibration.bulk_density "
          "is not set: the material keeps density = {} kg/m^3\n",
          material.density);
  }
  return material;
}

// What the material file says of keys the calibration did not measure or wrote at a range's end.
struct MeasurementNotes {
  MaterialKeyNotes notes;
  std::string not_measured;  // comma list of the keys not measured
};

// A key the lab did not measure keeps the default of MacroMaterial (the Table 1 sand's values
// for the stiffness): said in the file the FEM reads and in the log, so that nobody takes it
// for a calibrated value.
MeasurementNotes notes_on_measurement(const PointMeasurement& m, const MacroMaterial& material, std::ostream* log) {
  const std::map<std::string, std::string> needs = {
      {"janbu_number", "a virtual lab measures Janbu N, n with biaxial tests at 3 or more confining stresses"},
      {"janbu_exponent", "a virtual lab measures Janbu N, n with biaxial tests at 3 or more confining stresses"},
      {"phi_i", "a virtual lab measures it with biaxial tests"},
      {"psi", "a virtual lab measures it with biaxial tests"},
      {"phi_w", "a virtual lab measures it with wall shear tests"},
      {"phi_r", "a virtual lab measures it with the heap test"}};
  MeasurementNotes out;
  std::string unmeasured;
  for (const auto& k : macro_material_keys()) {
    const auto why = needs.find(k.key);
    const auto at = std::find(m.names.begin(), m.names.end(), k.key);
    const double written = material.*(k.field);
    if (at != m.names.end()) {
      // A seed mean outside the material's range is written at the range's end (material_from_outputs):
      // said too, with the measured value.
      const double measured = m.mean[static_cast<std::size_t>(at - m.names.begin())];
      if ((k.key == std::string("psi") || k.key == std::string("janbu_exponent")) && measured != written) {
        out.notes[k.key] = fmt::format("measured {:.4g} over the seeds, outside {}: written at the range's end",
                                       measured, k.range_text());
        if (log) *log << "note: material." << k.key << " = " << written << " (" << out.notes[k.key] << ")\n";
      }
      continue;
    }
    if (why == needs.end()) continue;
    out.notes[k.key] = "not measured by this calibration (" + why->second + "): the default";
    unmeasured += fmt::format("{}{} = {:.4g}", unmeasured.empty() ? "" : ", ", k.key, written);
    out.not_measured += (out.not_measured.empty() ? "" : ",") + std::string(k.key);
  }
  if (!unmeasured.empty() && log)
    *log << "note: not measured by this calibration, written at their defaults (the material file says so): "
         << unmeasured << "\n";
  return out;
}

// The discs of a DEM virtual lab at the calibrated point, written beside the material file
// (res.discs_file); none for another model.
std::optional<dem::DiscMaterial> write_lab_discs(const Scene& sc, const DemVirtualLab* dem_lab,
                                                 const std::vector<double>& point, CalibrationRunResult& res) {
  if (!dem_lab) return std::nullopt;
  dem::DiscMaterial discs = lab_disc_material(dem_lab->options(), point);
  discs.name = sc.string("scene.name");
  res.discs_file = discs_file_beside(res.material_file);
  dem::write_disc_material_toml(
      res.discs_file, discs,
      fmt::format("The discs of the virtual lab at the calibrated point of {} (silo calibrate).\n"
                  "A DEM scene runs them with dem.discs_file = \"{}\".",
                  sc.string("scene.name"), res.discs_file.filename().string()));
  return discs;
}

// The result file (docs/results.md): scene, material, the point's seed outputs, the disc
// material, the search report and the fits.
void write_result_file(const Scene& sc, const CalibrationRunSettings& st, const CalibrationRunResult& res,
                       const PointMeasurement& m, const std::vector<double>& point,
                       const std::optional<dem::DiscMaterial>& discs, const std::string& not_measured) {
  ResultWriter w(st.output);
  write_scene_group(w, sc);
  w.set_attribute("/", "kind", std::string("calibration"));
  write_macro_material(w, res.material);
  w.set_attribute("/material", "not_measured", not_measured);  // comma list; empty: all measured
  w.write_matrix("/calibration/point/outputs", m.runs.size(), m.names.size(), m.all);
  w.write_vector("/calibration/point/parameters", point);
  std::string joined;
  for (const auto& n : m.names) joined += (joined.empty() ? "" : ",") + n;
  w.set_attribute("/calibration/point/outputs", "columns", joined);
  for (std::size_t i = 0; i < m.names.size(); ++i) {
    w.write_scalar("point_" + m.names[i], {m.mean[i], "", "mean over seeds at the calibrated point"});
    w.write_scalar("point_" + m.names[i] + "_sd", {m.sd[i], "", "standard deviation over seeds"});
  }
  if (discs)
    for (const auto& k : dem::disc_material_keys()) w.set_attribute("/discs", k.key, (*discs).*(k.field));
  if (res.report) write_calibration_report(w, *res.report);
  if (res.fits) w.write_text("/calibration/fits", format_fit_report(*res.fits));
  if (st.add_provenance) st.add_provenance(w);
  w.commit();
}

}  // namespace

std::filesystem::path discs_file_beside(const std::filesystem::path& material_file) {
  std::filesystem::path p = material_file;
  p.replace_extension(".discs.toml");
  return p;
}

CalibrationRunResult run_calibration(const Scene& sc, const CalibrationRunSettings& st) {
  if (sc.kind() != "calibration")
    throw InputError(fmt::format("{}: scene kind '{}' (allowed: calibration)", sc.origin(), sc.kind()));
  if (st.output.empty()) throw InputError("calibration: no output file given");
  auto o = inverse_options_from_scene(sc);
  if (st.seed) o.base_seed = o.design_seed = *st.seed;
  CalibrationModels models(sc, st);

  CalibrationRunResult res;
  res.result_file = st.output;
  const auto dir = st.output.has_parent_path() ? st.output.parent_path() : std::filesystem::path(".");
  std::filesystem::create_directories(dir);
  res.cache_file = dir / sc.string("calibration.cache_file");
  res.material_file = dir / sc.string("calibration.material_output");
  EvaluationCache cache(res.cache_file);

  const std::vector<double> point = calibrated_point(sc, o, models, cache, res.report, st.log);
  // The material at the chosen point: outputs averaged over the K seeds, with their scatter;
  // for a virtual lab also the fits of the first seed (standard errors of the curve fits, kept as text).
  const PointMeasurement measured = measure_point(models.full(), cache, point, o);
  res.material = material_at_point(sc, measured, res.report, o.seeds_per_point, st.log);
  // Fits of the first seed when this process ran it (a cached point is not run again: a DEM lab
  // point costs minutes; the seed means above are the material either way).
  if (const auto* lab_model = models.lab_model()) {
    if (const auto* f = lab_model->summary(point, o.base_seed))
      res.fits = *f;
    else if (st.log)
      *st.log << "note: the calibrated point came from the cache; its curve fits are not re-run\n";
  }
  const MeasurementNotes notes = notes_on_measurement(measured, res.material, st.log);
  write_macro_material_toml(res.material_file, res.material, nullptr, notes.notes);
  const auto discs = write_lab_discs(sc, models.dem_lab(), point, res);
  write_result_file(sc, st, res, measured, point, discs, notes.not_measured);
  if (st.log) *st.log << "macro material written to " << res.material_file.string() << "\n";
  if (st.log && discs) *st.log << "disc material written to " << res.discs_file.string() << "\n";
  return res;
}

}  // namespace silo::calibration
