#include "child_run.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "mpi_farm.hpp"
#include "silo/core/error.hpp"
#include "silo/core/text_file.hpp"

extern char** environ;

namespace silo::cli {

pid_t spawn_silo(const std::vector<std::string>& args, const std::filesystem::path& log_file, const std::string& what,
                 bool own_process_group) {
  // argv[0] names the binary; the image executed is the running one's, /proc/self/exe, which
  // stays valid after its file is replaced or deleted (a rebuild during a long pipeline: its
  // path then reads "... (deleted)" and would not execute; proc(5)).
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  std::vector<std::string> all = {self};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The environment without the MPI launcher's rank variables: a child of a rank (a pipeline's
  // stage on rank 0 of mpirun) is a process of its own, not another rank, and must not join
  // the world of its parent (mpi_farm.hpp).
  std::vector<char*> envp;
  for (char** e = environ; *e != nullptr; ++e)
    if (!farm::is_launch_variable(*e)) envp.push_back(*e);
  envp.push_back(nullptr);
  const int log = open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0)
    throw RunError(
        fmt::format("cannot start {}: cannot write its log {}: {}", what, log_file.string(), std::strerror(errno)));
  const pid_t parent = getpid();
  // fork + exec rather than posix_spawn, which cannot ask for the parent-death signal. Between
  // the two only async-signal-safe calls (POSIX.1-2017, 2.4.3): the parent may have threads.
  const pid_t pid = fork();
  if (pid == 0) {
    if (own_process_group) setpgid(0, 0);
    // SIGTERM when the parent dies, however it dies (prctl(2)); kept across execve. A parent
    // that died before the call is not noticed by it: compare with the pid before the fork.
    if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent) _exit(127);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    if (dup2(log, STDOUT_FILENO) < 0 || dup2(log, STDERR_FILENO) < 0) _exit(127);
    execve("/proc/self/exe", argv.data(), envp.data());
    _exit(127);
  }
  const int fork_errno = errno;
  close(log);
  if (pid < 0) throw RunError(fmt::format("cannot start {}: {}", what, std::strerror(fork_errno)));
  if (own_process_group) setpgid(pid, pid);  // in both, so that the group exists when either returns
  return pid;
}

std::string log_tail(const std::filesystem::path& log_file, std::size_t max_chars) {
  const std::string s = read_text_file(log_file).value_or("");
  return s.size() > max_chars ? "..." + s.substr(s.size() - max_chars) : s;
}

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void record_stop_signal(int sig) { g_stop_signal = sig; }

constexpr int kStopSignals[] = {SIGTERM, SIGINT, SIGHUP};

}  // namespace

struct StopSignals::Saved {
  struct sigaction old[std::size(kStopSignals)];
};

StopSignals::StopSignals() : saved_(new Saved) {
  g_stop_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = record_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking wait returns with EINTR and the caller looks
  for (std::size_t i = 0; i < std::size(kStopSignals); ++i) sigaction(kStopSignals[i], &sa, &saved_->old[i]);
}

StopSignals::~StopSignals() {
  for (std::size_t i = 0; i < std::size(kStopSignals); ++i) sigaction(kStopSignals[i], &saved_->old[i], nullptr);
  delete saved_;
}

int stop_signal() { return g_stop_signal; }

Interrupted::Interrupted(int signal, const std::string& what)
    : std::runtime_error(fmt::format("{}: stopped by signal {} ({})", what, signal, strsignal(signal))),
      signal_(signal) {}

void stop_children(const std::vector<pid_t>& children, int signal, bool groups, double grace_seconds) {
  for (const pid_t c : children) kill(groups ? -c : c, signal);
  std::vector<bool> reaped(children.size(), false);
  // Done: the child reaped and, for a group, no process left in it (kill(2) with signal 0).
  const auto done = [&](std::size_t i) {
    if (!reaped[i]) {
      const pid_t w = waitpid(children[i], nullptr, WNOHANG);
      reaped[i] = w == children[i] || (w < 0 && errno == ECHILD);
    }
    return reaped[i] && (!groups || kill(-children[i], 0) != 0);
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_seconds);
  for (;;) {
    bool all = true;
    for (std::size_t i = 0; i < children.size(); ++i) all = done(i) && all;
    if (all) return;
    if (std::chrono::steady_clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (std::size_t i = 0; i < children.size(); ++i) {
    if (done(i)) continue;
    kill(groups ? -children[i] : children[i], SIGKILL);
    if (!reaped[i]) waitpid(children[i], nullptr, 0);
  }
}

int run_children(std::size_t count, int parallel, const std::function<pid_t(std::size_t)>& start,
                 const std::function<void(std::size_t, int)>& finished) {
  struct Running {
    pid_t pid;
    std::size_t index;
  };
  std::vector<Running> running;
  std::size_t next = 0;
  while ((next < count || !running.empty()) && !stop_signal()) {
    while (next < count && static_cast<int>(running.size()) < parallel) {
      pid_t pid = -1;
      try {
        pid = start(next);
      } catch (...) {  // a child that cannot start: the running ones are stopped, not orphaned
        std::vector<pid_t> left;
        for (const auto& r : running) left.push_back(r.pid);
        stop_children(left, SIGTERM, false);
        throw;
      }
      if (pid > 0) running.push_back({pid, next});
      ++next;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid == 0 || (pid < 0 && errno == EINTR)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    if (pid < 0) break;
    const auto it = std::find_if(running.begin(), running.end(), [&](const Running& r) { return r.pid == pid; });
    if (it == running.end()) continue;
    const std::size_t index = it->index;
    running.erase(it);
    // A child ended by the stop (the signal reaches a pipeline stage's whole group) is no failure.
    if (stop_signal()) break;
    finished(index, status);
  }
  std::vector<pid_t> left;
  for (const auto& r : running) left.push_back(r.pid);
  const int sig = stop_signal();
  if (!left.empty()) stop_children(left, sig ? sig : SIGTERM, false);
  return sig;
}

}  // namespace silo::cli
