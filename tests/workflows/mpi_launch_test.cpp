// How `silo` knows it was launched by mpirun or srun, and which child variables it drops
// (workflows/src/mpi_farm.hpp); built with or without MPI.
#include <cstdlib>

#include <gtest/gtest.h>

#include "mpi_farm.hpp"
#include "silo/core/error.hpp"

namespace silo::cli::farm {
namespace {

// Sets the launcher variables of one test and restores the environment after it.
class LaunchEnvironment : public ::testing::Test {
 protected:
  void SetUp() override { clear(); }
  void TearDown() override { clear(); }
  static void clear() {
    for (const char* v : {"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
      unsetenv(v);
  }
};

TEST_F(LaunchEnvironment, OutsideALaunchThereIsNoPlace) { EXPECT_FALSE(launch_place().has_value()); }

TEST_F(LaunchEnvironment, OpenMpiGivesRankAndSize) {
  setenv("OMPI_COMM_WORLD_RANK", "3", 1);
  setenv("OMPI_COMM_WORLD_SIZE", "8", 1);
  const auto place = launch_place();
  ASSERT_TRUE(place.has_value());
  EXPECT_EQ(place->rank, 3);
  EXPECT_EQ(place->size, 8);
}

TEST_F(LaunchEnvironment, PmixGivesTheRankOnly) {
  setenv("PMIX_RANK", "0", 1);
  const auto place = launch_place();
  ASSERT_TRUE(place.has_value());
  EXPECT_EQ(place->rank, 0);
  EXPECT_FALSE(place->size.has_value());
}

TEST_F(LaunchEnvironment, AMalformedRankIsRefusedByName) {
  setenv("PMI_RANK", "two", 1);
  try {
    launch_place();
    FAIL() << "PMI_RANK=two accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("PMI_RANK=two"), std::string::npos) << e.what();
  }
}

TEST(LaunchVariables, OnlyTheRankAndSizeVariablesAreDroppedFromChildren) {
  for (const char* v : {"OMPI_COMM_WORLD_RANK=1", "OMPI_COMM_WORLD_SIZE=2", "PMIX_RANK=0", "PMI_RANK=0", "PMI_SIZE=4"})
    EXPECT_TRUE(is_launch_variable(v)) << v;
  for (const char* v : {"OMPI_COMM_WORLD_RANKS=1", "OMPI_MCA_btl=self", "PATH=/usr/bin", "PMIX_RANK", "XPMI_RANK=0"})
    EXPECT_FALSE(is_launch_variable(v)) << v;
}

TEST(LaunchVariables, TasksGoRoundRobin) {
  EXPECT_EQ(rank_of_task(0, 3), 0);
  EXPECT_EQ(rank_of_task(4, 3), 1);
  EXPECT_EQ(rank_of_task(5, 1), 0);
}

}  // namespace
}  // namespace silo::cli::farm
