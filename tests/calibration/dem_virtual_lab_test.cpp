// DEM virtual lab (docs/calibration.md): a biaxial series reproduces the Mohr-Coulomb stress
// ratio of its own fitted phi; K0 of a frictionless disc packing where the literature puts it;
// the wall-shear Coulomb bound; repeatability for a seed; bad input.
#include "silo/calibration/dem_virtual_lab.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "silo/calibration/bulk_density_fit.hpp"
#include "silo/calibration/calibration_schema.hpp"
#include "silo/calibration/k0_fit.hpp"
#include "silo/calibration/macro_fit.hpp"
#include "silo/calibration/mohr_coulomb_fit.hpp"
#include "silo/calibration/wall_friction_fit.hpp"
#include "silo/core/error.hpp"
#include "silo/core/schema.hpp"
#include "silo/dem/dem_schema.hpp"

namespace silo::calibration {
namespace {

// Table 3 particles (d = 0.1 m, CoV 0.2, rho = 1607, e = 0.3, k_n = 1e7 N/m per m, the kN
// reading of docs/benchmark.md), specimens of a few hundred discs.
DemLabOptions small_lab() {
  DemLabOptions o;
  o.specimen_particles = 300;
  o.shear_particles = 200;
  o.threads = 1;
  return o;
}

std::vector<double> micro(double mu, double mu_w = 0.5) { return {mu, mu_w, 0.0, 1e7}; }

// The cheapest reading of the lab: a biaxial of 150 discs to 2 % axial strain (about 0.3 s).
DemLabOptions cheapest_biaxial_lab() {
  auto o = small_lab();
  o.specimen_particles = 150;
  o.max_axial_strain = 0.02;
  return o;
}

TEST(DemVirtualLab, BiaxialSeriesReproducesTheStressRatioOfItsOwnFittedPhi) {
  // Confining stresses within a factor 1.6: over 50-200 kPa these small specimens show a
  // stress ratio falling with sigma3 (a stiffness-level effect, bench/calibration_envelope_results.md),
  // which a straight cohesionless envelope cannot follow; this test is about the fit's
  // consistency with the curves, not about the curvature.
  auto o = small_lab();
  o.specimen_particles = 400;
  DemVirtualLab lab(o);
  std::vector<BiaxialCurve> curves;
  for (double s3 : {80e3, 100e3, 125e3}) {
    curves.push_back(lab.biaxial(micro(0.5), s3, 3));
    EXPECT_LT(curves.back().inertial_number, 1e-3) << "not quasi-static at " << s3;
  }
  const auto fit = fit_biaxial_series(curves);
  // Cohesionless envelope through the peak states; each specimen's peak sigma1/sigma3 must be
  // (1 + sin phi)/(1 - sin phi) of that phi. Tolerance: the scatter of the peak stress ratio of
  // specimens of a few hundred discs, about +-0.03 in sin phi (+-2 deg), i.e. +-10 % in the ratio.
  MohrCoulombFitOptions no_c;
  no_c.fit_cohesion = false;
  const auto mc = fit_mohr_coulomb(fit.peak, no_c);
  const double kp = mohr_coulomb_stress_ratio(mc.phi_deg.value);
  for (const auto& st : fit.peak) EXPECT_NEAR(st.sigma1 / st.sigma3 / kp, 1.0, 0.10) << st.sigma3;
  // The envelope with cohesion fitted as a check: dry discs have none, so c must vanish within
  // what the scatter of the specimens allows. Not within 3 of the fit's own standard errors:
  // three points and two parameters leave one degree of freedom, for which 3 standard errors
  // are an 80 % bound (Student t), and a packing-dependent one. Instead, the known scatter is
  // propagated: one specimen's peak ratio R scatters by delta_R = 3 % (one standard deviation;
  // seeds 1 and 2 of bench/calibration_envelope_results.md differ by 1-6 %), which moves its
  // peak state along (1, 1) in the s-t plane and off the line t = s sin(phi) + c cos(phi) by
  // e = sigma3 R delta_R (1 - sin phi) / 2. The intercept a = c cos(phi) of a least-squares line
  // through n points then has the standard deviation e sqrt(1/n + s_mean^2 / S_ss) (Draper &
  // Smith 1998, Applied Regression Analysis, 3rd ed., section 3.1). Over sigma3 = 80-125 kPa
  // that is about 7 kPa: three specimens over a factor 1.6 cannot resolve a cohesion better.
  const auto& c = fit.peak_envelope.cohesion;
  const double sin_phi = std::sin(fit.peak_envelope.phi_deg.value * std::numbers::pi / 180.0);
  const auto cohesion_sd = [&](const std::vector<StressState>& peak) {
    double s_mean = 0.0, e2 = 0.0;
    for (const auto& st : peak) {
      s_mean += 0.5 * (st.sigma1 + st.sigma3) / static_cast<double>(peak.size());
      const double e = 0.5 * st.sigma1 * 0.03 * (1.0 - sin_phi);  // sigma3 R = sigma1
      e2 += e * e / static_cast<double>(peak.size());
    }
    double s_ss = 0.0;
    for (const auto& st : peak) s_ss += std::pow(0.5 * (st.sigma1 + st.sigma3) - s_mean, 2);
    const double n = static_cast<double>(peak.size());
    return std::sqrt(e2 * (1.0 / n + s_mean * s_mean / s_ss)) / std::sqrt(1.0 - sin_phi * sin_phi);
  };
  const double c_sd = cohesion_sd(fit.peak);
  EXPECT_LT(std::abs(c.value), 3.0 * c_sd) << "c = " << c.value << " Pa, fit se " << c.se << " Pa";
  // The bound is what the data allow, not a blank cheque: peak states carrying a cohesion of
  // 6 c_sd (sigma1 over-read by 2 c cos(phi) / (1 - sin phi), about half of it here) are refused.
  std::vector<StressState> offset = fit.peak;
  for (auto& st : offset) st.sigma1 += 12.0 * c_sd * std::sqrt(1.0 - sin_phi * sin_phi) / (1.0 - sin_phi);
  MohrCoulombFitOptions with_c;
  with_c.fit_cohesion = true;
  EXPECT_GT(std::abs(fit_mohr_coulomb(offset, with_c).cohesion.value), 3.0 * c_sd);
  // Discs with sliding friction 0.5 and no rolling resistance: peak phi 22-30 deg for dense,
  // lower for a loose specimen, critical state 18-25 deg (docs/models.md [M]); our specimens
  // are consolidated with their own friction (medium loose).
  EXPECT_GT(mc.phi_deg.value, 16.0);
  EXPECT_LT(mc.phi_deg.value, 30.0);
  // The critical state: the envelope with c fitted has a slope as poorly determined as its
  // intercept. The same propagation (the residual e of each state from its specimen's scatter,
  // taken as the peak's 3 %) gives sd(sin phi) = sqrt(mean e^2 / S_ss) (Draper & Smith, as
  // above), about 2.5 deg in phi here; packings that differ only by rounding gave 13.8 deg and
  // above 14. Bound: the low end of the range above, 18 deg, less 3 of those.
  const auto& crit = fit.critical_envelope;
  const double sin_cs = std::sin(crit.phi_deg.value * std::numbers::pi / 180.0);
  double s_mean = 0.0, e2 = 0.0, s_ss = 0.0;
  for (const auto& st : fit.critical)
    s_mean += 0.5 * (st.sigma1 + st.sigma3) / static_cast<double>(fit.critical.size());
  for (const auto& st : fit.critical) {
    const double e = 0.5 * st.sigma1 * 0.03 * (1.0 - sin_cs);
    e2 += e * e / static_cast<double>(fit.critical.size());
    s_ss += std::pow(0.5 * (st.sigma1 + st.sigma3) - s_mean, 2);
  }
  const double phi_sd_deg = std::sqrt(e2 / s_ss) / std::sqrt(1.0 - sin_cs * sin_cs) * 180.0 / std::numbers::pi;
  RecordProperty("cohesion_sd_Pa", std::to_string(c_sd));
  RecordProperty("phi_cs_deg", std::to_string(crit.phi_deg.value));
  RecordProperty("phi_cs_sd_deg", std::to_string(phi_sd_deg));
  EXPECT_GT(crit.phi_deg.value, 18.0 - 3.0 * phi_sd_deg) << "sd " << phi_sd_deg << " deg";
  EXPECT_LE(crit.phi_deg.value, fit.peak_envelope.phi_deg.value + 1.0);
}

TEST(DemVirtualLab, K0OfAFrictionlessDiscPackingIsNearJakyOfItsResidualFriction) {
  // 600 discs: with 300 the fabric of one specimen scatters K0 by about 0.1 (0.73-0.98 over
  // three seeds), with 600 by about 0.02 (0.89-0.93).
  auto o = small_lab();
  o.specimen_particles = 600;
  DemVirtualLab lab(o);
  const auto curve = lab.oedometer(micro(0.0, 0.0), 200e3, 5);
  const auto k0 = fit_k0(curve);
  // Frictionless packings keep a small macroscopic friction, phi of 5-7 deg (Peyneau & Roux
  // 2008, Phys. Rev. E 78:011307, 3D spheres ~5.8 deg; docs/models.md): Jaky's
  // K0 = 1 - sin phi (Jaky 1944) gives 0.88-0.91. Band: +-0.06 for the specimen scatter of a
  // specimen of 600 discs (3 sd), and K0 < 1 since the packing resists shear at all.
  EXPECT_GT(k0.k0_loading.value, 0.84);
  EXPECT_LT(k0.k0_loading.value, 0.97);
  EXPECT_LT(curve.inertial_number, 1e-3);
  // With friction the packing carries more shear: K0 falls (docs/models.md [M]: 0.4-0.6 for
  // mu 0.3-0.5; the loose specimens here sit at the high end).
  DemVirtualLab small(small_lab());
  const auto k0_f = fit_k0(small.oedometer(micro(0.5), 200e3, 5));
  EXPECT_LT(k0_f.k0_loading.value, k0.k0_loading.value - 0.1);
  EXPECT_GT(k0_f.k0_loading.value, 0.3);
}

// The solid fraction of the oedometer specimen is the sum of its disc areas over the box area:
// the disc areas are those of the sampled diameters (same seed), the box keeps its width (rigid
// lateral walls), so nu (1 - eps) is the same at every point; the bulk density is rho_s nu.
TEST(DemVirtualLab, OedometerSolidFractionIsTheDiscAreaOverTheBoxArea) {
  auto o = small_lab();
  o.specimen_particles = 100;
  DemVirtualLab lab(o);
  const std::uint64_t seed = 3;
  const auto c = lab.oedometer(micro(0.5), 100e3, seed);
  double area = 0.0;
  for (double d : dem::sample_diameters(o.sizes, 100, seed)) area += std::numbers::pi * d * d / 4.0;
  EXPECT_NEAR(c.solids_area, area, 1e-12 * area);
  ASSERT_EQ(c.solid_fraction.size(), c.sigma_v.size());
  ASSERT_GT(c.solid_fraction.size(), 3u);
  // The box area is solids / nu, and A0 (1 - eps) with A0 after the consolidation.
  const double a0 = c.solids_area / c.solid_fraction[0] / (1.0 - c.axial_strain[0]);
  for (std::size_t i = 0; i < c.solid_fraction.size(); ++i)
    EXPECT_NEAR(c.solids_area / c.solid_fraction[i], a0 * (1.0 - c.axial_strain[i]), 1e-12 * a0) << i;
  // A consolidated polydisperse disc packing lies between random loose (about 0.77) and the
  // hexagonal crystal pi / (2 sqrt 3) = 0.907 (e.g. Andreotti, Forterre & Pouliquen 2013, ch. 2).
  EXPECT_GT(c.solid_fraction[0], 0.75);
  EXPECT_LT(c.solid_fraction[0], 0.907);
  EXPECT_EQ(c.particle_density, o.density);
  EXPECT_DOUBLE_EQ(bulk_density_at(c, 0.0), o.density * c.solid_fraction[0]);
  // Loading compacts: the density read higher on the branch is not lower.
  EXPECT_GE(bulk_density_at(c, 90e3), bulk_density_at(c, 0.0));
  EXPECT_THROW(bulk_density_at(c, 1e9), InputError);
}

TEST(DemVirtualLab, WallShearNeverExceedsTheContactFrictionOfTheStrip) {
  auto o = small_lab();
  o.shear_displacement = 3.0;
  DemVirtualLab lab(o);
  const double mu_w = 0.3, sn = 50e3;
  const auto c = lab.wall_shear(micro(1.0, mu_w), sn, 2);
  ASSERT_GT(c.shear_stress.size(), 20u);
  // Coulomb at each contact, |f_t| <= mu_w f_n, summed over a flat strip: tau <= mu_w sigma_n.
  for (double t : c.shear_stress) EXPECT_LE(std::abs(t), mu_w * sn * (1.0 + 1e-9));
  // Mobilised: the specimen is dragged over the strip, so the steady friction is a good part of
  // mu_w (discs partly roll at the wall; half is the bound used here).
  double mean = 0.0;
  const std::size_t n0 = c.shear_stress.size() * 7 / 10;
  for (std::size_t i = n0; i < c.shear_stress.size(); ++i) mean += c.shear_stress[i];
  mean /= static_cast<double>(c.shear_stress.size() - n0);
  EXPECT_GT(mean, 0.5 * mu_w * sn);
  EXPECT_LT(c.inertial_number, 1e-3);
}

TEST(DemVirtualLab, WallShearSmootherThanTheMaterialSlidesAtTheContactFriction) {
  // A strip much smoother than the material's internal friction (mu_w = 0.2 against tan phi_i =
  // 0.43 of mu = 1 discs): the failure is at the wall, every strip contact slides, so Coulomb at
  // each gives tau = mu_w sigma_n on the strip (the cobbles at mu_w = 0.2 read 11.31 +- 0.00 deg
  // over 8 seeds). Tolerance 2 %: the few contacts that stick for a moment (1-2 % of them).
  // Near tan phi_i the wall layer of these discs (no rolling resistance) partly rolls and the
  // reading wanders (bench/calibration_dem_results.md "Wall shear scatter of the cobbles").
  auto o = small_lab();
  o.shear_displacement = 3.0;
  const double mu_w = 0.2, sn = 50e3;
  DemVirtualLab lab(o);
  const auto f = fit_wall_friction({lab.wall_shear(micro(1.0, mu_w), sn, 2)});
  EXPECT_NEAR(std::tan(f.steady.phi_wall_deg.value * std::numbers::pi / 180.0), mu_w, 0.02 * mu_w);
  EXPECT_GT(lab.last_stats().strip_sliding, 0.95);
}

TEST(DemVirtualLab, WallShearLidTravelsWithTheSpecimen) {
  // The lid is carried along the strip with the specimen, as the cover of a Jenike cell (ASTM
  // D6128): its contacts move with the top layer, so they do not slide and the lid's friction
  // stays far below mu_w. A lid the engine saw at rest (lab dem-lab/5) was a second rough plate:
  // the top layer slid on it over the whole travel at 0.63-0.94 mu_w (cobbles, 8 seeds,
  // bench/calibration_dem_results.md "Wall shear scatter of the cobbles"). Bound: a third of mu_w.
  auto o = small_lab();
  o.shear_displacement = 3.0;
  const double mu_w = 0.5, sn = 50e3;
  DemVirtualLab lab(o);
  lab.wall_shear(micro(1.0, mu_w), sn, 2);
  const auto st = lab.last_stats();
  EXPECT_LT(std::abs(st.lid_friction), mu_w / 3.0);
  // The lid's servo holds sigma_n (proportional: a lag of a few per cent while the layer dilates).
  EXPECT_NEAR(st.lid_held, 1.0, 0.05);
  o.shear_box_velocity = false;
  DemVirtualLab rest(o);
  EXPECT_NE(rest.identity(), lab.identity()) << "cached readings of the dem-lab/5 wall shear must not be reused";
}

TEST(DemVirtualLab, RepeatableForASeed) {
  DemVirtualLab lab(cheapest_biaxial_lab());
  const auto a = lab.biaxial(micro(0.5), 100e3, 11);
  const auto b = lab.biaxial(micro(0.5), 100e3, 11);
  const auto c = lab.biaxial(micro(0.5), 100e3, 12);
  ASSERT_EQ(a.deviator.size(), b.deviator.size());
  EXPECT_EQ(a.deviator, b.deviator);
  EXPECT_EQ(a.volumetric_strain, b.volumetric_strain);
  EXPECT_NE(a.deviator, c.deviator);
}

// Golden values: the cheapest reading (a biaxial of 150 discs to 2 % axial strain, seed 11, one
// thread) against numbers stored here, so that a change in the specimen's draw (silo::Random
// through make_specimen), in a contact kernel or in the engine's time stepping is caught, which
// RepeatableForASeed (a run against itself) cannot see. The values are this build's output for
// lab dem-lab/8 on x86-64 with GCC, Release; each is compared within 8 ulps of the curve's
// largest magnitude (a DEM run is a long chain of roundings, but one thread and one binary
// repeat it bit for bit, tests/dem/determinism_test.cpp, so any real change moves them by far
// more). To regenerate them deliberately (a new lab version, a new kernel): run this test with
// SILO_PRINT_GOLDEN=1 in the environment, paste the printed lines here, and bump
// kDemLabVersion if the lab's readings changed.
TEST(DemVirtualLab, GoldenBiaxialReadingOfASeed) {
  DemVirtualLab lab(cheapest_biaxial_lab());
  const auto c = lab.biaxial(micro(0.5), 100e3, 11);
  ASSERT_GE(c.deviator.size(), 5u);
  const std::size_t n = c.deviator.size(), mid = n / 2;
  const std::vector<double> got = {static_cast<double>(n), c.axial_strain[mid],      c.deviator[mid],
                                   c.deviator[n - 1],      c.volumetric_strain[mid], c.volumetric_strain[n - 1]};
  if (std::getenv("SILO_PRINT_GOLDEN") != nullptr)
    for (double v : got) std::printf("    %.17g,\n", v);
  const std::vector<double> golden = {
      309,  // points of the curve
      0.010029113388173028,
      40368.912868945969,  // eps_1 and q at the middle point
      75959.443226735093,  // q at the last point
      0.003247931165580753,
      0.0076073297015135655,  // eps_v at the middle and the last point
  };
  ASSERT_EQ(golden.size(), got.size());
  EXPECT_EQ(got[0], golden[0]) << "points of the curve";
  // Each curve's scale: the largest |value| of its stored points (strains about 1e-2, the
  // deviator about 1e5 Pa), so a value near zero is not held to a relative tolerance.
  const double strain_scale = std::max({std::abs(golden[1]), std::abs(golden[4]), std::abs(golden[5])});
  const double stress_scale = std::max(std::abs(golden[2]), std::abs(golden[3]));
  const double ulps = 8.0 * std::numeric_limits<double>::epsilon();
  for (std::size_t i = 1; i < got.size(); ++i) {
    const double scale = (i == 2 || i == 3) ? stress_scale : strain_scale;
    EXPECT_NEAR(got[i], golden[i], ulps * scale) << "value " << i;
  }
}

TEST(DemVirtualLab, BadInputNamesTheValue) {
  DemLabOptions o;
  o.specimen_particles = 10;
  EXPECT_THROW(DemVirtualLab{o}, InputError);
  DemLabOptions small_heap;
  small_heap.heap_particles = 60;  // too few discs to form flanks
  EXPECT_THROW(DemVirtualLab{small_heap}, InputError);
  DemVirtualLab lab(small_lab());
  EXPECT_THROW(lab.biaxial({0.5, 0.5}, 100e3, 1), InputError);
  EXPECT_THROW(lab.biaxial(micro(0.5), -1.0, 1), InputError);
  EXPECT_THROW(lab.oedometer({-0.1, 0.5, 0.0, 1e7}, 100e3, 1), InputError);
}

// A consolidation to a tiny stress on stiff discs never settles (4e6 steps at k_n / sigma =
// 2e5, bench/extremes_report.md): refused before the first step, naming the key and the range.
TEST(DemVirtualLab, OedometerAtATinyStressIsRefusedUpFront) {
  DemVirtualLab lab(small_lab());
  const auto t0 = std::chrono::steady_clock::now();
  try {
    lab.oedometer(micro(0.5), 1e3, 1);  // seated at 50 Pa: k_n / sigma = 2e5
    ADD_FAILURE() << "an oedometer to 1 kPa ran";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("calibration.oedometer_stress"), std::string::npos) << what;
    EXPECT_NE(what.find("2e+04"), std::string::npos) << what;        // the allowed stiffness number
    EXPECT_NE(what.find(">= 1e+04 Pa"), std::string::npos) << what;  // k_n / 2e4 / 0.05
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  EXPECT_EQ(lab.last_stats().steps, 0);
  EXPECT_THROW(lab.wall_shear(micro(0.5), 100.0, 1), InputError);  // 1e7 / 100 = 1e5
}

// The biaxial and oedometer do not depend on the wall friction (frictionless platens): the
// claim VirtualLab::parameters_used makes, on which the cache of the decoupled search relies.
// And a test run alone equals the same test run in parallel with others (each its own engine).
TEST(DemVirtualLab, SubsetOfTestsEqualsTheSameTestsOfALargerPlanAndIgnoresWallFriction) {
  auto o = small_lab();
  o.specimen_particles = 150;
  o.max_axial_strain = 0.02;
  DemVirtualLab lab(o);
  const auto a = lab.biaxial({0.5, 0.1, 0.1, 1e7}, 100e3, 11);
  const auto b = lab.biaxial({0.5, 0.9, 0.1, 1e7}, 100e3, 11);
  EXPECT_EQ(a.deviator, b.deviator);
  EXPECT_EQ(lab.parameters_used(LabTest::kBiaxial), (std::vector<bool>{true, false, true, true}));
  EXPECT_EQ(lab.parameters_used(LabTest::kWallShear), (std::vector<bool>{true, true, true, true}));

  VirtualLabPlan full;
  full.confining_stresses = {100e3};
  full.biaxial.mohr_coulomb.fit_cohesion = false;
  full.oedometer_stress = 100e3;
  full.wall_normal_stresses = {};
  full.heap = false;
  full.parallel_tests = 2;
  VirtualLabModel both(lab, full);
  VirtualLabModel phi(lab, plan_for_outputs(full, {"phi_i"}));
  const auto y_both = both.evaluate_seeds({0.5, 0.3, 0.1, 1e7}, {11, 12});
  const auto y_phi = phi.evaluate_seeds({0.5, 0.7, 0.1, 1e7}, {11, 12});
  for (std::size_t k = 0; k < 2; ++k) EXPECT_EQ(y_phi[k][0], y_both[k][0]) << k;
  // phi_i of the curve the lab returned alone, by the c = 0 secant of its peak.
  const double q = *std::max_element(a.deviator.begin(), a.deviator.end());
  EXPECT_NEAR(std::sin(y_phi[0][0] * std::numbers::pi / 180.0), q / (2 * 100e3 + q), 1e-9);
  EXPECT_EQ(phi.cache_parameters({0.5, 0.7, 0.1, 1e7}), (std::vector<double>{0.5, 0.0, 0.1, 1e7}));
}

// calibration.dem_scene: the particles and contact law of a DEM scene reach the lab.
TEST(DemVirtualLab, OptionsFromADemScene) {
  Schema s;
  add_core_schema(s);
  dem::add_dem_schema(s);
  add_calibration_schema(s);
  const auto data = std::filesystem::path(SILO_SOURCE_DIR) / "data";
  const auto dem_scene = Scene::from_file(data / "dem" / "small_silo.toml", s);
  DemLabOptions o;
  apply_dem_scene(dem_scene, o);
  // data/dem/small_silo.toml: Table 2 rods, d = 0.01 m, CoV 0.05, rho 1190, kn 1e6, ks 1e5,
  // pw kn 1.5e6, cn = 150: zeta = 150 / (2 sqrt(m/2 kn)), m = 1190 pi 0.01^2 / 4.
  EXPECT_EQ(o.sizes.mean_diameter, 0.01);
  EXPECT_EQ(o.sizes.cov, 0.05);
  EXPECT_EQ(o.density, 1190.0);
  EXPECT_NEAR(o.ks_over_kn, 0.1, 1e-12);
  EXPECT_NEAR(o.wall_stiffness_ratio, 1.5, 1e-12);
  const double m = 1190.0 * std::numbers::pi * 1e-4 / 4.0;
  const double zeta = 150.0 / (2.0 * std::sqrt(0.5 * m * 1e6));
  EXPECT_NEAR(o.restitution, std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta)), 1e-12);
  // Through a calibration scene: the path is relative to the calibration scene's folder; the
  // lab keys of the calibration scene apply on top.
  const auto tmp = std::filesystem::path(SILO_BINARY_DIR) / "test_output" / "calibration" / "dem_scene";
  std::filesystem::create_directories(tmp);
  std::filesystem::copy_file(data / "dem" / "small_silo.toml", tmp / "rods.toml",
                             std::filesystem::copy_options::overwrite_existing);
  {
    std::ofstream f(tmp / "cal.toml");
    f << "[scene]\nkind = \"calibration\"\n[calibration]\ndem_scene = \"rods.toml\"\nspecimen_particles = 123\n"
         "[targets]\nphi_i = 30.0\n";
  }
  const auto cal = Scene::from_file(tmp / "cal.toml", s);
  const SceneLoader load = [&s](const std::filesystem::path& p) { return Scene::from_file(p, s); };
  const auto oc = dem_lab_options_from_scene(cal, load);
  EXPECT_EQ(oc.sizes.mean_diameter, 0.01);
  EXPECT_EQ(oc.specimen_particles, 123);
  // Without a loader, or a missing file, a clear error naming the key.
  EXPECT_THROW(dem_lab_options_from_scene(cal), InputError);
  const auto bad = Scene::from_text(
      "[scene]\nkind = \"calibration\"\n[calibration]\ndem_scene = \"nope.toml\"\n"
      "[targets]\nphi_i = 30.0\n",
      (tmp / "bad.toml").string(), s);
  try {
    dem_lab_options_from_scene(bad, load);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("calibration.dem_scene"), std::string::npos) << e.what();
  }
  // A DEM scene with another contact law is refused.
  const auto hm = Scene::from_file(data / "dem" / "small_silo.toml", s,
                                   {"dem.contact.law=hertz_mindlin", "dem.contact.youngs_modulus=1e9"});
  EXPECT_THROW(apply_dem_scene(hm, o), InputError);
}

