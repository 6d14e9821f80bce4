// The only translation unit compiled against mpi.h (mpi_farm.hpp). Messages: every report is
// one message of tag kReportTag (its task, outcome, numbers and the names and sizes of its
// files), followed by the bytes of each file, in order, in messages of tag kFileTag of at most
// kChunkBytes each (an MPI count is an int). Messages between one pair of ranks on one
// communicator arrive in the order they were sent (MPI-3.1, 3.5, "order"), so rank 0 takes a
// report from whichever rank sends first and then that rank's files.
#include "mpi_farm.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <ostream>

#include <fmt/format.h>

#include "silo/core/assert.hpp"
#include "silo/core/error.hpp"

#ifndef SILO_WITH_MPI
#define SILO_WITH_MPI 0
#endif
#if SILO_WITH_MPI
#include <mpi.h>
#endif

namespace fs = std::filesystem;

namespace silo::cli::farm {

namespace {

// The launcher variables launch_place() reads (mpi_farm.hpp), rank first.
constexpr std::string_view kRankVariables[] = {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"};
constexpr std::string_view kSizeVariables[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"};

std::optional<int> integer_variable(std::string_view name) {
  const char* v = std::getenv(std::string(name).c_str());
  if (v == nullptr || *v == '\0') return std::nullopt;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  if (*end != '\0' || n < 0 || n > 1 << 24)
    throw InputError(fmt::format("environment variable {}={}: expected an MPI rank or size (0 .. 2^24)", name, v));
  return static_cast<int>(n);
}

}  // namespace

std::optional<LaunchPlace> launch_place() {
  std::optional<LaunchPlace> place;
  for (const auto name : kRankVariables)
    if (const auto r = integer_variable(name)) {
      place = LaunchPlace{*r, std::nullopt};
      break;
    }
  if (!place) return std::nullopt;
  for (const auto name : kSizeVariables)
    if (const auto s = integer_variable(name)) {
      place->size = *s;
      break;
    }
  return place;
}

bool is_launch_variable(std::string_view entry) {
  const auto named = [&](std::string_view name) {
    return entry.size() > name.size() && entry.substr(0, name.size()) == name && entry[name.size()] == '=';
  };
  return std::any_of(std::begin(kRankVariables), std::end(kRankVariables), named) ||
         std::any_of(std::begin(kSizeVariables), std::end(kSizeVariables), named);
}

RankFolder::RankFolder(const World& world, const fs::path& gather_dir, const std::string& tag)
    : path_(world.rank == 0 ? gather_dir
                            : fs::temp_directory_path() / fmt::format(".silo-{}-{}-rank{}", tag, getpid(), world.rank)),
      owned_(world.rank != 0) {
  fs::create_directories(path_);
}

RankFolder::~RankFolder() {
  std::error_code ec;
  if (owned_) fs::remove_all(path_, ec);
}

std::vector<fs::path> files_of(const fs::path& dir, const std::string& stem) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.size() > stem.size() + 1 && name.compare(0, stem.size(), stem) == 0 &&
        name[stem.size()] == '.')
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool built_with_mpi() { return SILO_WITH_MPI != 0; }

#if SILO_WITH_MPI

namespace {

constexpr int kReportTag = 1801, kFileTag = 1802;
constexpr std::size_t kChunkBytes = std::size_t{1} << 28;

struct State {
  World world;
  bool joined = false;
  bool peers_may_wait = false;  // this rank's part of a farm is not finished
};

State& state() {
  static State s;
  return s;
}

// A report as bytes: integers little or big endian as this machine has them (every rank runs
// the same binary on the same architecture).
class Encoder {
 public:
  void integer(std::uint64_t v) { raw(&v, sizeof v); }
  void number(double v) { raw(&v, sizeof v); }
  void text(std::string_view s) {
    integer(s.size());
    raw(s.data(), s.size());
  }
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  void raw(const void* p, std::size_t n) {
    const char* c = static_cast<const char*>(p);
    bytes_.insert(bytes_.end(), c, c + n);
  }
  std::vector<char> bytes_;
};

class Decoder {
 public:
  explicit Decoder(const std::vector<char>& bytes) : bytes_(bytes) {}
  std::uint64_t integer() {
    std::uint64_t v = 0;
    raw(&v, sizeof v);
    return v;
  }
  double number() {
    double v = 0;
    raw(&v, sizeof v);
    return v;
  }
  std::string text() {
    const std::uint64_t n = integer();
    if (n > bytes_.size() - at_) throw RunError("MPI farm: a report message is truncated");
    std::string s(bytes_.data() + at_, n);
    at_ += n;
    return s;
  }

