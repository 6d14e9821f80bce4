#pragma once
/// Filling of a plane silo (exercises 1A, 1B, 2, 3) or of a circular one (o.mesh.section
/// axisymmetric: forces on the whole ring in N where a plane silo's are in N/m per metre of
/// thickness; pressures in Pa either way): incremented gravity over the whole body, or
/// progressive filling in N layers, each placed stress-free on the current surface with its top
/// at the angle of repose, each converged before the next (docs/benchmark.md "FEM filling").
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "silo/fem/lade.hpp"
#include "silo/fem/linear_solver.hpp"
#include "silo/fem/material.hpp"
#include "silo/fem/mesh.hpp"
#include "silo/fem/nonlinear_solver.hpp"
#include "silo/fem/wall_interface.hpp"

namespace silo::fem {

enum class BaseCondition { kRough, kSmooth, kFrictional };
enum class MaterialModel { kElastic, kMohrCoulomb, kDruckerPrager, kLade };
enum class FillMethod { kGravity, kLayers };

/// The fill test a material file carries (core/include/silo/core/macro_material.hpp): the
/// virtual lab's small silo filled as the silo is (calibration/dem_virtual_lab.hpp).
struct FillTestColumn {
  double width = 0.0;          ///< m
  double height = 0.0;         ///< settled mean surface height, m
  double wall_friction = 0.0;  ///< developed: wall shear / normal force over the whole wall
};

/// The agitated depth identified from a fill test (fem/include/silo/fem/agitated_depth.hpp).
struct AgitatedDepthFit {
  double depth = 0.0;                ///< m, in [0, column height]
  double friction = 0.0;             ///< the FEM column's developed wall friction at `depth`
  bool within = true;                ///< false: the target lies outside f(0)..f(H), depth clamped
  std::vector<double> trial_depths;  ///< every FEM of the column, in the order run
  std::vector<double> trial_frictions;
};

struct FillOptions {
  SiloMeshOptions mesh;
  MaterialModel model = MaterialModel::kMohrCoulomb;
  ElasticLaw elastic;                  ///< linear or Janbu
  double phi = 0.6108652;              ///< rad (35 deg, Table 1)
  double psi = 0.6108652;              ///< rad; = phi for associated flow
  double cohesion = 0.0;               ///< Pa
  LadeParameters lade;                 ///< with model kLade (phi, psi and cohesion unused then)
  double unit_weight = 1417.0 * 9.81;  ///< gamma, N/m^3
  double wall_mu = 0.3249197;          ///< tan(phi_w), phi_w = 18 deg
  BaseCondition base = BaseCondition::kRough;
  double base_mu = 0.3249197;  ///< for a frictional base
  FillMethod method = FillMethod::kGravity;
  int gravity_steps = 10;         ///< increments of gravity (Janbu modulus updated per step)
  int layers = 20;                ///< number of layers for progressive filling
  double penalty_factor = 100.0;  ///< k_n = factor * E_ref / h_wall; typical 100
  /// Elastic slip of the silo walls (vertical and hopper), m: the slip that mobilises their
  /// friction (WallContact::elastic_slip); 0: rigid stick.
  double wall_elastic_slip = 0.0;
  /// Layered filling: the silo walls hold no friction within this depth below the current
  /// surface, m (the surface zone that the stream's impacts keep agitated); a wall node's friction
  /// starts, from zero shear, once the surface has risen this far above it. 0: friction everywhere.
  double wall_agitated_depth = 0.0;
  /// When set, wall_agitated_depth is identified from this fill test before the fill
  /// (identify_agitated_depth, fem/include/silo/fem/agitated_depth.hpp).
  std::optional<FillTestColumn> agitated_depth_from_fill_test;
  /// Layered fill: the first iterate of a layer is the previous layer's increment shifted up by
  /// the nodes each element column gains (silo_fill.cpp, shifted_by_new_nodes); false: each
  /// node's own increment of the previous layer. Only the start of Newton changes, not its
  /// convergence test.
  bool predict_from_surface = true;
  int max_cutbacks = 8;  ///< halvings of a load step that does not converge
  bool bbar = true;
  int threads = 0;  ///< OpenMP threads of the element loop (0: default)
  LinearBackend linear = LinearBackend::kAuto;
  NonlinearOptions solver;
};

/// One wall node's traction.
struct WallSample {
  double x = 0.0, z = 0.0;  ///< m
  double pressure = 0.0;    ///< normal pressure on the wall, Pa
  double shear = 0.0;       ///< friction of the wall on the solid along the wall upward, Pa
  WallKind kind = WallKind::kVertical;
  int side = 1;  ///< +1 right, -1 left, 0 base
  bool slipping = false;
  double length = 0.0;  ///< tributary length of the node along the wall, m (its force is
                        ///< pressure * length, the lumped interface of wall_interface.hpp, per
                        ///< metre of thickness or, axisymmetric, per metre of circumference)
};

struct StageReport {
  std::string name;
  double weight = 0.0;  ///< weight in place after the stage, N/m
  int substeps = 0;     ///< solves that converged (1 without cut-back)
  int cutbacks = 0;     ///< halvings of the step after a solve that did not converge
  /// Sub-steps the watchdog Newton did not converge and Newton with backtracking at every
  /// iteration did, before any cut-back (fem/src/silo_fill.cpp).
  int backtracking_fallbacks = 0;
  int factorized_dofs = 0;  ///< order of the stage's last factorised system
  SolveSummary summary;     ///< of the last solve; iterations summed over all solves of the stage
};

struct FillResult {
  bool converged = false;
  std::string message;
  bool half = true;
  Section section = Section::kPlaneStrain;  ///< axisymmetric: the forces below are in N, not N/m
  int newton_iterations = 0;
  int factorizations = 0;
  int symbolic_analyses = 0;  ///< of the linear solver: one per new set of free dofs
  /// Where the solves' time went, s, summed over every solve (SolveSummary)
  double assembly_seconds = 0.0, factorization_seconds = 0.0, solve_seconds = 0.0;
  /// Order of the factorised systems, averaged over the factorisations (free dofs only with
  /// NonlinearOptions::free_block_only, else degrees_of_freedom)
  double mean_factorized_dofs = 0.0;
  double weight = 0.0;             ///< of the modelled part, N/m
  double base_force = 0.0;         ///< vertical support from the base, N/m
  double wall_force = 0.0;         ///< vertical support from the walls (friction + hopper), N/m
  double equilibrium_error = 0.0;  ///< |weight - base - wall| / weight
  double normal_stiffness = 0.0;   ///< wall penalty used, Pa/m
  double wall_time_s = 0.0;
  int degrees_of_freedom = 0;
  std::vector<StageReport> stages;
  std::vector<WallSample> wall;  ///< every wall contact (walls and hopper; base if frictional)
  Mesh mesh;
  Eigen::VectorXd displacement;      ///< 2 per node, m
  std::vector<Vec4> element_stress;  ///< element mean, Pa
  std::vector<int> element_status;   ///< most plastic status of the 4 points (MaterialStatus)
  std::vector<char> active;
  std::optional<AgitatedDepthFit> agitated_depth;  ///< when identified from a fill test
};

/// Runs the filling. Bad options throw InputError; a stage that does not converge stops the run
/// and is reported (converged = false, message), never thrown.
FillResult run_fill(const FillOptions& o, std::ostream* log = nullptr);

/// Right-wall (side +1) samples of the given kinds, sorted by height.
std::vector<WallSample> wall_profile(const FillResult& r, int side, bool include_hopper = true);

/// Mean vertical stress -sigma_yy across the cross-section at height z, Pa: in each element
/// column interpolated between element centroids, weighted by the column's part of the
/// cross-section (its width, or its annulus' area in a circular silo). 0 where no column
/// has active elements both below and above z.
double mean_vertical_stress(const FillResult& r, double z);

}  // namespace silo::fem
