#pragma once
/// `silo study SCENE`: the speed-accuracy trade of a scene's knobs. Each knob is swept one at a
/// time (values listed from the cheapest to the most accurate, the others at their most
/// accurate value); the reference is the run with every knob at its most accurate value. Each
/// run's cost is its wall time and its error the relative RMS difference of its wall normal
/// pressure profile from the reference's over the height both cover. Writes a table (Markdown
/// and CSV) and a plot of error against cost with the Pareto front marked.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace silo::cli {

struct Knob {
  std::string key;                  ///< scene key, e.g. fem.mesh.ny
  std::vector<std::string> values;  ///< cheapest first, most accurate last
};

/// Parses "KEY=v1,v2,v3" (throws InputError naming the argument).
Knob parse_knob(const std::string& spec);

/// Knobs studied when none are given, by scene kind (empty for kinds with no default).
std::vector<Knob> default_knobs(const std::string& kind);

struct StudyOptions {
  std::filesystem::path scene;
  std::vector<Knob> knobs;
  std::vector<std::string> overrides;  ///< --set applied to every run
  std::string profile;                 ///< profile group under /profiles; empty: the first filled one
  std::filesystem::path output_dir;    ///< empty: results/<scene.name>_study
  int threads = 1;
  int repeats = 1;  ///< runs per point; the cost is the fastest (least disturbed)
  /// Launched by mpirun or srun: point i runs on rank i mod N, in that rank's process
  /// (mpi_farm.hpp), and rank 0 writes the table; otherwise each run is a child process.
  bool farm_over_ranks = false;
};

/// Relative RMS difference of profile (z, p) from (zr, pr) over their common height range.
double relative_rms_difference(const std::vector<double>& z, const std::vector<double>& p,
                               const std::vector<double>& zr, const std::vector<double>& pr);

/// Indices of the points on the Pareto front of (cost, error): no other point is at most as
/// costly and at most as wrong, and strictly better in one.
std::vector<std::size_t> pareto_front(const std::vector<double>& cost, const std::vector<double>& error);

int run_study(const StudyOptions& options, std::ostream& log);

}  // namespace silo::cli
