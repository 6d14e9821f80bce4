#pragma once
/// The verbs of `silo` and what they share. Each engine's runner turns a validated Scene into
/// a result file; it throws InputError (exit 2) for bad input and RunError (exit 1) for a run
/// that failed, and never leaves a partial result (ResultWriter commits only at the end).
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "silo/core/result_store.hpp"
#include "silo/core/scene.hpp"
#include "silo/core/scene_record.hpp"  // write_scene_group: every runner's /scene

namespace silo::cli {

struct RunContext {
  std::filesystem::path output;  ///< result file to write
  int threads = 1;
  bool threads_forced = false;         ///< --threads given: use exactly that many
  std::optional<std::uint64_t> seed;   ///< --seed overrides the scene's scene.seed
  int seeds = 1;                       ///< ensemble members (--seeds N)
  std::string command;                 ///< the command line, for provenance
  std::ostream* log = nullptr;         ///< progress and notes (stderr)
  std::vector<std::string> overrides;  ///< --set KEY=VALUE, applied on top of the scene file
  bool no_plot = false;                ///< --no-plot: results only
  bool check_only = false;             ///< `silo check`: validate everything, run nothing
  /// Launched by mpirun or srun: ensemble members go to the ranks, each run in its rank's
  /// process (workflows/src/mpi_farm.hpp), instead of to child processes.
  bool farm_over_ranks = false;
  /// --engine: the DEM engine of a dem scene, "builtin" (dem/) or "lammps" (Debian's lmp,
  /// run_lammps.cpp); --ranks: LAMMPS' MPI ranks (mpirun -np N when N > 1).
  std::string engine = "builtin";
  int ranks = 1;
};

/// The schema of every module (core, dem, fem, ...), built once.
const Schema& full_schema();

/// Runs a scene by the runner of its kind (below) and writes ctx.output; refuses a pipeline
/// scene (it runs with `silo pipeline`) and a kind without a runner.
int run_scene_of_its_kind(const Scene& scene, const RunContext& ctx);

/// Scene kinds: "analytic" is in workflows; others belong to their engine's runner.
int run_analytic_scene(const Scene& scene, const RunContext& ctx);
int run_dem_scene(const Scene& scene, const RunContext& ctx);
/// A dem scene run by LAMMPS (`--engine lammps`): the input written, lmp run in RESULT.lammps/
/// beside the result, its dumps read back and reduced by the built-in engine's probes.
int run_lammps_scene(const Scene& scene, const RunContext& ctx);
int run_fem_scene(const Scene& scene, const RunContext& ctx);
int run_calibration_scene(const Scene& scene, const RunContext& ctx);

/// Plots through Debian's python3 + matplotlib (script embedded at build time).
/// Returns false (and logs why) if python3 or matplotlib is missing: the result stays valid.
bool plot_profiles(const std::filesystem::path& result, const std::filesystem::path& png, std::ostream& log);

/// The discharge plots of a DEM result (single run or ensemble): RESULT_velocity.png,
/// RESULT_pressure.png and RESULT_flow_rate.png beside RESULT.h5 (workflows/plots/plot_discharge.py).
/// Returns false (and logs why) if the plotting failed: the result stays valid.
bool plot_discharge(const std::filesystem::path& result, std::ostream& log);

}  // namespace silo::cli
