#pragma once
/// What a pipeline profile costs in accuracy, as measured against the full profile by
/// bench/profile_trade.sh (bench/profile_trade.py writes the file): a [profile_accuracy] table
/// that a profile names with pipeline.<profile>.accuracy and the report quotes beside the run's
/// own answers. The figures are a measurement of one pair of runs (their commits are in the
/// table's name), not a property of this run; the report says so.
#include <filesystem>
#include <optional>
#include <string>

#include "silo/core/scene.hpp"

namespace silo::cli {

/// The keys a [profile_accuracy] table may hold (every one a number).
const std::vector<std::string>& profile_accuracy_keys();

/// The accuracy file a profile names, read and checked (unknown keys, non-numbers and a missing
/// file are refused naming the pipeline key); nullopt when the profile names none. `embedded`:
/// the pipeline is the one built into the binary, whose files are looked up in data/pipelines/.
std::optional<std::string> read_profile_accuracy(const Scene& pipe, const std::string& profile,
                                                 const std::filesystem::path& pipeline_file, bool embedded,
                                                 const std::string& origin);

}  // namespace silo::cli
