#pragma once
/// The virtual lab: the virtual tests one specimen description can run (each drives a DEM
/// specimen and returns curves; docs/calibration.md), a plan of which tests at which stresses,
/// and the forward model that runs the plan and reduces the curves by the Ceres fits.
///
/// The DEM engine implements VirtualLab (one class per specimen kind, in calibration/ on top of
/// dem/); SyntheticVirtualLab (synthetic_lab.hpp) implements it for the tests.
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "silo/calibration/curves.hpp"
#include "silo/calibration/forward_model.hpp"
#include "silo/calibration/macro_fit.hpp"

namespace silo::calibration {

/// The micro parameters of a disc material, in the order the labs take them (the DEM lab and
/// the synthetic lab that stands in for it in tests): Coulomb friction, wall friction, rolling
/// resistance, normal stiffness.
std::vector<std::string> disc_micro_parameter_names();
/// Throws InputError naming `lab` unless `micro` holds those four, friction, wall friction and
/// rolling resistance >= 0 and stiffness > 0.
void check_disc_micro_parameters(const std::vector<double>& micro, const std::string& lab);

/// The virtual tests.
enum class LabTest { kBiaxial, kOedometer, kWallShear, kHeap, kFill };

class VirtualLab {
 public:
  virtual ~VirtualLab() = default;
  /// Specimen and engine description for the cache key (particle count, size distribution,
  /// contact law, time-step fraction, code version, ...).
  virtual std::string identity() const = 0;
  /// The micro parameters, e.g. friction, wall_friction, rolling_resistance, stiffness.
  virtual std::vector<std::string> parameter_names() const = 0;
  /// Isotropic consolidation to sigma3, then axial strain at constant sigma3 (servo).
  virtual BiaxialCurve biaxial(const std::vector<double>& micro, double sigma3, std::uint64_t seed) = 0;
  /// 1D compression to sigma_v_max in a rigid box, then unloading.
  virtual OedometerCurve oedometer(const std::vector<double>& micro, double sigma_v_max, std::uint64_t seed) = 0;
  /// Shear over a strip of wall material at constant normal stress.
  virtual WallShearCurve wall_shear(const std::vector<double>& micro, double sigma_n, std::uint64_t seed) = 0;
  /// Angle of repose of a poured heap, degrees.
  virtual double repose_angle_deg(const std::vector<double>& micro, std::uint64_t seed) = 0;
  /// A small silo filled under `conditions` (impact speed and feed flux of the silo), settled.
  /// Default: RunError (a lab without the test).
  virtual FillReading fill(const std::vector<double>& micro, const FillConditions& conditions, std::uint64_t seed);
  /// True if the tests may be called concurrently on this object (each call builds its own
  /// specimen); VirtualLabModel then runs the tests of a point on VirtualLabPlan::parallel_tests
  /// threads. Default false.
  virtual bool concurrent() const { return false; }
  /// Which micro parameters (one flag per parameter_names() entry) a test's curve depends on; a
  /// parameter flagged false must not change the curve at all (the cache then ignores it).
  /// Default: every parameter.
  virtual std::vector<bool> parameters_used(LabTest test) const {
    (void)test;
    return std::vector<bool>(parameter_names().size(), true);
  }
};

/// Which virtual tests to run, and how to reduce them.
struct VirtualLabPlan {
  /// Pa; empty: no biaxial. At least 3 when the envelope's cohesion is fitted
  /// (biaxial.mohr_coulomb.fit_cohesion), else at least 1; Janbu N, n need 3.
  std::vector<double> confining_stresses = {50e3, 100e3, 200e3};
  double oedometer_stress = 200e3;  ///< Pa; 0: no oedometer
  /// Vertical stress of the oedometer's loading branch at which the bulk density (output
  /// `density`) is read, Pa; 0 (default): its first loading point, at about the seating stress
  /// 0.05 oedometer_stress (a poured silo fill is loose: the low-stress state is its own).
  /// At most oedometer_stress.
  double density_stress = 0.0;
  std::vector<double> wall_normal_stresses = {25e3, 50e3, 100e3};  ///< Pa; empty: no wall test
  bool heap = true;                                                ///< run the heap test
  bool fill = false;                                               ///< run the fill test (outputs k_fill, mu_fill)
  FillConditions fill_conditions;
  /// Quasi-static check: a curve whose inertial number exceeds this adds a warning.
  double max_inertial_number = 1e-3;
  BiaxialSeriesOptions biaxial;
  K0FitOptions k0;
  WallFrictionFitOptions wall;
  /// Threads running the independent tests of a point (all its seeds) at once, when the lab is
  /// concurrent(); each test keeps its own engine threads. Does not change any result, so it is
  /// not part of description(). Typical: the core count.
  int parallel_tests = 1;