// A silo height the loaded fill test cannot be loaded to (below 1.5 times the test's own column:
// 2000 discs of 0.1 m, CoV 0.2, over 50 d at a solid fraction of 0.8 stand 4.08 m) is refused
// with the key and the allowed range, before any test runs; 0 (no loading) and a taller silo pass.
TEST(DemVirtualLab, FillSiloHeightBelowTheTestsLoadableRangeIsRefused) {
  Schema s;
  add_core_schema(s);
  add_calibration_schema(s);
  const std::string head =
      "[scene]\nkind = \"calibration\"\n[calibration]\nfill_test = true\n"
      "[targets]\nphi_i = 30.0\n";
  DemLabOptions o;
  const double h = fill_test_height(o);
  EXPECT_NEAR(h, 2000 * std::numbers::pi * 0.01 / 4.0 * 1.04 / 0.8 / 5.0, 1e-12);
  for (const char* ok : {"calibration.fill_silo_height=0", "calibration.fill_silo_height=19.9"})
    EXPECT_NO_THROW(dem_lab_options_from_scene(Scene::from_text(head, "c.toml", s, {ok}))) << ok;
  try {
    dem_lab_options_from_scene(Scene::from_text(head, "c.toml", s, {"calibration.fill_silo_height=5"}));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("calibration.fill_silo_height"), std::string::npos) << what;
    EXPECT_NE(what.find("6.13"), std::string::npos) << what;  // 1.5 x 4.084 m
  }
}

