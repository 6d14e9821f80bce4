#pragma once
/// Structured quadrilateral meshes of a silo fill (flat bottom or the plane hopper of exercise 3;
/// for a circular silo the meridian half-plane 0 <= r <= R = W/2 with the axis on the left, a
/// cone for a hopper), columns graded towards the walls, top surface flat or at the angle of repose.
#include <array>
#include <vector>

#include <Eigen/Core>

#include "silo/fem/section.hpp"

namespace silo::fem {

struct Mesh {
  std::vector<Eigen::Vector2d> nodes;        ///< m
  std::vector<std::array<int, 4>> elements;  ///< 4-node quads, counter-clockwise
  int node_columns = 0;                      ///< structured: node (i, j) = i * node_rows + j, i from x_min, j upward
  int node_rows = 0;
  int node(int i, int j) const { return i * node_rows + j; }
  /// Centroid of element e, m.
  Eigen::Vector2d centroid(int e) const;
  /// Signed area of element e by the shoelace formula, m^2: positive when counter-clockwise.
  double signed_area(std::size_t e) const;
};

struct SiloMeshOptions {
  /// Plane strain, or axisymmetric (section.hpp): a circular silo of diameter `width`, modelled
  /// on the half-plane x = r >= 0 only (half), a hopper being a cone.
  Section section = Section::kPlaneStrain;
  double width = 5.0;          ///< W, m
  bool hopper = false;         ///< plane hopper from (+-W/2, h_t) to the outlet edges (e_o +- B/2, 0)
  double hopper_height = 8.0;  ///< h_t, m
  double outlet_width = 1.0;   ///< B, m (closed during filling)
  /// e_o, m: abscissa of the outlet's centre, signed (> 0 towards the right wall at x = W/2),
  /// |e_o| <= (W - B)/2; non-zero only on a full model. A hopper then has two walls of different
  /// slopes, each from its wall's foot (+-W/2, h_t) to its own outlet edge e_o +- B/2.
  double outlet_offset = 0.0;
  double mean_fill_height = 18.6;  ///< mean height of the top surface above z = 0, m
  double repose = 0.0;             ///< slope of the top surface, rad (0: flat top); apex at x = 0
  bool half = true;                ///< model x in [0, W/2] only (symmetry about x = 0)
  int nx = 20;                     ///< elements across the modelled width (full: even)
  int ny = 50;                     ///< elements from the bottom to the top surface
  double grading = 1.0;            ///< widest / narrowest column (narrowest at the walls), >= 1
  bool outlet_column = false;      ///< discharge: max(2, nx/4) uniform columns across the outlet
                                   ///< (edge on a node), the rest graded towards the wall
};

/// The outlet's edge on the side of the right (side = 1) or the left (side = -1) wall, m.
double outlet_edge(const SiloMeshOptions& o, int side);
/// The same silo seen in a mirror at x = 0 (the outlet offset negated): the left wall of `o`
/// is the right wall of mirrored(o), so what is computed for a right wall serves both.
SiloMeshOptions mirrored(const SiloMeshOptions& o);

/// Height of the bottom (flat base or hopper wall) at abscissa x, m.
double silo_bottom(const SiloMeshOptions& o, double x);
/// Height of the top surface at x, m: flat at the mean height, or a symmetric heap with the
/// slope `repose` whose mean over the cross-section equals mean_fill_height (the mean over the
/// width of a plane silo, over the circle's area for a cone in a circular one).
double silo_top(const SiloMeshOptions& o, double x);

/// Column abscissae and node rows mapped between silo_bottom and silo_top. For a hopper one
/// column is placed exactly at the outlet edge x = B/2. An off-centre outlet (full model only)
/// has uniform columns across the outlet, an even number of them so that a node lies at its
/// centre, and on each side of it columns graded towards the wall, every outlet edge on a node.
/// Throws InputError for a top below the bottom anywhere or for non-positive element areas.
Mesh make_silo_mesh(const SiloMeshOptions& o);

/// A rectangle [x0, x1] x [y0, y1] of nx x ny elements (tests).
Mesh make_rectangle_mesh(double x0, double x1, double y0, double y1, int nx, int ny);

}  // namespace silo::fem
