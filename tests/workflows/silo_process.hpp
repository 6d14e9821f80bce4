#pragma once
// The `silo` program run as a user runs it, for the tests of the ensemble and the MPI farm:
// its exit status and everything it printed, and the comparison of two results' members.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "silo/core/error.hpp"
#include "silo/core/result_store.hpp"

namespace silo::test {

struct Outcome {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs a shell command line and collects what it printed; `command` is run by /bin/sh.
inline Outcome run_command(const std::string& command) {
  Outcome o;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return o;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) o.output += buf.data();
  const int status = pclose(p);
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

inline Outcome run_silo(const std::string& args) { return run_command(std::string(SILO_EXECUTABLE) + " " + args); }

inline std::filesystem::path source_dir() { return std::filesystem::path(SILO_SOURCE_DIR); }

// A fresh folder of this test process.
inline std::filesystem::path scratch_folder(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("silo_farm_" + std::to_string(getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// Scalars that measure the run's time, not its physics: they differ between any two runs.
inline const std::set<std::string>& timing_scalars() {
  static const std::set<std::string> names = {"wall_time_s", "simulation_time_s", "simulation_cpu_s",
                                              "ns_per_particle_step"};
  return names;
}

// Same bits, NaN included (a NaN equals nothing, not even itself).
inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Expects the object `path` (a group with everything under it, or a dataset) to be the same
// in both files: the same names, datasets of the same bits, the same attributes; the timing
// scalars (timing_scalars) are left out.
inline void expect_same_tree(const ResultReader& a, const ResultReader& b, const std::string& path) {
  ASSERT_TRUE(b.exists(path)) << b.path() << " lacks " << path;
  EXPECT_EQ(a.attributes_as_text(path), b.attributes_as_text(path)) << path;
  if (a.is_group(path)) {
    ASSERT_TRUE(b.is_group(path)) << path;
    ASSERT_EQ(a.members(path), b.members(path)) << path;
    for (const auto& m : a.members(path)) {
      if (path.size() >= 8 && path.compare(path.size() - 8, 8, "/scalars") == 0 && timing_scalars().count(m)) continue;
      expect_same_tree(a, b, path + "/" + m);
    }
    return;
  }
  try {
    EXPECT_TRUE(same_bits(a.read_vector(path), b.read_vector(path))) << path;
  } catch (const InputError&) {  // not numbers: a text
    EXPECT_EQ(a.read_text(path), b.read_text(path)) << path;
  }
}

}  // namespace silo::test
