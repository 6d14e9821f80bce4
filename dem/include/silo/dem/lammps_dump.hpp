#pragma once
/// LAMMPS' dumps of a silo run read back as the state silo's probes read (probes.hpp
/// ProbeState): the discs, and the contacts with the walls from `fix wall/gran ... contacts`
/// (lammps_input.hpp names the columns), each attached to the silo wall segment it touches.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "silo/dem/engine.hpp"
#include "silo/dem/particles.hpp"
#include "silo/dem/walls.hpp"

namespace silo::dem {

struct LammpsSnapshot {
  std::int64_t step = 0;
  Particles particles;            ///< in the order of the atom IDs
  std::vector<std::int64_t> ids;  ///< LAMMPS atom IDs, ascending
  std::vector<WallContact> contacts;
};

/// Reads one dump written by the input of lammps_input.hpp; `walls` are silo's own walls of the
/// scene (build_silo_walls), to which the contacts are attached: the left and right plane to the
/// segments tagged kLeft and kRight, a hopper's inclined walls to kHopperLeft and kHopperRight,
/// the base plane to the gate where |x| < B/2 (or where the scene has no base, a hopper) and to
/// the base segment on that side otherwise. Throws RunError for a missing file or a missing column.
LammpsSnapshot read_lammps_dump(const std::filesystem::path& file, const std::vector<WallSegment>& walls,
                                double outlet_width);

}  // namespace silo::dem
