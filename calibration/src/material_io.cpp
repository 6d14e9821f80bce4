// Macro material writers (TOML with fitted standard errors, HDF5 with the calibration scalars).
// The keys and the readers are in core (macro_material_io), so the FEM reads what this writes.
#include "silo/calibration/material_io.hpp"

#include <fmt/format.h>

#include <functional>
#include <limits>

#include "silo/calibration/macro_fit.hpp"
#include "silo/core/error.hpp"
#include "silo/core/macro_material_io.hpp"
#include "silo/core/text_file.hpp"

namespace silo::calibration {
namespace {

// Standard error of a TOML key from the fits, or < 0 when not fitted.
double fitted_se(const MacroFitSummary& f, const std::string& key) {
  if (f.biaxial) {
    const auto& b = *f.biaxial;
    const auto& env = f.use_peak_friction ? b.peak_envelope : b.critical_envelope;
    if (key == "phi_i") return env.phi_deg.se;
    if (key == "cohesion") return env.cohesion.se;
    if (key == "psi") return b.psi_deg.se;
    if (key == "poisson") return b.poisson.se;
    if (key == "janbu_number" && b.has_janbu) return b.janbu.modulus_number.se;
    if (key == "janbu_exponent" && b.has_janbu) return b.janbu.exponent.se;
  }
  if (f.oedometer && key == "k0") return f.oedometer->k0_loading.se;
  if (f.wall && key == "phi_w") return (f.use_peak_wall_friction ? f.wall->peak : f.wall->steady).phi_wall_deg.se;
  if (f.repose_deg && key == "phi_r") return f.repose_deg->se;
  return -1.0;
}

void add_scalar(ResultWriter& w, const std::string& name, const Estimate& e, const std::string& unit,
                const std::string& help) {
  w.write_scalar(name, {e.value, unit, help});
  w.write_scalar(name + "_se", {e.se, unit, "standard error of " + name});
}

}  // namespace

std::string macro_material_toml(const MacroMaterial& m, const MacroFitSummary* fits, const MaterialKeyNotes& notes) {
  std::string out = "[material]\n";
  out += fmt::format("name = \"{}\"\n", m.name);
  for (const auto& k : macro_material_keys()) {
    const double v = m.*(k.field);
    std::string line = fmt::format("{} = {}", k.key, v);
    if (line.find_first_of(".eE", line.find('=')) == std::string::npos) line += ".0";  // a TOML float
    std::string comment = k.unit[0] ? std::string(k.unit) : std::string();
    if (fits) {
      const double se = fitted_se(*fits, k.key);
      if (se >= 0.0) comment += fmt::format("{}fitted, standard error {:.3g}", comment.empty() ? "" : "; ", se);
    }
    if (const auto it = notes.find(k.key); it != notes.end()) comment += (comment.empty() ? "" : "; ") + it->second;
    if (!comment.empty()) line += "  # " + comment;
    out += line + "\n";
  }
  return out;
}

void write_macro_material_toml(const std::filesystem::path& path, const MacroMaterial& m, const MacroFitSummary* fits,
                               const MaterialKeyNotes& notes) {
  write_text_file_atomically(path, macro_material_toml(m, fits, notes), "macro material");
}

void write_macro_material(ResultWriter& w, const MacroMaterial& m, const MacroFitSummary* fits,
                          const std::string& group) {
  w.set_attribute(group, "name", m.name);
  for (const auto& k : macro_material_keys()) {
    w.set_attribute(group, k.key, m.*(k.field));
    w.write_scalar(std::string("material_") + k.key, {m.*(k.field), k.unit, k.help});
  }
  if (!fits) return;
  if (fits->biaxial) {
    const auto& b = *fits->biaxial;
    add_scalar(w, "calibration_phi_peak", b.peak_envelope.phi_deg, "deg",
               "peak friction angle (Mohr-Coulomb envelope)");
    add_scalar(w, "calibration_cohesion_peak", b.peak_envelope.cohesion, "Pa", "cohesion of the peak envelope");
    add_scalar(w, "calibration_phi_cs", b.critical_envelope.phi_deg, "deg", "critical-state friction angle");
    add_scalar(w, "calibration_cohesion_cs", b.critical_envelope.cohesion, "Pa",
               "cohesion of the critical-state envelope");
    add_scalar(w, "calibration_psi", b.psi_deg, "deg", "dilatancy angle (mean over curves)");
    add_scalar(w, "calibration_poisson", b.poisson, "", "Poisson's ratio (mean over curves)");
    if (b.has_janbu) {
      add_scalar(w, "calibration_janbu_number", b.janbu.modulus_number, "", "Janbu modulus number N");
      add_scalar(w, "calibration_janbu_exponent", b.janbu.exponent, "", "Janbu exponent n");
    }
    w.write_vector("/calibration/biaxial/sigma3", b.sigma3, "Pa");
  }
  if (fits->oedometer) {
    add_scalar(w, "calibration_k0_loading", fits->oedometer->k0_loading, "", "K0 on loading");
    if (fits->oedometer->has_unloading) {
      add_scalar(w, "calibration_k0_unloading_slope", fits->oedometer->unloading_slope, "",
                 "d sigma_h / d sigma_v on unloading");
      add_scalar(w, "calibration_mayne_kulhawy_alpha", fits->oedometer->mayne_kulhawy_alpha, "",
                 "K0 = K0_nc OCR^alpha on unloading");
    }
  }
  if (fits->wall) {
    add_scalar(w, "calibration_phi_w_peak", fits->wall->peak.phi_wall_deg, "deg", "peak wall friction angle");
    add_scalar(w, "calibration_phi_w_steady", fits->wall->steady.phi_wall_deg, "deg", "steady wall friction angle");
  }
}

}  // namespace silo::calibration
