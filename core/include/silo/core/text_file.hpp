#pragma once
/// Whole text files in and out: read in one piece, written so that no reader ever sees one
/// half-written (a temporary file beside it, then a rename, which POSIX makes atomic within a
/// file system).
#include <filesystem>
#include <optional>
#include <string>

namespace silo {

/// The content of `path`, or nothing if it cannot be opened (each caller names the file in an
/// error of its own).
std::optional<std::string> read_text_file(const std::filesystem::path& path);

/// Writes `text` to `path` (its folder created if missing) through a temporary file and a
/// rename. Throws RunError naming `what` and the file when it cannot be written.
void write_text_file_atomically(const std::filesystem::path& path, const std::string& text, const std::string& what);

}  // namespace silo
