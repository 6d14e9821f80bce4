#pragma once
/// The runs of a design (design_plan.hpp), each a `silo run` into the design's cache unless its
/// result is there: as child processes, `parallel` at a time, each on one thread (a design's
/// parallelism is its many small runs), or under mpirun / srun in the processes of the MPI ranks
/// (mpi_farm.hpp, run i on rank i mod N), as `silo study` farms its points.
#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "design_plan.hpp"

namespace silo::cli {

struct JobOutcome {
  bool ok = false;
  bool cached = false;  ///< read from the cache, not run
  std::string note;     ///< why it failed
  /// A failed run's result, if it wrote one (an FEM whose discharge did not converge keeps its
  /// filling): moved out of the cache to <out>/failed/, where a design reads its filling.
  std::filesystem::path kept;
};

struct JobsSummary {
  std::vector<JobOutcome> outcomes;  ///< per job (empty on a rank other than 0)
  std::size_t ran = 0, cached = 0, failed = 0;
  bool rank_zero = true;  ///< false on the other ranks of a farm: they have nothing to write
};

JobsSummary run_design_jobs(const DesignPlan& plan, int parallel, bool farm_over_ranks, std::ostream& log);

}  // namespace silo::cli
