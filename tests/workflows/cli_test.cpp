// End-to-end tests of the `silo` program as a user runs it: exit codes, messages, files.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <regex>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "silo/core/result_store.hpp"
#include "silo_process.hpp"

namespace fs = std::filesystem;

namespace {

using silo::test::Outcome;
using silo::test::run_silo;

fs::path source_dir() { return fs::path(SILO_SOURCE_DIR); }

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("silo_cli_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d / name;
}

std::string expected_text(const fs::path& scene) {
  std::ifstream in(scene);
  std::string line;
  std::getline(in, line);
  const std::string tag = "# expect: ";
  return line.rfind(tag, 0) == 0 ? line.substr(tag.size()) : "";
}

TEST(Cli, EveryBadSceneIsRefusedWithExitTwoAndNamesItsKey) {
  std::size_t count = 0;
  for (const auto& e : fs::directory_iterator(source_dir() / "data" / "bad")) {
    if (e.path().extension() != ".toml") continue;
    ++count;
    const std::string expect = expected_text(e.path());
    ASSERT_FALSE(expect.empty()) << e.path() << " lacks its '# expect: KEY' first line";
    const Outcome o = run_silo("check " + e.path().string());
    EXPECT_EQ(o.exit_code, 2) << e.path() << "\n" << o.output;
    EXPECT_NE(o.output.find(expect), std::string::npos) << e.path() << ": message does not name '" << expect << "':\n"
                                                        << o.output;
    EXPECT_NE(o.output.find(e.path().filename().string()), std::string::npos)
        << e.path() << ": message does not name the file:\n"
        << o.output;
  }
  EXPECT_GE(count, 10u) << "data/bad/ must hold at least ten malformed scenes";
}

TEST(Cli, EveryShippedSceneIsValid) {
  // Every scene in data/ except the deliberately malformed ones passes `silo check`.
  std::size_t count = 0;
  for (const char* dir : {"exercises", "calibration", "dem", "bench", "pipelines", "extremes"}) {
    if (!fs::exists(source_dir() / "data" / dir)) continue;
    for (const auto& e : fs::directory_iterator(source_dir() / "data" / dir)) {
      if (e.path().extension() != ".toml") continue;
      ++count;
      const Outcome o = run_silo("check " + e.path().string());
      EXPECT_EQ(o.exit_code, 0) << e.path() << "\n" << o.output;
    }
  }
  EXPECT_GE(count, 20u);
}

TEST(Cli, AnalyticDefaultWritesAResultThatShowReads) {
  const fs::path out = scratch("ex2.h5");
  const Outcome run = run_silo("analytic -o " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_TRUE(fs::exists(out));
  const Outcome show = run_silo("show --json " + out.string());
  ASSERT_EQ(show.exit_code, 0) << show.output;
  const auto j = nlohmann::json::parse(show.output);
  EXPECT_EQ(j["scene"]["kind"], "analytic");
  for (const char* key : {"version", "git_commit", "seed", "threads", "wall_time_s", "host"})
    EXPECT_TRUE(j["provenance"].contains(key)) << key;
  for (const char* key : {"janssen_z0", "equilibrium_error", "unit_weight", "k", "mu", "wall_time_s"})
    EXPECT_TRUE(j["scalars"].contains(key)) << key;
  // The slice method integrates the same balance that the check sums with the trapezoidal
  // rule over 201 points: its error is O(h^2 / z0^2) ~ 1e-5 here.
  EXPECT_LT(j["scalars"]["equilibrium_error"].get<double>(), 1e-4);
  const Outcome human = run_silo("show " + out.string());
  EXPECT_EQ(human.exit_code, 0);
  EXPECT_NE(human.output.find("/profiles/"), std::string::npos) << human.output;
}

// A discharge whose filling fails (a cohesionless solid steeper than its friction angle, on a
// coarse hopper mesh) never lowers its gate: the run ends with exit status 1 and a result saying
// so, not with a crash on the discharge's missing increments.
TEST(Cli, ADischargeWhoseFillingFailsEndsWithExitOneAndSaysSo) {
  const fs::path out = scratch("failed_fill_discharge") / "fem.h5";
  fs::remove_all(out.parent_path());
  const fs::path design = source_dir() / "data/design";
  const Outcome r =
      run_silo("run " + (design / "table1_sand_fem.toml").string() +
               " --set geometry.bottom=hopper --set geometry.hopper_height=5.495 --set solid.fill_height=8"
               " --set geometry.height=10 --set fem.material.cohesion=0 --set fem.mesh.nx=8"
               " --set fem.mesh.ny=30 --set fem.material_file=" +
               (design / "table1_sand.material.toml").string() + " --no-plot -o " + out.string());
  ASSERT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("did not converge"), std::string::npos) << r.output;
  const Outcome shown = run_silo("show --json " + out.string());
  ASSERT_EQ(shown.exit_code, 0) << shown.output;
  const auto j = nlohmann::json::parse(shown.output);
  EXPECT_EQ(j["scalars"]["converged"].get<double>(), 0.0);
  EXPECT_EQ(j["scalars"]["discharge_converged"].get<double>(), 0.0);
}

// A dynamic discharge (fem.discharge.mode = "dynamic") writes the quasi-static discharge's
// datasets, which the report and consistency stages read, and its own instants and series.
TEST(Cli, DynamicFemDischargeWritesTheQuasiStaticProfilesAndItsInstants) {
  const fs::path out = scratch("dynamic_discharge") / "fem.h5";
  fs::remove_all(out.parent_path());
  const Outcome r = run_silo("run " + (source_dir() / "data/exercises/ex2_discharge_fem_dynamic.toml").string() +
                             " --set fem.mesh.nx=10 --set fem.mesh.ny=30 --set fem.discharge.dynamic.dt=0.01"
                             " --set fem.discharge.dynamic.end_time=0.2 --no-plot -o " +
                             out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  silo::ResultReader f(out);
  for (const std::string g : {"/profiles/discharge/fem_right", "/profiles/discharge/fem_right_windows",
                              "/profiles/discharge/fem_right_change", "/profiles/t_0/fem_right",
                              "/profiles/t_0.2/fem_right", "/profiles/t_0.2/fem_right_windows_change"})
    EXPECT_TRUE(f.exists(g + "/z")) << g;
  EXPECT_FALSE(f.exists("/profiles/t_1/fem_right/z"));  // beyond the end time
  const std::vector<double> t = f.read_vector("/series/dynamic/t");
  ASSERT_EQ(t.size(), 21u);  // 20 steps of 10 ms and the filled state
  EXPECT_NEAR(t.back(), 0.2, 1e-12);
  EXPECT_EQ(f.read_vector("/series/dynamic/energy_error").size(), t.size());
  // The discharge instant is the last report time within the run, 0.2 s.
  const std::vector<double> at_discharge = f.read_vector("/profiles/discharge/fem_right/normal");
  EXPECT_EQ(at_discharge, f.read_vector("/profiles/t_0.2/fem_right/normal"));
}

TEST(Cli, EnsembleOfIdenticalMembersHasZeroBand) {
  // The analytic theories do not depend on the seed: every member is identical.
  const fs::path out = scratch("ens.h5");
  const Outcome run = run_silo("run " + (source_dir() / "data/exercises/ex3_analytic.toml").string() +
                               " --seeds 3 --threads 2 -o " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Outcome show = run_silo("show --json " + out.string());
  ASSERT_EQ(show.exit_code, 0) << show.output;
  const auto j = nlohmann::json::parse(show.output);
  EXPECT_EQ(j["scalars"]["janssen_p_bottom_std"].get<double>(), 0.0);
  EXPECT_EQ(j["scalars"]["janssen_p_bottom_p05"].get<double>(), j["scalars"]["janssen_p_bottom_p95"].get<double>());
  EXPECT_EQ(j["scalars"]["janssen_p_bottom_p05"].get<double>(), j["scalars"]["janssen_p_bottom"].get<double>());
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".members-"), std::string::npos) << "leftover " << e.path();
}

TEST(Cli, PipelineWritesAReportWithNumbersAndRerunsFromCache) {
  const fs::path dir = scratch("pipeline");
  fs::remove_all(dir);
  const std::string pipeline = (source_dir() / "data/pipelines/ci.toml").string();
  const Outcome first = run_silo("pipeline " + pipeline + " -o " + dir.string());
  ASSERT_EQ(first.exit_code, 0) << first.output;
  ASSERT_TRUE(fs::exists(dir / "report.html"));
  ASSERT_TRUE(fs::exists(dir / "summary.md"));
  std::ifstream in(dir / "summary.md");
  const std::string summary((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Every section of the summary must hold a number, not a placeholder.
  std::size_t sections = 0;
  std::size_t pos = 0;
  while ((pos = summary.find("\n## ", pos)) != std::string::npos) {
    const std::size_t end = summary.find("\n## ", pos + 1);
    const std::string body = summary.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    EXPECT_TRUE(std::regex_search(body, std::regex("[0-9]"))) << body;
    EXPECT_EQ(body.find("n/a"), std::string::npos) << body;
    ++sections;
    pos += 1;
  }
  EXPECT_GE(sections, 7u) << summary;
  for (const char* stage : {"calibration", "analytic", "fem_fill", "fem_discharge", "dem_fill", "dem_discharge"})
    EXPECT_NE(summary.find(std::string("| ") + stage + " |"), std::string::npos) << stage << " missing:\n" << summary;
  // One verdict, the same in the log, the result file (consistency.h5) and the report: ci.toml's
  // two DEM members make no band, so it is "undecided".
  EXPECT_NE(summary.find("Verdict: FEM against the DEM silo"), std::string::npos) << summary;
  EXPECT_NE(summary.find("after filling: UNDECIDED"), std::string::npos) << summary;
  EXPECT_NE(first.output.find("FEM against the DEM silo after filling: undecided"), std::string::npos) << first.output;
  ASSERT_TRUE(fs::exists(dir / "consistency.h5"));
  const Outcome shown = run_silo("show --json " + (dir / "consistency.h5").string());
  ASSERT_EQ(shown.exit_code, 0) << shown.output;
  const auto jc = nlohmann::json::parse(shown.output);
  EXPECT_TRUE(jc["scalars"].contains("consistency_filled_rms_over_half_width")) << jc.dump();
  // silo compare on the stages' results gives the pipeline's verdict and figures; the wrong
  // kind of file is refused, naming the option.
  const fs::path again = dir / "compare.h5";
  const Outcome cmp =
      run_silo("compare --fem-fill " + (dir / "fem_fill.h5").string() + " --dem-fill " +
               (dir / "dem_fill.h5").string() + " --fem-discharge " + (dir / "fem_discharge.h5").string() +
               " --dem-discharge " + (dir / "dem_discharge.h5").string() + " -o " + again.string());
  ASSERT_EQ(cmp.exit_code, 0) << cmp.output;
  EXPECT_NE(cmp.output.find("verdict (FEM against the DEM silo after filling): undecided"), std::string::npos)
      << cmp.output;
  const Outcome shown_again = run_silo("show --json " + again.string());
  ASSERT_EQ(shown_again.exit_code, 0) << shown_again.output;
  const auto jc2 = nlohmann::json::parse(shown_again.output);
  EXPECT_EQ(jc2["scalars"]["consistency_filled_rms_over_half_width"],
            jc["scalars"]["consistency_filled_rms_over_half_width"]);
  const Outcome wrong = run_silo("compare --fem-fill " + (dir / "dem_fill.h5").string() + " --dem-fill " +
                                 (dir / "dem_fill.h5").string() + " -o " + (dir / "wrong.h5").string());
  EXPECT_EQ(wrong.exit_code, 2) << wrong.output;
  EXPECT_NE(wrong.output.find("--fem-fill"), std::string::npos) << wrong.output;
  EXPECT_FALSE(fs::exists(dir / "wrong.h5"));
  // ci.toml's discharge differs from its filling only in discharge keys: it must not fill again.
  EXPECT_NE(first.output.find("dem_discharge: resumes the settled packings of dem_fill"), std::string::npos)
      << first.output;
  const Outcome second = run_silo("pipeline " + pipeline + " -o " + dir.string());
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_NE(second.output.find("cached"), std::string::npos) << second.output;
  EXPECT_EQ(second.output.find("done in"), std::string::npos) << "nothing changed, nothing reruns:\n" << second.output;
}

// A pipeline whose binary is replaced or deleted while it runs (a rebuild during a long run)
// still starts its stages: they exec the running image, not the path it was started from,
// which then reads "... (deleted)" and would exit 127 (proc(5)). The binary is deleted once the
// pipeline has said it starts its stages, before the first one is spawned.
TEST(Cli, PipelineStagesStartAfterItsBinaryIsDeleted) {
  const fs::path dir = scratch("deleted_binary");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path copy = dir / "silo";
  fs::copy_file(SILO_EXECUTABLE, copy);
  const std::string cmd = copy.string() + " pipeline " + (source_dir() / "data/pipelines/ci.toml").string() + " -o " +
                          (dir / "out").string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string output;
  std::array<char, 4096> buf{};
  bool removed = false;
  while (std::fgets(buf.data(), buf.size(), p)) {
    output += buf.data();
    if (!removed && output.find("stages into") != std::string::npos) removed = fs::remove(copy);
  }
  const int status = pclose(p);
  EXPECT_TRUE(removed) << output;
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 0) << output;
  EXPECT_TRUE(fs::exists(dir / "out" / "fem_fill.h5")) << output;
}

// A stage's cache key holds what determines its numbers (workflows/src/stage_cache.hpp): the same
// scene read from another folder, with a comment added (its values' lines shift), is the same
// stage; the log and the report say it was reused and which silo computed it. A changed value
// is another stage.
TEST(Cli, PipelineReusesAStageWhoseNumbersCannotHaveChanged) {
  const fs::path dir = scratch("pipeline_reuse");
  fs::remove_all(dir);
  const auto write_pipeline = [&](const fs::path& folder, const std::string& scene_head) {
    fs::create_directories(folder);
    std::ifstream in(source_dir() / "data/exercises/ex2_analytic.toml");
    std::ofstream(folder / "analytic.toml") << scene_head << in.rdbuf();
    std::ofstream(folder / "p.toml") << "[scene]\nkind = \"pipeline\"\nname = \"reuse\"\n"
                                        "[pipeline.quick]\nanalytic = \"analytic.toml\"\n";
    return (folder / "p.toml").string();
  };
  const Outcome first = run_silo("pipeline " + write_pipeline(dir / "a", "") + " -o " + (dir / "out").string());
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_NE(first.output.find("analytic       done"), std::string::npos) << first.output;
  const Outcome second = run_silo("pipeline " + write_pipeline(dir / "b", "# another folder, another line\n\n") +
                                  " -o " + (dir / "out").string());
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_EQ(second.output.find("done in"), std::string::npos) << "the same stage ran again:\n" << second.output;
  EXPECT_NE(second.output.find("cached (analytic-"), std::string::npos) << second.output;
  EXPECT_NE(second.output.find("computed by silo "), std::string::npos) << second.output;
  std::ifstream in(dir / "out" / "summary.md");
  const std::string summary((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(summary.find("| analytic | analytic |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("reused from the cache | silo "), std::string::npos) << summary;
  // A value that changes the numbers makes another stage.
  const std::string changed_pipeline = write_pipeline(dir / "c", "");
  std::ofstream(changed_pipeline, std::ios::app) << "analytic_set = [\"solid.phi_w=20\"]\n";
  const Outcome changed = run_silo("pipeline " + changed_pipeline + " -o " + (dir / "out").string());
  ASSERT_EQ(changed.exit_code, 0) << changed.output;
  EXPECT_NE(changed.output.find("analytic       done"), std::string::npos) << changed.output;
}

// A stage whose run fails keeps no result in the cache (an FEM that does not converge writes
// what it reached, converged = 0): a rerun runs it again instead of taking the failure for it.
TEST(Cli, PipelineKeepsNoFailedStageInItsCache) {
  const fs::path dir = scratch("failing_pipeline");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "failing.toml";
  std::ofstream(file) << "[scene]\nkind = \"pipeline\"\nname = \"failing\"\n[pipeline]\nreport = false\n"
                      << "[pipeline.quick]\nfem_fill = \""
                      << (source_dir() / "data/exercises/ex2_fill_fem.toml").string()
                      << "\"\nfem_fill_set = [\"fem.mesh.nx=4\", \"fem.mesh.ny=8\", \"fem.loading.gravity_steps=1\", "
                         "\"fem.solver.max_iterations=1\"]\n";
  const Outcome first = run_silo("pipeline " + file.string() + " -o " + (dir / "out").string());
  EXPECT_EQ(first.exit_code, 1) << first.output;
  EXPECT_NE(first.output.find("not kept in the cache"), std::string::npos) << first.output;
  for (const auto& e : fs::directory_iterator(dir / "out" / "cache"))
    for (const char* ext : {".h5", ".xmf"}) EXPECT_NE(e.path().extension(), ext) << "left in the cache: " << e.path();
  const Outcome second = run_silo("pipeline " + file.string() + " -o " + (dir / "out").string());
  EXPECT_EQ(second.exit_code, 1) << second.output;
  EXPECT_EQ(second.output.find("cached"), std::string::npos) << second.output;
}

TEST(Cli, DischargeResumingAnEnsembleMembersFillEqualsFillingAgain) {
  const fs::path dir = scratch("resume_fill");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string base = (source_dir() / "data/extremes/dem_base.toml").string() +
                           " --no-plot --set dem.output.checkpoint=true --set geometry.outlet_width=0.05";
  // Each member of a 2-seed ensemble on 2 threads runs on 1: the resumed runs must too.
  const std::string discharge =
      " --threads 1 --set dem.discharge.enabled=true --set dem.discharge.max_time=0.3"
      " --set dem.discharge.instants=[0.1] --set dem.discharge.cell=0.02"
      " --set dem.discharge.removal_depth=0.02";
  // Two filled members (seeds 5 and 6) keep their final states as <result>.seed-<seed>.checkpoint.
  const Outcome fill = run_silo("run " + base + " --seeds 2 --threads 2 -o " + (dir / "fill.h5").string());
  ASSERT_EQ(fill.exit_code, 0) << fill.output;
  for (const char* seed : {"5", "6"})
    ASSERT_TRUE(fs::exists(dir / (std::string("fill.h5.seed-") + seed + ".checkpoint"))) << fill.output;
  // Member 2 (seed 6) discharged from its checkpoint through the {seed} pattern, and the same
  // seed filled again and discharged: the discharge must be the same to the last bit.
  const Outcome resumed =
      run_silo("run " + base + discharge + " --seed 6 --set dem.fill.source=checkpoint" +
               " --set dem.fill.checkpoint_file=" + (dir / "fill.h5.seed-{seed}.checkpoint").string() + " -o " +
               (dir / "resumed.h5").string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resumed from"), std::string::npos) << resumed.output;
  const Outcome again = run_silo("run " + base + discharge + " --seed 6 -o " + (dir / "again.h5").string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  const auto jr = nlohmann::json::parse(run_silo("show --json " + (dir / "resumed.h5").string()).output);
  const auto ja = nlohmann::json::parse(run_silo("show --json " + (dir / "again.h5").string()).output);
  ASSERT_TRUE(ja["scalars"].contains("discharge_removed_mass")) << ja.dump();
  EXPECT_GT(ja["scalars"]["discharge_removed_mass"].get<double>(), 0.0);
  for (const char* key : {"discharge_removed_mass", "discharge_remaining_particles"})
    EXPECT_EQ(jr["scalars"][key].get<double>(), ja["scalars"][key].get<double>()) << key;
  // A missing member is named with its seed resolved.
  const Outcome missing =
      run_silo("run " + base + discharge + " --seed 9 --set dem.fill.source=checkpoint" +
               " --set dem.fill.checkpoint_file=" + (dir / "fill.h5.seed-{seed}.checkpoint").string() + " -o " +
               (dir / "x.h5").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("fill.h5.seed-9.checkpoint"), std::string::npos) << missing.output;
}

TEST(Cli, StudyWritesTableAndPlotWithAParetoFront) {
  const fs::path dir = scratch("study");
  fs::remove_all(dir);
  const Outcome o = run_silo(
      "study " + (source_dir() / "data/exercises/ex2_fill_fem.toml").string() +
      " --sweep fem.mesh.ny=10,20 --sweep fem.mesh.nx=4,8 --set fem.loading.gravity_steps=2 -o " + dir.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_TRUE(fs::exists(dir / "study.png"));
  std::ifstream in(dir / "study.md");
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("| reference |"), std::string::npos) << md;
  EXPECT_NE(md.find("| yes |"), std::string::npos) << md;
  const Outcome bad = run_silo("study " + (source_dir() / "data/exercises/ex2_fill_fem.toml").string() +
                               " --sweep fem.mesh.nyy=10,20 -o " + dir.string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("fem.mesh.ny"), std::string::npos) << bad.output;
}

TEST(Cli, FemReadsACalibratedMaterialUnchanged) {
  const fs::path dir = scratch("material");
  fs::create_directories(dir);
  const Outcome cal = run_silo("calibrate " + (source_dir() / "data/calibration/disc_surrogate_demo.toml").string() +
                               " -o " + (dir / "cal.h5").string());
  ASSERT_EQ(cal.exit_code, 0) << cal.output;
  // `silo show` names a calibration result's scene as it does every other kind's.
  const auto jc = nlohmann::json::parse(run_silo("show --json " + (dir / "cal.h5").string()).output);
  EXPECT_EQ(jc["scene"]["kind"], "calibration") << jc.dump();
  EXPECT_NE(jc["scene"]["origin"].get<std::string>().find("disc_surrogate_demo.toml"), std::string::npos) << jc.dump();
  const fs::path material = dir / "material.toml";
  ASSERT_TRUE(fs::exists(material)) << cal.output;
  const std::string fem = (source_dir() / "data/exercises/ex2_fill_fem.toml").string() +
                          " --no-plot --set fem.mesh.nx=6 --set fem.mesh.ny=18 --set fem.loading.gravity_steps=2";
  const Outcome base = run_silo("run " + fem + " -o " + (dir / "base.h5").string());
  ASSERT_EQ(base.exit_code, 0) << base.output;
  const Outcome with =
      run_silo("run " + fem + " --set fem.material_file=" + material.string() + " -o " + (dir / "with.h5").string());
  ASSERT_EQ(with.exit_code, 0) << with.output;
  const auto jb = nlohmann::json::parse(run_silo("show --json " + (dir / "base.h5").string()).output);
  const auto jw = nlohmann::json::parse(run_silo("show --json " + (dir / "with.h5").string()).output);
  // The calibrated material has another angle of repose (so another top surface and weight)
  // and wall friction: the run must follow it.
  EXPECT_NE(jb["scalars"]["weight"].get<double>(), jw["scalars"]["weight"].get<double>());
  const Outcome missing =
      run_silo("run " + fem + " --set fem.material_file=nowhere.toml -o " + (dir / "x.h5").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("fem.material_file"), std::string::npos) << missing.output;
}

// A full model of a centred hopper is symmetric about its axis: every window figure written for
// the left wall (the one an eccentric outlet loads differently) equals the right wall's, to the
// Newton tolerance's share of the pressures (1e-9 of the force scale; 1e-6 relative leaves room
// for the two sides' different round-off in the window sums).
TEST(Cli, FullModelWritesTheLeftWallsWindowFiguresAsTheRightsWhenCentred) {
  const fs::path dir = scratch("left_wall");
  fs::create_directories(dir);
  const Outcome o = run_silo("run " + (source_dir() / "data/exercises/ex3_discharge_fem.toml").string() +
                             " --no-plot --set fem.mesh.symmetry=full --set fem.mesh.nx=12 --set fem.mesh.ny=36 -o " +
                             (dir / "full.h5").string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const auto j = nlohmann::json::parse(run_silo("show --json " + (dir / "full.h5").string()).output);
  const auto& sc = j["scalars"];
  std::size_t compared = 0;
  for (const char* name :
       {"transition_window_hopper_filled", "transition_window_hopper_discharge", "outlet_window_pressure_filled",
        "outlet_window_pressure_discharge", "discharge_window_pressure_ratio_max"}) {
    ASSERT_TRUE(sc.contains(name) && sc.contains(std::string("left_") + name)) << name << "\n" << j.dump();
    const double right = sc[name].get<double>(), left = sc[std::string("left_") + name].get<double>();
    EXPECT_NEAR(left, right, 1e-6 * std::max(1.0, std::abs(right))) << name;
    ++compared;
  }
  EXPECT_EQ(compared, 5u);
}

TEST(Cli, AnalyticReadsACalibratedMaterialUnchanged) {
  const fs::path dir = scratch("analytic_material");
  fs::create_directories(dir);
  // A measured K0 and no Janssen K: EN 1991-4's K = 1.1 K0 must be used, with the file's
  // unit weight and wall friction in the Janssen asymptote gamma R / mu (R = W/2 in plane strain).
  std::ofstream(dir / "material.toml") << "[material]\nname = \"hand\"\ndensity = 1600.0\nphi_i = 30.0\n"
                                          "phi_w = 20.0\nphi_r = 30.0\nk0 = 0.5\n";
  const std::string scene = (source_dir() / "data/exercises/ex2_analytic.toml").string() + " --no-plot";
  const Outcome with = run_silo("run " + scene + " --set analytic.material_file=" + (dir / "material.toml").string() +
                                " -o " + (dir / "with.h5").string());
  ASSERT_EQ(with.exit_code, 0) << with.output;
  const auto j = nlohmann::json::parse(run_silo("show --json " + (dir / "with.h5").string()).output);
  const double gamma = 1600.0 * 9.81, mu = std::tan(20.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(j["scalars"]["k"].get<double>(), 0.55, 1e-12);
  EXPECT_NEAR(j["scalars"]["mu"].get<double>(), mu, 1e-12);
  EXPECT_NEAR(j["scalars"]["unit_weight"].get<double>(), gamma, 1e-9);
  EXPECT_NEAR(j["scalars"]["janssen_p_asymptote"].get<double>(), gamma * 2.5 / mu, 1e-6 * gamma);
  const Outcome missing =
      run_silo("run " + scene + " --set analytic.material_file=nowhere.toml -o " + (dir / "x.h5").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("analytic.material_file"), std::string::npos) << missing.output;
  EXPECT_FALSE(fs::exists(dir / "x.h5"));
}

TEST(Cli, ShowRefusesCorruptAndForeignFiles) {
  const fs::path junk = scratch("junk.h5");
  std::ofstream(junk) << "not hdf5 at all";
  const Outcome o = run_silo("show " + junk.string());
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.output.find("junk.h5"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("not an HDF5 file"), std::string::npos) << o.output;
}

TEST(Cli, HelpForEveryVerbAndUsageErrors) {
  for (const char* verb : {"run", "check", "schema", "show", "analytic", "calibrate", "pipeline", "study"}) {
    const Outcome o = run_silo(std::string(verb) + " --help");
    EXPECT_EQ(o.exit_code, 0) << verb;
    EXPECT_NE(o.output.find("Usage"), std::string::npos) << verb << o.output;
  }
  EXPECT_EQ(run_silo("").exit_code, 2);
  EXPECT_EQ(run_silo("frobnicate").exit_code, 2);
  EXPECT_EQ(run_silo("run /nonexistent.toml").exit_code, 2);
}

TEST(Cli, SchemaListsEveryKeyWithUnitAndRange) {
  const Outcome o = run_silo("schema");
  ASSERT_EQ(o.exit_code, 0);
  EXPECT_NE(o.output.find("geometry.width"), std::string::npos);
  EXPECT_NE(o.output.find("allowed: value > 0 m"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("stiffness"), std::string::npos);
}

}  // namespace
