#pragma once
/// `silo design DESIGN.toml [-o DIR]`: a family of silos with one calibrated material. Every
/// case of the swept geometry runs the FEM filling (and discharge) and the EN 1991-4 and
/// slice-method loads, each a cached child `silo run` (design_plan.hpp, design_jobs.hpp); the
/// table, the envelopes, the uncertainty of the calibrated parameters and the report land in
/// DIR (design_output.hpp, workflows/plots/design_report.py). docs/design.md is the guide.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "silo/core/scene.hpp"

namespace silo::cli {

struct DesignOptions {
  std::filesystem::path scene;
  std::filesystem::path output_dir;    ///< empty: results/<scene.name>
  std::vector<std::string> overrides;  ///< --set KEY=VALUE on the design scene
  int parallel = 2;                    ///< runs at once (child processes of one thread each)
  bool farm_over_ranks = false;        ///< under mpirun / srun: the runs go to the ranks
  std::string command;
};

/// Runs the design; exit status 0, or 1 when a run failed (the table says which).
int run_design(const DesignOptions& options, std::ostream& log);

/// What `silo check` does with a design scene: every check of run_design, nothing written.
void check_design_scene(const Scene& scene);

}  // namespace silo::cli
