#pragma once
/// Wall pressure against height: the one type dem/ and fem/ exchange through core
/// (docs/architecture.md "What may include what").
#include <string>
#include <vector>

namespace silo {

class ResultWriter;

struct WallPressureProfile {
  std::string label;           ///< e.g. "janssen", "dem_mean_moving_average"
  std::vector<double> z;       ///< height above the outlet level, m
  std::vector<double> normal;  ///< wall normal pressure, Pa
  /// Wall friction traction, Pa; may be empty. Sign: positive when the solid drags the wall
  /// downward (settling solid, as Janssen's p_w = mu p_h and EN 1991-4 p_w); it then supports
  /// the solid upward. DEM and FEM probes use the same convention.
  std::vector<double> shear;
  /// Optional: mean vertical stress of the slice at z, Pa (theories that give it).
  std::vector<double> vertical;

  std::size_t size() const { return z.size(); }
  /// Writes z, normal and (if present) shear and vertical under `group`.
  void write(ResultWriter& out, const std::string& group) const;
};

}  // namespace silo
