// The analytic scene's options: what each key turns into (gamma = rho g, mu = tan phi_w, the EN
// K of phi_i, the fill height defaulting to the walls), a material file replacing the solid, and
// the cross-key checks naming the key they refuse.
#include "silo/core/analytic_options.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "silo/core/error.hpp"
#include "silo/core/units.hpp"

namespace silo {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

const Schema& core_schema() {
  static const Schema s = [] {
    Schema schema;
    add_core_schema(schema);
    return schema;
  }();
  return s;
}

AnalyticOptions options_of(const std::string& text, const std::vector<std::string>& overrides = {},
                           const std::string& origin = "test.toml") {
  return analytic_options(Scene::from_text(text, origin, core_schema(), overrides));
}

std::string error_of(const std::string& text, const std::vector<std::string>& overrides) {
  try {
    options_of(text, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Exercise 3's geometry (data/exercises/ex3_analytic.toml) with the Table 1 sand.
const char* kHopper = R"([scene]
kind = "analytic"
[geometry]
width = 5.0
height = 25.0
bottom = "hopper"
hopper_height = 8.0
outlet_width = 1.0
[solid]
density = 1417.0
phi_i = 35.0
phi_w = 18.0
)";

TEST(AnalyticOptions, KeysTurnIntoTheClosedFormsInputs) {
  const AnalyticOptions o = options_of(kHopper);
  EXPECT_FALSE(o.axisymmetric);
  EXPECT_TRUE(o.hopper);
  EXPECT_DOUBLE_EQ(o.unit_weight, 1417.0 * kGravity);
  EXPECT_NEAR(o.mu, std::tan(18.0 * kDeg), 1e-15);
  EXPECT_TRUE(o.k_from_phi);
  EXPECT_NEAR(o.k, 1.1 * (1.0 - std::sin(35.0 * kDeg)), 1e-15);
  EXPECT_DOUBLE_EQ(o.fill_height, 25.0);  // no solid.fill_height: the top of the walls
  EXPECT_DOUBLE_EQ(o.transition_height(), 8.0);
  EXPECT_DOUBLE_EQ(o.hydraulic_radius(), 2.5);  // A/U = W/2 for a plane silo
  EXPECT_TRUE(o.wants("janssen") && o.wants("en1991_4") && o.wants("slice"));

  const AnalyticOptions c =
      options_of(kHopper, {"geometry.shape=axisymmetric", "solid.k=0.5", "analytic.theories=[\"slice\"]"});
  EXPECT_DOUBLE_EQ(c.hydraulic_radius(), 1.25);  // A/U = D/4 for a circular silo
  EXPECT_FALSE(c.k_from_phi);
  EXPECT_DOUBLE_EQ(c.k, 0.5);
  EXPECT_FALSE(c.wants("janssen"));
}

TEST(AnalyticOptions, TheoryInputsFollowTheGeometry) {
  const AnalyticOptions o = options_of(kHopper, {"solid.fill_height=19"});
  const std::vector<WallVertex> wall = wall_polyline(o);
  ASSERT_EQ(wall.size(), 3u);  // outlet edge, transition, top of the walls
  EXPECT_DOUBLE_EQ(wall[0].half_width, 0.5);
  EXPECT_DOUBLE_EQ(wall[1].z, 8.0);
  EXPECT_DOUBLE_EQ(wall[2].z, 25.0);
  const EnGeometry geo = en_geometry(o);
  EXPECT_DOUBLE_EQ(geo.h_c, 19.0 - 8.0);  // from the transition to the equivalent surface
  EXPECT_DOUBLE_EQ(geo.d_c, 5.0);
  EXPECT_DOUBLE_EQ(en_solid(o).k_m, 0.0);  // K not given: EN's own rule
  // The wedge narrows by 2 m over 8 m on each side: tan(beta) = 1/4, apex 2.5 / (1/4) = 10 m
  // below the transition, 2 m below the outlet.
  const HopperParams h = en_hopper_params(o, EnCharacteristic{0.4, 0.3, 35.0}, 1e4);
  EXPECT_NEAR(std::tan(h.half_angle), 0.25, 1e-15);
  EXPECT_NEAR(h.height, 10.0, 1e-12);
  EXPECT_DOUBLE_EQ(h.k, 0.4);
  EXPECT_DOUBLE_EQ(h.mu, 0.3);
  const SliceOptions so = slice_options(o, SliceMode::kFilling);
  EXPECT_DOUBLE_EQ(so.surface_height, 19.0);
  EXPECT_EQ(so.wall.size(), 3u);
  EXPECT_DOUBLE_EQ(janssen_params(o).hydraulic_radius, 2.5);
}

TEST(AnalyticOptions, SliceDischargeTakesEnFactorsOfTheSlenderness) {
  // h_c/d_c = 11/5: slender, C_h = 1.15 and C_w = 1.10 (EN 1991-4 5.2.2.1).
  SliceOptions so = slice_options(options_of(kHopper, {"solid.fill_height=19"}), SliceMode::kDischarge);
  EXPECT_DOUBLE_EQ(so.discharge_ch, 1.15);
  EXPECT_DOUBLE_EQ(so.discharge_cw, 1.10);
  // 7/5: intermediate, C_S = h_c/d_c - 1 = 0.4, C_h = 1 + 0.15 C_S, C_w = 1 + 0.1 C_S (5.3.2.1).
  so = slice_options(options_of(kHopper, {"solid.fill_height=15"}), SliceMode::kDischarge);
  EXPECT_NEAR(so.discharge_ch, 1.06, 1e-14);
  EXPECT_NEAR(so.discharge_cw, 1.04, 1e-14);
  // 9/10: squat, no magnification.
  so = slice_options(options_of(kHopper, {"geometry.bottom=flat", "geometry.width=10", "geometry.height=9"}),
                     SliceMode::kDischarge);
  EXPECT_DOUBLE_EQ(so.discharge_ch, 1.0);
  EXPECT_DOUBLE_EQ(so.discharge_cw, 1.0);
}

TEST(AnalyticOptions, MaterialFileReplacesTheSolid) {
  const auto dir = std::filesystem::temp_directory_path() / "silo_analytic_options_test";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "material.toml");
    f << "[material]\ndensity = 1600.0\nphi_i = 30.0\nphi_w = 20.0\nphi_r = 31.0\nk0 = 0.4\n";
  }
  // The file is found relative to the scene.
  const AnalyticOptions o =
      options_of(kHopper, {"analytic.material_file=material.toml"}, (dir / "scene.toml").string());
  EXPECT_DOUBLE_EQ(o.unit_weight, 1600.0 * kGravity);
  EXPECT_DOUBLE_EQ(o.phi_i_deg, 30.0);
  EXPECT_DOUBLE_EQ(o.phi_r_deg, 31.0);
  EXPECT_NEAR(o.mu, std::tan(20.0 * kDeg), 1e-15);
  EXPECT_FALSE(o.k_from_phi);
  EXPECT_DOUBLE_EQ(o.k, 1.1 * 0.4);
  std::filesystem::remove_all(dir);
}

TEST(AnalyticOptions, CrossKeyChecksNameTheKey) {
  EXPECT_NE(error_of(kHopper, {"geometry.outlet_width=6"}).find("'geometry.outlet_width'"), std::string::npos);
  EXPECT_NE(error_of(kHopper, {"geometry.outlet_width=0"}).find("a hopper needs an outlet"), std::string::npos);
  EXPECT_NE(error_of(kHopper, {"geometry.hopper_height=30"}).find("'geometry.hopper_height'"), std::string::npos);
  EXPECT_NE(error_of(kHopper, {"solid.fill_height=5"}).find("above the hopper transition"), std::string::npos);
  EXPECT_NE(error_of(kHopper, {"solid.unit_weight=14000"}).find("give exactly one of"), std::string::npos);
  EXPECT_NE(error_of(kHopper, {"solid.phi_i=4"}).find("'solid.phi_i'"), std::string::npos);  // K > 1
  EXPECT_NE(error_of(kHopper, {"solid.k=1.2"}).find("'solid.k'"), std::string::npos);
  EXPECT_NE(error_of(kHopper, {"solid.phi_w=0"}).find("EN 1991-4 needs wall friction"), std::string::npos);
  EXPECT_NE(error_of(kHopper, {"solid.phi_w=36"}).find("wall smoother than the solid"), std::string::npos);
  EXPECT_NE(error_of(kHopper, {"analytic.material_file=none.toml"}).find("no such material file"), std::string::npos);
  EXPECT_EQ(
      error_of(kHopper, {"solid.phi_w=0", "analytic.theories=[\"janssen\", \"slice\"]", "analytic.discharge=false"}),
      "");
}

TEST(AnalyticOptions, OutletOffsetFeedsEnAndIsCheckedByKey) {
  // A flat slender silo (h_c/d_c = 25/5 = 5) with its 1 m outlet 1.5 m off the axis.
  const std::vector<std::string> flat = {"geometry.bottom=\"flat\"", "geometry.outlet_offset=1.5"};
  const AnalyticOptions o = options_of(kHopper, flat);
  EXPECT_DOUBLE_EQ(o.outlet_offset, 1.5);
  EXPECT_DOUBLE_EQ(en_geometry(o).eccentricity_outlet, 1.5);
  // EN 1991-4 5.2.2.2 by hand: E = 2 e / d_c with e = max(e_f, e_o) = 1.5 m, so E = 0.6 and
  // C_pe = 0.42 C_op (1 + 2 E^2) (1 - exp(-1.5 (h_c/d_c - 1))) = 0.42 0.4 1.72 (1 - e^-6) = 0.288244;
  // the filling factor has e_f = 0: 0.21 0.4 (1 - e^-6) = 0.0837918.
  const EnPatchLoad p = en_patch_load(en_solid(o), en_geometry(o));
  EXPECT_NEAR(p.c_pe, 0.2882437, 1e-7);
  EXPECT_NEAR(p.c_pf, 0.0837918, 1e-7);
  // e_o = 1.5 m > 0.25 d_c = 1.25 m in a slender silo: EN's large-eccentricity discharge
  // (5.2.4.1); 1.0 m is below, and so is a squat silo however eccentric.
  EXPECT_TRUE(o.en_large_eccentricity());
  EXPECT_FALSE(options_of(kHopper, {"geometry.bottom=\"flat\"", "geometry.outlet_offset=1.0"}).en_large_eccentricity());
  EXPECT_FALSE(options_of(kHopper, {"geometry.bottom=\"flat\"", "geometry.outlet_offset=1.5", "solid.fill_height=4"})
                   .en_large_eccentricity());
  // Refused by key: negative, past the wall (naming both geometry keys), at the wall over a
  // hopper, a circular silo, the slice method over the asymmetric hopper.
  EXPECT_NE(error_of(kHopper, {"geometry.outlet_offset=-1"}).find("geometry.outlet_offset"), std::string::npos);
  const std::string past = error_of(kHopper, {"geometry.bottom=\"flat\"", "geometry.outlet_offset=2.5"});
  for (const char* key : {"'geometry.outlet_offset'", "geometry.width", "geometry.outlet_width"})
    EXPECT_NE(past.find(key), std::string::npos) << past;
  EXPECT_NE(error_of(kHopper, {"geometry.outlet_offset=2", "analytic.theories=[\"en1991_4\"]"})
                .find("'geometry.outlet_offset'"),
            std::string::npos);
  EXPECT_NE(error_of(kHopper, {"geometry.shape=\"axisymmetric\"", "geometry.outlet_offset=1"})
                .find("'geometry.outlet_offset'"),
            std::string::npos);
  EXPECT_NE(error_of(kHopper, {"geometry.outlet_offset=1"}).find("'analytic.theories'"), std::string::npos);
  const AnalyticOptions asym = options_of(kHopper, {"geometry.outlet_offset=1", "analytic.theories=[\"en1991_4\"]"});
  EXPECT_TRUE(asym.asymmetric_hopper());
}

}  // namespace
}  // namespace silo