TEST(DemVirtualLab, BiaxialRefusesAConfinementItsServoCannotHold) {
  // At 1 kPa (k_n / sigma3 = 1e4) and I = 5e-4 the lateral walls lag the dilating specimen so
  // far that sigma_xx averages about 4 sigma3 (bench/extremes_report.md); the old deviator
  // sigma_yy - sigma_xx over the target sigma3 read as phi_peak = 54 deg for discs of mu = 0.5
  // (23 deg at 50 kPa). The integral servo holds the mean (1.16 sigma3) but lets sigma_xx fall to
  // 0.03 sigma3 at the peak (phi_peak 49 +- 16 deg over 2 seeds). Such a test must stop, naming
  // the option to change, with either servo.
  for (double gain : {0.0, 0.05}) {
    DemLabOptions o = small_lab();
    o.specimen_particles = 150;
    o.max_axial_strain = 0.05;
    o.servo_integral = gain;
    DemVirtualLab lab(o);
    try {
      lab.biaxial(micro(0.5), 1e3, 1);
      ADD_FAILURE() << "a biaxial at 1 kPa ran, servo_integral " << gain;
    } catch (const RunError& e) {
      EXPECT_NE(std::string(e.what()).find("inertial_number"), std::string::npos) << e.what();
    }
  }
}

