#pragma once
/// The DEM virtual lab: the virtual tests on small 2D disc specimens with the engine of dem/
/// (docs/calibration.md "Virtual tests"). Walls are moved between short runs of the
/// engine (a servo on the stress they measure, or a prescribed velocity); gravity is off except
/// in heap and fill. Micro parameters, in order: friction (particle-particle mu), wall_friction
/// (particle-wall mu_w, used by the wall-shear strip and the fill test only: the biaxial and
/// oedometer platens are frictionless, the heap floor a rough base of the particle material),
/// rolling_resistance (mu_r, EPSD) and stiffness (k_n, N/m per m; k_s = ks_over_kn k_n; walls
/// wall_stiffness_ratio k_n). So only the wall shear and the fill test depend on mu_w
/// (parameters_used), which the decoupled search uses.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "silo/calibration/calibration_run.hpp"
#include "silo/calibration/heap_surface_fit.hpp"
#include "silo/calibration/virtual_lab.hpp"
#include "silo/core/scene.hpp"
#include "silo/dem/disc_material.hpp"
#include "silo/dem/size_distribution.hpp"

namespace silo::calibration {

struct DemLabOptions {
  dem::SizeDistribution sizes{0.1, 0.2, 2.0};  ///< Table 3: mean 0.10 m, CoV 20 %, truncated at 2 sd
  double density = 1607.0;                     ///< kg/m^3 (Table 3)
  double restitution = 0.3;                    ///< particle-particle and particle-wall (Table 3)
  double ks_over_kn = 0.1;                     ///< Table 3: K_s = K_n / 10
  double cs_over_cn = 0.1;                     ///< Table 3: C_s = C_n / 10
  double wall_stiffness_ratio = 1.5;           ///< Table 3: wall K_n = 1.5 particle K_n
  double dt_fraction = 0.15;                   ///< of the critical step (dem::critical_time_step)
  int specimen_particles = 400;                ///< biaxial and oedometer specimens
  int shear_particles = 300;                   ///< wall-shear specimen (twice as wide as high)
  int heap_particles = 300;                    ///< poured heap
  /// Heap: how the angle is read from the settled surface (heap_surface_fit.hpp) and the band
  /// of the apex height fitted (bench/calibration_heap_results.md).
  HeapFitMethod heap_fit = HeapFitMethod::kFlanks;
  double heap_fit_low = 0.2, heap_fit_high = 0.8;
  double heap_pour_time = 5.0;  ///< heap: s over which the discs are poured (slow: grows from the apex)
  /// Heap: speed of the discs entering the slot (m/s): with the slot width it limits the pour
  /// rate (bench/calibration_heap_results.md: at 0.5 m/s the slot passes a
  /// quarter of the 5-s rate of 300 discs and the pour takes about 25 s; at 2 m/s about 7 s).
  double heap_inlet_speed = 2.0;
  double heap_slot_clearance = 6.0;  ///< heap: slot height above sqrt(heap area), mean diameters
  /// Heap: settled when the mean kinetic energy per disc is below this fraction of m g d
  /// (dem/filling.hpp); typical 1e-4.
  double heap_ke_fraction = 1e-4;
  /// Heap: > 0 replaces the energy criterion by a surface one: settled when no surface bin
  /// moves by more than this many mean diameters over heap_surface_window (typical 0.05).
  double heap_surface_settle = 0.0;
  double heap_surface_window = 0.5;  ///< s
  /// Heap: the heap test of one seed pours this many heaps (seeds derived from it) and returns
  /// the mean angle; typical 1-8.
  int heaps_per_test = 1;
  /// Strain rates from this inertial number I = eps_dot d sqrt(rho / p) at the lowest stress
  /// of the test (GDR MiDi 2004): quasi-static below 1e-3.
  double inertial_number = 5e-4;
  double max_axial_strain = 0.12;   ///< biaxial: end of the test
  double shear_displacement = 6.0;  ///< wall shear: end of the test, mean diameters
  /// Wall shear: the engine is told the velocity of the box carried along the strip (lateral
  /// walls and lid, dem::Engine::set_wall_velocity), so the lid moves with the specimen as the
  /// cover of a Jenike cell does (ASTM D6128). false: the engine sees the lid at rest, a
  /// second rough plate dragging the specimen's top at up to mu_w sigma_n (for A/B
  /// benches only; bench/calibration_dem_results.md "Wall shear scatter of the cobbles").
  bool shear_box_velocity = true;
  /// Wall shear: friction of the box's lateral walls and lid (< 0: mu_w, a box of the strip's
  /// material).
  double shear_box_friction = -1.0;
  /// Particle friction while the specimen is consolidated (then the test's own): a low value
  /// gives a dense specimen with a peak and dilatancy. Typical 0.1.
  double preparation_friction = 0.1;
  double compaction_speed = 2.5;  ///< wall speed limit while consolidating, diameters per second
  double servo_tolerance = 0.01;  ///< consolidated when each wall stress is within this fraction
  double unload_fraction = 0.25;  ///< oedometer: unload down to this fraction of sigma_v_max
  /// Biaxial: stop this much axial strain after the largest deviator so far (the peak is then
  /// behind), but not before peak_stop_min_strain; 0: always run to max_axial_strain. Only the
  /// peak (phi_i) is then meaningful; the "critical state" of a stopped curve is its last 20 %.
  double peak_stop_strain = 0.0;
  double peak_stop_min_strain = 0.03;  ///< see peak_stop_strain
  /// Biaxial: gain of the confining servo's integral part (0: proportional only). The
  /// proportional servo lags a specimen whose walls must move by the error
  /// v dt kw N_c / (0.2 L), v growing with the specimen's width: sigma_xx rose to 1.5 sigma3
  /// at 400 discs and 2.1 sigma3 at 1600 (bench/calibration_table1_results.md "Specimen
  /// size"). The integral part learns the wall's speed, so the error falls to zero (within 1-3 %
  /// at 0.05).
  double servo_integral = 0.05;
  /// Fill test: a small flat-bottomed silo of the silo's walls (wall friction mu_w), filled
  /// through a centred slot of fill_slot_fraction of its width at the silo's impact speed and
  /// feed flux (FillConditions), settled. fill_width in mean diameters; fill_particles sets
  /// the fill height (about 0.8 widths at the defaults). The lateral ratio falls with the width
  /// (walls order the packing): 1.00 / 0.96 / 0.92 at 15 / 30 / 50 d for the cobbles dropped
  /// 20 m, sd 0.12 / 0.07 / 0.04 over seeds (bench/fill_test_results.md); 50 d is the width of
  /// the benchmark's silos (W = 5 m of 0.1 m discs).
  int fill_particles = 2000;
  /// Fill test loading (FillConditions::silo_fill_height): gravity steps after the filling, in
  /// equal ratios up to the silo's height over the test's.
  int fill_load_steps = 2;
  /// true: each step is a fill of its own at that gravity (in flight); false: the settled
  /// column's gravity is raised (quasi-static loading).
  bool fill_in_flight = true;
  double fill_width = 50.0;
  double fill_slot_fraction = 0.3;
  double roll_k_factor = 2.25;  ///< EPSD k_r = factor k_n mu_r^2 R^2 (dem/rolling_resistance.hpp)
  double roll_damping = 0.0;    ///< EPSD rolling damping ratio eta_r
  int threads = 1;              ///< engine threads of each test
};

/// One result of a test besides its curve: the work it did (for bench/).
struct DemLabStats {
  std::int64_t steps = 0;      ///< engine steps of the last test
  std::int64_t particles = 0;  ///< particles of the last test
  double dt = 0.0;             ///< time step of the last test, s
  double strain_rate = 0.0;    ///< 1/s (or shear rate v/H for the wall shear)
  /// Biaxial and oedometer: the consolidated specimen (disc area / box area, typical 0.84;
  /// 2 particle contacts / discs, typical 3.5), before the test's loading.
  double solid_fraction = 0.0;
  double coordination = 0.0;
  /// Biaxial: the confining servo's sigma_xx / sigma3, mean over the shearing and at each
  /// recorded point of the curve (its lag while the specimen dilates; typical 1.0-1.3).
  double lateral_held = 0.0;
  std::vector<double> lateral_ratio;
  /// Wall shear (bench/calibration_dem_results.md "Wall shear scatter of the cobbles"): the
  /// lid's and the strip's sigma_n / target (means over the shearing; typical 1.0), the lid's
  /// and the strip's tau / sigma_n (the lid's is negative when it resists the specimen's travel),
  /// the standard deviation of the strip's tau / sigma_n between chunks of 20 steps (stick-slip)
  /// and, per band of one mean diameter above the strip (bottom first), the band's mean x
  /// displacement over the shearing / the box's travel (1: moves with the box, 0: stays on the strip).
  double lid_held = 0.0, strip_held = 0.0;
  double lid_friction = 0.0, strip_friction = 0.0, strip_friction_sd = 0.0;
  /// Wall shear: the fraction of the strip's contacts that slide (|f_t| >= 0.98 mu_w f_n; the
  /// others stick or roll), mean over the shearing, and the strip's mean contact count.
  double strip_sliding = 0.0, strip_contacts = 0.0;
  std::vector<double> slip_profile;
};

/// The version of the DEM lab's tests, the head of DemVirtualLab::identity() (so of every
/// evaluation-cache key); bumped when a test's numbers change (silo/core/model_version.hpp).
/// dem-lab/8: the lattice jitter of the biaxial, oedometer and wall-shear specimens drawn from the
/// portable silo::Random (silo/core/random.hpp: the same specimen on every standard library), so their readings of a
/// seed differ from dem-lab/7's; the heap and the fill test (poured by dem/'s filling) and the
/// procedures are those of dem-lab/7 (the fill test loaded to the silo's height, the wall
/// shear's box carried with its velocity: bench/fill_test_results.md,
/// bench/calibration_dem_results.md).
inline constexpr const char* kDemLabVersion = "dem-lab/8";

class DemVirtualLab : public VirtualLab {
 public:
  explicit DemVirtualLab(DemLabOptions options);
  std::string identity() const override;
  std::vector<std::string> parameter_names() const override;
  BiaxialCurve biaxial(const std::vector<double>& micro, double sigma3, std::uint64_t seed) override;
  OedometerCurve oedometer(const std::vector<double>& micro, double sigma_v_max, std::uint64_t seed) override;
  WallShearCurve wall_shear(const std::vector<double>& micro, double sigma_n, std::uint64_t seed) override;
  double repose_angle_deg(const std::vector<double>& micro, std::uint64_t seed) override;
  FillReading fill(const std::vector<double>& micro, const FillConditions& conditions, std::uint64_t seed) override;
  /// The settled heap's surface (the highest disc top per bin of one mean diameter, above the
  /// floor's tooth tips): repose_angle_deg reads it with options().heap_fit. Throws RunError if
  /// the heap does not settle in 40 s.
  HeapSurface heap_surface(const std::vector<double>& micro, std::uint64_t seed);
  /// Each call builds its own engine: tests may run concurrently.
  bool concurrent() const override { return true; }
  /// Only the wall shear and the fill test use wall_friction.
  std::vector<bool> parameters_used(LabTest test) const override;
  /// The work of the test that finished last (of any thread).
  DemLabStats last_stats() const;
  const DemLabOptions& options() const { return o_; }

