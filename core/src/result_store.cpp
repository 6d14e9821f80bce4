#include "silo/core/result_store.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>

#include <fmt/format.h>

#include "silo/core/assert.hpp"
#include "silo/core/error.hpp"

namespace fs = std::filesystem;

namespace silo {
namespace {

// Temporary files of open writers, removed by SIGINT/SIGTERM so that an interrupted run leaves
// nothing behind. A fixed table of C strings: the handler may only call async-signal-safe unlink.
constexpr int kMaxOpenWriters = 16;
constexpr std::size_t kMaxPath = 4096;
char g_temp_paths[kMaxOpenWriters][kMaxPath];
std::atomic<bool> g_temp_used[kMaxOpenWriters];
std::once_flag g_handlers_once;

extern "C" void remove_temporaries_and_reraise(int sig) {
  for (int i = 0; i < kMaxOpenWriters; ++i)
    if (g_temp_used[i].load()) unlink(g_temp_paths[i]);
  signal(sig, SIG_DFL);
  raise(sig);
}

void install_handlers() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction sa {};
    struct sigaction old {};
    sigaction(sig, nullptr, &old);
    if (old.sa_handler != SIG_DFL) continue;  // respect a handler the program installed
    sa.sa_handler = remove_temporaries_and_reraise;
    sigemptyset(&sa.sa_mask);
    sigaction(sig, &sa, nullptr);
  }
}

int register_temp(const fs::path& p) {
  std::call_once(g_handlers_once, install_handlers);
  const std::string s = p.string();
  if (s.size() >= kMaxPath) return -1;
  for (int i = 0; i < kMaxOpenWriters; ++i) {
    bool expected = false;
    if (g_temp_used[i].compare_exchange_strong(expected, true)) {
      g_temp_used[i].store(false);
      std::memcpy(g_temp_paths[i], s.c_str(), s.size() + 1);
      g_temp_used[i].store(true);
      return i;
    }
  }
  return -1;
}

void unregister_temp(const fs::path& p) {
  for (int i = 0; i < kMaxOpenWriters; ++i)
    if (g_temp_used[i].load() && p.string() == g_temp_paths[i]) g_temp_used[i].store(false);
}

// Temporary files are ".<name>.partial-<pid>" beside the target.
std::string temp_prefix(const fs::path& target) { return "." + target.filename().string() + ".partial-"; }

void remove_stale_temporaries(const fs::path& target) {
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = temp_prefix(target);
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid_text = name.substr(prefix.size());
    char* end = nullptr;
    const long pid = std::strtol(pid_text.c_str(), &end, 10);
    if (end == pid_text.c_str() || *end != '\0') continue;
    if (kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM) continue;  // still running
    fs::remove(entry.path(), ec);
  }
}

class ErrorStackSilencer {  // HDF5 prints its error stack by default; we report our own.
 public:
  ErrorStackSilencer() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const ErrorStackSilencer g_silencer;

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : path) {
    if (c == '/') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  return parts;
}

void check(herr_t status, const std::string& what) {
  if (status < 0) throw RunError("HDF5: " + what + " failed");
}
hid_t check_id(hid_t id, const std::string& what) {
  if (id < 0) throw RunError("HDF5: " + what + " failed");
  return id;
}

hid_t string_type(std::size_t n) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, std::max<std::size_t>(n, 1));
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
ResultWriter::ResultWriter(fs::path final_path) : final_path_(std::move(final_path)) {
  const fs::path dir = final_path_.parent_path();
  std::error_code ec;
  if (!dir.empty()) fs::create_directories(dir, ec);
  if (ec)
    throw RunError(
        fmt::format("cannot create folder '{}' for result '{}': {}", dir.string(), final_path_.string(), ec.message()));
  remove_stale_temporaries(final_path_);
  temp_path_ = (dir.empty() ? fs::path(".") : dir) / (temp_prefix(final_path_) + std::to_string(getpid()));
  register_temp(temp_path_);
  file_ = H5Fcreate(temp_path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) {
    unregister_temp(temp_path_);
    throw RunError(fmt::format("cannot write result '{}': the folder is not writable", final_path_.string()));
  }
  set_attribute("/", "format", std::string(kResultFormat));
  set_attribute("/", "format_version", static_cast<std::int64_t>(kResultFormatVersion));
}

ResultWriter::~ResultWriter() {
  if (file_ >= 0) H5Fclose(file_);
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_path_, ec);
  }
  unregister_temp(temp_path_);
}

