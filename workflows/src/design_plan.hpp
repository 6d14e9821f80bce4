#pragma once
/// The plan of `silo design`: what a design scene asks for, read and checked before anything is
/// written (a refused design leaves no folder behind), then turned into the runs it needs, each
/// a child `silo run` of an FEM or an analytic scene keyed by the hash of its inputs as the
/// pipeline keys its stages (stage_cache.hpp).
#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "silo/core/macro_material.hpp"
#include "silo/core/scene.hpp"

namespace silo::cli {

/// One silo of the family: a point of the grid of the swept lists.
struct DesignCase {
  std::size_t index = 0;
  std::string label;           ///< e.g. "hc/dc 2, hopper 30 deg, B 1 m, dc 5 m"
  double width = 0.0;          ///< d_c, m
  double slenderness = 0.0;    ///< h_c / d_c
  double half_angle = 0.0;     ///< hopper half-angle beta from the vertical, deg (0: flat bottom)
  double outlet_width = 0.0;   ///< B, m
  double eccentricity = 0.0;   ///< e_o / d_c of the outlet's centre (0: centred; design.outlet_eccentricities)
  double hopper_height = 0.0;  ///< transition height above the outlet h_t, m (0: flat)
  double fill_height = 0.0;    ///< equivalent solid surface above the outlet, h_t + h_c, m
  double wall_height = 0.0;    ///< top of the walls, above the heap's apex, m
  bool axisymmetric = false;   ///< a circular silo (d_c its diameter), else a plane one
  bool hopper() const { return half_angle > 0.0; }
  /// e_o, the outlet's centre from the axis, m (geometry.outlet_offset): towards the right wall.
  double outlet_offset() const { return eccentricity * width; }
  /// An off-centre outlet: the FEM runs the full model and, over a hopper, the two hopper walls
  /// have different slopes (half_angle is the centred hopper's, which sets h_t).
  bool eccentric() const { return eccentricity > 0.0; }
  /// Hydraulic radius R = A / U of the vertical section: d_c / 2 between two walls, d_c / 4 in a
  /// circle; the scale gamma R of the wall pressures (Janssen's asymptote is gamma R / mu).
  double hydraulic_radius() const { return axisymmetric ? 0.25 * width : 0.5 * width; }
};

/// The calibrated material or one of its one-at-a-time variations (a parameter at -1 or +1 se).
struct MaterialVariant {
  std::string name = "nominal";  ///< "nominal", "phi_i-", "phi_i+", ...
  std::string parameter;         ///< "" for the nominal material, else phi_i, phi_w, k, janbu_number
  int sign = 0;                  ///< -1, 0 or +1
  double delta = 0.0;            ///< the change of the parameter (its unit: deg or none)
  MacroMaterial material;
  std::string text;            ///< the [material] table as written
  std::string hash;            ///< content_hash(text)
  std::filesystem::path file;  ///< where the runs read it (the user's file for the nominal one)
};

/// One child run: `silo run scene -o cached --set overrides...`.
struct DesignJob {
  std::string kind;  ///< "fem" or "analytic"
  std::filesystem::path scene_file;
  std::vector<std::string> overrides;
  std::string what;  ///< for the log: "case 3 (...) fem, phi_i+"
  std::string key;
  std::filesystem::path cached;  ///< <out>/cache/<kind>-<key>.h5
};

/// The runs of one case at one material variant (indices into DesignPlan::jobs).
struct CaseRuns {
  std::size_t fem = 0, analytic = 0;
};

struct DesignPlan {
  std::filesystem::path scene_file;  ///< the design scene, absolute
  std::string name;                  ///< scene.name
  std::filesystem::path fem_scene;   ///< base FEM scene, absolute
  std::string fem_scene_hash;        ///< content_hash of its text
  std::vector<std::string> fem_set, analytic_set;
  std::string loading, mesh, shape;
  bool discharge = true, report = true;
  double transition_band = 0.25;
  std::vector<DesignCase> cases;
  std::vector<MaterialVariant> variants;    ///< [0] the nominal material
  std::vector<DesignJob> jobs;              ///< distinct runs (a run two cases share is listed once)
  std::vector<std::vector<CaseRuns>> runs;  ///< [case][variant]
  std::filesystem::path out;                ///< absolute output folder
};

/// Reads the design scene and checks every case's FEM and analytic scene as `silo check` would,
/// writing nothing. Throws InputError naming the file, the key and the allowed range.
DesignPlan read_design(const Scene& design, const std::filesystem::path& output_dir);

/// Creates the output folder and writes what the runs read (the varied materials, the analytic
/// base scene), then lists the runs with their cache keys.
void materialise_design(DesignPlan& plan, std::ostream& log);

/// FEM mesh of a case: element columns across the half width (twice as many across the full
/// width of an eccentric case's full model) and rows from the outlet
/// to the top, so that the row over the outlet gate is at most a fraction of B (fem/ refuses a
/// row taller than B, silo_discharge.hpp).
struct DesignMesh {
  int nx = 8, ny = 30;
};
DesignMesh design_mesh(const DesignCase& c, const std::string& quality);

}  // namespace silo::cli