 private:
  void set_stats(const DemLabStats& s);
  HeapSurface pour_heap(const std::vector<double>& micro, std::uint64_t seed, std::int64_t& steps) const;
  DemLabOptions o_;
  DemLabStats stats_;
  mutable std::mutex stats_mutex_;
};

/// The disc material of the lab at a point of its micro parameters (friction, wall_friction,
/// rolling_resistance, stiffness): what a DEM scene runs with dem.discs_file. The lab's tests
/// build their contacts from it, so the silo and the lab share one description of a contact.
dem::DiscMaterial lab_disc_material(const DemLabOptions& o, const std::vector<double>& micro);

/// The fill test's expected column height, m: its discs' area at a solid fraction of 0.8 (a
/// poured 2D packing of these discs is 0.80-0.84) over its width.
double fill_test_height(const DemLabOptions& o);

/// Reads a DEM scene's particles into `o` (one description of a particle for the
/// DEM runs and the lab): dem.particles.{diameter, cov, truncation, density}; dem.contact.law
/// (must be linear); ks/kn of dem.contact.pp; pw kn / pp kn; the restitution of dem.contact.pp
/// (or, given its cn, the restitution of the mean-size pair); pp cs_ratio; rolling stiffness
/// factor and damping; dem.time_step.fraction. Friction and k_n stay micro parameters (the
/// calibration's [parameters]). Throws InputError naming the key for what the lab cannot use.
void apply_dem_scene(const Scene& dem_scene, DemLabOptions& o);

/// Loads a scene file (workflows/ passes one that knows every kind's keys).
using SceneLoader = std::function<Scene(const std::filesystem::path&)>;

/// The lab options of a calibration scene: the calibration.* specimen keys (particle counts,
/// max_axial_strain, peak_stop_strain, shear_displacement) and, when calibration.dem_scene is
/// set, that scene's particles (path relative to the calibration scene's folder, loaded with
/// `load`; without a loader such a scene gets an InputError). A calibration.fill_silo_height
/// that is not 0 must be at least 1.5 fill_test_height (InputError otherwise): a shorter silo
/// has no deeper stresses to load the test to, and levels closer together give no slope.
DemLabOptions dem_lab_options_from_scene(const Scene& calibration_scene, const SceneLoader& load = {});

/// The factory `silo calibrate` uses (CalibrationRunSettings::dem_lab): dem_lab_options_from_scene
/// with `threads` engine threads per test.
VirtualLabFactory dem_virtual_lab_factory(int threads = 1, SceneLoader load = {});

}  // namespace silo::calibration
