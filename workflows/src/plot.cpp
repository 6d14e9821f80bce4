#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <ostream>

#include <fmt/format.h>

#include "runners.hpp"
#include "silo/embedded.hpp"

namespace silo::cli {

namespace {

// Writes an embedded script to a temporary file and runs it with `args` (already quoted).
bool run_embedded_script(const char* text, const std::string& name, const std::string& args, std::ostream& log) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path script = fs::temp_directory_path(ec) / fmt::format("silo_{}_{}.py", name, getpid());
  {
    std::ofstream f(script);
    f << text;
    if (!f) {
      log << "plot skipped: cannot write a temporary script to " << script.string() << "\n";
      return false;
    }
  }
  // Debian's python3 has matplotlib and h5py (docs/architecture.md); a pyenv python3 may not.
  const std::string cmd = fmt::format("MPLBACKEND=Agg '{}' '{}' {} 2>&1", SILO_PYTHON, script.string(), args);
  const int rc = std::system(cmd.c_str());
  fs::remove(script, ec);
  if (rc != 0) {
    log << "plot skipped: " << SILO_PYTHON << " with matplotlib and h5py failed (exit " << rc
        << "); the result file is complete\n";
    return false;
  }
  return true;
}

}  // namespace

bool plot_profiles(const std::filesystem::path& result, const std::filesystem::path& png, std::ostream& log) {
  return run_embedded_script(embedded::plot_profiles_py, "plot_profiles",
                             fmt::format("'{}' '{}'", result.string(), png.string()), log);
}

bool plot_discharge(const std::filesystem::path& result, std::ostream& log) {
  std::filesystem::path prefix = result;
  prefix.replace_extension();
  // The script prints "wrote <png>" for each plot to stdout; the log is stderr.
  return run_embedded_script(embedded::plot_discharge_py, "plot_discharge",
                             fmt::format("'{}' '{}' 1>&2", result.string(), prefix.string()), log);
}

}  // namespace silo::cli
