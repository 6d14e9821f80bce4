// `silo` under mpirun (workflows/src/mpi_farm.hpp): the members of an ensemble and the points
// of a study shared over 2 ranks equal those of the single-process run, a failed member is
// named and the others kept, and a verb that does not farm runs on rank 0 only. Registered only
// in a build with MPI (SILO_WITH_MPI); ctest lets Open MPI run as root (CI runs as root).
#include <fstream>
#include <sstream>

#include "silo_process.hpp"

namespace fs = std::filesystem;

namespace silo::test {
namespace {

// `silo ARGS` on `ranks` ranks, with `tmpdir` as the node-local folder of the ranks.
Outcome mpirun_silo(int ranks, const std::string& args, const fs::path& tmpdir) {
  fs::create_directories(tmpdir);
  return run_command("TMPDIR=" + tmpdir.string() + " " + SILO_MPIEXEC + " -n " + std::to_string(ranks) + " " +
                     SILO_MPIEXEC_PREFLAGS + " " + SILO_EXECUTABLE + " " + args);
}

std::string tiny_dem_scene() { return (source_dir() / "data/extremes/dem_base.toml").string() + " --no-plot"; }

void expect_no_rank_folders_left(const fs::path& tmpdir) {
  for (const auto& e : fs::directory_iterator(tmpdir))
    EXPECT_NE(e.path().filename().string().rfind(".silo-", 0), 0u) << "left by a rank: " << e.path();
}

std::string read_file(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The label and error columns of a study.csv (its cost column is a wall time).
std::vector<std::string> labels_and_errors(const fs::path& csv) {
  std::vector<std::string> rows;
  std::istringstream in(read_file(csv));
  for (std::string line; std::getline(in, line);) {
    const auto first = line.find(','), second = line.find(',', first + 1), third = line.find(',', second + 1);
    rows.push_back(line.substr(0, first) + "|" + line.substr(second + 1, third - second - 1));
  }
  return rows;
}

TEST(MpiFarm, EnsembleMembersEqualTheSingleProcessRun) {
  const fs::path dir = scratch_folder("members");
  // Three members on two ranks: rank 0 runs two of them in one process, one after the other.
  const Outcome single =
      run_silo("run " + tiny_dem_scene() + " --seeds 3 --threads 2 -o " + (dir / "single.h5").string());
  ASSERT_EQ(single.exit_code, 0) << single.output;
  const Outcome farmed =
      mpirun_silo(2, "run " + tiny_dem_scene() + " --seeds 3 -o " + (dir / "mpi.h5").string(), dir / "tmp");
  ASSERT_EQ(farmed.exit_code, 0) << farmed.output;
  EXPECT_NE(farmed.output.find("3 members over 2 MPI ranks"), std::string::npos) << farmed.output;
  EXPECT_NE(farmed.output.find("on rank 1"), std::string::npos) << farmed.output;
  const ResultReader a(dir / "single.h5"), b(dir / "mpi.h5");
  ASSERT_EQ(b.members("/members"), (std::vector<std::string>{"0", "1", "2"}));
  for (const char* m : {"0", "1", "2"})
    for (const char* g : {"scalars", "profiles", "series", "fields"}) {
      const std::string path = std::string("/members/") + m + "/" + g;
      if (a.exists(path)) expect_same_tree(a, b, path);
    }
  expect_same_tree(a, b, "/profiles");  // the band of identical members in the same order
  expect_same_tree(a, b, "/ensemble/member_seeds");
  EXPECT_EQ(b.number_attribute("/provenance", "mpi_ranks"), 2);
  EXPECT_EQ(b.number_attribute("/provenance", "threads"), 1);
  expect_no_rank_folders_left(dir / "tmp");
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".members-"), std::string::npos) << "leftover " << e.path();
}

TEST(MpiFarm, AFailedMemberIsNamedAndTheOthersAreKept) {
  const fs::path dir = scratch_folder("failed");
  const Outcome fill =
      run_silo("run " + tiny_dem_scene() + " --seeds 2 --threads 2 --set dem.output.checkpoint=true -o " +
               (dir / "fill.h5").string());
  ASSERT_EQ(fill.exit_code, 0) << fill.output;
  const std::string resume = " --set dem.fill.source=checkpoint --set dem.fill.checkpoint_file=" +
                             (dir / "fill.h5.seed-{seed}.checkpoint").string();
  // Seeds 5, 6 and 7: member 2 (seed 7, on rank 0) has no checkpoint to resume.
  const Outcome run = mpirun_silo(
      2, "run " + tiny_dem_scene() + resume + " --seeds 3 -o " + (dir / "resumed.h5").string(), dir / "tmp");
  EXPECT_NE(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("member 3/3 (seed 7) FAILED on rank 0"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("1 of 3 members failed (seeds 7)"), std::string::npos) << run.output;
  ASSERT_TRUE(fs::exists(dir / "resumed.h5")) << run.output;
  const ResultReader r(dir / "resumed.h5");
  EXPECT_EQ(r.read_vector("/ensemble/member_seeds"), (std::vector<double>{5, 6}));
  EXPECT_EQ(r.read_vector("/ensemble/failed_seeds"), (std::vector<double>{7}));
  EXPECT_NE(r.read_text("/ensemble/failures/member_0002").find("seed-7.checkpoint does not exist"), std::string::npos);
  // The same run in one process keeps the same two members.
  const Outcome single =
      run_silo("run " + tiny_dem_scene() + resume + " --seeds 3 --threads 2 -o " + (dir / "single.h5").string());
  EXPECT_EQ(single.exit_code, 1) << single.output;
  const ResultReader s(dir / "single.h5");
  for (const char* m : {"/members/0/profiles", "/members/1/profiles", "/members/1/scalars"}) expect_same_tree(s, r, m);
  expect_no_rank_folders_left(dir / "tmp");
}

TEST(MpiFarm, StudyPointsOverRanksHaveTheSingleProcessErrors) {
  const fs::path dir = scratch_folder("study");
  const std::string study = "study " + (source_dir() / "data/exercises/ex2_fill_fem.toml").string() +
                            " --sweep fem.mesh.ny=8,16 --sweep fem.mesh.nx=4,8 --threads 1 -o ";
  const Outcome single = run_silo(study + (dir / "single").string());
  ASSERT_EQ(single.exit_code, 0) << single.output;
  const Outcome farmed = mpirun_silo(2, study + (dir / "mpi").string(), dir / "tmp");
  ASSERT_EQ(farmed.exit_code, 0) << farmed.output;
  EXPECT_NE(farmed.output.find("3 points over 2 MPI ranks"), std::string::npos) << farmed.output;
  EXPECT_EQ(labels_and_errors(dir / "single/study.csv"), labels_and_errors(dir / "mpi/study.csv"));
  // Rank 1's point came back with all its files: result, log and the XDMF that names the result.
  for (const char* f : {"run_001.h5", "run_001.log", "run_001.xmf"}) EXPECT_TRUE(fs::exists(dir / "mpi/runs" / f)) << f;
  expect_same_tree(ResultReader(dir / "single/runs/run_001.h5"), ResultReader(dir / "mpi/runs/run_001.h5"),
                   "/profiles");
  expect_no_rank_folders_left(dir / "tmp");
}

TEST(MpiFarm, AVerbThatDoesNotFarmRunsOnRankZeroOnly) {
  const fs::path dir = scratch_folder("rank_zero");
  const Outcome run = mpirun_silo(2,
                                  "run " + (source_dir() / "data/exercises/ex2_analytic.toml").string() +
                                      " --no-plot -o " + (dir / "a.h5").string(),
                                  dir / "tmp");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("MPI rank 1 of 2: `silo run` runs on rank 0 only"), std::string::npos) << run.output;
  EXPECT_TRUE(fs::exists(dir / "a.h5"));
  // A pipeline's stages are child processes of rank 0: its ensemble runs its members as its own
  // children, not as ranks of the pipeline's world.
  std::ofstream(dir / "p.toml") << "[scene]\nkind = \"pipeline\"\nname = \"children\"\n[pipeline.quick]\ndem_fill = \""
                                << (source_dir() / "data/extremes/dem_base.toml").string()
                                << "\"\ndem_fill_seeds = 2\n";
  const Outcome pipeline =
      mpirun_silo(2, "pipeline " + (dir / "p.toml").string() + " -o " + (dir / "p").string(), dir / "tmp");
  ASSERT_EQ(pipeline.exit_code, 0) << pipeline.output;
  const std::string stage_log = read_file(dir / "p/logs/dem_fill.log");
  EXPECT_NE(stage_log.find("2 members (seeds 5..6), 2 at a time"), std::string::npos) << stage_log;
}

}  // namespace
}  // namespace silo::test