// The heap reading of the calibration (flank fits over 0.2-0.8 of the apex height) is
// repeatable for a seed: a test of 2 heaps per seed returns exactly the mean of the readings of
// its two heaps (seeds 3 and 3 * 1000 + 1) poured again on their own. And a heap of smooth
// discs (no rolling resistance) stays where discs pile: about 15-22 deg (docs/models.md [M]),
// band widened by 3 deg for a small heap as below (200 discs read 16-19 deg where 300 read
// 17-19, bench/extremes_report.md); both flanks stand.
TEST(DemVirtualLab, HeapFlankReadingIsRepeatableForASeed) {
  auto o = small_lab();
  o.heap_fit = HeapFitMethod::kFlanks;
  o.heap_particles = 200;  // the smallest heap the lab allows: four heaps in a few seconds
  DemVirtualLab one(o);
  const auto a = fit_heap_angle(one.heap_surface(micro(0.5), 3), HeapFitMethod::kFlanks, 0.2, 0.8);
  const auto b = fit_heap_angle(one.heap_surface(micro(0.5), 3001), HeapFitMethod::kFlanks, 0.2, 0.8);
  o.heaps_per_test = 2;
  DemVirtualLab two(o);
  EXPECT_EQ(two.repose_angle_deg(micro(0.5), 3), (a.angle_deg + b.angle_deg) / 2.0);
  EXPECT_NE(a.angle_deg, b.angle_deg);
  for (const auto& h : {a, b}) {
    EXPECT_GT(h.angle_deg, 12.0);
    EXPECT_LT(h.angle_deg, 25.0);
    EXPECT_GT(h.left_deg, 5.0);
    EXPECT_GT(h.right_deg, 5.0);
  }
}

