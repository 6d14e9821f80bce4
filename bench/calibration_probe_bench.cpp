// Probe of single DEM virtual tests at one micro point over a few seeds (issue 5 bench): the
// per-seed result, its wall time and the scatter over seeds. Used to size the specimens of the
// inverse calibration (bench/calibration_table1_results.md) and to look at the Mohr-Coulomb
// envelope against sigma_3 (bench/calibration_envelope_results.md).
// Usage: calibration_probe_bench TEST key=value...
//   TEST: biaxial | wall | heap | oedometer | fill
//   keys: mu mu_w mu_r kn (micro point), seeds (count, from 1), n (particles of the test),
//         stress (Pa; biaxial: comma list), eps (biaxial end strain), travel (wall, diameters),
//         I (inertial number), seed0 (first seed, default 1); wall: box_v (0: the engine sees
//         the shear box at rest, the lab of dem-lab/5), box_mu (friction of the box's walls, default mu_w),
//         curve (print tau / sigma_n); heap: pour (s), ke (settling
//         fraction), surface_settle (d), surface_window (s), inlet (m/s), clearance (d),
//         roll_damping, profile (print the surface, diameters); biaxial: stop (peak_stop_strain,
//         default 0: the full test), servo_i (servo_integral), curve (print the curve and the servo's sigma_xx / sigma3);
//         fill: drop (m), v_in (m/s), flux (kg/s per m of slot), fill_n (discs), fill_width (diameters),
//         silo_h (m: the silo's fill height, loads the test by gravity steps), load_steps
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "silo/calibration/dem_virtual_lab.hpp"
#include "silo/calibration/heap_surface_fit.hpp"
#include "silo/calibration/k0_fit.hpp"
#include "silo/calibration/macro_fit.hpp"
#include "silo/calibration/wall_friction_fit.hpp"

using namespace silo::calibration;

