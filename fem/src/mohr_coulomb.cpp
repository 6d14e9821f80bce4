// Mohr-Coulomb, elastic-perfectly plastic, associated or not, returned in principal stresses to
// the main plane, to one of the two edges or to the apex: de Souza Neto, Peric & Owen (2008),
// "Computational Methods for Plasticity", sec. 8.2.2 and Boxes 8.4-8.5. With perfect plasticity
// and constant elasticity over the increment every return is linear in the plastic multipliers,
// so each candidate active set is solved exactly (a 1x1 or 2x2 system) and checked.
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include <Eigen/Dense>

#include "isotropic_return.hpp"
#include "silo/fem/material.hpp"

namespace silo::fem {
namespace {

using detail::Mat3;
using detail::PrincipalReturn;
using detail::Vec3;

class MohrCoulomb final : public Material {
 public:
  MohrCoulomb(const ElasticLaw& law, double phi, double psi, double c)
      : law_(law), sphi_(std::sin(phi)), spsi_(std::sin(psi)), c_(c), cos_phi_(std::cos(phi)) {}

  MaterialUpdate update(const Vec4& dstrain, const MaterialState& state) const override {
    const double e = law_.modulus(state.stress), nu = law_.poisson_at(state.stress);
    // The predictor takes the law's matrix, deposition coupling included; the corrector below
    // works in principal stresses with the isotropic (E, nu), exact when deposition_ratio = 0
    // (with it, the return is to the same yield surface along the isotropic metric).
    const Mat4 d = law_.matrix_with(e, nu);
    const Vec4 trial = state.stress + d * dstrain;
    const double g = ElasticLaw::shear_modulus(e, nu), k = ElasticLaw::bulk_modulus(e, nu);
    Mat3 dp;  // elasticity in principal space
    dp.setConstant(k - 2.0 * g / 3.0);
    dp.diagonal().array() += 2.0 * g;
    const bool was_plastic = state.status != MaterialStatus::kElastic;
    return detail::isotropic_update(trial, d, state, [&](const Vec3& p) { return principal(p, dp, was_plastic); });
  }
  std::string name() const override { return "mohr_coulomb"; }
  const ElasticLaw& elastic() const override { return law_; }

 private:
  // Yield (n) and flow (m) vectors of the plane through sorted principal stresses i >= j:
  // F = (s_i - s_j) + (s_i + s_j) sin(phi) - 2 c cos(phi).
  Vec3 plane(int i, int j, double s) const {
    Vec3 v = Vec3::Zero();
    v(i) = 1.0 + s;
    v(j) = -(1.0 - s);
    return v;
  }

