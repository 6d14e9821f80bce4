#pragma once
/// The micro description of a disc material: what a calibration finds (silo calibrate writes it
/// beside the macro material) and a DEM scene runs unchanged (`dem.discs_file`), so that the
/// full-scale DEM silo runs the very discs the virtual lab measured, as the FEM runs the macro
/// material the lab reduced them to.
///
/// The contact law is the linear spring-dashpot with a tangential spring and Coulomb cap, and
/// per-pair damping (every pair has the restitution `restitution`, c_n = 2 zeta sqrt(m_eff k_n),
/// c_s = cs_ratio c_n), with the EPSD rolling resistance of Ai et al. (2011): the law of the
/// virtual lab (calibration/dem_virtual_lab.hpp).
///
/// TOML: a `[discs]` table with the keys of disc_material_keys() (SI units per metre of
/// thickness) and an optional `name`.
#include <filesystem>
#include <string>
#include <vector>

#include "silo/core/number_table.hpp"
#include "silo/dem/engine.hpp"
#include "silo/dem/size_distribution.hpp"

namespace silo::dem {

struct DiscMaterial {
  std::string name = "discs";
  double density = 1607.0;                 ///< particle density, kg/m^3
  double diameter = 0.1;                   ///< mean diameter, m
  double cov = 0.2;                        ///< coefficient of variation of the diameter
  double truncation = 2.0;                 ///< normal distribution truncated at +- truncation sd
  double kn = 1e7;                         ///< particle-particle normal stiffness, N/m per m
  double ks_over_kn = 0.1;                 ///< tangential / normal stiffness (pairs and walls)
  double friction = 1.0;                   ///< particle-particle Coulomb coefficient
  double wall_friction = 0.5;              ///< particle-wall Coulomb coefficient
  double rolling_friction = 0.0;           ///< particle-particle EPSD mu_r
  double wall_rolling_friction = 0.0;      ///< particle-wall EPSD mu_r
  double wall_stiffness_ratio = 1.5;       ///< wall k_n / particle k_n
  double restitution = 0.3;                ///< of every pair and of a disc on a wall
  double cs_ratio = 0.1;                   ///< tangential / normal damping
  double rolling_stiffness_factor = 2.25;  ///< k_r = factor k_n mu_r^2 R_r^2
  double rolling_damping = 0.0;            ///< EPSD rolling damping ratio
  double time_step_fraction = 0.15;        ///< of the critical step sqrt(m_min / k_max)

  SizeDistribution sizes() const { return {diameter, cov, truncation}; }
};

/// One numeric key of the `[discs]` table: declared once for the reader, the writer and the
/// range checks.
using DiscMaterialKey = NumberKey<DiscMaterial>;
const std::vector<DiscMaterialKey>& disc_material_keys();

/// Throws InputError naming `origin`, the line, the key, the value and the allowed range.
DiscMaterial parse_disc_material_toml(const std::string& text, const std::string& origin);
DiscMaterial read_disc_material_toml(const std::filesystem::path& path);
std::string disc_material_toml(const DiscMaterial& m, const std::string& header_comment = "");
/// Atomic write (temporary file, then rename).
void write_disc_material_toml(const std::filesystem::path& path, const DiscMaterial& m,
                              const std::string& header_comment = "");

/// The pair properties of the material: particle-particle and particle-wall.
PairProperties particle_pair(const DiscMaterial& m);
PairProperties wall_pair(const DiscMaterial& m);

}  // namespace silo::dem