 private:
  void raw(void* p, std::size_t n) {
    if (n > bytes_.size() - at_) throw RunError("MPI farm: a report message is truncated");
    std::memcpy(p, bytes_.data() + at_, n);
    at_ += n;
  }
  const std::vector<char>& bytes_;
  std::size_t at_ = 0;
};

int as_count(std::size_t n) { return static_cast<int>(n); }  // callers keep n <= kChunkBytes < INT_MAX

// Waits for a request by testing it every millisecond: a blocking MPI call polls the network
// without pause (Open MPI's default), and a rank that waits for rank 0 would take a core from
// the runs still going on it.
void wait_sleeping(MPI_Request& request) {
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    usleep(1000);
  }
}

void send_sleeping(const void* data, std::size_t n, int tag) {
  MPI_Request request;
  MPI_Isend(data, as_count(n), MPI_BYTE, 0, tag, MPI_COMM_WORLD, &request);
  wait_sleeping(request);
}

// The status of the next report message from any rank, waited for as wait_sleeping does.
MPI_Status probe_sleeping() {
  MPI_Status status;
  for (int found = 0;;) {
    MPI_Iprobe(MPI_ANY_SOURCE, kReportTag, MPI_COMM_WORLD, &found, &status);
    if (found) return status;
    usleep(1000);
  }
}

void send_file(const fs::path& file, std::uintmax_t size) {
  std::ifstream in(file, std::ios::binary);
  std::vector<char> chunk(static_cast<std::size_t>(std::min<std::uintmax_t>(size, kChunkBytes)));
  for (std::uintmax_t left = size; left > 0;) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uintmax_t>(left, kChunkBytes));
    if (!in.read(chunk.data(), static_cast<std::streamsize>(n)))
      throw RunError(fmt::format("MPI farm: cannot read {} to send it to rank 0", file.string()));
    send_sleeping(chunk.data(), n, kFileTag);
    left -= n;
  }
}

// A task's report and then its files, to rank 0. Only files that exist are listed.
void send_report(std::size_t task, const TaskReport& report) {
  std::vector<std::pair<fs::path, std::uintmax_t>> files;
  for (const auto& f : report.files)
    if (fs::is_regular_file(f)) files.emplace_back(f, fs::file_size(f));
  Encoder e;
  e.integer(task);
  e.integer(report.ok ? 1 : 0);
  e.text(report.note);
  e.integer(report.numbers.size());
  for (double x : report.numbers) e.number(x);
  e.integer(files.size());
  for (const auto& [path, size] : files) {
    e.text(path.filename().string());
    e.integer(size);
  }
  if (e.bytes().size() > kChunkBytes) throw RunError(fmt::format("MPI farm: the report of task {} is too long", task));
  send_sleeping(e.bytes().data(), e.bytes().size(), kReportTag);
  for (const auto& [path, size] : files) send_file(path, size);
}

void receive_file(int source, const fs::path& file, std::uintmax_t size) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  std::vector<char> chunk(static_cast<std::size_t>(std::min<std::uintmax_t>(size, kChunkBytes)));
  for (std::uintmax_t left = size; left > 0;) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uintmax_t>(left, kChunkBytes));
    MPI_Recv(chunk.data(), as_count(n), MPI_BYTE, source, kFileTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    out.write(chunk.data(), static_cast<std::streamsize>(n));
    left -= n;
  }
  out.close();
  if (!out) throw RunError(fmt::format("MPI farm: cannot write {} received from rank {}", file.string(), source));
}