// A heap that never meets the energy criterion (threshold 1e-300 m g d: never) is read once its
// surface is at rest, and reads what the heap settled by energy reads. The rest test allows
// 0.05 d per bin over the window, atan(0.05 / 10) = 0.3 deg on a flank of ~10 bins, hence 0.5 deg.
// Discs with rolling resistance (the calibrations' case) have stopped by the energy criterion:
// the late reading differed by 0.002 deg when written. Smooth discs (mu_r = 0) creep on for tens
// of seconds (0.85 deg flatter at 40 s than at the energy criterion), so they are not used here.
TEST(DemVirtualLab, HeapAboveTheEnergyThresholdIsReadWhenItsSurfaceRests) {
  auto o = small_lab();
  o.heap_fit = HeapFitMethod::kFlanks;
  o.heap_particles = 200;
  const std::vector<double> rolling = {0.8, 0.5, 0.75, 1.4e7};
  const auto settled = fit_heap_angle(DemVirtualLab(o).heap_surface(rolling, 3), HeapFitMethod::kFlanks, 0.2, 0.8);
  o.heap_ke_fraction = 1e-300;
  const auto rested = fit_heap_angle(DemVirtualLab(o).heap_surface(rolling, 3), HeapFitMethod::kFlanks, 0.2, 0.8);
  EXPECT_NEAR(rested.angle_deg, settled.angle_deg, 0.5);
}

