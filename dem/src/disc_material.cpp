// The disc material's TOML table. The key table is the single declaration the reader, the
// writer and the range checks use.
#include "silo/dem/disc_material.hpp"

#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "silo/core/error.hpp"
#include "silo/core/number_table.hpp"
#include "silo/core/text_file.hpp"

namespace silo::dem {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

const std::vector<DiscMaterialKey>& disc_material_keys() {
  using M = DiscMaterial;
  static const std::vector<DiscMaterialKey> keys = {
      {"density", &M::density, 0.0, kInf, true, true, "kg/m^3", "particle density"},
      {"diameter", &M::diameter, 0.0, kInf, true, true, "m", "mean diameter"},
      {"cov", &M::cov, 0.0, 0.5, false, true, "", "coefficient of variation of the diameter"},
      {"truncation", &M::truncation, 0.0, 5.0, false, true, "", "diameters truncated at mean +- truncation sd"},
      {"kn", &M::kn, 0.0, kInf, true, true, "N/m/m", "particle-particle normal stiffness"},
      {"ks_over_kn", &M::ks_over_kn, 0.0, 10.0, false, true, "", "tangential / normal stiffness"},
      {"friction", &M::friction, 0.0, 10.0, false, true, "", "particle-particle Coulomb friction coefficient"},
      {"wall_friction", &M::wall_friction, 0.0, 10.0, false, true, "", "particle-wall Coulomb friction coefficient"},
      {"rolling_friction", &M::rolling_friction, 0.0, 1.0, false, true, "",
       "particle-particle rolling friction (EPSD)"},
      {"wall_rolling_friction", &M::wall_rolling_friction, 0.0, 1.0, false, true, "", "particle-wall rolling friction"},
      {"wall_stiffness_ratio", &M::wall_stiffness_ratio, 0.0, kInf, true, true, "", "wall k_n / particle k_n"},
      {"restitution", &M::restitution, 0.0, 1.0, true, true, "", "restitution of every pair (per-pair damping)"},
      {"cs_ratio", &M::cs_ratio, 0.0, 10.0, false, true, "", "tangential / normal damping"},
      {"rolling_stiffness_factor", &M::rolling_stiffness_factor, 0.0, 100.0, true, true, "",
       "k_r = factor k_n mu_r^2 R^2"},
      {"rolling_damping", &M::rolling_damping, 0.0, 1.0, false, true, "", "EPSD rolling damping ratio"},
      {"time_step_fraction", &M::time_step_fraction, 0.0, 0.3, true, true, "", "time step / sqrt(m_min / k_max)"},
  };
  return keys;
}

DiscMaterial parse_disc_material_toml(const std::string& text, const std::string& origin) {
  const DiscMaterial m = parse_number_record(text, origin, "discs", disc_material_keys());
  if (m.cov * m.truncation >= 1.0)
    throw InputError(fmt::format("{}: discs.cov * discs.truncation = {} (allowed: < 1, a positive smallest diameter)",
                                 origin, m.cov * m.truncation));
  return m;
}

DiscMaterial read_disc_material_toml(const std::filesystem::path& path) {
  const auto text = read_text_file(path);
  if (!text) throw InputError(path.string() + ": cannot open the discs file");
  return parse_disc_material_toml(*text, path.string());
}

std::string disc_material_toml(const DiscMaterial& m, const std::string& header_comment) {
  std::ostringstream os;
  if (!header_comment.empty()) {
    std::istringstream lines(header_comment);
    for (std::string l; std::getline(lines, l);) os << "# " << l << "\n";
  }
  os << "[discs]\n" << fmt::format("name = \"{}\"\n", m.name);
  for (const auto& k : disc_material_keys())
    os << fmt::format("{} = {:.17g}  # {}{}\n", k.key, m.*(k.field), k.help,
                      k.unit[0] ? std::string(", ") + k.unit : "");
  return os.str();
}

void write_disc_material_toml(const std::filesystem::path& path, const DiscMaterial& m,
                              const std::string& header_comment) {
  write_text_file_atomically(path, disc_material_toml(m, header_comment), "discs file");
}

PairProperties particle_pair(const DiscMaterial& m) {
  PairProperties p;
  p.kn = m.kn;
  p.ks = m.ks_over_kn * m.kn;
  p.zeta = damping_ratio_from_restitution(m.restitution);
  p.cs_over_cn = m.cs_ratio;
  p.mu = m.friction;
  p.mu_roll = m.rolling_friction;
  p.roll_k_factor = m.rolling_stiffness_factor;
  p.roll_eta = m.rolling_damping;
  return p;
}

PairProperties wall_pair(const DiscMaterial& m) {
  PairProperties p = particle_pair(m);
  p.kn = m.wall_stiffness_ratio * m.kn;
  p.ks = m.ks_over_kn * p.kn;
  p.mu = m.wall_friction;
  p.mu_roll = m.wall_rolling_friction;
  return p;
}

}  // namespace silo::dem
