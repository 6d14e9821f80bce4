#include "silo/core/text_file.hpp"

#include <unistd.h>

#include <fstream>
#include <sstream>

#include "silo/core/error.hpp"

namespace silo {

std::optional<std::string> read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text_file_atomically(const std::filesystem::path& path, const std::string& text, const std::string& what) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  // The process id in the temporary name keeps two processes writing the same file apart.
  const auto tmp = path.parent_path() / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()));
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw RunError(what + ": cannot write " + tmp.string());
    f << text;
    f.flush();
    if (!f) throw RunError(what + ": write failed for " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace silo
