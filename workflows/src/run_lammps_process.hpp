#pragma once
// Debian's LAMMPS as a child process of `silo run --engine lammps`: found on PATH, run in its
// work folder under mpirun when more than one rank is asked for.
#include <filesystem>
#include <iosfwd>
#include <string>

namespace silo::cli {

/// The executable `name` on PATH; empty if there is none.
std::filesystem::path find_on_path(const std::string& name);

/// Runs `lmp -in INPUT -log LOG` in `work` (stdout and stderr to lammps.out there), under
/// `mpirun -np ranks` when ranks > 1 (as root with Open MPI's run-as-root switches, and
/// --oversubscribe, so that a machine with fewer cores still runs it). Throws RunError naming
/// the Debian package when lmp (or mpirun) is missing, and with the log's tail when LAMMPS fails.
void run_lammps_process(const std::filesystem::path& work, const std::string& input, const std::string& log_file,
                        int ranks, std::ostream& log);

/// The version line LAMMPS writes first in its log ("LAMMPS (29 Sep 2021 - Update 2)"); empty if absent.
std::string lammps_version(const std::filesystem::path& log_file);

}  // namespace silo::cli
