#pragma once
/// The 4-node quadrilateral with 2x2 Gauss integration and the B-bar (mean dilatation)
/// strain-displacement matrix of Hughes (1980), "Generalization of selective integration
/// procedures to anisotropic and nonlinear media", IJNME 15:1413-1418: the volumetric part of B
/// is replaced by its element average, so that isochoric (plastic) flow does not lock. The
/// strain vector is (xx, yy, zz, xy) with engineering shear; in plane strain B-bar gives each
/// point eps_zz = 0 on the element average only, as in Hughes' formulation.
///
/// Axisymmetric (section.hpp): x = r, y = z, the strain (rr, zz, theta-theta, rz) in the same
/// slots, the hoop row N_a / r on the radial degrees of freedom (Zienkiewicz and Taylor 2000,
/// vol. 1, ch. 5), the volumetric row dN_a/dr + N_a/r, dN_a/dz averaged over the element's
/// volume (Hughes 1980 holds for any strain whose trace is linear in u, the hoop term included),
/// and the weight 2 pi r det J w: the volume of the whole ring, so that forces are those on the
/// full circumference. Gauss points lie off the axis (r > 0 inside an element), so the hoop
/// row never divides by zero; the axis itself is a boundary held at u_r = 0.
#include <array>

#include <Eigen/Core>

#include "silo/fem/section.hpp"

namespace silo::fem {

using Bmat = Eigen::Matrix<double, 4, 8>;

struct Q4Point {
  Bmat b;                 ///< strain = b * (ux0, uy0, ux1, uy1, ...)
  double weight = 0.0;    ///< Gauss weight * det J, m^2 (per metre of thickness); axisymmetric:
                          ///< times 2 pi r, m^3 (the ring)
  Eigen::Vector4d shape;  ///< N_a at the point
  Eigen::Vector2d x;      ///< position, m
};

/// Gauss points of an element with corners `x` (counter-clockwise). `bbar` false: plain B.
/// Axisymmetric: every corner at x >= 0 (the axis at x = 0), the element not of zero radius.
std::array<Q4Point, 4> q4_points(const std::array<Eigen::Vector2d, 4>& x, bool bbar = true,
                                 Section section = Section::kPlaneStrain);

/// Bilinear shape functions at (xi, eta) in [-1, 1]^2.
Eigen::Vector4d q4_shape(double xi, double eta);

}  // namespace silo::fem
