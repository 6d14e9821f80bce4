#pragma once
/// Seed ensembles: `silo run SCENE --seeds N` runs N realisations (seeds s, s+1, ...) as child
/// processes, in parallel where cores allow, or under mpirun / srun in the processes of the MPI
/// ranks (mpi_farm.hpp), and writes one result holding every member and the mean and band of
/// every profile, series and scalar (the scatter is measured, not guessed). The result is the
/// same either way, member for member. A member that fails is named in the log and in the
/// result (/ensemble/failed_seeds, /ensemble/failures/member_<i>), the others are kept, and the
/// run ends with the failure (exit status 1); /ensemble/member_seeds gives the seed of each
/// /members/<i>.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "runners.hpp"
#include "silo/core/result_store.hpp"

namespace silo::cli {

struct EnsembleBand {
  double lower = 0.05;  ///< quantile of the lower band edge
  double upper = 0.95;  ///< quantile of the upper band edge
};

/// Quantile with linear interpolation between order statistics (Hyndman & Fan 1996, type 7,
/// the default of R and numpy). `values` must not be empty.
double quantile(std::vector<double> values, double q);

/// Writes into `out`: /members/<i>/{provenance,scalars,profiles,series} of each member file;
/// for every curve group (a group under /profiles or /series holding an abscissa "z" or "t"),
/// the abscissa and, for every other dataset D of the same length, D (the mean), D_std,
/// D_p05 and D_p95 (quantiles of the band); members whose abscissae differ are interpolated
/// linearly onto a common grid over the range all members cover. /scalars/<name> is the mean,
/// with <name>_std, <name>_p05, <name>_p95 beside it and /ensemble/scalars/<name> the values.
void aggregate_members(const std::vector<std::filesystem::path>& members, ResultWriter& out,
                       const EnsembleBand& band = {});

/// Members run at once for `seeds` members on `threads` threads: min(seeds, threads), at least 1.
inline int ensemble_jobs(int seeds, int threads) { return std::max(1, std::min(seeds, threads)); }
/// Engine threads of each member (a DEM checkpoint can only be resumed with the same count).
inline int ensemble_threads_per_member(int seeds, int threads) {
  return std::max(1, threads / ensemble_jobs(seeds, threads));
}

/// Runs the ensemble of `scene` (read from `scene_path`) and writes ctx.output (on rank 0 of a
/// farm; the other ranks run their members and send them there).
int run_ensemble(const std::filesystem::path& scene_path, const Scene& scene, const RunContext& ctx);

}  // namespace silo::cli
