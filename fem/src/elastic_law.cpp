#include <algorithm>
#include <cmath>

#include "isotropic_return.hpp"
#include "silo/fem/material.hpp"

namespace silo::fem {

double ElasticLaw::modulus(const Vec4& stress) const {
  if (!janbu) return young;
  // sigma_3 = minor principal compressive stress = -(largest principal stress), Janbu (1963).
  const detail::InPlane ip = detail::in_plane_principal(stress);
  const double largest = std::max(ip.a, stress(2));
  const double sigma3 = std::max(-largest, sigma3_floor);
  return janbu_number * p_atm * std::pow(sigma3 / p_atm, janbu_exponent);
}

double ElasticLaw::poisson_at(const Vec4& stress) const {
  if (!(poisson_transition_stress > 0.0)) return poisson;
  // sigma_1 = major principal compressive stress = -(smallest principal stress).
  const detail::InPlane ip = detail::in_plane_principal(stress);
  const double sigma1 = -std::min(ip.b, stress(2));
  return sigma1 >= poisson_transition_stress ? poisson_loaded : poisson;
}

Mat4 ElasticLaw::matrix_at(const Vec4& stress) const { return matrix_with(modulus(stress), poisson_at(stress)); }

Mat4 ElasticLaw::matrix_with(double e, double nu) const {
  Mat4 d = matrix(e, nu);
  // Both horizontal directions (x and the out-of-plane z) take the coupling, so uniaxial vertical
  // strain gives sigma_xx = sigma_zz = K_d sigma_yy; z's column meets no strain in plane strain.
  if (deposition_ratio > 0.0) d(0, 1) = d(1, 0) = d(2, 1) = d(1, 2) = deposition_ratio * d(1, 1);
  return d;
}

Mat4 ElasticLaw::matrix(double e, double nu) {
  // Hooke's law in plane strain with sigma_zz kept (e.g. de Souza Neto et al. 2008, sec. 4.4).
  const double g = shear_modulus(e, nu);
  const double lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  Mat4 d = Mat4::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) d(i, j) = lambda;
    d(i, i) += 2.0 * g;
  }
  d(3, 3) = g;
  return d;
}

namespace detail {

InPlane in_plane_principal(const Vec4& s) {
  const double c = 0.5 * (s(0) + s(1));
  const double h = 0.5 * (s(0) - s(1));
  const double r = std::hypot(h, s(3));
  return {c + r, c - r, 0.5 * std::atan2(2.0 * s(3), s(0) - s(1))};
}

Mat4 stress_rotation(double theta) {
  // sigma' = R sigma for axes rotated by theta (Mohr transformation, tensor shear).
  const double c = std::cos(theta), s = std::sin(theta);
  Mat4 r = Mat4::Zero();
  r(0, 0) = c * c;
  r(0, 1) = s * s;
  r(0, 3) = 2.0 * c * s;
  r(1, 0) = s * s;
  r(1, 1) = c * c;
  r(1, 3) = -2.0 * c * s;
  r(2, 2) = 1.0;
  r(3, 0) = -c * s;
  r(3, 1) = c * s;
  r(3, 3) = c * c - s * s;
  return r;
}

}  // namespace detail

namespace {
class Elastic final : public Material {
 public:
  explicit Elastic(const ElasticLaw& law) : law_(law) {}
  MaterialUpdate update(const Vec4& dstrain, const MaterialState& state) const override {
    MaterialUpdate out;
    out.tangent = law_.matrix_at(state.stress);
    out.state = state;
    out.state.stress = state.stress + out.tangent * dstrain;
    out.state.status = MaterialStatus::kElastic;
    return out;
  }
  std::string name() const override { return law_.janbu ? "janbu_elastic" : "linear_elastic"; }
  const ElasticLaw& elastic() const override { return law_; }

 private:
  ElasticLaw law_;
};
}  // namespace

std::unique_ptr<Material> make_elastic(const ElasticLaw& law) { return std::make_unique<Elastic>(law); }

}  // namespace silo::fem
