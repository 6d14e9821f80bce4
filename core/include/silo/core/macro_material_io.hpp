#pragma once
/// Reading the macro material (what calibration/ writes, fem/ reads unchanged): a TOML
/// `[material]` table, or the `/material` group of a result file. Here in core so that the FEM
/// can read a calibrated material without depending on calibration/ (docs/architecture.md).
///
/// TOML keys (SI units, angles in degrees): name, density [kg/m^3], phi_i, psi, phi_w, phi_r
/// [deg], cohesion [Pa], janbu_number, janbu_exponent, p_atm [Pa], poisson, k0, k_janssen.
#include <filesystem>
#include <string>
#include <vector>

#include "silo/core/macro_material.hpp"
#include "silo/core/number_table.hpp"
#include "silo/core/result_store.hpp"

namespace silo {

/// One numeric key of the material table, declared once for the reader, the writers and the
/// range checks.
using MacroMaterialKey = NumberKey<MacroMaterial>;
const std::vector<MacroMaterialKey>& macro_material_keys();

/// Parses a `[material]` table from TOML text. Keys not given keep the MacroMaterial defaults.
/// Throws InputError naming `origin`, the line, the key, the value and the allowed range.
MacroMaterial parse_macro_material_toml(const std::string& text, const std::string& origin);
MacroMaterial read_macro_material_toml(const std::filesystem::path& path);

/// Reads the attributes of `group` (default /material). Throws InputError if it is missing.
MacroMaterial read_macro_material(const ResultReader& reader, const std::string& group = "/material");

}  // namespace silo
