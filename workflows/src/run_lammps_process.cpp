#include "run_lammps_process.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <ostream>
#include <sstream>
#include <vector>

#include "child_run.hpp"
#include "silo/core/error.hpp"

namespace silo::cli {

namespace fs = std::filesystem;

fs::path find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path p = fs::path(dir.empty() ? "." : dir) / name;
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return {};
}

namespace {

std::vector<std::string> command_line(const fs::path& lmp, const std::string& input, const std::string& log_file,
                                      int ranks) {
  std::vector<std::string> args;
  if (ranks > 1) {
    const fs::path mpirun = find_on_path("mpirun");
    if (mpirun.empty())
      throw RunError(fmt::format("--ranks {}: mpirun is not on PATH; install the Debian package openmpi-bin", ranks));
    args = {mpirun.string(), "--oversubscribe", "-np", std::to_string(ranks)};
    if (::geteuid() == 0) args.push_back("--allow-run-as-root");  // CI containers run as root
  }
  args.insert(args.end(), {lmp.string(), "-nocite", "-in", input, "-log", log_file});
  return args;
}

// fork + exec in `work`, output to `out`; returns the waitpid status.
int run_in(const fs::path& work, const std::vector<std::string>& args, const fs::path& out) {
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw RunError("cannot start LAMMPS: fork failed");
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // LAMMPS ends with silo, however silo ends
    if (::getppid() != parent) ::_exit(127);
    if (::chdir(work.c_str()) != 0) ::_exit(127);
    const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) ::_exit(127);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::setenv("OMP_NUM_THREADS", "1", 1);  // one thread a rank: the ranks are the parallelism
    ::setenv("OMPI_MCA_rmaps_base_oversubscribe", "1", 1);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw RunError("cannot wait for LAMMPS");
  return status;
}

}  // namespace

void run_lammps_process(const fs::path& work, const std::string& input, const std::string& log_file, int ranks,
                        std::ostream& log) {
  const fs::path lmp = find_on_path("lmp");
  if (lmp.empty())
    throw RunError(
        "--engine lammps: the LAMMPS executable lmp is not on PATH; install the Debian package lammps "
        "(apt-get install lammps)");
  const std::vector<std::string> args = command_line(lmp, input, log_file, ranks);
  std::string shown;
  for (const auto& a : args) shown += (shown.empty() ? "" : " ") + a;
  log << fmt::format("lammps: {} (in {})\n", shown, work.string());
  const fs::path out = fs::absolute(work / "lammps.out");
  const int status = run_in(work, args, out);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw RunError(fmt::format("LAMMPS failed ({}); the end of {}:\n{}",
                               WIFEXITED(status) ? fmt::format("exit status {}", WEXITSTATUS(status))
                                                 : fmt::format("signal {}", WTERMSIG(status)),
                               out.string(), log_tail(out)));
}

std::string lammps_version(const fs::path& log_file) {
  std::ifstream in(log_file);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("LAMMPS (", 0) == 0) return line;
  return {};
}

}  // namespace silo::cli
