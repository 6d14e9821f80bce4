#pragma once
/// Child `silo` processes: ensembles and pipelines run every member or stage in a process of
/// its own, so that HDF5 (not thread-safe in Debian's serial build) and each engine's threads
/// stay isolated, and a failure is contained and reported with its log.
///
/// A parent that is stopped stops its children: SIGTERM, SIGINT or SIGHUP (a scheduler's time
/// limit or cancel, Ctrl-C, a closed terminal) are forwarded to them and waited for
/// (stop_children), and a parent killed outright (SIGKILL) takes them along, since every child
/// asks the kernel for SIGTERM when its parent dies (prctl PR_SET_PDEATHSIG, Linux).
#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace silo::cli {

/// Starts this program with `args` (without argv[0]), stdout and stderr to `log_file`. With
/// `own_process_group` the child leads a process group of its own (its pid), which its own
/// children join, so that one kill(-pid) reaches the whole tree. Throws RunError naming `what`
/// if it cannot start.
pid_t spawn_silo(const std::vector<std::string>& args, const std::filesystem::path& log_file, const std::string& what,
                 bool own_process_group = false);

/// The last `max_chars` characters of a log, for failure messages.
std::string log_tail(const std::filesystem::path& log_file, std::size_t max_chars = 3000);

/// While alive, SIGTERM, SIGINT and SIGHUP no longer end this process: they are recorded for
/// stop_signal() (the handler does nothing else, and interrupts a blocking call with EINTR), so
/// that a parent can stop its children before it ends. The previous handlers come back on
/// destruction.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct Saved;
  Saved* saved_;
};

/// The stop signal received since a StopSignals was installed; 0 if none.
int stop_signal();

/// Thrown by a parent that was asked to stop, once its children are stopped; main() ends the
/// program with that signal (so that its own parent sees it) after the stack is unwound.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, const std::string& what);
  int signal() const { return signal_; }

 private:
  int signal_;
};

/// Sends `signal` to each child (to its whole process group when `groups`), waits up to
/// `grace_seconds` for each to end (and its group to empty), then SIGKILLs what remains; reaps
/// the children.
void stop_children(const std::vector<pid_t>& children, int signal, bool groups, double grace_seconds = 10.0);

/// Runs `count` children, at most `parallel` at a time: `start(i)` starts child i and returns its
/// pid, or -1 when child i needs no process (it is then done); `finished(i, status)` is called
/// as each ends, with its waitpid(2) status. Waits by polling, so that a stop signal arriving
/// between the loop's test and a wait is seen. Returns the stop signal that ended the loop (0:
/// every child ended); the children still running then have been stopped with it. Call it with
/// a StopSignals installed.
int run_children(std::size_t count, int parallel, const std::function<pid_t(std::size_t)>& start,
                 const std::function<void(std::size_t, int)>& finished);

}  // namespace silo::cli