long long ResultWriter::ensure_group(const std::string& path) {
  hid_t current = H5Gopen2(file_, "/", H5P_DEFAULT);
  std::string so_far;
  for (const auto& part : split_path(path)) {
    so_far += "/" + part;
    hid_t next = H5Lexists(current, part.c_str(), H5P_DEFAULT) > 0
                     ? H5Gopen2(current, part.c_str(), H5P_DEFAULT)
                     : H5Gcreate2(current, part.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Gclose(current);
    current = check_id(next, "creating group " + so_far);
  }
  return current;
}

namespace {
std::pair<std::string, std::string> split_parent(const std::string& path) {
  const auto p = path.rfind('/');
  if (p == std::string::npos) return {"/", path};
  return {p == 0 ? "/" : path.substr(0, p), path.substr(p + 1)};
}
}  // namespace

void ResultWriter::write_text(const std::string& path, const std::string& text) {
  const auto [parent, name] = split_parent(path);
  hid_t g = ensure_group(parent);
  hid_t t = string_type(text.size() + 1);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t d = H5Dcreate2(g, name.c_str(), t, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const bool ok = d >= 0 && H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str()) >= 0;
  if (d >= 0) H5Dclose(d);
  H5Sclose(space);
  H5Tclose(t);
  H5Gclose(g);
  if (!ok) throw RunError("HDF5: writing text " + path + " failed");
}

namespace {
void write_numeric(hid_t file_group, const std::string& name, hid_t mem_type, const void* data,
                   const std::vector<hsize_t>& dims, const std::string& full) {
  hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  std::size_t total = 1;
  for (auto d : dims) total *= d;
  if (total >= 4096) {  // compress large datasets (fields); small ones stay contiguous
    std::vector<hsize_t> chunk = dims;
    chunk[0] = std::min<hsize_t>(dims[0], std::max<hsize_t>(1, 65536 / std::max<hsize_t>(1, total / dims[0])));
    H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
    H5Pset_deflate(dcpl, 4);
  }
  hid_t file_type = mem_type == H5T_NATIVE_DOUBLE ? H5T_IEEE_F64LE : H5T_STD_I64LE;
  hid_t d = H5Dcreate2(file_group, name.c_str(), file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  const bool ok = d >= 0 && (total == 0 || H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0);
  if (d >= 0) H5Dclose(d);
  H5Pclose(dcpl);
  H5Sclose(space);
  if (!ok) throw RunError("HDF5: writing dataset " + full + " failed");
}

// The dataset at `path` written into its group (opened, or created, by `open_group`), which is
// closed again whatever happens.
template <class OpenGroup>
void write_numeric_at(OpenGroup&& open_group, const std::string& path, hid_t mem_type, const void* data,
                      const std::vector<hsize_t>& dims) {
  const auto [parent, name] = split_parent(path);
  const hid_t g = open_group(parent);
  try {
    write_numeric(g, name, mem_type, data, dims, path);
  } catch (...) {
    H5Gclose(g);
    throw;
  }
  H5Gclose(g);
}
}  // namespace

void ResultWriter::write_vector(const std::string& path, const std::vector<double>& values, const std::string& unit) {
  write_numeric_at([this](const std::string& g) { return static_cast<hid_t>(ensure_group(g)); }, path,
                   H5T_NATIVE_DOUBLE, values.data(), {values.size()});
  if (!unit.empty()) set_attribute(path, "unit", unit);
}

void ResultWriter::write_int_vector(const std::string& path, const std::vector<std::int64_t>& values) {
  write_numeric_at([this](const std::string& g) { return static_cast<hid_t>(ensure_group(g)); }, path, H5T_NATIVE_INT64,
                   values.data(), {values.size()});
}

void ResultWriter::write_matrix(const std::string& path, std::size_t rows, std::size_t cols,
                                const std::vector<double>& row_major, const std::string& unit) {
  SILO_ASSERT(row_major.size() == rows * cols,
              fmt::format("write_matrix {}: {} values for {}x{}", path, row_major.size(), rows, cols));
  write_numeric_at([this](const std::string& g) { return static_cast<hid_t>(ensure_group(g)); }, path,
                   H5T_NATIVE_DOUBLE, row_major.data(), {rows, cols});
  if (!unit.empty()) set_attribute(path, "unit", unit);
}

void ResultWriter::write_scalar(const std::string& name, const Scalar& s) {
  const std::string path = "/scalars/" + name;
  write_vector(path, {s.value}, s.unit);
  if (!s.help.empty()) set_attribute(path, "help", s.help);
}

namespace {
hid_t open_object(hid_t file, const std::string& object) { return H5Oopen(file, object.c_str(), H5P_DEFAULT); }
void replace_attribute(hid_t obj, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
}
}  // namespace

namespace {
// Writes one scalar attribute of `file_type` from memory of `mem_type` onto `object`
// (a group is created if the object does not exist yet), replacing an existing one.
void write_attribute(hid_t obj, const std::string& object, const std::string& name, hid_t file_type, hid_t mem_type,
                     const void* data) {
  check_id(obj, "opening " + object);
  replace_attribute(obj, name);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT);
  const bool ok = a >= 0 && H5Awrite(a, mem_type, data) >= 0;
  if (a >= 0) H5Aclose(a);
  H5Sclose(space);
  H5Oclose(obj);
  if (!ok) throw RunError("HDF5: writing attribute " + object + "@" + name + " failed");
}
}  // namespace

long long ResultWriter::open_or_create(const std::string& object) {
  return H5Lexists(file_, object.c_str(), H5P_DEFAULT) > 0 || object == "/" ? open_object(file_, object)
                                                                            : ensure_group(object);
}

void ResultWriter::set_attribute(const std::string& object, const std::string& name, const std::string& v) {
  hid_t t = string_type(v.size() + 1);
  try {
    write_attribute(open_or_create(object), object, name, t, t, v.c_str());
  } catch (...) {
    H5Tclose(t);
    throw;
  }
  H5Tclose(t);
}

void ResultWriter::set_attribute(const std::string& object, const std::string& name, double v) {
  write_attribute(open_or_create(object), object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v);
}

void ResultWriter::set_attribute(const std::string& object, const std::string& name, std::int64_t v) {
  write_attribute(open_or_create(object), object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &v);
}

void ResultWriter::copy_from(const fs::path& src_file, const std::string& src, const std::string& dst) {
  hid_t in = H5Fopen(src_file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (in < 0) throw InputError(fmt::format("cannot open '{}' to copy {} from it", src_file.string(), src));
  const auto [parent, name] = split_parent(dst);
  hid_t g = -1;
  try {
    g = ensure_group(parent);
  } catch (...) {
    H5Fclose(in);
    throw;
  }
  const herr_t rc = H5Ocopy(in, src.c_str(), g, name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  H5Gclose(g);
  H5Fclose(in);
  if (rc < 0) throw RunError(fmt::format("HDF5: copying {} from '{}' to {} failed", src, src_file.string(), dst));
}

void ResultWriter::commit() {
  if (committed_) return;
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing " + temp_path_.string());
  check(H5Fclose(file_), "closing " + temp_path_.string());
  file_ = -1;
  // fsync the data before the rename makes it visible, so that a crash cannot expose a file
  // whose name is final and whose content is not.
  if (int fd = open(temp_path_.c_str(), O_RDONLY); fd >= 0) {
    fsync(fd);
    close(fd);
  }
  std::error_code ec;
  fs::rename(temp_path_, final_path_, ec);
  if (ec) throw RunError(fmt::format("cannot move result into place at '{}': {}", final_path_.string(), ec.message()));
  committed_ = true;
  unregister_temp(temp_path_);
}

// ---------------------------------------------------------------------------------------------
ResultReader::ResultReader(const fs::path& path) : path_(path) {
  if (!fs::exists(path)) throw InputError(fmt::format("result file '{}' does not exist", path.string()));
  const htri_t is = H5Fis_hdf5(path.c_str());
  if (is <= 0) throw InputError(fmt::format("'{}' is not an HDF5 file (or it is truncated or corrupt)", path.string()));
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw InputError(fmt::format("'{}' is a damaged HDF5 file: it cannot be opened", path.string()));
  if (!has_attribute("/", "format") || string_attribute("/", "format") != kResultFormat) {
    H5Fclose(file_);
    file_ = -1;
    throw InputError(fmt::format("'{}' is an HDF5 file but not a silo result (no root attribute format = \"{}\")",
                                 path.string(), kResultFormat));
  }
  const double version = number_attribute("/", "format_version");
  if (version > kResultFormatVersion) {
    H5Fclose(file_);
    file_ = -1;
    throw InputError(fmt::format("'{}' has result format version {}, newer than this silo reads ({})", path.string(),
                                 version, kResultFormatVersion));
  }
}

ResultReader::~ResultReader() {
  if (file_ >= 0) H5Fclose(file_);
}

bool ResultReader::exists(const std::string& path) const {
  if (path == "/") return true;
  std::string so_far;
  for (const auto& part : split_path(path)) {
    so_far += "/" + part;
    if (H5Lexists(file_, so_far.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

std::string ResultReader::read_text(const std::string& path) const {
  hid_t d = H5Dopen2(file_, path.c_str(), H5P_DEFAULT);
  if (d < 0) throw InputError(fmt::format("'{}': missing dataset {}", path_.string(), path));
  hid_t t = H5Dget_type(d);
  std::string out;
  if (H5Tget_class(t) == H5T_STRING && !H5Tis_variable_str(t)) {
    std::vector<char> buf(H5Tget_size(t) + 1, '\0');
    hid_t mt = string_type(H5Tget_size(t));
    if (H5Dread(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) >= 0) out = buf.data();
    H5Tclose(mt);
  }
  H5Tclose(t);
  H5Dclose(d);
  return out;
}

std::vector<double> ResultReader::read_vector(const std::string& path) const {
  hid_t d = H5Dopen2(file_, path.c_str(), H5P_DEFAULT);
  if (d < 0) throw InputError(fmt::format("'{}': missing dataset {}", path_.string(), path));
  hid_t space = H5Dget_space(d);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<double> out(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
  const bool ok = out.empty() || H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) >= 0;
  H5Sclose(space);
  H5Dclose(d);
  if (!ok) throw InputError(fmt::format("'{}': dataset {} cannot be read as numbers (corrupt?)", path_.string(), path));
  return out;
}

bool ResultReader::has_attribute(const std::string& object, const std::string& name) const {
  if (!exists(object)) return false;
  return H5Aexists_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

std::string ResultReader::string_attribute(const std::string& object, const std::string& name) const {
  hid_t a = H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) throw InputError(fmt::format("'{}': missing attribute {}@{}", path_.string(), object, name));
  hid_t t = H5Aget_type(a);
  std::string out;
  if (H5Tget_class(t) == H5T_STRING && !H5Tis_variable_str(t)) {
    std::vector<char> buf(H5Tget_size(t) + 1, '\0');
    hid_t mt = string_type(H5Tget_size(t));
    if (H5Aread(a, mt, buf.data()) >= 0) out = buf.data();
    H5Tclose(mt);
  }
  H5Tclose(t);
  H5Aclose(a);
  return out;
}

double ResultReader::number_attribute(const std::string& object, const std::string& name) const {
  hid_t a = H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) throw InputError(fmt::format("'{}': missing attribute {}@{}", path_.string(), object, name));
  double v = 0.0;
  const bool ok = H5Aread(a, H5T_NATIVE_DOUBLE, &v) >= 0;
  H5Aclose(a);
  if (!ok) throw InputError(fmt::format("'{}': attribute {}@{} is not a number", path_.string(), object, name));
  return v;
}

namespace {
herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
herr_t collect_attr(hid_t, const char* name, const H5A_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
}  // namespace

bool ResultReader::is_group(const std::string& path) const {
  if (!exists(path)) return false;
  const hid_t g = H5Gopen2(file_, path.c_str(), H5P_DEFAULT);  // fails quietly for a dataset
  if (g < 0) return false;
  H5Gclose(g);
  return true;
}

std::vector<std::string> ResultReader::members(const std::string& group) const {
  std::vector<std::string> out;
  if (!exists(group)) return out;
  hid_t g = H5Gopen2(file_, group.c_str(), H5P_DEFAULT);
  if (g < 0) return out;
  H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name, &out);
  H5Gclose(g);
  std::sort(out.begin(), out.end());
  return out;
}

std::map<std::string, Scalar> ResultReader::scalars() const {
  std::map<std::string, Scalar> out;
  for (const auto& name : members("/scalars")) {
    const std::string path = "/scalars/" + name;
    const auto v = read_vector(path);
    Scalar s;
    s.value = v.empty() ? 0.0 : v[0];
    if (has_attribute(path, "unit")) s.unit = string_attribute(path, "unit");
    if (has_attribute(path, "help")) s.help = string_attribute(path, "help");
    out[name] = s;
  }
  return out;
}

std::map<std::string, std::string> ResultReader::attributes_as_text(const std::string& object) const {
  std::map<std::string, std::string> out;
  if (!exists(object)) return out;
  hid_t obj = H5Oopen(file_, object.c_str(), H5P_DEFAULT);
  if (obj < 0) return out;
  std::vector<std::string> names;
  H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_attr, &names);
  H5Oclose(obj);
  for (const auto& n : names) {
    hid_t a = H5Aopen_by_name(file_, object.c_str(), n.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    hid_t t = H5Aget_type(a);
    const bool is_string = H5Tget_class(t) == H5T_STRING;
    H5Tclose(t);
    H5Aclose(a);
    out[n] = is_string ? string_attribute(object, n) : fmt::format("{}", number_attribute(object, n));
  }
  return out;
}

}  // namespace silo
