// Macro material readers. The key table is the single declaration that the writers in
// calibration/ also use, so reader, writers and range checks cannot drift apart.
#include "silo/core/macro_material_io.hpp"

#include <limits>

#include <fmt/format.h>

#include "silo/core/error.hpp"
#include "silo/core/number_table.hpp"
#include "silo/core/text_file.hpp"

namespace silo {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

const std::vector<MacroMaterialKey>& macro_material_keys() {
  static const std::vector<MacroMaterialKey> keys = {
      {"density", &MacroMaterial::density, 0.0, kInf, true, true, "kg/m^3", "bulk density at placement"},
      {"phi_i", &MacroMaterial::phi_deg, 0.0, 90.0, true, false, "deg", "angle of internal friction"},
      {"psi", &MacroMaterial::psi_deg, 0.0, 90.0, false, false, "deg", "dilatancy angle"},
      {"cohesion", &MacroMaterial::cohesion, 0.0, kInf, false, true, "Pa", "cohesion"},
      {"phi_w", &MacroMaterial::phi_wall_deg, 0.0, 90.0, false, false, "deg", "wall friction angle"},
      {"phi_r", &MacroMaterial::phi_repose_deg, 0.0, 90.0, false, false, "deg", "angle of repose"},
      {"janbu_number", &MacroMaterial::janbu_n_number, 0.0, kInf, true, true, "",
       "Janbu modulus number N in E = N p_a (sigma_3/p_a)^n"},
      {"janbu_exponent", &MacroMaterial::janbu_exponent, 0.0, 1.0, false, true, "", "Janbu exponent n"},
      {"p_atm", &MacroMaterial::p_atm, 0.0, kInf, true, true, "Pa", "Janbu reference pressure p_a"},
      {"poisson", &MacroMaterial::poisson, 0.0, 0.5, false, false, "", "Poisson's ratio"},
      {"poisson_transition_stress", &MacroMaterial::poisson_transition_stress, 0.0, kInf, false, true, "Pa",
       "major principal stress from which Poisson's ratio is poisson_loaded (0: never)"},
      {"poisson_loaded", &MacroMaterial::poisson_loaded, 0.0, 0.5, false, false, "",
       "Poisson's ratio at and above poisson_transition_stress"},
      {"deposition_ratio", &MacroMaterial::deposition_ratio, 0.0, 1.0, false, false, "",
       "lateral ratio of the fill's deposition K_d: the FEM's elasticity gives sigma_xx = K_d sigma_yy in "
       "uniaxial vertical strain (0: isotropic)"},
      {"k0", &MacroMaterial::k0, 0.0, 10.0, false, true, "", "measured K0 (0: unknown)"},
      {"k_janssen", &MacroMaterial::k_janssen, 0.0, 10.0, false, true, "",
       "measured lateral pressure ratio with wall friction (0: unknown)"},
      {"mu_fill", &MacroMaterial::mu_fill, 0.0, 10.0, false, true, "",
       "wall friction a silo fill developed, wall shear / normal force (0: unknown)"},
      {"fill_test_height", &MacroMaterial::fill_test_height, 0.0, kInf, false, true, "m",
       "settled height of the fill test's column that measured k_janssen and mu_fill (0: no fill test)"},
      {"fill_test_width", &MacroMaterial::fill_test_width, 0.0, kInf, false, true, "m",
       "width of the fill test's column (0: no fill test)"},
  };
  return keys;
}

MacroMaterial parse_macro_material_toml(const std::string& text, const std::string& origin) {
  return parse_number_record(text, origin, "material", macro_material_keys());
}

MacroMaterial read_macro_material_toml(const std::filesystem::path& path) {
  const auto text = read_text_file(path);
  if (!text) throw InputError(path.string() + ": cannot open the material file");
  return parse_macro_material_toml(*text, path.string());
}

MacroMaterial read_macro_material(const ResultReader& r, const std::string& group) {
  if (!r.exists(group)) throw InputError(r.path().string() + ": no " + group + " group (not a calibration result?)");
  MacroMaterial m;
  if (r.has_attribute(group, "name")) m.name = r.string_attribute(group, "name");
  for (const auto& k : macro_material_keys())
    if (r.has_attribute(group, k.key)) m.*(k.field) = r.number_attribute(group, k.key);
  return m;
}

}  // namespace silo