// The confining servo holds sigma3 (bench/calibration_table1_results.md, "Specimen size"). The proportional servo moves a
// lateral wall by 0.2 (sigma_xx - sigma3) L / (k_w N_c) per update, so a wall that must keep
// moving at v lags by sigma_xx - sigma3 = v dt_chunk k_w N_c / (0.2 L), v growing with the
// specimen's width: sigma_xx rose to 1.5 sigma3 at 400 discs and 2 sigma3 at 1600, and phi_i
// fell with the size. With the integral part the lag must vanish: the mean sigma_xx within 3 %
// of sigma3 (3 sd of one chunk-mean reading, sd 1 % at 400 discs) and every reading past 1 %
// axial strain within 10 % (the servo_tolerance of the consolidation is 1 %; the dilating
// specimen's jolts reach 4 %). The same specimen without it lags by more than 10 %, the
// failure the integral part removes (so the check above can fail).
TEST(DemVirtualLab, BiaxialServoWithIntegralPartHoldsTheConfiningStress) {
  auto o = small_lab();
  o.max_axial_strain = 0.04;
  const std::vector<double> rolling = {0.8, 0.3, 0.734, 1.22e7};
  o.servo_integral = 0.05;
  DemVirtualLab pi(o);
  const auto c = pi.biaxial(rolling, 100e3, 1);
  const auto st = pi.last_stats();
  EXPECT_NEAR(st.lateral_held, 1.0, 0.03);
  ASSERT_EQ(st.lateral_ratio.size() + 1, c.axial_strain.size());
  for (std::size_t i = 0; i < st.lateral_ratio.size(); ++i) {
    if (c.axial_strain[i + 1] <= 0.01) continue;
    EXPECT_NEAR(st.lateral_ratio[i], 1.0, 0.10) << "eps1 " << c.axial_strain[i + 1];
  }
  o.servo_integral = 0.0;
  DemVirtualLab p(o);
  p.biaxial(rolling, 100e3, 1);
  EXPECT_GT(p.last_stats().lateral_held, 1.10);
  EXPECT_NE(pi.identity(), p.identity()) << "cached readings of the proportional lab must not be reused";
}

// Longer (label validation): the poured heap of smooth discs.
TEST(DemVirtualLabValidation, HeapOfSmoothDiscsHasALowAngleOfRepose) {
  DemVirtualLab lab(small_lab());
  const double a = lab.repose_angle_deg(micro(0.5), 1);
  // Smooth discs without rolling resistance: about 15-22 deg (docs/models.md [M]); the band
  // is widened by 3 deg for a heap of 300 discs.
  EXPECT_GT(a, 12.0);
  EXPECT_LT(a, 25.0);
}

}  // namespace
}  // namespace silo::calibration
