// Scene files of kind "fem": every shipped scene parses into options; bad input names the key.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "silo/core/scene.hpp"
#include "silo/fem/fem_scene.hpp"
#include "silo/fem/fem_schema.hpp"

namespace silo::fem {
namespace {

Schema fem_schema() {
  Schema s;
  add_core_schema(s);
  add_fem_schema(s);
  return s;
}

TEST(FemScene, EveryShippedSceneParsesAndMeshes) {
  const Schema schema = fem_schema();
  int count = 0;
  for (const auto& f : std::filesystem::directory_iterator(std::string(SILO_SOURCE_DIR) + "/data/exercises")) {
    const std::string name = f.path().filename().string();
    if (name.find("_fem") == std::string::npos || f.path().extension() != ".toml") continue;
    const Scene scene = Scene::from_file(f.path(), schema);
    const FillOptions o = fill_options(scene);
    const Mesh m = make_silo_mesh(o.mesh);
    EXPECT_GT(m.elements.size(), 0u) << name;
    // Executable documentation: the scene runs at a reduced size. Below about
    // 6 x 18 the element-row staircase of a layer is too tall for the scenes' 1 kPa cohesion
    // to hold (see the scenes' comment) and layered filling does not converge.
    FillOptions small = o;
    small.mesh.nx = 6;
    small.mesh.ny = 18;
    small.gravity_steps = std::min(small.gravity_steps, 3);
    small.layers = std::min(small.layers, 4);
    if (discharge_requested(scene)) {
      // Discharge scenes at the size of tests/fem/silo_discharge_test (a quarter of the
      // columns across the outlet), the first 2 cm of the gate's travel: at this size with the
      // scene's grading 3 the hopper's Newton stalls at 3.6 cm (residual 2e-5 of the force
      // scale; a reported outcome, see bench/fem_discharge_results.md).
      small.mesh.nx = 10;
      small.mesh.ny = 30;
      DischargeOptions d = discharge_options(scene);
      if (dynamic_discharge_requested(scene)) {
        // A dynamic scene for its first 50 ms: the gate opened and the solid set in motion.
        DynamicDischargeOptions dd = dynamic_discharge_options(scene);
        dd.end_time = 0.05;
        dd.t_open = std::min(dd.t_open, dd.end_time);
        const DynamicDischargeResult r = run_dynamic_discharge(small, d, dd);
        EXPECT_TRUE(r.discharge.converged) << name << ": " << r.discharge.message;
        EXPECT_NEAR(r.time_reached, 0.05, 1e-12) << name;
        ++count;
        continue;
      }
      d.outlet_displacement = 0.02;
      const DischargeResult r = run_discharge(small, d);
      EXPECT_TRUE(r.converged) << name << ": " << r.message;
      EXPECT_LT(r.discharged.equilibrium_error, 1e-6) << name;
      ++count;
      continue;
    }
    const FillResult r = run_fill(small);
    EXPECT_TRUE(r.converged) << name << ": " << r.message;
    EXPECT_LT(r.equilibrium_error, 1e-6) << name;
    EXPECT_NEAR(o.unit_weight, 1417.0 * 9.81, 1e-9) << name;
    ++count;
  }
  EXPECT_GE(count, 4);
}

const char* kBase = R"(
[scene]
kind = "fem"
[geometry]
width = 5.0
height = 25.0
[solid]
density = 1417.0
fill_height = 18.6
)";

TEST(FemScene, DefaultsAreTableOneSand) {
  const Scene scene = Scene::from_text(kBase, "test", fem_schema());
  const FillOptions o = fill_options(scene);
  EXPECT_TRUE(o.elastic.janbu);
  EXPECT_DOUBLE_EQ(o.elastic.janbu_number, 960.0);
  EXPECT_DOUBLE_EQ(o.elastic.janbu_exponent, 0.57);
  EXPECT_NEAR(o.phi, 35.0 * 3.14159265358979 / 180.0, 1e-9);
  EXPECT_DOUBLE_EQ(o.psi, o.phi);  // associated
  EXPECT_TRUE(o.mesh.half);
}

TEST(FemScene, BadInputNamesTheKey) {
  const Schema schema = fem_schema();
  auto fails_with = [&](const std::string& extra, const std::string& key) {
    try {
      fill_options(Scene::from_text(std::string(kBase) + extra, "test", schema));
      ADD_FAILURE() << "accepted: " << extra;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  // Poisson's ratio out of range is refused by the parser itself.
  fails_with("[fem.material]\npoisson = 0.5\n", "fem.material.poisson");
  fails_with("[fem.material]\npsi = 40.0\n", "fem.material.psi");
  fails_with("[fem.mesh]\nsymmetry = \"full\"\nnx = 7\n", "fem.mesh.nx");
  fails_with("[fem.loading]\nmethod = \"pouring\"\n", "fem.loading.method");
  // The agitated zone is a layered fill's: with gravity loading it would be ignored.
  fails_with("[fem.loading]\nmethod = \"gravity\"\nagitated_depth = 2.0\n", "fem.loading.agitated_depth");
  fails_with("[fem.loading]\nmethod = \"gravity\"\nagitated_depth_from = \"fill_test\"\n",
             "fem.loading.agitated_depth_from");
  fails_with("[fem.loading]\nmethod = \"layers\"\nagitated_depth = 2.0\nagitated_depth_from = \"fill_test\"\n",
             "fem.loading.agitated_depth");
  fails_with("[fem.material]\ndeposition_ratio = 1.0\n", "fem.material.deposition_ratio");
}

TEST(FemScene, DischargeKeysAreChecked) {
  const Schema schema = fem_schema();
  auto fails_with = [&](const std::string& extra, const std::string& key) {
    try {
      std::string text = kBase;
      text.replace(text.find("height = 25.0"), 13, "height = 25.0\noutlet_width = 1.0");
      const Scene scene = Scene::from_text(text + extra, "test", schema);
      fill_options(scene);
      discharge_options(scene);
      ADD_FAILURE() << "accepted: " << extra;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  fails_with("[fem]\nanalysis = \"empty\"\n", "fem.analysis");
  fails_with("[fem.discharge]\nsteps = 0\n", "fem.discharge.steps");
  fails_with("[fem.discharge]\noutlet_displacement = -0.1\n", "fem.discharge.outlet_displacement");
  fails_with("[fem.discharge]\npsi = 40.0\n", "fem.discharge.psi");
  fails_with("[fem]\nanalysis = \"fill_discharge\"\n[fem.base]\ncondition = \"frictional\"\n", "fem.base.condition");
  // No outlet: refused by name.
  try {
    discharge_options(Scene::from_text(std::string(kBase) + "[fem]\nanalysis = \"fill_discharge\"\n", "test", schema));
    ADD_FAILURE() << "accepted a discharge without an outlet";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("geometry.outlet_width"), std::string::npos) << e.what();
  }
  std::string text = kBase;
  text.replace(text.find("height = 25.0"), 13, "height = 25.0\noutlet_width = 1.0");
  const Scene ok = Scene::from_text(text + "[fem]\nanalysis = \"fill_discharge\"\n", "test", schema);
  EXPECT_TRUE(discharge_requested(ok));
  EXPECT_DOUBLE_EQ(discharge_options(ok).psi, 0.0);
  EXPECT_FALSE(discharge_requested(Scene::from_text(kBase, "test", schema)));
}

TEST(FemScene, AxisymmetricFillIsAcceptedItsDischargeAndAFullModelAreRefused) {
  // A circular silo is its meridian half-plane (fem/include/silo/fem/section.hpp): the fill runs;
  // the discharge is not verified (bench/fem_axisym_results.md) and a full model has no
  // meaning: both refused by key.
  const Schema schema = fem_schema();
  std::string text = kBase;
  text.replace(text.find("[geometry]"), 10, "[geometry]\nshape = \"axisymmetric\"");
  const FillOptions o = fill_options(Scene::from_text(text, "test", schema));
  EXPECT_EQ(o.mesh.section, Section::kAxisymmetric);
  EXPECT_TRUE(o.mesh.half);
  EXPECT_EQ(fill_options(Scene::from_text(kBase, "test", schema)).mesh.section, Section::kPlaneStrain);
  auto fails_with = [&](const std::string& extra, const std::string& key) {
    try {
      fill_options(Scene::from_text(text + extra, "test", schema));
      ADD_FAILURE() << "accepted: " << extra;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  fails_with("[fem.mesh]\nsymmetry = \"full\"\n", "fem.mesh.symmetry");
  fails_with("[fem]\nanalysis = \"fill_discharge\"\n", "geometry.shape");
}

TEST(FemScene, OutletOffsetIsCheckedAgainstTheGeometryAndTheModel) {
  // geometry.outlet_offset (core/src/core_schema.cpp): within the base, (W - B)/2 = 2 m here
  // (strictly inside with a hopper, whose wall needs a run), on the full model of a plane silo.
  const Schema schema = fem_schema();
  auto with = [](const std::string& geometry, const std::string& rest = "") {
    std::string text = kBase;
    text.replace(text.find("[geometry]"), 10, "[geometry]\noutlet_width = 1.0\n" + geometry);
    return text + rest;
  };
  auto fails_with = [&](const std::string& text, const std::vector<std::string>& keys) {
    try {
      fill_options(Scene::from_text(text, "test", schema));
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      for (const auto& key : keys) EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  fails_with(with("outlet_offset = -0.5"), {"geometry.outlet_offset"});
  fails_with(with("outlet_offset = 2.5"), {"geometry.outlet_offset", "geometry.width", "geometry.outlet_width"});
  fails_with(with("outlet_offset = 2.0\nbottom = \"hopper\"\nhopper_height = 8.0"), {"geometry.outlet_offset"});
  fails_with(with("outlet_offset = 1.0", "[fem.mesh]\nsymmetry = \"half\"\n"),
             {"fem.mesh.symmetry", "geometry.outlet_offset"});
  fails_with(with("outlet_offset = 1.0\nshape = \"axisymmetric\""), {"geometry.outlet_offset", "geometry.shape"});
  // Accepted: "auto" takes the full model, and the outlet may touch the wall of a flat bottom.
  const FillOptions o = fill_options(Scene::from_text(with("outlet_offset = 2.0"), "test", schema));
  EXPECT_FALSE(o.mesh.half);
  EXPECT_DOUBLE_EQ(o.mesh.outlet_offset, 2.0);
  EXPECT_TRUE(fill_options(Scene::from_text(with("outlet_offset = 0.0"), "test", schema)).mesh.half);
}

TEST(FemScene, MacroMaterialIsReadUnchanged) {
  FillOptions o = fill_options(Scene::from_text(kBase, "test", fem_schema()));
  MacroMaterial m;
  m.density = 1600.0;
  m.phi_deg = 30.0;
  m.psi_deg = 5.0;
  m.cohesion = 50.0;
  m.phi_wall_deg = 20.0;
  m.phi_repose_deg = 32.0;
  m.janbu_n_number = 500.0;
  m.janbu_exponent = 0.4;
  m.poisson = 0.25;
  apply_macro_material(m, o);
  const double deg = 3.14159265358979323846 / 180.0;
  EXPECT_DOUBLE_EQ(o.unit_weight, 1600.0 * 9.81);
  EXPECT_DOUBLE_EQ(o.phi, 30.0 * deg);
  EXPECT_DOUBLE_EQ(o.psi, 5.0 * deg);
  EXPECT_DOUBLE_EQ(o.cohesion, 50.0);
  EXPECT_DOUBLE_EQ(o.wall_mu, std::tan(20.0 * deg));
  EXPECT_DOUBLE_EQ(o.mesh.repose, 32.0 * deg);
  EXPECT_DOUBLE_EQ(o.elastic.janbu_number, 500.0);
  EXPECT_DOUBLE_EQ(o.elastic.janbu_exponent, 0.4);
  EXPECT_DOUBLE_EQ(o.elastic.poisson, 0.25);
}

}  // namespace
}  // namespace silo::fem
