#include "silo/dem/lammps_dump.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>

#include "silo/core/error.hpp"
#include "silo/dem/lammps_input.hpp"

namespace silo::dem {

namespace {

// The segment of `tag` whose x range holds cx (the first of that tag if none does).
std::int32_t segment_for(const std::vector<WallSegment>& walls, WallTag tag, double cx) {
  std::int32_t first = -1;
  for (std::size_t k = 0; k < walls.size(); ++k) {
    if (walls[k].tag != tag) continue;
    if (first < 0) first = static_cast<std::int32_t>(k);
    const double lo = std::min(walls[k].ax, walls[k].bx), hi = std::max(walls[k].ax, walls[k].bx);
    if (cx >= lo && cx <= hi) return static_cast<std::int32_t>(k);
  }
  return first;
}

struct Columns {
  std::map<std::string, std::size_t> at;
  std::size_t operator()(const std::string& name, const std::filesystem::path& file) const {
    const auto it = at.find(name);
    if (it == at.end()) throw RunError(fmt::format("{}: LAMMPS dump has no column '{}'", file.string(), name));
    return it->second;
  }
};

void add_contacts(const std::vector<double>& row, const Columns& c, const std::filesystem::path& file,
                  std::int32_t particle, const std::vector<WallSegment>& walls, double outlet_width,
                  std::vector<WallContact>& out) {
  for (const char* w : kLammpsContactWalls) {
    const std::string f = fmt::format("f_{}", w);
    if (!c.at.count(f + "[1]")) continue;         // a wall the dump does not hold (the base, once open)
    if (row[c(f + "[1]", file)] < 0.5) continue;  // no contact with this wall
    WallContact wc;
    wc.particle = particle;
    wc.cx = row[c(f + "[5]", file)];
    wc.cy = row[c(f + "[6]", file)];
    // The dump holds the wall's force on the particle; a probe wants the particle's on the wall.
    wc.fx = -row[c(f + "[2]", file)];
    wc.fy = -row[c(f + "[3]", file)];
    const std::string name = w;
    const bool has_base = segment_for(walls, WallTag::kBase, wc.cx) >= 0;
    const WallTag tag = name == "left"           ? WallTag::kLeft
                        : name == "right"        ? WallTag::kRight
                        : name == "hopper_left"  ? WallTag::kHopperLeft
                        : name == "hopper_right" ? WallTag::kHopperRight
                        : (std::fabs(wc.cx) < 0.5 * outlet_width || !has_base)
                            ? WallTag::kGate  // a hopper's base plane is its gate alone
                            : WallTag::kBase;
    wc.segment = segment_for(walls, tag, wc.cx);
    if (wc.segment < 0)
      throw RunError(fmt::format("{}: a contact with the {} wall, which the scene lacks", file.string(), w));
    out.push_back(wc);
  }
}

}  // namespace

LammpsSnapshot read_lammps_dump(const std::filesystem::path& file, const std::vector<WallSegment>& walls,
                                double outlet_width) {
  std::ifstream in(file);
  if (!in) throw RunError(fmt::format("cannot read the LAMMPS dump {}", file.string()));
  LammpsSnapshot s;
  std::string line;
  Columns c;
  std::int64_t declared = -1;  // ITEM: NUMBER OF ATOMS: a dump cut short reads as fewer discs otherwise
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      in >> s.step;
    } else if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      in >> declared;
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      std::istringstream names(line.substr(11));
      std::string n;
      for (std::size_t k = 0; names >> n; ++k) c.at[n] = k;
      break;
    }
  }
  if (c.at.empty()) throw RunError(fmt::format("{}: not a LAMMPS dump (no ITEM: ATOMS)", file.string()));
  const std::size_t ix = c("x", file), iy = c("y", file), ivx = c("vx", file), ivy = c("vy", file),
                    iw = c("omegaz", file), ifx = c("fx", file), ify = c("fy", file), ir = c("radius", file),
                    im = c("mass", file);
  const std::size_t iid = c("id", file);
  std::vector<double> row(c.at.size());
  Particles& p = s.particles;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream ls(line);
    for (double& v : row)
      if (!(ls >> v)) throw RunError(fmt::format("{}: a short row: '{}'", file.string(), line));
    s.ids.push_back(static_cast<std::int64_t>(row[iid]));
    const double d = 2.0 * row[ir];
    // rho from the dumped mass, so that add() gives back LAMMPS' m = rho pi r^2 exactly enough.
    p.add(row[ix], row[iy], d, row[im] / (std::numbers::pi * row[ir] * row[ir]), row[ivx], row[ivy]);
    p.w.back() = row[iw];
    p.m.back() = row[im];  // LAMMPS' own mass, not its rounding through rho
    p.inv_m.back() = 1.0 / row[im];
    p.inv_i.back() = 2.0 / (row[im] * row[ir] * row[ir]);
    p.fx.back() = row[ifx];
    p.fy.back() = row[ify];
    add_contacts(row, c, file, static_cast<std::int32_t>(p.size() - 1), walls, outlet_width, s.contacts);
  }
  if (declared < 0) throw RunError(fmt::format("{}: not a LAMMPS dump (no ITEM: NUMBER OF ATOMS)", file.string()));
  if (static_cast<std::int64_t>(p.size()) != declared)
    throw RunError(fmt::format("{}: the dump declares {} atoms and holds {} rows (cut short?)", file.string(), declared,
                               p.size()));
  return s;
}

}  // namespace silo::dem
