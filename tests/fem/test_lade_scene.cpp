// fem.material.model = "lade" in a scene: the Table 1 scene's constants reach the options, and
// a missing, misplaced or out-of-range constant is refused naming its key; the same constants
// from a [lade] file (fem.material.lade_file), and what a file or a Lade scene may not hold.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "silo/core/error.hpp"
#include "silo/core/scene.hpp"
#include "silo/core/text_file.hpp"
#include "silo/fem/fem_scene.hpp"
#include "silo/fem/fem_schema.hpp"
#include "silo/fem/lade_file.hpp"

namespace silo::fem {
namespace {

Schema fem_schema() {
  Schema s;
  add_core_schema(s);
  add_fem_schema(s);
  return s;
}

std::string lade_scene_text() {
  std::ifstream in(std::string(SILO_SOURCE_DIR) + "/data/exercises/ex2_fill_fem_lade.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The text with the line starting with `key =` replaced by `line` (removed when empty).
std::string with_line(const std::string& text, const std::string& key, const std::string& line) {
  std::istringstream in(text);
  std::string out, l;
  while (std::getline(in, l)) {
    if (l.rfind(key + " =", 0) == 0) {
      if (!line.empty()) out += line + "\n";
    } else {
      out += l + "\n";
    }
  }
  return out;
}

void expect_refused(const std::string& text, const std::string& key) {
  try {
    fill_options(Scene::from_text(text, "lade.toml", fem_schema()));
    ADD_FAILURE() << "accepted; expected a refusal naming " << key;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(LadeScene, TableOneReachesTheOptions) {
  const FillOptions o = fill_options(Scene::from_text(lade_scene_text(), "lade.toml", fem_schema()));
  EXPECT_EQ(o.model, MaterialModel::kLade);
  EXPECT_DOUBLE_EQ(o.lade.collapse_modulus, 0.00028);
  EXPECT_DOUBLE_EQ(o.lade.collapse_exponent, 0.94);
  EXPECT_DOUBLE_EQ(o.lade.eta1, 28.0);
  EXPECT_DOUBLE_EQ(o.lade.yield_exponent, 0.093);
  EXPECT_DOUBLE_EQ(o.lade.potential_r, 1.0);
  EXPECT_DOUBLE_EQ(o.lade.potential_s, 0.43);
  EXPECT_DOUBLE_EQ(o.lade.potential_t, 0.0);
  EXPECT_DOUBLE_EQ(o.lade.hardening_alpha, 3.0);
  EXPECT_DOUBLE_EQ(o.lade.hardening_beta, -0.076);
  EXPECT_DOUBLE_EQ(o.lade.peak_work_coefficient, 0.24);
  EXPECT_DOUBLE_EQ(o.lade.peak_work_exponent, 1.25);
  EXPECT_DOUBLE_EQ(o.elastic.p_atm, 101.3e3);
}

TEST(LadeScene, BadConstantsAreRefusedByKey) {
  const std::string text = lade_scene_text();
  expect_refused(with_line(text, "eta1", ""), "fem.material.lade.eta1");  // missing
  expect_refused(with_line(text, "yield_exponent", "yield_exponent = 1.5"), "fem.material.lade.yield_exponent");
  expect_refused(with_line(text, "hardening_beta", "hardening_beta = -3.5"), "fem.material.lade.hardening_beta");
  expect_refused(with_line(text, "model", "model = \"mohr_coulomb\""), "fem.material.lade.");  // misplaced
  expect_refused(text + "\n[fem]\nanalysis = \"fill_discharge\"\n", "fem.analysis");
  expect_refused(with_line(text, "eta1", "eta1 = 28.0\neta2 = 3.0"), "eta2");  // unknown key: a typo is refused
  // Lade's elasticity is isotropic: the deposition coupling would be silently ignored.
  expect_refused(with_line(text, "elasticity", "elasticity = \"janbu\"\ndeposition_ratio = 0.5"),
                 "fem.material.deposition_ratio");
}

// A scene naming data/materials/table1_sand_lade.toml, as if it stood in data/exercises/ (the
// file is found relative to the scene).
FillOptions options_with_file(const std::string& text) {
  const std::string origin = std::string(SILO_SOURCE_DIR) + "/data/exercises/lade_file_probe.toml";
  return fill_options(Scene::from_text(text, origin, fem_schema()));
}

// The inline scene's [fem.material.lade] table replaced by the file, and `extra` lines added to
// its [fem.material] table.
std::string scene_with_file(const std::string& file, const std::string& extra = "") {
  std::string text = lade_scene_text();
  const std::size_t a = text.find("[fem.material.lade]");
  const std::size_t b = text.find("[fem.base]");
  text = text.substr(0, a) + text.substr(b);
  return with_line(text, "model", "model = \"lade\"\nlade_file = \"" + file + "\"\n" + extra);
}

void expect_refused_naming(const std::string& text, const std::string& what) {
  try {
    options_with_file(text);
    ADD_FAILURE() << "accepted; expected a refusal naming " << what;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

// Writes `text` to a file of that name in the test's temporary folder and returns its path.
std::string temp_file(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// The stored Table 1 file and the Table 1 scene's keys are the same solid, constant by constant.
TEST(LadeFile, TableOneFileEqualsTheSceneKeys) {
  const LadeParameters keys = fill_options(Scene::from_text(lade_scene_text(), "lade.toml", fem_schema())).lade;
  const LadeParameters file = options_with_file(scene_with_file("../materials/table1_sand_lade.toml")).lade;
  for (const LadeKey& k : lade_keys()) EXPECT_EQ(file.*(k.field), keys.*(k.field)) << k.key;
  EXPECT_EQ(file.name, "Table 1 sand (Lade 1977)");
}

TEST(LadeFile, BadFilesAndMixedSourcesAreRefusedByName) {
  expect_refused_naming(scene_with_file("no_such_lade.toml"), "no_such_lade.toml");
  // The file and a key at once: which one holds is not guessed.
  expect_refused_naming(scene_with_file("../materials/table1_sand_lade.toml") + "\n[fem.material.lade]\neta1 = 30.0\n",
                        "fem.material.lade.eta1");
  const std::string good = *read_text_file(std::string(SILO_SOURCE_DIR) + "/data/materials/table1_sand_lade.toml");
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  const std::string out_of_range = temp_file("lade_out_of_range.toml", replaced("eta1 = 28.0", "eta1 = -1.0"));
  expect_refused_naming(scene_with_file(out_of_range), "lade_out_of_range.toml:10: lade.eta1 = -1 is out of range");
  const std::string missing = temp_file("lade_missing.toml", replaced("potential_s = 0.430", ""));
  expect_refused_naming(scene_with_file(missing), "lacks potential_s");
  const std::string typo = temp_file("lade_typo.toml", replaced("eta1 = 28.0", "eta_1 = 28.0"));
  expect_refused_naming(scene_with_file(typo), "eta_1");
}

// Keys Lade's model would not read are refused, not ignored: a Mohr-Coulomb cohesion and
// dilatancy, and the file with another model.
TEST(LadeFile, KeysLadeDoesNotReadAreRefused) {
  expect_refused_naming(scene_with_file("../materials/table1_sand_lade.toml", "cohesion = 1000.0"),
                        "fem.material.cohesion");
  expect_refused_naming(scene_with_file("../materials/table1_sand_lade.toml", "psi = 0.0"), "fem.material.psi");
  expect_refused_naming(
      with_line(scene_with_file("../materials/table1_sand_lade.toml"), "model", "model = \"mohr_coulomb\""),
      "fem.material.lade_file");
}

}  // namespace
}  // namespace silo::fem