namespace {
double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
constexpr double kDeg = 180.0 / std::numbers::pi;

void summary(const char* what, const std::vector<double>& v) {
  double m = 0.0, ss = 0.0;
  for (double x : v) m += x / static_cast<double>(v.size());
  for (double x : v) ss += (x - m) * (x - m);
  const double sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  std::printf("%s: mean %.3f sd %.3f over %zu seeds\n", what, m, sd, v.size());
}

// The key=value arguments of the command line.
struct Args {
  std::map<std::string, std::string> kv;
  bool has(const char* key) const { return kv.count(key) > 0; }
  double num(const char* key, double fallback) const {
    const auto it = kv.find(key);
    return it == kv.end() ? fallback : std::atof(it->second.c_str());
  }
  std::string text(const char* key, const char* fallback) const {
    const auto it = kv.find(key);
    return it == kv.end() ? std::string(fallback) : it->second;
  }
};

DemLabOptions lab_options(const Args& args) {
  DemLabOptions o;
  o.threads = 1;
  if (args.has("n")) {
    o.specimen_particles = o.shear_particles = static_cast<int>(args.num("n", 400));
    o.heap_particles = std::max(200, o.specimen_particles);  // the lab's least heap (a biaxial of 150 runs)
  }
  o.max_axial_strain = args.num("eps", o.max_axial_strain);
  o.shear_displacement = args.num("travel", o.shear_displacement);
  o.shear_box_velocity = args.num("box_v", 1.0) != 0.0;
  o.shear_box_friction = args.num("box_mu", -1.0);
  o.inertial_number = args.num("I", o.inertial_number);
  o.peak_stop_strain = args.num("stop", 0.0);
  o.servo_integral = args.num("servo_i", o.servo_integral);
  o.heap_pour_time = args.num("pour", o.heap_pour_time);
  o.heap_ke_fraction = args.num("ke", o.heap_ke_fraction);
  o.roll_damping = args.num("roll_damping", o.roll_damping);
  o.heap_surface_settle = args.num("surface_settle", o.heap_surface_settle);
  o.heap_surface_window = args.num("surface_window", o.heap_surface_window);
  o.heap_inlet_speed = args.num("inlet", o.heap_inlet_speed);
  o.heap_slot_clearance = args.num("clearance", o.heap_slot_clearance);
  o.fill_particles = static_cast<int>(args.num("fill_n", o.fill_particles));
  o.fill_width = args.num("fill_width", o.fill_width);
  o.fill_load_steps = static_cast<int>(args.num("load_steps", o.fill_load_steps));
  o.fill_in_flight = args.num("in_flight", 1.0) != 0.0;
  return o;
}

// Each probe prints its seed's readings and appends the test's main value; false: the run failed.
bool probe_biaxial(DemVirtualLab& lab, const std::vector<double>& micro, const Args& args, std::uint64_t seed,
                   std::vector<double>& main_value) {
  std::vector<double> stresses;
  std::stringstream ss(args.text("stress", "100000"));
  for (std::string item; std::getline(ss, item, ',');) stresses.push_back(std::atof(item.c_str()));
  double sum_sin = 0.0;
  for (double s3 : stresses) {
    const double t1 = now();
    const auto c = lab.biaxial(micro, s3, seed);
    double qmax = 0.0, e_at = 0.0;
    for (std::size_t i = 0; i < c.deviator.size(); ++i)
      if (c.deviator[i] > qmax) {
        qmax = c.deviator[i];
        e_at = c.axial_strain[i];
      }
    double qcs = 0.0;
    int n = 0;
    for (std::size_t i = c.deviator.size() * 4 / 5; i < c.deviator.size(); ++i) {
      qcs += c.deviator[i];
      ++n;
    }
    qcs /= std::max(n, 1);
    const double rp = (s3 + qmax) / s3, rc = (s3 + qcs) / s3;
    const double sp = (rp - 1) / (rp + 1), sc = (rc - 1) / (rc + 1);
    sum_sin += sp;
    std::printf(
        "seed %llu sigma3 %.0f kPa: peak ratio %.3f (phi %.2f deg at eps1 %.3f) critical ratio %.3f "
        "(phi %.2f deg) kappa %.0f steps %lld time %.2f s\n",
        static_cast<unsigned long long>(seed), s3 / 1e3, rp, std::asin(sp) * kDeg, e_at, rc, std::asin(sc) * kDeg,
        micro[3] / s3, static_cast<long long>(lab.last_stats().steps), now() - t1);
    // The specimen and the servo (issue 5, "Specimen size"): the consolidated solid fraction
    // and coordination, the confining sigma_xx / sigma3 held (mean, and at the peak).
    const auto st = lab.last_stats();
    std::size_t at = 0;
    for (std::size_t i = 0; i < c.deviator.size(); ++i)
      if (c.deviator[i] >= c.deviator[at]) at = i;
    const double lat_peak = at >= 1 && at - 1 < st.lateral_ratio.size() ? st.lateral_ratio[at - 1] : 0.0;
    std::printf(
        "  specimen: solid fraction %.4f coordination %.3f strain rate %.4g 1/s I %.3g; sigma_xx/sigma3 "
        "held %.3f, at the peak %.3f; last eps1 %.3f\n",
        st.solid_fraction, st.coordination, st.strain_rate, c.inertial_number, st.lateral_held, lat_peak,
        c.axial_strain.back());
    if (args.has("curve")) {
      std::printf("  curve (eps1 q/sigma3 eps_v sigma_xx/sigma3):");
      for (std::size_t i = 1; i < c.deviator.size(); ++i)
        std::printf(" %.4f %.3f %.4f %.3f;", c.axial_strain[i], c.deviator[i] / s3, c.volumetric_strain[i],
                    i - 1 < st.lateral_ratio.size() ? st.lateral_ratio[i - 1] : 0.0);
      std::printf("\n");
    }
  }
  main_value.push_back(std::asin(sum_sin / static_cast<double>(stresses.size())) * kDeg);
  return true;
}

bool probe_wall_shear(DemVirtualLab& lab, const std::vector<double>& micro, const Args& args, std::uint64_t seed,
                      double mean_diameter, std::vector<double>& main_value) {
  const double sn = args.num("stress", 50e3);
  const auto c = lab.wall_shear(micro, sn, seed);
  const auto f = fit_wall_friction({c});
  main_value.push_back(f.steady.phi_wall_deg.value);
  std::printf("seed %llu: phi_w steady %.2f peak %.2f deg, steps %lld\n", static_cast<unsigned long long>(seed),
              f.steady.phi_wall_deg.value, f.peak.phi_wall_deg.value, static_cast<long long>(lab.last_stats().steps));
  // The servo, the two rough plates and where the specimen slips (calibration_dem_results.md
  // "Wall shear scatter of the cobbles").
  const auto st = lab.last_stats();
  std::printf(
      "  sigma_n held: lid %.3f strip %.3f; tau/sigma_n: strip %.3f (chunk sd %.3f) lid %.3f; "
      "strip contacts %.1f sliding %.3f; "
      "slip profile (x displacement / travel, per diameter band from the strip):",
      st.lid_held, st.strip_held, st.strip_friction, st.strip_friction_sd, st.lid_friction, st.strip_contacts,
      st.strip_sliding);
  for (double s : st.slip_profile) std::printf(" %.2f", s);
  std::printf("\n");
  if (args.has("curve")) {
    std::printf("  curve (displacement/d tau/sigma_n):");
    for (std::size_t i = 0; i < c.shear_stress.size(); ++i)
      std::printf(" %.3f %.4f;", c.displacement[i] / mean_diameter, c.shear_stress[i] / sn);
    std::printf("\n");
  }
  return true;
}

bool probe_heap(DemVirtualLab& lab, const std::vector<double>& micro, const Args& args, std::uint64_t seed,
                double mean_diameter, std::vector<double>& main_value) {
  // One heap, every reading of its surface (bench/calibration_heap_results.md).
  silo::calibration::HeapSurface surf;
  try {
    surf = lab.heap_surface(micro, seed);
  } catch (const std::exception& ex) {
    std::printf("seed %llu: run failed: %s\n", static_cast<unsigned long long>(seed), ex.what());
    return false;
  }
  std::printf("seed %llu: phi_r", static_cast<unsigned long long>(seed));
  try {
    const auto comb = fit_heap_angle(surf, HeapFitMethod::kCombined, 0.2, 0.8);
    main_value.push_back(comb.angle_deg);
    std::printf(" combined(0.2,0.8) %.2f", comb.angle_deg);
  } catch (const std::exception&) {
    std::printf(" combined(0.2,0.8) failed");
  }
  const double bands[][2] = {{0.2, 0.8}, {0.25, 0.75}, {0.3, 0.7}, {0.1, 0.9}};
  for (const auto& bd : bands) {
    try {
      const auto f = fit_heap_angle(surf, HeapFitMethod::kFlanks, bd[0], bd[1]);
      std::printf(" flanks(%.2g,%.2g) %.2f [%.2f %.2f]", bd[0], bd[1], f.angle_deg, f.left_deg, f.right_deg);
    } catch (const std::exception& ex) {
      std::printf(" flanks(%.2g,%.2g) failed", bd[0], bd[1]);
    }
  }
  std::printf(" steps %lld\n", static_cast<long long>(lab.last_stats().steps));
  if (args.has("profile")) {
    std::printf("profile seed %llu:", static_cast<unsigned long long>(seed));
    for (double t : surf.top) std::printf(" %.2f", t / mean_diameter);
    std::printf("\n");
  }
  return true;
}

bool probe_oedometer(DemVirtualLab& lab, const std::vector<double>& micro, const Args& args, std::uint64_t seed,
                     std::vector<double>& main_value) {
  const auto curve = lab.oedometer(micro, args.num("stress", 200e3), seed);
  const auto f = fit_k0(curve);
  main_value.push_back(f.k0_loading.value);
  std::printf("seed %llu: K0 %.3f, steps %lld\n", static_cast<unsigned long long>(seed), f.k0_loading.value,
              static_cast<long long>(lab.last_stats().steps));
  // The constrained modulus M = d sigma_v / d eps_v between successive points of the loading
  // branch (the 1-D stiffness an FEM of the same solid must have).
  if (args.has("curve") && curve.axial_strain.size() == curve.sigma_v.size()) {
    std::printf("  sigma_v kPa, sigma_h/sigma_v, M MPa:");
    for (std::size_t i = 1; i < curve.sigma_v.size() && curve.sigma_v[i] > curve.sigma_v[i - 1]; ++i)
      std::printf(
          " %.1f %.3f %.2f;", curve.sigma_v[i] / 1e3, curve.sigma_h[i] / curve.sigma_v[i],
          (curve.sigma_v[i] - curve.sigma_v[i - 1]) / (curve.axial_strain[i] - curve.axial_strain[i - 1]) / 1e6);
    std::printf("\n");
  }
  return true;
}

bool probe_fill(DemVirtualLab& lab, const std::vector<double>& micro, const Args& args, std::uint64_t seed,
                std::vector<double>& main_value) {
  FillConditions fc{args.num("drop", 15.0), args.num("v_in", 5.0), args.num("flux", 2667.0), args.num("silo_h", 0.0)};
  const auto r = lab.fill(micro, fc, seed);
  main_value.push_back(r.lateral_ratio);
  std::printf("seed %llu: K_fill %.3f, mu_fill %.3f, H %.2f m, bulk density %.0f, steps %lld\n",
              static_cast<unsigned long long>(seed), r.lateral_ratio, r.wall_friction, r.surface_height, r.bulk_density,
              static_cast<long long>(lab.last_stats().steps));
  for (const auto& lv : r.loaded)
    std::printf("  gravity x %.2f: K %.3f, wall friction %.3f, sigma_v %.1f kPa, p_h %.1f kPa\n", lv.gravity_factor,
                lv.lateral_ratio, lv.wall_friction, lv.vertical_stress / 1e3, lv.wall_pressure / 1e3);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: calibration_probe_bench biaxial|wall|heap|oedometer|fill key=value...\n");
    return 2;
  }
  const std::string test = argv[1];
  if (test != "biaxial" && test != "wall" && test != "heap" && test != "oedometer" && test != "fill") {
    std::fprintf(stderr, "unknown test %s\n", test.c_str());
    return 2;
  }
  Args args;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq != std::string::npos) args.kv[a.substr(0, eq)] = a.substr(eq + 1);
  }
  const std::vector<double> micro = {args.num("mu", 0.5), args.num("mu_w", 0.3), args.num("mu_r", 0.0),
                                     args.num("kn", 1e7)};
  const int seeds = static_cast<int>(args.num("seeds", 3));
  const DemLabOptions o = lab_options(args);
  DemVirtualLab lab(o);
  std::printf("probe %s: mu %g mu_w %g mu_r %g kn %g\n", test.c_str(), micro[0], micro[1], micro[2], micro[3]);
  std::vector<double> main_value;
  double total = 0.0;
  for (int k = 0; k < seeds; ++k) {
    const std::uint64_t seed = static_cast<std::uint64_t>(args.num("seed0", 1)) + static_cast<std::uint64_t>(k);
    const std::clock_t c0 = std::clock();
    const double t0 = now();
    bool ran = true;
    if (test == "biaxial")
      ran = probe_biaxial(lab, micro, args, seed, main_value);
    else if (test == "wall")
      ran = probe_wall_shear(lab, micro, args, seed, o.sizes.mean_diameter, main_value);
    else if (test == "heap")
      ran = probe_heap(lab, micro, args, seed, o.sizes.mean_diameter, main_value);
    else if (test == "oedometer")
      ran = probe_oedometer(lab, micro, args, seed, main_value);
    else
      ran = probe_fill(lab, micro, args, seed, main_value);
    if (!ran) continue;
    const double dt = now() - t0;
    total += dt;
    std::printf("  seed %llu wall time %.2f s, CPU %.2f s\n", static_cast<unsigned long long>(seed), dt,
                static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
    std::fflush(stdout);
  }
  summary(test == "biaxial"     ? "phi (c = 0, peak, deg)"
          : test == "oedometer" ? "K0"
          : test == "fill"      ? "K_fill"
                                : "angle (deg)",
          main_value);
  std::printf("wall time per seed %.2f s\n", total / seeds);
  return 0;
}
