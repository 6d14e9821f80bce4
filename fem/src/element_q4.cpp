#include "silo/fem/element_q4.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/Dense>

#include "silo/core/assert.hpp"

namespace silo::fem {

namespace {
constexpr double kXi[4] = {-1.0, 1.0, 1.0, -1.0};
constexpr double kEta[4] = {-1.0, -1.0, 1.0, 1.0};
}  // namespace

Eigen::Vector4d q4_shape(double xi, double eta) {
  Eigen::Vector4d n;
  for (int a = 0; a < 4; ++a) n(a) = 0.25 * (1.0 + kXi[a] * xi) * (1.0 + kEta[a] * eta);
  return n;
}

std::array<Q4Point, 4> q4_points(const std::array<Eigen::Vector2d, 4>& x, bool bbar, Section section) {
  const bool axisymmetric = section == Section::kAxisymmetric;
  const double g = 1.0 / std::sqrt(3.0);
  std::array<Q4Point, 4> pts;
  Eigen::Matrix<double, 1, 8> vol_mean = Eigen::Matrix<double, 1, 8>::Zero();
  double area = 0.0;
  std::array<Eigen::Matrix<double, 1, 8>, 4> vol;
  for (int q = 0; q < 4; ++q) {
    const double xi = kXi[q] * g, eta = kEta[q] * g;
    Eigen::Matrix<double, 2, 4> dn;  // d N / d (xi, eta)
    for (int a = 0; a < 4; ++a) {
      dn(0, a) = 0.25 * kXi[a] * (1.0 + kEta[a] * eta);
      dn(1, a) = 0.25 * kEta[a] * (1.0 + kXi[a] * xi);
    }
    Eigen::Matrix2d jac = Eigen::Matrix2d::Zero();
    Eigen::Vector2d pos = Eigen::Vector2d::Zero();
    const Eigen::Vector4d n = q4_shape(xi, eta);
    for (int a = 0; a < 4; ++a) {
      jac.col(0) += dn(0, a) * x[a];
      jac.col(1) += dn(1, a) * x[a];
      pos += n(a) * x[a];
    }
    // jac(i, k) = d x_i / d xi_k; gradients d N/d x = J^{-T} d N/d xi.
    const Eigen::Matrix<double, 2, 4> dx = jac.transpose().inverse() * dn;
    Q4Point& p = pts[q];
    p.weight = jac.determinant();
    if (axisymmetric) {
      SILO_ASSERT(pos.x() > 0.0, "an axisymmetric Gauss point at r <= 0 (an element across the axis)");
      p.weight *= 2.0 * std::numbers::pi * pos.x();
    }
    p.shape = n;
    p.x = pos;
    p.b.setZero();
    for (int a = 0; a < 4; ++a) {
      p.b(0, 2 * a) = dx(0, a);
      p.b(1, 2 * a + 1) = dx(1, a);
      p.b(3, 2 * a) = dx(1, a);
      p.b(3, 2 * a + 1) = dx(0, a);
      vol[q](0, 2 * a) = dx(0, a);
      vol[q](0, 2 * a + 1) = dx(1, a);
      if (axisymmetric) {
        // Hoop strain u_r / r, in the trace too.
        p.b(2, 2 * a) = n(a) / pos.x();
        vol[q](0, 2 * a) += n(a) / pos.x();
      }
    }
    vol_mean += p.weight * vol[q];
    area += p.weight;
  }
  if (bbar) {
    vol_mean /= area;
    for (int q = 0; q < 4; ++q) {
      const Eigen::Matrix<double, 1, 8> corr = (vol_mean - vol[q]) / 3.0;
      for (int r = 0; r < 3; ++r) pts[q].b.row(r) += corr;
    }
  }
  return pts;
}

}  // namespace silo::fem
