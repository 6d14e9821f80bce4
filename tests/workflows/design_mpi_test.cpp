// `silo design` under mpirun (workflows/src/design_jobs.hpp): the runs of a design shared over
// 2 ranks give the table of the single-process design, value for value, and the other rank
// leaves no folder behind. Registered with the MPI tests (tests/workflows/CMakeLists.txt).
#include <fstream>
#include <sstream>

#include "silo_process.hpp"

namespace fs = std::filesystem;

namespace silo::test {
namespace {

std::string text_of(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(MpiFarm, DesignRunsOverRanksGiveTheSingleProcessTable) {
  const fs::path dir = scratch_folder("design");
  const std::string design = "design " + (source_dir() / "data/design/table1_sand.toml").string() +
                             " --set design.slenderness=[1.0,2.5] --set design.hopper_half_angles=[0,30]"
                             " --set design.outlet_widths=[1.0] --set design.outlet_eccentricities=[0]"
                             " --set design.uncertainty.se_phi_w=0"
                             " --set design.uncertainty.se_k=0 --set design.uncertainty.se_janbu_number=0 -o ";
  const Outcome single = run_silo(design + (dir / "single").string() + " --threads 2");
  ASSERT_EQ(single.exit_code, 0) << single.output;
  const fs::path tmp = dir / "tmp";
  fs::create_directories(tmp);
  const Outcome farmed = run_command("TMPDIR=" + tmp.string() + " " + SILO_MPIEXEC + " -n 2 " + SILO_MPIEXEC_PREFLAGS +
                                     " " + SILO_EXECUTABLE + " " + design + (dir / "mpi").string());
  ASSERT_EQ(farmed.exit_code, 0) << farmed.output;
  EXPECT_NE(farmed.output.find("24 runs over 2 MPI ranks"), std::string::npos) << farmed.output;
  for (const char* f : {"design.csv", "uncertainty.csv"})
    EXPECT_EQ(text_of(dir / "single" / f), text_of(dir / "mpi" / f)) << f;
  EXPECT_TRUE(fs::is_empty(tmp)) << "a rank left its folder in " << tmp;
}

}  // namespace
}  // namespace silo::test
