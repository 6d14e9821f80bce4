// `silo design` (workflows/src/design*.hpp): its arithmetic against closed forms, a slender
// flat silo's FEM filling against Janssen and EN 1991-4, the example at a tiny size and its
// cache, and the refusal of bad design scenes.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "design_loads.hpp"
#include "design_plan.hpp"
#include "design_uncertainty.hpp"
#include "silo/core/macro_material_io.hpp"
#include "silo/core/result_store.hpp"
#include "silo/core/units.hpp"
#include "silo_process.hpp"

namespace fs = std::filesystem;

namespace silo::cli {
namespace {

using test::Outcome;
using test::run_silo;
using test::source_dir;

fs::path scratch(const std::string& name) { return test::scratch_folder("design_" + name); }

DesignCase hopper_case() {
  DesignCase c;
  c.width = 4.0;
  c.half_angle = 30.0;
  c.outlet_width = 1.0;
  c.hopper_height = 3.0;
  c.fill_height = 11.0;
  c.wall_height = 12.0;
  return c;
}

TEST(DesignArithmetic, ZoneMaximaSplitTheWallAtTheTransitionBand) {
  // Band 0.25 d_c = 1 m around h_t = 3 m: wall above 4 m, transition 2-4 m, hopper below 2 m.
  const DesignCase c = hopper_case();
  const PressureProfile p{{10.0, 5.0, 4.5, 3.9, 3.0, 2.1, 1.9, 0.5}, {1.0, 7.0, 9.0, 20.0, 30.0, 25.0, 18.0, 11.0}};
  const ZoneValues m = zone_maxima(p, c, 0.25);
  EXPECT_EQ(m[0], 9.0);
  EXPECT_EQ(m[1], 30.0);
  EXPECT_EQ(m[2], 18.0);
  DesignCase flat = c;
  flat.half_angle = 0.0;
  flat.hopper_height = 0.0;
  const ZoneValues f = zone_maxima(p, flat, 0.25);  // a flat bottom is all vertical wall
  EXPECT_EQ(f[0], 30.0);
  EXPECT_TRUE(std::isnan(f[1]) && std::isnan(f[2]));
  // Windows go by their centre: [3.5, 4.5] is centred at 4 m, the band's upper end.
  const WindowProfile w{{4.6, 3.5, 0.0}, {5.6, 4.5, 1.0}, {12.0, 40.0, 5.0}, {false, false, true}, {1.0, 1.0, 1.0}};
  const ZoneValues mw = zone_maxima(w, c, 0.25);
  EXPECT_EQ(mw[0], 12.0);
  EXPECT_EQ(mw[1], 40.0);
  EXPECT_EQ(mw[2], 5.0);
}

TEST(DesignArithmetic, CentralDifferencesAreExactForALinearLoad) {
  // A load q = 100 + 3 a + 4 b in two parameters varied by +-1 se (se_a = 0.5, se_b = 2): the
  // half-differences are the slopes times the se, 1.5 and 8; the se is their root sum of
  // squares and the shares their squares over its square.
  std::vector<MaterialVariant> v(5);
  v[1].parameter = v[2].parameter = "a";
  v[3].parameter = v[4].parameter = "b";
  const auto q = [](double a, double b) { return 100.0 + 3.0 * a + 4.0 * b; };
  const std::vector<double> values = {q(0, 0), q(-0.5, 0), q(0.5, 0), q(0, -2), q(0, 2)};
  const Spread s = spread_of(v, values);
  ASSERT_EQ(s.parts.size(), 2u);
  EXPECT_NEAR(s.parts[0].half_difference, 1.5, 1e-12);
  EXPECT_NEAR(s.parts[1].half_difference, 8.0, 1e-12);
  EXPECT_NEAR(s.se, std::hypot(1.5, 8.0), 1e-12);
  EXPECT_NEAR(s.parts[0].share + s.parts[1].share, 1.0, 1e-12);
  EXPECT_NEAR(s.parts[1].share, 64.0 / (64.0 + 2.25), 1e-12);
  EXPECT_EQ(varied_parameters(v), (std::vector<std::string>{"a", "b"}));
  // Pointwise on profiles: the same arithmetic at every point.
  std::vector<PressureProfile> profs(5);
  for (std::size_t i = 0; i < 5; ++i) profs[i] = {{1.0, 0.0}, {values[i], 2.0 * values[i]}};
  std::vector<const PressureProfile*> ptr;
  for (const auto& p : profs) ptr.push_back(&p);
  const auto se = profile_se(v, ptr);
  EXPECT_NEAR(se[0], std::hypot(1.5, 8.0), 1e-12);
  EXPECT_NEAR(se[1], 2.0 * std::hypot(1.5, 8.0), 1e-12);
}

TEST(DesignArithmetic, MeshRowsStayBelowTheOutletWidth) {
  // fem/ refuses an element row over the gate taller than B (silo_discharge.hpp); the design's
  // meshes keep rows of at most 0.9 B (quick) and 0.45 B (full) up to the top of the walls.
  DesignCase c = hopper_case();
  for (double b : {0.3, 0.5, 1.0, 2.0}) {
    c.outlet_width = b;
    for (const char* q : {"quick", "full"}) {
      const DesignMesh m = design_mesh(c, q);
      EXPECT_LE(c.wall_height / m.ny, (std::string(q) == "full" ? 0.45 : 0.9) * b + 1e-12) << q << ", B = " << b;
    }
  }
  EXPECT_GE(design_mesh(c, "quick").ny, 30);
  EXPECT_GE(design_mesh(c, "full").ny, 60);
}

TEST(DesignArithmetic, JenikeFlowPatternOfTheSweep) {
  // Exercise 3's figures (data/exercises/ex3_discharge_fem.toml): plane-flow limit 45.9 deg for
  // phi_i = 35, phi_w = 18 deg; a flat bottom is funnel flow.
  EXPECT_NEAR(jenike_limit_deg(35.0, 18.0), 45.911, 0.01);
  EXPECT_NEAR(jenike_limit_deg(35.0, 18.0, true), 37.911, 0.01);  // a cone: 8 deg less
  DesignCase c = hopper_case();
  EXPECT_EQ(predicted_flow_pattern(c, 35.0, 18.0), "mass");
  c.half_angle = 50.0;
  EXPECT_EQ(predicted_flow_pattern(c, 35.0, 18.0), "funnel");
  c.half_angle = 40.0;  // between the cone's limit and the wedge's
  EXPECT_EQ(predicted_flow_pattern(c, 35.0, 18.0), "mass");
  c.axisymmetric = true;
  EXPECT_EQ(predicted_flow_pattern(c, 35.0, 18.0), "funnel");
  c.half_angle = 0.0;
  EXPECT_EQ(predicted_flow_pattern(c, 35.0, 18.0), "funnel");
  // An asymmetric hopper: the 30 deg hopper of hopper_case (h_t = 3 m, d_c = 4 m, B = 1 m) with
  // its outlet 1 m off the axis has walls of atan(2.5/3) = 39.8 deg and atan(0.5/3) = 9.5 deg:
  // inside the plane limit of 46 deg, mass flow; at 1.4 m the shallow wall's atan(2.9/3) =
  // 44.0 deg still is, and a 35 deg wall friction's lower limit then is not.
  c = hopper_case();
  c.eccentricity = 0.25;
  EXPECT_EQ(predicted_flow_pattern(c, 35.0, 18.0), "mass");
  c.eccentricity = 0.35;
  EXPECT_EQ(predicted_flow_pattern(c, 35.0, 18.0), "mass");
  EXPECT_LT(jenike_limit_deg(35.0, 25.0), std::atan(2.9 / 3.0) / kDeg);
  EXPECT_EQ(predicted_flow_pattern(c, 35.0, 25.0), "funnel");
  c.eccentricity = 0.0;  // centred, the same hopper is in mass flow at that friction
  EXPECT_EQ(predicted_flow_pattern(c, 35.0, 25.0), "mass");
}

std::vector<double> read(const ResultReader& r, const std::string& path) { return r.read_vector(path); }

double interpolate(const std::vector<double>& z, const std::vector<double>& p, double at) {
  for (std::size_t i = 1; i < z.size(); ++i) {
    const double a = z[i - 1], b = z[i];
    if ((a - at) * (b - at) <= 0.0 && a != b) return p[i - 1] + (p[i] - p[i - 1]) * (at - a) / (b - a);
  }
  return NAN;
}

// A slender flat silo of d_c = 2 m, h_c/d_c = 8, B = 0.35 m in the configuration in which the
// FEM is verified against Janssen: an elastic fill on a smooth base, flat top, walls of friction
// mu, 8 element columns across the 1 m (half) width, rows of about 0.3-0.5 m, Janssen with the
// model's own K from 1.5 d_c above the base to 1.5 d_c below the surface (the middle 80 % of
// the H/W = 15 silos of SiloFill.SlippingWallFollowsJanssenWithItsOwnK, tests/fem/
// silo_fill_test.cpp, within 2 %, and of AxisymmetricSilo.SlippingWallFollowsAxisymmetric
// JanssenWithItsOwnK, tests/fem/axisymmetric_silo_test.cpp, within 1 %), here built by a design
// scene with the calibrated material; the quick mesh's rows are at most 0.9 B = 0.32 m. EN
// 1991-4's filling load with its mean values (a_K = a_mu = a_phi = 1) is Janssen with the
// material's K, so it differs from the FEM by `tolerance` plus what the two K change in
// Janssen's closed form. R_h = A/U: d_c/2 between two walls, d_c/4 in a circle.
void expect_janssen_and_en_filling(const std::string& shape, double tolerance) {
  const fs::path dir = scratch("janssen_" + shape);
  const std::string data = (source_dir() / "data" / "design").string();
  std::ofstream(dir / "janssen.toml")
      << "[scene]\nkind = \"design\"\nname = \"janssen_check\"\n[design]\n"
      << "shape = \"" << shape << "\"\n"
      << "material_file = \"" << data << "/table1_sand.material.toml\"\n"
      << "fem_scene = \"" << data << "/table1_sand_fem.toml\"\n"
      << "fem_set = [\"fem.material.model=elastic\", \"fem.material.elasticity=linear\", "
         "\"fem.base.condition=smooth\", \"fem.mesh.top=flat\"]\n"
      << "analytic_set = [\"analytic.en.a_k=1\", \"analytic.en.a_mu=1\", "
         "\"analytic.en.a_phi=1\"]\n"
      << "widths = [2.0]\nslenderness = [8.0]\nhopper_half_angles = [0.0]\n"
      << "outlet_widths = [0.35]\ndischarge = false\nreport = false\n"
      << "[design.uncertainty]\nenabled = false\n";
  const Outcome o = run_silo("design " + (dir / "janssen.toml").string() + " -o " + (dir / "out").string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const ResultReader r(dir / "out" / "design.h5");
  const MacroMaterial m = read_macro_material_toml(source_dir() / "data/design/table1_sand.material.toml");
  const double mu = std::tan(m.phi_wall_deg * 3.14159265358979323846 / 180.0), w = 2.0, h = 16.0;
  const double rh = shape == "axisymmetric" ? 0.25 * w : 0.5 * w;
  const double gamma = read(r, "/cases/unit_weight_n_per_m3")[0], k = read(r, "/cases/fem_k_global")[0];
  ASSERT_NEAR(read(r, "/cases/fill_height_m")[0], h, 1e-12);
  const auto janssen = [&](double kk, double z) { return gamma * rh / mu * (1 - std::exp(-mu * kk * (h - z) / rh)); };
  const auto z = read(r, "/cases/case_000/filled/fem/z"), p = read(r, "/cases/case_000/filled/fem/normal");
  const auto ze = read(r, "/cases/case_000/filled/en/z"), pe = read(r, "/cases/case_000/filled/en/normal");
  int checked = 0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (z[i] < 1.5 * w || z[i] > h - 1.5 * w) continue;
    const double pj = janssen(k, z[i]);
    EXPECT_NEAR(p[i], pj, tolerance * pj) << shape << ", z = " << z[i] << ", FEM k = " << k;
    const double tol = tolerance * pj + std::abs(pj - janssen(m.k_janssen, z[i]));
    EXPECT_NEAR(p[i], interpolate(ze, pe, z[i]), tol)
        << shape << ", z = " << z[i] << ", FEM k = " << k << ", EN K = " << m.k_janssen;
    ++checked;
  }
  EXPECT_GT(checked, 15);
}

TEST(Design, SlenderFlatSiloMatchesJanssenAndEnFilling) { expect_janssen_and_en_filling("plane", 0.02); }

TEST(Design, SlenderFlatCircularSiloMatchesAxisymmetricJanssenAndEnFilling) {
  expect_janssen_and_en_filling("axisymmetric", 0.01);
}

TEST(Design, ACircularDesignThatDischargesIsRefused) {
  const Outcome o = run_silo("check " + (source_dir() / "data/design/table1_sand.toml").string() +
                             " --set design.shape=axisymmetric");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("design.discharge"), std::string::npos) << o.output;
}

std::map<fs::path, fs::file_time_type> log_times(const fs::path& dir) {
  std::map<fs::path, fs::file_time_type> t;
  for (const auto& e : fs::directory_iterator(dir)) t[e.path()] = fs::last_write_time(e.path());
  return t;
}

std::string tiny_example(const fs::path& out, const std::string& slenderness) {
  return "design " + (source_dir() / "data/design/table1_sand.toml").string() + " -o " + out.string() +
         " --threads 2 --set design.slenderness=" + slenderness +
         " --set design.hopper_half_angles=[0,30] --set design.outlet_widths=[1.0] --set "
         "design.outlet_eccentricities=[0]"
         " --set design.uncertainty.se_phi_w=0 --set design.uncertainty.se_k=0"
         " --set design.uncertainty.se_janbu_number=0";
}

TEST(Design, ExampleAtATinySizeWritesItsTableAndReadsRepeatedRunsFromTheCache) {
  // data/design/table1_sand.toml with 2 slenderness ratios x 2 bottoms x 1 outlet and phi_i at
  // +-1 se: 4 cases x 3 materials, an FEM (filling and discharge) and an analytic run each.
  const fs::path out = scratch("example") / "out";
  const Outcome first = run_silo(tiny_example(out, "[1.0,2.5]"));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_NE(first.output.find("24 runs: 24 computed, 0 from the cache, 0 failed"), std::string::npos) << first.output;
  const ResultReader r(out / "design.h5");
  const auto angle = read(r, "/cases/hopper_half_angle_deg");
  ASSERT_EQ(angle.size(), 4u);
  for (const char* s : {"filled", "discharge"}) {
    const auto wall = read(r, std::string("/cases/ratio_fem_en_") + s + "_wall");
    const auto hop = read(r, std::string("/cases/ratio_fem_en_") + s + "_hopper");
    const auto se = read(r, std::string("/cases/fem_") + s + "_wall_se_pa");
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_TRUE(std::isfinite(wall[i]) && wall[i] > 0.0) << s << " case " << i;
      EXPECT_EQ(std::isfinite(hop[i]), angle[i] > 0.0) << s << " case " << i;  // a zone only a hopper has
      EXPECT_TRUE(std::isfinite(se[i]) && se[i] > 0.0) << s << " case " << i;  // phi_i +-1 se moves the load
    }
  }
  EXPECT_EQ(r.read_text("/cases/flow_pattern_jenike"), "funnel\nmass\nfunnel\nmass\n");
  for (const char* f : {"design.csv", "uncertainty.csv", "design.html", "flow_map.png", "envelopes_dc5_B1.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;

  // The same design again: every run from the cache, no child started (no log rewritten).
  const auto before = log_times(out / "logs");
  const Outcome again = run_silo(tiny_example(out, "[1.0,2.5]"));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("24 runs: 0 computed, 24 from the cache"), std::string::npos) << again.output;
  auto after = log_times(out / "logs");
  for (const auto& [file, time] : before)
    if (file.extension() == ".log" && file.filename() != "report.log") {
      EXPECT_EQ(after[file], time) << file;
    }

  // A case repeated within a design shares its runs with its twin, which the cache holds.
  const Outcome twins = run_silo(tiny_example(out, "[2.5,2.5]"));
  ASSERT_EQ(twins.exit_code, 0) << twins.output;
  EXPECT_NE(twins.output.find("4 cases x 3 material(s), 12 distinct runs"), std::string::npos) << twins.output;
  EXPECT_NE(twins.output.find("12 runs: 0 computed, 12 from the cache"), std::string::npos) << twins.output;
}

TEST(Design, TinyExampleWithAnEccentricOutletReportsTheWorseWallAndWhatEnDoesNotCover) {
  // data/design/table1_sand_tiny.toml: h_c/d_c = 2.5, flat or 30 deg hopper, the outlet centred
  // or at e_o = 0.3 d_c = 1.5 m. EN 1991-4 5.2.4.1: e_o > 0.25 d_c = 1.25 m in a slender silo
  // (h_c/d_c >= 2) is a large eccentricity, flagged; the asymmetric hopper has no EN hopper load.
  const fs::path out = scratch("eccentric") / "out";
  const Outcome o = run_silo("design " + (source_dir() / "data/design/table1_sand_tiny.toml").string() + " -o " +
                             out.string() + " --threads 2");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("8 runs: 8 computed, 0 from the cache, 0 failed"), std::string::npos) << o.output;
  const ResultReader r(out / "design.h5");
  const std::vector<double> ecc = read(r, "/cases/outlet_eccentricity_eo_over_dc"),
                            offset = read(r, "/cases/outlet_offset_m"), large = read(r, "/cases/en_large_eccentricity");
  ASSERT_EQ(ecc.size(), 4u);
  const std::vector<std::string> notes = [&] {
    std::vector<std::string> v;
    std::istringstream in(r.read_text("/cases/note"));
    for (std::string line; std::getline(in, line);) v.push_back(line);
    return v;
  }();
  ASSERT_EQ(notes.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const bool eccentric = i % 2 == 1;  // outlet positions innermost
    EXPECT_DOUBLE_EQ(ecc[i], eccentric ? 0.3 : 0.0);
    EXPECT_NEAR(offset[i], eccentric ? 1.5 : 0.0, 1e-12);
    EXPECT_EQ(large[i], eccentric ? 1.0 : 0.0) << "case " << i;
    EXPECT_EQ(notes[i].find("5.2.4") != std::string::npos, eccentric) << notes[i];
  }
  EXPECT_NE(notes[3].find("asymmetric hopper"), std::string::npos) << notes[3];
  // EN's discharge patch factor grows with the eccentricity, E = 2 e / d_c with e = max(e_f, e_o)
  // (EN 1991-4 5.2.2.2): each eccentric case's above its centred twin's.
  const std::vector<double> c_pe = read(r, "/cases/en_patch_c_pe");
  ASSERT_EQ(c_pe.size(), 4u);
  for (std::size_t i = 0; i < 4; i += 2) EXPECT_GT(c_pe[i + 1], c_pe[i]) << "cases " << i << ", " << i + 1;
  for (const char* s : {"filled", "discharge"}) {
    const auto wall = read(r, std::string("/cases/ratio_fem_en_") + s + "_wall");
    const auto hop = read(r, std::string("/cases/ratio_fem_en_") + s + "_hopper");
    for (std::size_t i = 0; i < 4; ++i) EXPECT_TRUE(std::isfinite(wall[i]) && wall[i] > 0.0) << s << " case " << i;
    EXPECT_TRUE(std::isfinite(hop[2])) << s;   // the centred hopper: EN's hopper load
    EXPECT_FALSE(std::isfinite(hop[3])) << s;  // the asymmetric one: none, not a symmetric stand-in
    // Nor in the transition band, where EN would be its vertical wall's alone.
    const auto band = read(r, std::string("/cases/ratio_fem_en_") + s + "_transition");
    EXPECT_TRUE(std::isfinite(band[2])) << s;
    EXPECT_FALSE(std::isfinite(band[3])) << s;
    // The eccentric case's vertical-wall maximum is the worse of its two walls' window means.
    for (std::size_t i : {1u, 3u}) {
      const std::string g = fmt::format("/cases/case_{:03d}/{}/", i, s);
      double worst = 0.0;
      for (const char* wall_group : {"fem_windows", "fem_left_windows"}) {
        ASSERT_TRUE(r.exists(g + wall_group + "/normal")) << g << wall_group;
        const auto p = read(r, g + wall_group + "/normal"), z0 = read(r, g + wall_group + "/z0_over_h"),
                   z1 = read(r, g + wall_group + "/z1_over_h");
        const double h = read(r, "/cases/fill_height_m")[i], t = read(r, "/cases/hopper_height_m")[i];
        // The wall zone: a window whose centre is above the transition band (half-height
        // design.transition_band d_c = 0.25 x 5 m), the whole wall of a flat bottom.
        for (std::size_t k = 0; k < p.size(); ++k)
          if (t == 0.0 || 0.5 * (z0[k] + z1[k]) * h > t + 0.25 * 5.0) worst = std::max(worst, p[k]);
      }
      EXPECT_NEAR(read(r, std::string("/cases/fem_") + s + "_wall_max_pa")[i], worst, 1e-9 * worst) << g;
    }
  }
  for (const char* f : {"design.csv", "design.html", "envelopes_dc5_B1.png", "envelopes_dc5_B1_e0.3.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
}

TEST(OutletOffset, EachKindRefusesWhatItDoesNotModelNamingTheKey) {
  // geometry.outlet_offset through `silo check` (exit 2): the DEM silo centres its outlet, the
  // FEM's half model is symmetric about the axis, a circular silo is axisymmetric; the analytic
  // stage and the FEM's full model take it.
  const fs::path ex = source_dir() / "data/exercises";
  const auto check = [&](const std::string& scene, const std::string& sets) {
    return run_silo("check " + (ex / scene).string() + " " + sets);
  };
  const Outcome dem = check("ex2_fill_dem.toml", "--set geometry.outlet_offset=1.0");
  EXPECT_EQ(dem.exit_code, 2) << dem.output;
  EXPECT_NE(dem.output.find("geometry.outlet_offset"), std::string::npos) << dem.output;
  const Outcome half = check("ex2_fill_fem.toml", "--set geometry.outlet_offset=1.0 --set fem.mesh.symmetry=half");
  EXPECT_EQ(half.exit_code, 2) << half.output;
  EXPECT_NE(half.output.find("fem.mesh.symmetry"), std::string::npos) << half.output;
  const Outcome round =
      check("ex2_analytic.toml", "--set geometry.outlet_offset=1.0 --set geometry.shape=axisymmetric");
  EXPECT_EQ(round.exit_code, 2) << round.output;
  EXPECT_NE(round.output.find("geometry.outlet_offset"), std::string::npos) << round.output;
  EXPECT_EQ(check("ex2_fill_fem.toml", "--set geometry.outlet_offset=1.0").exit_code, 0);
  EXPECT_EQ(check("ex2_analytic.toml", "--set geometry.outlet_offset=1.0").exit_code, 0);
}

TEST(Design, BadDesignScenesAreRefusedWithExitTwoAndLeaveNoFolder) {
  std::size_t count = 0;
  for (const auto& e : fs::directory_iterator(source_dir() / "data" / "bad")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("design_", 0) != 0) continue;
    ++count;
    std::ifstream in(e.path());
    std::string first;
    std::getline(in, first);
    const std::string key = first.substr(std::string("# expect: ").size());
    const fs::path out = scratch("bad") / "out";
    fs::remove_all(out);
    const Outcome o = run_silo("design " + e.path().string() + " -o " + out.string());
    EXPECT_EQ(o.exit_code, 2) << name << "\n" << o.output;
    EXPECT_NE(o.output.find(key), std::string::npos) << name << " does not name " << key << ":\n" << o.output;
    EXPECT_NE(o.output.find(name), std::string::npos) << name << " is not named:\n" << o.output;
    EXPECT_FALSE(fs::exists(out)) << name << " left " << out;
  }
  EXPECT_GE(count,
            4u);  // an empty sweep, a hopper angle out of range, a missing material file, an outlet past the wall
}

TEST(Design, ShippedDesignScenesAreValid) {
  for (const char* f : {"table1_sand.toml", "table1_sand_tiny.toml", "table1_sand_fem.toml"}) {
    const Outcome o = run_silo("check " + (source_dir() / "data/design" / f).string());
    EXPECT_EQ(o.exit_code, 0) << f << "\n" << o.output;
  }
}

}  // namespace
}  // namespace silo::cli
