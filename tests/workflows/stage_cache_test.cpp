// The pieces of a pipeline stage's cache key (workflows/src/stage_cache.hpp): the model versions
// of the code a kind runs through, and the scene's values without where they were read from.
#include "stage_cache.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "pipeline.hpp"
#include "runners.hpp"
#include "silo/calibration/dem_virtual_lab.hpp"
#include "silo/calibration/model_version.hpp"
#include "silo/core/error.hpp"
#include "silo/core/model_version.hpp"
#include "silo/core/provenance.hpp"
#include "silo/dem/disc_material.hpp"
#include "silo/dem/model_version.hpp"
#include "silo/fem/model_version.hpp"

namespace silo::cli {
namespace {

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The discs a DEM stage runs key it by their values: the same discs under another comment (the
// calibration names its own key in it) keep the DEM's result; another value does not.
TEST(StageCache, DiscsKeyOnTheirValuesNotOnTheFilesComments) {
  const auto dir = std::filesystem::temp_directory_path() / "silo_stage_cache_discs";
  std::filesystem::create_directories(dir);
  dem::DiscMaterial m;
  m.name = "cobbles";
  dem::write_disc_material_toml(dir / "a.discs.toml", m, "written by calibration-0e90e17903f1d3b5");
  dem::write_disc_material_toml(dir / "b.discs.toml", m, "written by calibration-23af8c45b4fbe2cb");
  EXPECT_EQ(discs_key_text(dir / "a.discs.toml"), discs_key_text(dir / "b.discs.toml"));
  m.friction += 0.01;
  dem::write_disc_material_toml(dir / "c.discs.toml", m, "written by calibration-0e90e17903f1d3b5");
  EXPECT_NE(discs_key_text(dir / "a.discs.toml"), discs_key_text(dir / "c.discs.toml"));
  std::ofstream(dir / "bad.discs.toml") << "[discs]\nfriction = -1\n";
  EXPECT_THROW(discs_key_text(dir / "bad.discs.toml"), InputError);
  std::filesystem::remove_all(dir);
}

TEST(StageCache, AKindIsKeyedOnTheModelVersionsOfItsCodeNotOnTheCommit) {
  for (const char* kind : {"analytic", "fem", "dem", "calibration"}) {
    const std::string k = model_versions_key(kind);
    EXPECT_TRUE(has(k, kCoreModelVersion)) << k;
    EXPECT_TRUE(has(k, kRunnersModelVersion)) << k;
    EXPECT_FALSE(has(k, silo_git_commit())) << k;
    EXPECT_FALSE(has(k, silo_version())) << k;
  }
  EXPECT_TRUE(has(model_versions_key("dem"), dem::kModelVersion));
  EXPECT_TRUE(has(model_versions_key("fem"), fem::kModelVersion));
  // A change of the DEM engine reruns the DEM stages and the calibration (its lab runs the DEM),
  // not the FEM or analytic stages.
  EXPECT_FALSE(has(model_versions_key("fem"), dem::kModelVersion));
  EXPECT_FALSE(has(model_versions_key("analytic"), dem::kModelVersion));
  const std::string cal = model_versions_key("calibration");
  EXPECT_TRUE(has(cal, calibration::kModelVersion) && has(cal, calibration::kDemLabVersion) &&
              has(cal, dem::kModelVersion))
      << cal;
  EXPECT_THROW(model_versions_key("pipeline"), InputError);
}

TEST(StageCache, TheSceneKeyHoldsValuesNotWhereTheyWereRead) {
  const std::string text = "[scene]\nkind = \"analytic\"\nname = \"x\"\n[solid]\nphi_w = 18.0\n";
  const auto a = Scene::from_text(text, "/one/folder/a.toml", full_schema());
  const auto b = Scene::from_text("# a comment moves every line\n\n" + text, "/another/b.toml", full_schema());
  EXPECT_NE(a.effective_toml(), b.effective_toml());  // it names the origin and each value's line
  EXPECT_EQ(scene_key_text(a), scene_key_text(b));
  // A default written out is the same value as the default left out.
  const auto c = Scene::from_text(text, "c.toml", full_schema(),
                                  {"analytic.points=" + std::to_string(a.integer("analytic.points"))});
  EXPECT_EQ(scene_key_text(a), scene_key_text(c));
  const auto d = Scene::from_text(text, "d.toml", full_schema(), {"solid.phi_w=18.5"});
  EXPECT_NE(scene_key_text(a), scene_key_text(d));
  EXPECT_TRUE(has(scene_key_text(d), "solid.phi_w = 18.5\n")) << scene_key_text(d);
}

// The key text of a shipped DEM scene is pinned: a new DEM key with a default, another way of
// writing a value or a refactoring of the scene parser changes every DEM stage's key, and so
// recomputes every cached ensemble (an hour of DEM for a full profile), even when no number
// moves. Such a change must be seen and meant: when it is, run this test with
// SILO_PRINT_GOLDEN=1 and store the printed hash, and say in the commit that DEM caches rerun.
TEST(StageCache, TheKeyTextOfAShippedDemSceneIsPinned) {
  const auto scene =
      Scene::from_file(std::string(SILO_SOURCE_DIR) + "/data/exercises/ex2_fill_dem.toml", full_schema());
  const std::string hash = content_hash(scene_key_text(scene) + model_versions_key("dem"));
  if (std::getenv("SILO_PRINT_GOLDEN")) std::printf("golden: %s\n", hash.c_str());
  EXPECT_EQ(hash, "350189728242c7b7") << scene_key_text(scene);
}

TEST(StageCache, ADischargeOptionKeysOnlyTheScenesThatDischarge) {
  const std::string fill = std::string(SILO_SOURCE_DIR) + "/data/exercises/ex2_fill_dem.toml";
  const std::string discharge = std::string(SILO_SOURCE_DIR) + "/data/exercises/ex2_discharge_dem.toml";
  const auto key = [](const std::string& file, std::vector<std::string> set) {
    return scene_key_text(Scene::from_file(file, full_schema(), set));
  };
  EXPECT_EQ(key(fill, {}), key(fill, {"dem.discharge.channel_fraction=0.3"}));
  EXPECT_NE(key(discharge, {}), key(discharge, {"dem.discharge.channel_fraction=0.3"}));
  EXPECT_NE(key(fill, {}), key(fill, {"dem.discharge.enabled=true"}));
}

}  // namespace
}  // namespace silo::cli
