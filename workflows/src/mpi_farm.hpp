#pragma once
/// An MPI task farm for independent runs (ensemble members, study points): task i runs on rank
/// i mod N, in that rank's process, and rank 0 gathers every task's report and files. This
/// header names no MPI type, so that only mpi_farm.cpp is compiled against mpi.h; without MPI
/// at build time (SILO_WITH_MPI=OFF) the same functions exist and refuse to farm.
///
/// MPI is initialised at most once per process and finalised once (MPI-3.1, section 8.7), so
/// the world this process joins is process-wide state here too: join() and leave().
#include <cstddef>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace silo::cli::farm {

/// This process's place in a launch by mpirun or srun, read from the launcher's environment
/// before any MPI call: Open MPI sets OMPI_COMM_WORLD_RANK and _SIZE, a PMIx launcher (srun
/// --mpi=pmix) PMIX_RANK, a PMI one (MPICH's hydra, srun --mpi=pmi2) PMI_RANK and PMI_SIZE.
struct LaunchPlace {
  int rank = 0;
  std::optional<int> size;  ///< unknown under PMIx until MPI is initialised
};

/// The launch this process is part of; nothing outside one.
std::optional<LaunchPlace> launch_place();

/// True if `name=value` (an environ entry) is one of the launcher variables launch_place()
/// reads: a child `silo` must not inherit them, or it would take itself for a rank.
bool is_launch_variable(std::string_view environ_entry);

/// True if this build can farm (SILO_WITH_MPI).
bool built_with_mpi();

struct World {
  int rank = 0;
  int size = 1;
};

/// Joins the MPI world (MPI_Init_thread with MPI_THREAD_FUNNELED: only the main thread calls
/// MPI, the engines' OpenMP threads do not) on the first call; the same world afterwards.
/// Throws InputError in a build without MPI, naming the option that enables it.
const World& join();

/// Ends MPI if this process joined it and returns `exit_code`. After a failure (`failed`) on a
/// rank whose peers may still wait for it (its part of a farm not finished: a rank 0 that
/// failed before gathering, a rank that failed before sending), MPI_Abort ends every rank with
/// `exit_code` instead of leaving them blocked (MPI-3.1, 8.7: MPI_Finalize is collective).
int leave(int exit_code, bool failed);

/// What one task reports: whether it succeeded, why not, a few numbers (a run's cost), and
/// the files it wrote (absolute paths on the rank that ran it; on rank 0, after gathering,
/// where the copies are).
struct TaskReport {
  bool ok = false;
  std::string note;
  std::vector<double> numbers;
  std::vector<std::filesystem::path> files;
};

/// The files in `dir` whose names begin with `stem` followed by a dot (a run's result, its
/// log, the XDMF beside it, its checkpoint: run_007.h5, run_007.log, run_007.xmf, ...).
std::vector<std::filesystem::path> files_of(const std::filesystem::path& dir, const std::string& stem);

/// Runs on the calling rank the task of that index and reports it. It must not throw for a
/// failure of the task itself (report it), and the names of the files it writes must differ
/// between tasks (they meet in one folder on rank 0).
using TaskRunner = std::function<TaskReport(std::size_t task)>;

/// Rank that runs task `task` of a farm over `ranks` ranks: round robin, a static assignment
/// of independent tasks of similar cost.
inline int rank_of_task(std::size_t task, int ranks) {
  return static_cast<int>(task % static_cast<std::size_t>(ranks));
}

/// The folder a rank of a farm works in: on rank 0 `gather_dir` itself (where the others' files
/// arrive), on another rank a fresh folder under TMPDIR named by `tag`, the rank and the pid (its
/// files travel to rank 0 as messages, so it need not be shared), removed with this object.
class RankFolder {
 public:
  RankFolder(const World& world, const std::filesystem::path& gather_dir, const std::string& tag);
  ~RankFolder();
  RankFolder(const RankFolder&) = delete;
  RankFolder& operator=(const RankFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  bool owned_ = false;
};

/// Runs tasks 0..tasks-1 over the world's ranks (each its own, in order), then sends every
/// report and its files to rank 0, which writes the files of the other ranks' tasks into
/// `gather_dir` under their file names. Returns the `tasks` reports, in task order, on rank
/// 0, and nothing on the other ranks. A task that failed on one rank leaves the others alone.
std::vector<TaskReport> run_tasks_over_ranks(std::size_t tasks, const TaskRunner& run,
                                             const std::filesystem::path& gather_dir, std::ostream& log);

}  // namespace silo::cli::farm
