// Synthetic curves and the synthetic virtual lab. Sources of the shapes: Kondner (1963) and
// Duncan & Chang (1970) hyperbola; Vermeer & de Borst (1984) plane-strain dilatancy; Mayne &
// Kulhawy (1982) unloading K0; Bolton (1986) phi - phi_cs = 0.8 psi in plane strain (from
// memory, [M]); Jaky (1944) K0 = 1 - sin phi. The micro -> macro map is made up (not physics).
#include "silo/calibration/synthetic_lab.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "silo/calibration/synthetic_models.hpp"
#include "silo/core/error.hpp"
#include "silo/core/units.hpp"

namespace silo::calibration {
namespace {

// Noise draw for point i of a curve identified by `tag` (stress and test kind).
double draw(std::uint64_t seed, double tag, std::size_t i, std::uint64_t stream) {
  return synthetic_normal({tag, static_cast<double>(i)}, seed, stream);
}

}  // namespace

double failure_deviator(double s3, double phi_deg, double c) {
  const double sp = std::sin(phi_deg * kDeg);
  return 2.0 * (s3 * sp + c * std::cos(phi_deg * kDeg)) / (1.0 - sp);
}

double janbu_modulus(const SyntheticMaterial& m, double s3) {
  return m.janbu_n * m.p_atm * std::pow(s3 / m.p_atm, m.janbu_exp);
}

BiaxialCurve synthetic_biaxial(const SyntheticMaterial& m, double s3, int points, double noise, std::uint64_t seed) {
  const double e = janbu_modulus(m, s3);
  const double ep = e / (1.0 - m.poisson * m.poisson);
  const double qf = failure_deviator(s3, m.phi_deg, m.cohesion);
  const double qcs = failure_deviator(s3, m.phi_cs_deg, 0.0);
  const double q_ult = qf / m.failure_ratio;
  const double eps_f = (qf / ep) / (1.0 - qf / q_ult);
  const double eps_end = 12.0 * eps_f;
  const double eps_soft = 0.4 * eps_f;  // exp(-(9.6 - 1)/0.4) ~ 5e-10 left at the start of the tail
  const double r = (1.0 - 2.0 * m.poisson) / (1.0 - m.poisson);
  const double sp = std::sin(m.psi_deg * kDeg);
  const double md = -2.0 * sp / (1.0 - sp);
  const double ea = 0.6 * eps_f, eb = 2.0 * eps_f;
  BiaxialCurve c;
  c.sigma3 = s3;
  auto push = [&](double eps) {
    double q =
        eps <= eps_f ? ep * eps / (1.0 + ep * eps / q_ult) : qcs + (qf - qcs) * std::exp(-(eps - eps_f) / eps_soft);
    double ev;
    if (eps <= ea) {
      ev = r * eps;
    } else if (eps <= eb) {
      ev = r * ea + md * (eps - ea);
    } else {
      ev = r * ea + md * (eb - ea) + md * eps_soft * (1.0 - std::exp(-(eps - eb) / eps_soft));
    }
    const std::size_t i = c.axial_strain.size();
    if (noise > 0.0 && i > 0) {
      q += noise * qf * draw(seed, s3, i, 1);
      ev += noise * 1e-3 * draw(seed, s3, i, 2);
    }
    c.axial_strain.push_back(eps);
    c.deviator.push_back(q);
    c.volumetric_strain.push_back(ev);
  };
  const int pre = points / 2;
  for (int i = 0; i <= pre; ++i) push(eps_f * i / pre);
  for (int i = 1; i <= points - pre; ++i) push(eps_f + (eps_end - eps_f) * i / (points - pre));
  return c;
}

OedometerCurve synthetic_oedometer(const SyntheticMaterial& m, double sv_max, double noise, std::uint64_t seed) {
  OedometerCurve c;
  const double e = janbu_modulus(m, 0.5 * sv_max);
  const double mod = e * (1 - m.poisson) / ((1 + m.poisson) * (1 - 2 * m.poisson));  // constrained
  auto push = [&](double sv, double sh, double eps) {
    const std::size_t i = c.sigma_v.size();
    if (noise > 0.0 && i > 0) sh += noise * sv_max * draw(seed, sv_max, i, 3);
    c.sigma_v.push_back(sv);
    c.sigma_h.push_back(sh);
    c.axial_strain.push_back(eps);
    // Rigid box: the box area is A0 (1 - eps), the particle area is conserved.
    c.solid_fraction.push_back(m.solid_fraction / (1.0 - eps));
  };
  c.particle_density = m.particle_density;
  for (int i = 0; i <= 40; ++i) push(sv_max * i / 40.0, m.k0 * sv_max * i / 40.0, sv_max * i / 40.0 / mod);
  const double eps_max = sv_max / mod;
  for (int i = 1; i <= 20; ++i) {
    const double sv = sv_max * (1.0 - 0.045 * i);
    push(sv, m.k0 * sv * std::pow(sv_max / sv, m.k0_alpha), eps_max - (sv_max - sv) / (3.0 * mod));
  }
  return c;
}

WallShearCurve synthetic_wall_shear(const SyntheticMaterial& m, double sn, double noise, std::uint64_t seed) {
  WallShearCurve c;
  c.normal_stress = sn;
  const double mp = std::tan(m.phi_wall_peak_deg * kDeg), ms = std::tan(m.phi_wall_deg * kDeg);
  for (int i = 0; i <= 100; ++i) {
    const double d = 0.001 * i;
    double tau = d <= 0.01 ? mp * sn * d / 0.01 : sn * (ms + (mp - ms) * std::exp(-(d - 0.01) / 0.002));
    if (noise > 0.0 && i > 0) tau += noise * sn * draw(seed, sn, static_cast<std::size_t>(i), 4);
    c.displacement.push_back(d);
    c.shear_stress.push_back(tau);
  }
  return c;
}

SyntheticVirtualLab::SyntheticVirtualLab(double noise, int points) : noise_(noise), points_(points) {
  if (!(noise >= 0.0)) throw InputError(fmt::format("synthetic lab: noise = {} (allowed: >= 0)", noise));
  if (points < 20) throw InputError(fmt::format("synthetic lab: points = {} (allowed: >= 20)", points));
}

std::string SyntheticVirtualLab::identity() const {
  return fmt::format("synthetic-lab/1 noise={} points={}", noise_, points_);
}

std::vector<std::string> SyntheticVirtualLab::parameter_names() const { return disc_micro_parameter_names(); }

SyntheticMaterial SyntheticVirtualLab::material(const std::vector<double>& x) {
  check_disc_micro_parameters(x, "synthetic lab");
  const double mu = x[0], mu_w = x[1], mu_r = x[2], kn = x[3];
  const double s0 = std::sin(6.0 * kDeg);
  const double s_sat =
      std::sin(24.0 * kDeg) + (std::sin(42.0 * kDeg) - std::sin(24.0 * kDeg)) * (1.0 - std::exp(-mu_r / 0.08));
  const double s_cs = s0 + (s_sat - s0) * (1.0 - std::exp(-mu / 0.2));
  SyntheticMaterial m;
  m.phi_cs_deg = std::asin(s_cs) / kDeg;
  m.psi_deg = 10.0 * (1.0 - std::exp(-mu / 0.3));
  m.phi_deg = m.phi_cs_deg + 0.8 * m.psi_deg;
  m.cohesion = 0.0;
  m.k0 = 1.0 - s_cs;
  m.k0_alpha = s_cs;
  m.phi_wall_deg = std::atan(0.9 * mu_w) / kDeg;
  m.phi_wall_peak_deg = std::atan(1.15 * 0.9 * mu_w) / kDeg;
  m.janbu_n = 960.0 * kn / 1e6;
  m.janbu_exp = 0.1;
  m.poisson = 0.3;
  m.repose_deg = m.phi_cs_deg + 1.0;
  return m;
}

BiaxialCurve SyntheticVirtualLab::biaxial(const std::vector<double>& x, double s3, std::uint64_t seed) {
  ++runs_;
  return synthetic_biaxial(material(x), s3, points_, noise_, seed);
}

OedometerCurve SyntheticVirtualLab::oedometer(const std::vector<double>& x, double sv, std::uint64_t seed) {
  ++runs_;
  return synthetic_oedometer(material(x), sv, noise_, seed);
}

WallShearCurve SyntheticVirtualLab::wall_shear(const std::vector<double>& x, double sn, std::uint64_t seed) {
  ++runs_;
  return synthetic_wall_shear(material(x), sn, noise_, seed);
}

FillReading SyntheticVirtualLab::fill(const std::vector<double>& x, const FillConditions& c, std::uint64_t) {
  ++runs_;
  const SyntheticMaterial m = material(x);
  constexpr double kHeight = 4.0, kG = 9.81;
  const double gamma = m.particle_density * m.solid_fraction * kG;
  const double k_fill = 1.1 * m.k0, mu_w = std::tan(m.phi_wall_deg * std::numbers::pi / 180.0);
  FillReading r;
  r.surface_height = kHeight;
  r.column_width = 5.0;
  r.bulk_density = m.particle_density * m.solid_fraction;
  const double sv0 = 0.5 * kHeight * gamma;
  auto level = [&](double n) {
    const double sv = n * sv0;
    const double ph = k_fill * sv0 + m.k0 * (sv - sv0);
    const double mu = n > 1.0 ? mu_w : 0.5 * mu_w;
    return FillLoadLevel{n, ph / sv, mu, sv, ph, kHeight};
  };
  r.loaded.push_back(level(1.0));
  const double n_max = c.silo_fill_height / kHeight;
  if (n_max > 1.0)
    for (int k = 1; k <= 3; ++k) r.loaded.push_back(level(std::pow(n_max, k / 3.0)));
  r.lateral_ratio = r.loaded.front().lateral_ratio;
  r.wall_friction = r.loaded.front().wall_friction;
  return r;
}

double SyntheticVirtualLab::repose_angle_deg(const std::vector<double>& x, std::uint64_t seed) {
  ++runs_;
  const double r = material(x).repose_deg;
  return noise_ > 0.0 ? r + noise_ * 100.0 * synthetic_normal(x, seed, 5) : r;
}

}  // namespace silo::calibration
