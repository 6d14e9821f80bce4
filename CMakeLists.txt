cmake_minimum_required(VERSION 3.25)
project(silo VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Silo wall pressures by DEM-calibrated plane-strain FEM, validated by DEM")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SILO_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(SILO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SILO_BUILD_BENCH "Build the benchmarks in bench/" ON)

# ccache with this checkout as its base directory: ccache then rewrites the absolute paths under it
# (the source file, -I of the sources and of build/generated) to paths relative to the compiler's
# working directory before hashing, so that a clone in another folder hits the cache of the first
# (ccache manual, "Compiling in different directories"). A Release build has no -g, so the
# working directory is not hashed (hash_dir applies to debug info only); a -g build in another
# folder still misses unless it adds -fdebug-prefix-map or CCACHE_NOHASHDIR=1.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(silo_ccache ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${silo_ccache})
  set(CMAKE_C_COMPILER_LAUNCHER ${silo_ccache})
endif()

# Warnings for our own targets only (third-party headers are SYSTEM includes).
add_library(silo_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports false positives inside libstdc++'s std::string operator+
# (GCC bug 105651), which would bury real warnings.
target_compile_options(silo_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion -Wno-restrict)
if(SILO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(SUNDIALS REQUIRED COMPONENTS cvode kinsol ida nvecserial)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Ceres REQUIRED)
find_package(OpenMP REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# MPI for the task farm of ensembles and studies (workflows/src/mpi_farm.hpp): on where an MPI
# (Debian: libopenmpi-dev) is installed. Without it silo builds and runs as one process, and
# refuses to farm under mpirun.
find_package(MPI COMPONENTS C QUIET)
option(SILO_WITH_MPI "Share ensemble members and study points over the ranks of mpirun / srun" ${MPI_C_FOUND})
if(SILO_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
endif()
message(STATUS "silo: MPI task farm ${SILO_WITH_MPI}")

# Git commit for provenance; re-read at every build so results name the code that made them.
set(SILO_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(silo_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${SILO_GENERATED_DIR}/silo/git_commit.hpp
          -P ${CMAKE_SOURCE_DIR}/core/git_commit.cmake
  BYPRODUCTS ${SILO_GENERATED_DIR}/silo/git_commit.hpp)

# A module library silo_<name>, its alias silo::<name> and its public headers under
# <name>/include (docs/architecture.md "Modules").
function(silo_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  add_library(silo_${name} ${ARG_SOURCES})
  add_library(silo::${name} ALIAS silo_${name})
  target_include_directories(silo_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
endfunction()

add_subdirectory(core)
add_subdirectory(dem)
add_subdirectory(fem)
add_subdirectory(calibration)
add_subdirectory(workflows)

if(SILO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SILO_BUILD_BENCH)
  add_subdirectory(bench)
endif()