  /// One line naming every setting that changes the outputs (part of the cache key).
  std::string description() const;
};

/// Runs the plan's tests for one seed and fits them (forward calibration of one specimen).
/// Throws InputError for too few confining stresses (see VirtualLabPlan) or negative stresses.
MacroFitSummary run_virtual_lab(VirtualLab& lab, const VirtualLabPlan& plan, const std::vector<double>& micro,
                                std::uint64_t seed);
/// The same for several seeds; the tests of all seeds run on plan.parallel_tests threads when
/// the lab is concurrent(). Each summary equals run_virtual_lab for its seed.
std::vector<MacroFitSummary> run_virtual_lab(VirtualLab& lab, const VirtualLabPlan& plan,
                                             const std::vector<double>& micro, const std::vector<std::uint64_t>& seeds);

/// The plan reduced to the tests that measure `outputs` (names as VirtualLabModel::output_names:
/// phi_i, phi_cs, psi, poisson, janbu_* need the biaxial; k0, density the oedometer; phi_w, phi_w_peak
/// the wall shear; phi_r the heap). Throws InputError for an unknown name.
VirtualLabPlan plan_for_outputs(const VirtualLabPlan& full, const std::vector<std::string>& outputs);

/// The virtual lab as a forward model. Outputs, as the plan measures them: phi_i (peak friction,
/// deg), phi_cs, psi, poisson, janbu_number, janbu_exponent (biaxial; Janbu with 3 or more
/// confining stresses); k0, density (oedometer; bulk density in kg/m^3, 0 if the lab's curve
/// has no solid fraction); phi_w
/// (steady), phi_w_peak (wall shear); phi_r (heap); k_fill, mu_fill, fill_density (fill test);
/// inertial_number (largest of all curves).
class VirtualLabModel : public ForwardModel {
 public:
  VirtualLabModel(VirtualLab& lab, VirtualLabPlan plan);
  std::string identity() const override;
  std::vector<std::string> parameter_names() const override { return lab_.parameter_names(); }
  std::vector<std::string> output_names() const override;
  std::vector<double> evaluate(const std::vector<double>& micro, std::uint64_t seed) override;
  std::vector<std::vector<double>> evaluate_seeds(const std::vector<double>& micro,
                                                  const std::vector<std::uint64_t>& seeds) override;
  /// Parameters no test of the plan uses (VirtualLab::parameters_used) replaced by 0.
  std::vector<double> cache_parameters(const std::vector<double>& micro) const override;
  const VirtualLabPlan& plan() const { return plan_; }
  /// The full fit summary of a point evaluated by this object (not of one read from a cache),
  /// so that the caller gets the fits' standard errors without running the lab again.
  const MacroFitSummary* summary(const std::vector<double>& micro, std::uint64_t seed) const;

 private:
  VirtualLab& lab_;
  VirtualLabPlan plan_;
  std::vector<double> outputs_of(const MacroFitSummary& s) const;
  std::map<std::pair<std::vector<double>, std::uint64_t>, MacroFitSummary> summaries_;
  std::vector<bool> used_;  // parameters any test of the plan uses
};

}  // namespace silo::calibration
