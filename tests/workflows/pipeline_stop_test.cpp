// A stopped pipeline stops its stage (workflows/src/child_run.hpp): SIGTERM is forwarded to the
// stage's process group and waited for, SIGKILL takes the stage along through the children's
// parent-death signal, and a second pipeline on the same folder waits for the live writer of a
// stage (its lock, workflows/src/stage_cache.hpp) instead of computing it again. The stage is
// the tiny two-member DEM filling of data/pipelines/ci.toml (about 2 s).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("silo_stop_" + std::to_string(getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A pipeline of the one DEM filling stage, without the report (not what is tested here).
fs::path write_pipeline(const fs::path& dir) {
  const fs::path p = dir / "p.toml";
  std::ofstream(p)
      << "[scene]\nkind = \"pipeline\"\nname = \"stop\"\n[pipeline]\nreport = false\n[pipeline.quick]\n"
      << "dem_fill = \"" << (fs::path(SILO_SOURCE_DIR) / "data/exercises/ex2_fill_dem.toml").string() << "\"\n"
      << "dem_fill_set = [\"dem.particles.count=400\", \"dem.particles.diameter=0.5\", "
         "\"dem.fill.band_height=2.0\", \"dem.probes.average_samples=10\", \"geometry.outlet_width=3.0\"]\n"
      << "dem_fill_seeds = 2\n";
  return p;
}

// `silo pipeline P -o OUT --threads 2` in the background, its output to `log`.
pid_t start_pipeline(const fs::path& pipeline, const fs::path& out, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    execl(SILO_EXECUTABLE, SILO_EXECUTABLE, "pipeline", pipeline.c_str(), "-o", out.c_str(), "--threads", "2",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Processes (not zombies: their command line is empty) whose command line names `text`. A
// process may end while /proc is read: its entry vanishes, or reading its cmdline fails with
// ESRCH (which the stream throws); it is then not running, and not counted.
int processes_naming(const std::string& text) {
  int n = 0;
  std::error_code ec;
  for (fs::directory_iterator it("/proc", ec), end; !ec && it != end; it.increment(ec)) {
    const std::string pid = it->path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos || pid == std::to_string(getpid())) continue;
    std::string cmd;
    try {
      std::ifstream in(it->path() / "cmdline");
      cmd.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    } catch (const std::exception&) {
      continue;
    }
    if (cmd.find(text) != std::string::npos) ++n;
  }
  return n;
}

bool within(double seconds, const std::function<bool()>& condition) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return condition();
}

std::string read(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Both members of the stage run: their result files lie in the stage's work folder in OUT/cache.
bool members_running(const fs::path& out) { return processes_naming((out / "cache").string() + "/.dem_fill-") >= 2; }

// No process of the stopped pipeline is left within 3 s, and none was left to finish the stage as
// an orphan: the stage takes about 2 s, so an orphan would either still run at 3 s or have
// written its result by then; so no stage result and no member folder at 3 s either.
void expect_nothing_left(const fs::path& out) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  EXPECT_TRUE(within(3, [&] { return processes_naming(out.string()) == 0; })) << processes_naming(out.string());
  std::this_thread::sleep_until(end);
  EXPECT_EQ(processes_naming(out.string()), 0);
  for (const auto& e : fs::directory_iterator(out / "cache")) {
    EXPECT_EQ(e.path().filename().string().find(".members-"), std::string::npos) << e.path();
    EXPECT_NE(e.path().extension(), ".h5") << "a stage result written after the pipeline was stopped: " << e.path();
  }
}

int run_to_end(const fs::path& pipeline, const fs::path& out, const fs::path& log) {
  int status = 0;
  waitpid(start_pipeline(pipeline, out, log), &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(PipelineStop, TermStopsTheStageAndAConcurrentRerunWaitsForTheLiveWriter) {
  const fs::path dir = scratch("term");
  const fs::path pipeline = write_pipeline(dir), out = dir / "out";
  const pid_t first = start_pipeline(pipeline, out, dir / "first.log");
  ASSERT_TRUE(within(60, [&] { return members_running(out); })) << read(dir / "first.log");
  kill(first, SIGTERM);
  int status = 0;
  waitpid(first, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status << "\n" << read(dir / "first.log");
  expect_nothing_left(out);
  EXPECT_NE(read(dir / "first.log").find("stopped by signal 15"), std::string::npos) << read(dir / "first.log");

  // A rerun computes the stage; a third pipeline started meanwhile waits for it, then reuses it.
  const pid_t second = start_pipeline(pipeline, out, dir / "second.log");
  ASSERT_TRUE(within(60, [&] { return members_running(out); })) << read(dir / "second.log");
  EXPECT_EQ(run_to_end(pipeline, out, dir / "third.log"), 0) << read(dir / "third.log");
  waitpid(second, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read(dir / "second.log");
  EXPECT_NE(read(dir / "second.log").find("dem_fill       done"), std::string::npos) << read(dir / "second.log");
  const std::string third = read(dir / "third.log");
  EXPECT_NE(third.find("stage dem_fill is being computed by another silo (pid " + std::to_string(second)),
            std::string::npos)
      << third;
  EXPECT_NE(third.find("dem_fill       cached"), std::string::npos) << third;
  EXPECT_TRUE(fs::exists(out / "dem_fill.h5"));
}

TEST(PipelineStop, KillTakesTheStageAlongAndARerunFinishesIt) {
  const fs::path dir = scratch("kill");
  const fs::path pipeline = write_pipeline(dir), out = dir / "out";
  const pid_t first = start_pipeline(pipeline, out, dir / "first.log");
  ASSERT_TRUE(within(60, [&] { return members_running(out); })) << read(dir / "first.log");
  kill(first, SIGKILL);
  waitpid(first, nullptr, 0);
  expect_nothing_left(out);
  EXPECT_EQ(run_to_end(pipeline, out, dir / "rerun.log"), 0) << read(dir / "rerun.log");
  EXPECT_NE(read(dir / "rerun.log").find("dem_fill       done"), std::string::npos) << read(dir / "rerun.log");
  EXPECT_TRUE(fs::exists(out / "dem_fill.h5"));
}

}  // namespace
