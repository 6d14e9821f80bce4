// An ensemble whose member fails: the member is named in the log and the result, the others
// are kept, and the run ends with exit status 1 (workflows/src/ensemble.hpp). The failing
// member resumes a checkpoint that does not exist: the fill wrote those of seeds 5 and 6 only.
#include <fstream>

#include "silo_process.hpp"

namespace fs = std::filesystem;

namespace silo::test {
namespace {

// The tiny DEM scene of the extremes suite (150 rods, a second a member).
std::string tiny_dem_scene() { return (source_dir() / "data/extremes/dem_base.toml").string() + " --no-plot"; }

// Fills members of seeds 5 and 6 into `dir`/fill.h5, keeping their checkpoints; returns the
// --set options that resume a member of any seed from them.
std::string fill_seeds_five_and_six(const fs::path& dir) {
  const Outcome fill =
      run_silo("run " + tiny_dem_scene() + " --seeds 2 --threads 2 --set dem.output.checkpoint=true -o " +
               (dir / "fill.h5").string());
  EXPECT_EQ(fill.exit_code, 0) << fill.output;
  return " --set dem.fill.source=checkpoint --set dem.fill.checkpoint_file=" +
         (dir / "fill.h5.seed-{seed}.checkpoint").string();
}

std::vector<double> as_doubles(std::initializer_list<double> v) { return v; }

TEST(EnsembleFailure, AFailedMemberIsNamedAndTheOthersAreKept) {
  const fs::path dir = scratch_folder("failed_member");
  const std::string resume = fill_seeds_five_and_six(dir);
  const fs::path out = dir / "resumed.h5";
  const Outcome run = run_silo("run " + tiny_dem_scene() + resume + " --seeds 3 --threads 2 -o " + out.string());
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("member 3/3 (seed 7) FAILED"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("1 of 3 members failed (seeds 7)"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("fill.h5.seed-7.checkpoint does not exist"), std::string::npos) << run.output;
  ASSERT_TRUE(fs::exists(out)) << run.output;
  const ResultReader r(out);
  EXPECT_EQ(r.number_attribute("/", "ensemble_members"), 2);
  EXPECT_EQ(r.number_attribute("/", "ensemble_members_failed"), 1);
  EXPECT_EQ(r.read_vector("/ensemble/member_seeds"), as_doubles({5, 6}));
  EXPECT_EQ(r.read_vector("/ensemble/failed_seeds"), as_doubles({7}));
  EXPECT_NE(r.read_text("/ensemble/failures/member_0002").find("seed-7.checkpoint"), std::string::npos);
  EXPECT_EQ(r.string_attribute("/provenance", "failed_seeds"), "7");
  EXPECT_EQ(r.members("/members"), (std::vector<std::string>{"0", "1"}));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".members-"), std::string::npos) << "leftover " << e.path();
}

TEST(EnsembleFailure, AnEnsembleWhoseMembersAllFailWritesNothing) {
  const fs::path dir = scratch_folder("all_failed");
  const std::string resume = fill_seeds_five_and_six(dir);
  const fs::path out = dir / "none.h5";
  const Outcome run =
      run_silo("run " + tiny_dem_scene() + resume + " --seed 8 --seeds 2 --threads 2 -o " + out.string());
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("all 2 members failed; no result written"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("seed-9.checkpoint does not exist"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace silo::test