// The next report of any rank, with its files written into `dir`; returns its task.
std::size_t receive_report(std::size_t tasks, const fs::path& dir, std::vector<std::optional<TaskReport>>& reports,
                           std::ostream& log) {
  MPI_Status status = probe_sleeping();
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  const int source = status.MPI_SOURCE;
  std::vector<char> bytes(static_cast<std::size_t>(count));
  MPI_Recv(bytes.data(), count, MPI_BYTE, source, kReportTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  Decoder d(bytes);
  const std::uint64_t task = d.integer();
  if (task >= tasks || rank_of_task(task, state().world.size) != source || reports[task])
    throw RunError(fmt::format("MPI farm: rank {} sent a report of task {}, not one of its own", source, task));
  TaskReport r;
  r.ok = d.integer() != 0;
  r.note = d.text();
  r.numbers.resize(d.integer());
  for (double& x : r.numbers) x = d.number();
  const std::uint64_t files = d.integer();
  std::uintmax_t bytes_received = 0;
  for (std::uint64_t i = 0; i < files; ++i) {
    const fs::path name = d.text();
    const std::uint64_t size = d.integer();
    if (name.has_parent_path() || name == ".." || name.empty())
      throw RunError(fmt::format("MPI farm: rank {} sent a file named '{}'", source, name.string()));
    receive_file(source, dir / name, size);
    r.files.push_back(dir / name);
    bytes_received += size;
  }
  log << fmt::format("farm: task {} gathered from rank {} ({} file(s), {:.1f} MB)\n", task, source, files,
                     static_cast<double>(bytes_received) / 1e6);
  reports[task] = std::move(r);
  return task;
}

}  // namespace

const World& join() {
  State& s = state();
  if (s.joined) return s.world;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  s.joined = true;
  s.peers_may_wait = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &s.world.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &s.world.size);
  if (provided < MPI_THREAD_FUNNELED)
    throw RunError("MPI provides no thread support (MPI_THREAD_FUNNELED): the engines' threads cannot run beside it");
  return s.world;
}

int leave(int exit_code, bool failed) {
  State& s = state();
  if (!s.joined) return exit_code;
  s.joined = false;
  if (failed && s.peers_may_wait && s.world.size > 1) MPI_Abort(MPI_COMM_WORLD, exit_code == 0 ? 1 : exit_code);
  MPI_Finalize();
  return exit_code;
}

std::vector<TaskReport> run_tasks_over_ranks(std::size_t tasks, const TaskRunner& run, const fs::path& gather_dir,
                                             std::ostream& log) {
  State& s = state();
  SILO_ASSERT(s.joined, "run_tasks_over_ranks before join()");
  const int rank = s.world.rank, size = s.world.size;
  std::vector<std::optional<TaskReport>> reports(tasks);
  for (std::size_t i = static_cast<std::size_t>(rank); i < tasks; i += static_cast<std::size_t>(size))
    reports[i] = run(i);
  if (rank != 0) {
    for (std::size_t i = static_cast<std::size_t>(rank); i < tasks; i += static_cast<std::size_t>(size))
      send_report(i, *reports[i]);
    s.peers_may_wait = false;
    return {};
  }
  fs::create_directories(gather_dir);
  std::size_t own = 0;
  for (std::size_t i = 0; i < tasks; i += static_cast<std::size_t>(size)) ++own;
  for (std::size_t received = 0; received < tasks - own; ++received) receive_report(tasks, gather_dir, reports, log);
  s.peers_may_wait = false;
  std::vector<TaskReport> out;
  for (auto& r : reports) out.push_back(std::move(*r));
  return out;
}

#else  // a build without MPI: nothing joins, nothing farms

const World& join() {
  throw InputError(
      "this silo was built without MPI, so it cannot share runs over the ranks of mpirun or srun: "
      "configure with -DSILO_WITH_MPI=ON (Open MPI: Debian's libopenmpi-dev), or run without mpirun");
}

int leave(int exit_code, bool) { return exit_code; }

std::vector<TaskReport> run_tasks_over_ranks(std::size_t, const TaskRunner&, const fs::path&, std::ostream&) {
  join();  // throws
  return {};
}

#endif

}  // namespace silo::cli::farm
