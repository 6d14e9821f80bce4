#include "silo/dem/checkpoint.hpp"

#include <cstring>
#include <istream>
#include <ostream>
#include <string>
#include <type_traits>

#include "silo/core/error.hpp"

namespace silo::dem {

namespace {

constexpr char kTag[8] = {'s', 'i', 'l', 'o', 'd', 'e', 'm', '2'};  // 2: with the reaches

template <class T>
void put(std::ostream& o, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  o.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void put(std::ostream& o, const std::vector<T>& v) {
  put(o, static_cast<std::uint64_t>(v.size()));
  if (!v.empty()) o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
void get(std::istream& in, T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (!in.read(reinterpret_cast<char*>(&v), sizeof v)) throw InputError("checkpoint: truncated file");
}
template <class T>
void get(std::istream& in, std::vector<T>& v) {
  std::uint64_t n = 0;
  get(in, n);
  if (n > (1ULL << 34)) throw InputError("checkpoint: damaged file (absurd array size)");
  v.resize(n);
  if (n && !in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))))
    throw InputError("checkpoint: truncated file");
}

template <class Stream, class Fn>
void each_array(Particles& p, NeighborList& nl, Fn&& fn) {
  for (auto* v : {&p.x, &p.y, &p.vx, &p.vy, &p.w, &p.fx, &p.fy, &p.tq, &p.r, &p.m, &p.inv_m, &p.inv_i}) fn(*v);
  for (auto* v : {&nl.start, &nl.j, &nl.bound, &nl.cross_start, &nl.cross_k, &nl.cross_j, &nl.wstart, &nl.wseg}) fn(*v);
  for (auto* v : {&nl.xi, &nl.roll, &nl.meff, &nl.cn, &nl.wxi, &nl.wroll, &nl.wfx, &nl.wfy, &nl.wcx, &nl.wcy, &nl.x0,
                  &nl.y0, &nl.reach2})
    fn(*v);
  fn(nl.react);
}

}  // namespace

// The order of the engine's fields in the file, written once for the writer and the reader.
struct CheckpointLayout {
  // The run's counters.
  template <class E, class Fn>
  static void counters(E& e, Fn&& fn) {
    fn(e.step_);
    fn(e.particle_steps_);
    fn(e.max_overlap_run_);
    fn(e.max_overlap_step_);
    fn(e.warn_steps_);
    fn(e.first_warn_step_);
  }
  // The neighbour list's bookkeeping and the walls.
  template <class E, class Fn>
  static void bookkeeping(E& e, Fn&& fn) {
    fn(e.nl_.builds);
    fn(e.nl_.max_row);
    fn(e.nl_.chunks);
    fn(e.walls_);
  }
};

void save_checkpoint(const Engine& e, std::ostream& out) {
  out.write(kTag, sizeof kTag);
  put(out, e.c_.dt);
  const auto write = [&out](const auto& v) { put(out, v); };
  CheckpointLayout::counters(e, write);
  put(out, static_cast<std::uint8_t>(e.dirty_));
  put(out, static_cast<std::uint8_t>(e.forces_valid_));
  CheckpointLayout::bookkeeping(e, write);
  auto& p = const_cast<Particles&>(e.p_);
  auto& nl = const_cast<NeighborList&>(e.nl_);
  each_array<std::ostream>(p, nl, [&out](const auto& v) { put(out, v); });
  if (!out) throw RunError("checkpoint: write failed");
}

void load_checkpoint(Engine& e, std::istream& in) {
  char tag[sizeof kTag];
  if (!in.read(tag, sizeof tag) || std::memcmp(tag, kTag, sizeof tag) != 0)
    throw InputError("checkpoint: not a silo DEM checkpoint (format silodem2)");
  double dt = 0;
  get(in, dt);
  if (dt != e.c_.dt)
    throw InputError("checkpoint: written with dt = " + std::to_string(dt) +
                     " s, this run has dt = " + std::to_string(e.c_.dt) + " s: resume only with the same scene");
  const auto read = [&in](auto& v) { get(in, v); };
  CheckpointLayout::counters(e, read);
  std::uint8_t dirty = 0, valid = 0;
  get(in, dirty);
  get(in, valid);
  e.dirty_ = dirty != 0;
  e.forces_valid_ = valid != 0;
  CheckpointLayout::bookkeeping(e, read);
  each_array<std::istream>(e.p_, e.nl_, [&in](auto& v) { get(in, v); });
  if (e.nl_.chunks != e.threads_for(e.p_.size()))
    throw InputError("checkpoint: written by a run with " + std::to_string(e.nl_.chunks) +
                     " threads; resume with the same thread count (results depend on it)");
}

}  // namespace silo::dem
