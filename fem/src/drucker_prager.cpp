// Drucker-Prager, elastic-perfectly plastic, matched to Mohr-Coulomb in plane strain
// (de Souza Neto, Peric & Owen 2008, eq. 6.121 for the match; sec. 8.3.2 and Box 8.7 for the
// return to the smooth cone and to the apex). Yield F = sqrt(J2) + eta p - xi c, flow potential
// sqrt(J2) + eta_bar p, p = mean stress (tension positive). Written in principal stresses so that
// it shares the isotropic tangent of isotropic_return.hpp.
#include <algorithm>
#include <cmath>

#include "isotropic_return.hpp"
#include "silo/fem/material.hpp"

namespace silo::fem {
namespace {

using detail::Mat3;
using detail::PrincipalReturn;
using detail::Vec3;

double plane_strain_eta(double angle) {
  const double t = std::tan(angle);
  return 3.0 * t / std::sqrt(9.0 + 12.0 * t * t);
}
double plane_strain_xi(double angle) {
  const double t = std::tan(angle);
  return 3.0 / std::sqrt(9.0 + 12.0 * t * t);
}

class DruckerPrager final : public Material {
 public:
  DruckerPrager(const ElasticLaw& law, double phi, double psi, double c)
      : law_(law), eta_(plane_strain_eta(phi)), eta_bar_(plane_strain_eta(psi)), xi_c_(plane_strain_xi(phi) * c) {}

  MaterialUpdate update(const Vec4& dstrain, const MaterialState& state) const override {
    const double e = law_.modulus(state.stress), nu = law_.poisson_at(state.stress);
    // The predictor takes the law's matrix, deposition coupling included; the corrector below
    // works in principal stresses with the isotropic (E, nu), exact when deposition_ratio = 0
    // (with it, the return is to the same yield surface along the isotropic metric).
    const Mat4 d = law_.matrix_with(e, nu);
    const Vec4 trial = state.stress + d * dstrain;
    const double g = ElasticLaw::shear_modulus(e, nu), k = ElasticLaw::bulk_modulus(e, nu);
    const bool was_plastic = state.status == MaterialStatus::kPlastic;
    return detail::isotropic_update(trial, d, state, [&](const Vec3& p) { return principal(p, g, k, was_plastic); });
  }
  std::string name() const override { return "drucker_prager"; }
  const ElasticLaw& elastic() const override { return law_; }

 private:
  // `was_plastic`: as for Mohr-Coulomb, a trial on the cone takes the plastic tangent.
  PrincipalReturn principal(const Vec3& sigma, double g, double k, bool was_plastic) const {
    PrincipalReturn out;
    const Vec3 one = Vec3::Ones();
    const double p_tr = sigma.mean();
    const Vec3 s_tr = sigma - p_tr * one;
    const double q_tr = std::sqrt(0.5 * s_tr.squaredNorm());  // sqrt(J2)
    const double f = q_tr + eta_ * p_tr - xi_c_;
    const double scale = sigma.cwiseAbs().maxCoeff() + xi_c_ + 1e-30;
    if (f <= 1e-12 * scale && !(was_plastic && f > -1e-9 * scale)) {
      out.status = MaterialStatus::kElastic;
      out.stress = sigma;
      out.jacobian.setIdentity();
      return out;
    }
    const double h = g + k * eta_ * eta_bar_;
    const double dg = std::max(f, 0.0) / h;
    if (q_tr - g * dg >= 0.0 && q_tr > 1e-14 * scale) {
      // Smooth cone: q = q_tr - G dg, p = p_tr - K eta_bar dg.
      const double r = 1.0 - g * dg / q_tr;
      out.stress = r * s_tr + (p_tr - k * eta_bar_ * dg) * one;
      const Vec3 g_q = s_tr / (2.0 * q_tr);
      const Vec3 g_p = one / 3.0;
      const Vec3 g_dg = (g_q + eta_ * g_p) / h;
      const Vec3 g_r = -g * g_dg / q_tr + g * dg * g_q / (q_tr * q_tr);
      const Vec3 g_pn = g_p - k * eta_bar_ * g_dg;
      const Mat3 dev = Mat3::Identity() - one * one.transpose() / 3.0;
      out.jacobian = r * dev + s_tr * g_r.transpose() + one * g_pn.transpose();
      out.status = MaterialStatus::kPlastic;
      out.multiplier = dg;
      return out;
    }
    // Apex (perfect plasticity): p = xi c / eta, no deviatoric stress, no stiffness.
    out.stress.setConstant(eta_ > 0.0 ? xi_c_ / eta_ : 0.0);
    out.jacobian.setZero();
    out.status = MaterialStatus::kApex;
    out.multiplier = dg;
    return out;
  }

  ElasticLaw law_;
  double eta_, eta_bar_, xi_c_;
};

}  // namespace

std::unique_ptr<Material> make_drucker_prager(const ElasticLaw& law, double phi, double psi, double cohesion) {
  return std::make_unique<DruckerPrager>(law, phi, psi, cohesion);
}

}  // namespace silo::fem
