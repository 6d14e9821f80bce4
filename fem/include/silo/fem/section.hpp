#pragma once
/// Which cross-section the 2D model stands for (Zienkiewicz O.C., Taylor R.L. 2000, *The Finite
/// Element Method*, 5th ed., vol. 1, ch. 4 and 5): a plane silo per metre of thickness, or a
/// circular silo by its meridian half-plane, x = r the radius from the axis (x = 0) and y = z the
/// height. The strain and stress slots (xx, yy, zz, xy) then hold (rr, zz, theta-theta, rz), so
/// every material law reads the hoop strain u_r / r where plane strain has eps_zz = 0.
namespace silo::fem {

enum class Section {
  kPlaneStrain,   ///< per metre of thickness: volumes are areas, forces N/m
  kAxisymmetric,  ///< the whole ring: volumes 2 pi r dA, forces N, pressures still Pa
};

/// The unit of a force (weight, support, reaction) in this section: "N/m" or "N".
inline const char* force_unit(Section s) { return s == Section::kAxisymmetric ? "N" : "N/m"; }

}  // namespace silo::fem