  // `was_plastic`: the point yielded in the last converged step. A trial on the yield surface
  // (zero increment, the first iteration of a step) then takes the plastic tangent of the
  // continued loading instead of the elastic one, which saves Newton iterations per step.
  PrincipalReturn principal(const Vec3& p, const Mat3& dp, bool was_plastic) const {
    std::array<int, 3> order{0, 1, 2};
    std::sort(order.begin(), order.end(), [&](int a, int b) { return p(a) > p(b); });
    Vec3 s;  // sorted s1 >= s2 >= s3
    for (int i = 0; i < 3; ++i) s(i) = p(order[i]);
    const double scale = s.cwiseAbs().maxCoeff() + c_ + 1e-30;
    const double yield_const = 2.0 * c_ * cos_phi_;
    PrincipalReturn out;
    const Vec3 n_main = plane(0, 2, sphi_);
    const double f_main = n_main.dot(s) - yield_const;
    const double at_yield = 1e-9 * scale;
    if (f_main <= 1e-12 * scale && !(was_plastic && f_main > -at_yield)) {
      out.status = MaterialStatus::kElastic;
      out.stress = p;
      out.jacobian.setIdentity();
      return out;
    }
    const double tol = 1e-12 * scale;
    // Main plane.
    Vec3 sorted_new;
    Mat3 jac_sorted;
    double multiplier = 0.0;
    // Multipliers down to -at_yield / |a| pass (a point just inside the surface, was_plastic).
    const double dg_tol = was_plastic ? 1e-9 : 0.0;
    bool done =
        solve<1>({n_main}, {plane(0, 2, spsi_)}, s, dp, yield_const, dg_tol, &sorted_new, &jac_sorted, &multiplier);
    MaterialStatus status = MaterialStatus::kPlastic;
    if (!done || sorted_new(0) < sorted_new(1) - tol || sorted_new(1) < sorted_new(2) - tol) {
      // Edge: s1 = s2 if the main return pushed s2 above s1, else s2 = s3.
      const bool upper = done && sorted_new(1) > sorted_new(0);
      const Vec3 n_b = upper ? plane(1, 2, sphi_) : plane(0, 1, sphi_);
      const Vec3 m_b = upper ? plane(1, 2, spsi_) : plane(0, 1, spsi_);
      done = solve<2>({n_main, n_b}, {plane(0, 2, spsi_), m_b}, s, dp, yield_const, dg_tol, &sorted_new, &jac_sorted,
                      &multiplier);
      status = MaterialStatus::kEdge;
      if (!done || sorted_new(0) < sorted_new(2) - tol) {
        // Apex: hydrostatic c cot(phi) (perfect plasticity), no stiffness left.
        const double apex = sphi_ > 0.0 ? c_ * cos_phi_ / sphi_ : 0.0;
        sorted_new.setConstant(apex);
        jac_sorted.setZero();
        status = MaterialStatus::kApex;
        multiplier = f_main / (n_main.dot(dp * plane(0, 2, spsi_)));
      }
    }
    out.status = status;
    out.multiplier = multiplier;
    for (int i = 0; i < 3; ++i) {
      out.stress(order[i]) = sorted_new(i);
      for (int j = 0; j < 3; ++j) out.jacobian(order[i], order[j]) = jac_sorted(i, j);
    }
    return out;
  }

  // Return to the active set of planes {n_k}, flows {m_k}: s = s_trial - sum dg_k D m_k with
  // n_j . s = 2 c cos(phi) for every j. Returns false if a multiplier is negative.
  template <std::size_t N>
  static bool solve(const std::array<Vec3, N>& n, const std::array<Vec3, N>& m, const Vec3& s, const Mat3& dp,
                    double yield_const, double dg_tol, Vec3* s_new, Mat3* jac, double* multiplier) {
    Eigen::Matrix<double, 3, N> dm, nn;
    for (std::size_t k = 0; k < N; ++k) {
      dm.col(k) = dp * m[k];
      nn.col(k) = n[k];
    }
    const Eigen::Matrix<double, N, N> a = nn.transpose() * dm;
    Eigen::Matrix<double, N, 1> f;
    for (std::size_t k = 0; k < N; ++k) f(k) = n[k].dot(s) - yield_const;
    const Eigen::Matrix<double, N, N> a_inv = a.inverse();
    Eigen::Matrix<double, N, 1> dg = a_inv * f;
    // dg_tol is relative to the trial stress over the modulus (the strain scale of dg).
    const double tol = dg_tol * s.cwiseAbs().maxCoeff() / (a.diagonal().cwiseAbs().maxCoeff() + 1e-300);
    if ((dg.array() < -tol).any()) return false;
    dg = dg.cwiseMax(0.0);
    *s_new = s - dm * dg;
    *jac = Mat3::Identity() - dm * a_inv * nn.transpose();
    *multiplier = dg.sum();
    return true;
  }

  ElasticLaw law_;
  double sphi_, spsi_, c_, cos_phi_;
};

}  // namespace

std::unique_ptr<Material> make_mohr_coulomb(const ElasticLaw& law, double phi, double psi, double cohesion) {
  return std::make_unique<MohrCoulomb>(law, phi, psi, cohesion);
}

}  // namespace silo::fem
