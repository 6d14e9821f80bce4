// `silo pipeline` with variants of the FEM filling and with parts (a pipeline of pipelines, as
// data/pipelines/benchmark.toml runs the benchmark's exercises): what runs, what is refused.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "silo_process.hpp"

namespace fs = std::filesystem;

namespace {

using silo::test::Outcome;
using silo::test::run_silo;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("silo_parts_" + std::to_string(getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string exercise(const std::string& name) { return (fs::path(SILO_SOURCE_DIR) / "data/exercises" / name).string(); }

std::string read(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A pipeline with one tiny FEM filling of `scene` and the given extra lines in [pipeline.quick].
fs::path write_fem_pipeline(const fs::path& dir, const std::string& name, const std::string& scene,
                            const std::string& extra, bool report = true) {
  const fs::path file = dir / (name + ".toml");
  std::ofstream(file) << "[scene]\nkind = \"pipeline\"\nname = \"" << name << "\"\n[pipeline]\n"
                      << (report ? "" : "report = false\n") << "validation = \"reproduction\"\n[pipeline.quick]\n"
                      << "fem_fill = \"" << exercise(scene) << "\"\n"
                      << "fem_fill_set = [\"fem.mesh.nx=4\", \"fem.mesh.ny=12\", \"fem.loading.gravity_steps=2\"]\n"
                      << extra;
  return file;
}

}  // namespace

TEST(PipelineVariants, EachVariantRunsAsAStageOfItsOwnWithItsOverrides) {
  const fs::path dir = scratch("variants");
  const fs::path file = write_fem_pipeline(dir, "variants", "ex1a_fem.toml",
                                           "fem_fill_variants = [\"smooth_base: fem.base.condition=smooth\"]\n", false);
  const Outcome o = run_silo("pipeline " + file.string() + " -o " + (dir / "out").string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("fem_fill_smooth_base done"), std::string::npos) << o.output;
  ASSERT_TRUE(fs::exists(dir / "out" / "fem_fill.h5"));
  ASSERT_TRUE(fs::exists(dir / "out" / "fem_fill_smooth_base.h5"));
  // The variant is the fem_fill scene with the fem_fill overrides and its own on top (the run's
  // command, in its provenance, lists them).
  const Outcome rough = run_silo("show --json " + (dir / "out" / "fem_fill.h5").string());
  const Outcome smooth = run_silo("show --json " + (dir / "out" / "fem_fill_smooth_base.h5").string());
  EXPECT_EQ(rough.output.find("--set fem.base.condition=smooth"), std::string::npos) << rough.output;
  EXPECT_NE(smooth.output.find("--set fem.base.condition=smooth"), std::string::npos) << smooth.output;
  EXPECT_NE(smooth.output.find("--set fem.mesh.nx=4"), std::string::npos) << smooth.output;
}

TEST(PipelineVariants, AMalformedVariantOrAnUnknownKeyIsRefusedBeforeAnythingRuns) {
  const fs::path dir = scratch("bad_variants");
  const fs::path unnamed = write_fem_pipeline(dir, "unnamed", "ex1a_fem.toml",
                                              "fem_fill_variants = [\"Smooth Base: fem.base.condition=smooth\"]\n");
  const Outcome a = run_silo("pipeline " + unnamed.string() + " -o " + (dir / "a").string());
  EXPECT_EQ(a.exit_code, 2) << a.output;
  EXPECT_NE(a.output.find("pipeline.quick.fem_fill_variants"), std::string::npos) << a.output;
  EXPECT_NE(a.output.find("a-z, 0-9 and _"), std::string::npos) << a.output;
  EXPECT_FALSE(fs::exists(dir / "a")) << "a refused pipeline left its output folder behind";
  const fs::path typo =
      write_fem_pipeline(dir, "typo", "ex1a_fem.toml", "fem_fill_variants = [\"smooth: fem.base.conditon=smooth\"]\n");
  const Outcome b = run_silo("pipeline " + typo.string() + " -o " + (dir / "b").string());
  EXPECT_EQ(b.exit_code, 2) << b.output;
  EXPECT_NE(b.output.find("fem.base.conditon"), std::string::npos) << b.output;
  EXPECT_FALSE(fs::exists(dir / "b" / "fem_fill.h5")) << "a stage ran before the variant was checked";
  const fs::path empty = write_fem_pipeline(dir, "empty", "ex1a_fem.toml", "fem_fill_variants = [\"same:\"]\n");
  const Outcome c = run_silo("pipeline " + empty.string() + " -o " + (dir / "c").string());
  EXPECT_EQ(c.exit_code, 2) << c.output;
  EXPECT_NE(c.output.find("variant 'same' sets no KEY=VALUE"), std::string::npos) << c.output;
}

// A stage scene may name an input file relative to itself (here Lade's constants beside the
// scene): the stage, which runs a copy of its scene in out/scenes, reads the file by the scene's
// folder, and an edit of the file reruns that stage only (the key holds the file's content).
TEST(PipelineVariants, AFileTheSceneNamesIsReadBesideItAndKeysTheStage) {
  const fs::path dir = scratch("lade_file");
  fs::create_directories(dir / "scenes");
  fs::copy_file(exercise("ex1a_fem.toml"), dir / "scenes" / "ex1a_fem.toml");
  const std::string lade = read(fs::path(SILO_SOURCE_DIR) / "data/materials/table1_sand_lade.toml");
  std::ofstream(dir / "scenes" / "sand_lade.toml") << lade;
  const fs::path file = dir / "lade.toml";
  std::ofstream(file) << "[scene]\nkind = \"pipeline\"\nname = \"lade\"\n[pipeline]\nreport = false\n"
                      << "validation = \"reproduction\"\n[pipeline.quick]\nfem_fill = \"scenes/ex1a_fem.toml\"\n"
                      << "fem_fill_set = [\"fem.mesh.nx=4\", \"fem.mesh.ny=12\", \"fem.loading.gravity_steps=2\"]\n"
                      << "fem_fill_variants = [\"lade: fem.material.model=lade; fem.material.cohesion=0; "
                      << "fem.material.lade_file=sand_lade.toml\"]\n";
  const std::string run = "pipeline " + file.string() + " -o " + (dir / "out").string();
  const Outcome first = run_silo(run);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_NE(first.output.find("fem_fill_lade  done"), std::string::npos) << first.output;
  const Outcome shown = run_silo("show --json " + (dir / "out" / "fem_fill_lade.h5").string());
  EXPECT_NE(shown.output.find((dir / "scenes" / "sand_lade.toml").string()), std::string::npos) << shown.output;
  const std::string original = "attraction = 1000.0";
  std::string text = lade;
  text.replace(text.find(original), original.size(), "attraction = 1500.0");
  std::ofstream(dir / "scenes" / "sand_lade.toml") << text;
  const Outcome second = run_silo(run);
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_NE(second.output.find("fem_fill       cached"), std::string::npos) << second.output;
  EXPECT_NE(second.output.find("fem_fill_lade  done"), std::string::npos) << second.output;
  fs::remove(dir / "scenes" / "sand_lade.toml");
  const Outcome missing = run_silo(run);
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("sand_lade.toml"), std::string::npos) << missing.output;
}

// A profile's measured cost in accuracy (pipeline.quick.accuracy, a file bench/profile_trade.py
// writes) is checked before anything runs and quoted in the report, figure for figure; a file
// that is missing or holds an unknown key is refused naming the pipeline key, with no output.
TEST(PipelineAccuracy, TheMeasuredTradeIsQuotedAndABadFileRefusedBeforeAnythingRuns) {
  const fs::path dir = scratch("accuracy");
  std::ofstream(dir / "trade.toml") << "[profile_accuracy]\nname = \"measured in a test\"\n"
                                    << "fem_filled_rms_relative = 0.0123\ntime_ratio = 14.5\n";
  const fs::path file = write_fem_pipeline(dir, "acc", "ex1a_fem.toml", "accuracy = \"trade.toml\"\n");
  const Outcome ok = run_silo("pipeline " + file.string() + " -o " + (dir / "out").string());
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  const std::string summary = read(dir / "out" / "summary.md");
  EXPECT_NE(summary.find("## What the quick profile costs in accuracy"), std::string::npos) << summary;
  EXPECT_NE(summary.find("measured in a test"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| 1.23 % |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| 14.5 |"), std::string::npos) << summary;

  const fs::path missing = write_fem_pipeline(dir, "missing", "ex1a_fem.toml", "accuracy = \"nowhere.toml\"\n");
  const Outcome m = run_silo("pipeline " + missing.string() + " -o " + (dir / "out_missing").string());
  EXPECT_EQ(m.exit_code, 2) << m.output;
  EXPECT_NE(m.output.find("pipeline.quick.accuracy"), std::string::npos) << m.output;
  EXPECT_NE(m.output.find("nowhere.toml"), std::string::npos) << m.output;
  EXPECT_FALSE(fs::exists(dir / "out_missing"));

  std::ofstream(dir / "typo_trade.toml") << "[profile_accuracy]\nfem_filed_rms_relative = 0.01\n";
  const fs::path typo = write_fem_pipeline(dir, "typo", "ex1a_fem.toml", "accuracy = \"typo_trade.toml\"\n");
  const Outcome t = run_silo("pipeline " + typo.string() + " -o " + (dir / "out_typo").string());
  EXPECT_EQ(t.exit_code, 2) << t.output;
  EXPECT_NE(t.output.find("fem_filed_rms_relative"), std::string::npos) << t.output;
  EXPECT_NE(t.output.find("typo_trade.toml"), std::string::npos) << t.output;
  EXPECT_FALSE(fs::exists(dir / "out_typo"));
}

TEST(PipelineParts, PartsRunIntoTheirFoldersWithOneCacheAndOneReportWithTheScaleComparison) {
  const fs::path dir = scratch("parts");
  write_fem_pipeline(dir, "small", "ex1a_fem.toml", "");
  write_fem_pipeline(dir, "large", "ex1b_fem.toml", "");
  const fs::path bench = dir / "bench.toml";
  std::ofstream(bench) << "[scene]\nkind = \"pipeline\"\nname = \"bench\"\n[pipeline]\n"
                       << "parts = [\"small.toml\", \"large.toml\"]\nscale_pair = [\"small\", \"large\"]\n";
  const Outcome o = run_silo("pipeline " + bench.string() + " -o " + (dir / "out").string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  for (const char* part : {"small", "large"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / part / "fem_fill.h5")) << part;
    EXPECT_TRUE(fs::exists(dir / "out" / part / "report.html")) << part;
    EXPECT_TRUE(fs::is_symlink(dir / "out" / part / "cache")) << part << ": the parts share the cache";
  }
  ASSERT_TRUE(fs::exists(dir / "out" / "report.html"));
  ASSERT_TRUE(fs::exists(dir / "out" / "report" / "scale_effect.png"));
  const std::string summary = read(dir / "out" / "summary.md");
  EXPECT_NE(summary.find("## Parts"), std::string::npos) << summary;
  EXPECT_NE(summary.find("## Scale effect: small against large"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| small fem_fill |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| large fem_fill |"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("n/a"), std::string::npos) << summary;
  // A second run takes every stage from the shared cache.
  const Outcome again = run_silo("pipeline " + bench.string() + " -o " + (dir / "out").string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(again.output.find(" done in "), std::string::npos) << again.output;
}

TEST(PipelineParts, AFailedPartIsNamedAndTheOthersStillRunAndReport) {
  const fs::path dir = scratch("failed_part");
  // A part whose FEM cannot converge in one Newton iteration fails as a stage fails.
  const fs::path failing = dir / "failing.toml";
  std::ofstream(failing)
      << "[scene]\nkind = \"pipeline\"\nname = \"failing\"\n[pipeline]\nvalidation = "
         "\"reproduction\"\n[pipeline.quick]\nfem_fill = \""
      << exercise("ex1a_fem.toml")
      << "\"\nfem_fill_set = [\"fem.mesh.nx=4\", \"fem.mesh.ny=8\", \"fem.loading.gravity_steps=1\", "
         "\"fem.solver.max_iterations=1\"]\n";
  write_fem_pipeline(dir, "fine", "ex1b_fem.toml", "");
  const fs::path bench = dir / "bench.toml";
  std::ofstream(bench) << "[scene]\nkind = \"pipeline\"\nname = \"bench\"\n[pipeline]\n"
                       << "parts = [\"failing.toml\", \"fine.toml\"]\n";
  const Outcome o = run_silo("pipeline " + bench.string() + " -o " + (dir / "out").string());
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("part failing FAILED"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("1 of 2 parts failed: failing"), std::string::npos) << o.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "fine" / "fem_fill.h5")) << "the part after the failed one did not run";
  const std::string summary = read(dir / "out" / "summary.md");
  EXPECT_NE(summary.find("| failing | FAILED |"), std::string::npos) << summary;
}

TEST(PipelineParts, WrongPartsAreRefusedNamingTheKey) {
  const fs::path dir = scratch("bad_parts");
  write_fem_pipeline(dir, "one", "ex1a_fem.toml", "");
  const auto refused = [&](const std::string& name, const std::string& body, const std::string& expected) {
    const fs::path f = dir / (name + ".toml");
    std::ofstream(f) << "[scene]\nkind = \"pipeline\"\nname = \"" << name << "\"\n[pipeline]\n" << body;
    const Outcome o = run_silo("pipeline " + f.string() + " -o " + (dir / name).string());
    EXPECT_EQ(o.exit_code, 2) << name << ":\n" << o.output;
    EXPECT_NE(o.output.find(expected), std::string::npos) << name << ":\n" << o.output;
    EXPECT_FALSE(fs::exists(dir / name)) << name << ": a refused pipeline left its output folder behind";
  };
  refused("missing", "parts = [\"one.toml\", \"nowhere.toml\"]\n", "pipeline.parts: 'nowhere.toml' not found");
  refused("pair", "parts = [\"one.toml\"]\nscale_pair = [\"one\", \"two\"]\n",
          "pipeline.scale_pair: 'two' is not the scene.name of a part");
  refused("twice", "parts = [\"one.toml\", \"one.toml\"]\n", "two parts are named 'one'");
  refused("both", "parts = [\"one.toml\"]\n[pipeline.quick]\nanalytic = \"" + exercise("ex1a_analytic.toml") + "\"\n",
          "pipeline.parts and pipeline.quick.analytic both set");
}
