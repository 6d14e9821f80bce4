#pragma once
/// Verlet lists built from cell lists (Allen & Tildesley 1987, sections 5.3-5.4) with a reach
/// s_i per particle: pairs closer than r_i + r_j + s_i + s_j are kept until some particle has
/// moved more than its own s_i since the build, so that no contact can appear unseen (a pair
/// not listed is at least s_i + s_j apart, and it closes by at most the sum of the two
/// displacements). s_i = skin/2 for all (the textbook list), unless `adaptive`: then a particle
/// faster than v_ref = max(v_max / 4, 2 v_median) gets s_i = skin/2 |v_i| / v_ref (at most
/// 2 skin), so that the fast ones of a falling stream last as long as the bulk instead of
/// setting off a rebuild every few steps. Contact history lives with the pair and is
/// carried across rebuilds. Pairs are stored once (j > i), row by row (CSR), plus a transposed
/// index by j so that the force on j is gathered without atomics.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "silo/dem/particles.hpp"
#include "silo/dem/walls.hpp"

namespace silo::dem {

class NeighborList {
 public:
  /// Rebuilds the lists; `threads` OpenMP threads; vectors keep their capacity, so after the
  /// first few builds no memory is allocated. track_roll false: roll and wroll stay empty (a
  /// scene without rolling resistance keeps no rolling history).
  /// adaptive: per-particle reach from the velocities (see above); false: s_i = skin/2.
  void build(const Particles& p, const std::vector<WallSegment>& walls, double skin, int threads,
             bool track_roll = true, bool adaptive = false);

  // Particle pairs (i < j), row i in [start[i], start[i+1]).
  std::vector<std::int32_t> start, j;
  std::vector<double> xi, roll;  ///< tangential spring elongation (m), rolling spring torque (N m/m)
  /// Constants of each pair, filled by the engine after a build: effective mass (kg/m) and
  /// normal damping of the linear law (N s/m per m), so that the step computes neither.
  std::vector<double> meff, cn;
  /// Force and torque on j of a cross pair from the last evaluation (unused for other pairs).
  struct Reaction {
    double fx = 0, fy = 0, t = 0;
  };
  std::vector<Reaction> react;
  std::int32_t max_row = 0;  ///< longest row, for the per-thread contact scratch
  // Particles are split into `chunks` contiguous ranges [bound[c], bound[c+1]), one per thread.
  // A pair whose j lies in the chunk of i adds its reaction to j directly; a pair whose j lies
  // in a later chunk ("cross" pair) leaves it in react[k], and the chunk of j gathers it, in
  // the order (j, k) listed in cross_k[cross_start[c] .. cross_start[c+1]).
  std::int32_t chunks = 1;
  std::vector<std::int32_t> bound, cross_start, cross_k, cross_j;
  // Wall candidates, row i in [wstart[i], wstart[i+1]).
  std::vector<std::int32_t> wstart, wseg;
  std::vector<double> wxi, wroll;  ///< wall-contact history, as for pairs
  std::vector<double> wfx, wfy;    ///< force of the wall on the particle, N per m (0 if apart)
  std::vector<double> wcx, wcy;    ///< contact point, m
  std::vector<double> x0, y0;      ///< positions at the build
  /// Square of each particle's reach s_i (m^2, typically (0.25 d)^2): the list stays valid while
  /// every particle is closer than s_i to where it was at the build. Wall candidates lie within
  /// r_i + s_i + skin/2 (walls may move up to skin/4 between rebuilds).
  std::vector<double> reach2;
  std::int64_t wide = 0;  ///< particles with s_i > skin/2 at the last build
  std::int64_t builds = 0;

 private:
  struct Chunk {
    std::vector<std::int32_t> j, wseg;
    std::vector<double> xi, roll, wxi, wroll;
    void clear() {  // empties the rows, keeps the capacity
      j.clear();
      xi.clear();
      roll.clear();
      wseg.clear();
      wxi.clear();
      wroll.clear();
    }
  };
  /// Square cells of side 1/inv_h over the particles' bounding box, row-major (c = cy nx + cx).
  struct CellGrid {
    double xmin = 0, ymin = 0, inv_h = 1, rmax = 0;
    std::int32_t nx = 1, ny = 1;
  };
  // The steps of build, in order.
  std::int32_t keep_old_lists();  ///< swaps the lists into old_*; returns the old particle count
  void assign_reach(const Particles& p, double skin, bool adaptive);  ///< reach_, wide_i_, reach2
  void clear_lists();                                                 ///< the lists of no particles
  CellGrid cell_grid(const Particles& p, double skin) const;
  void sort_into_cells(const Particles& p, const CellGrid& g, double half);    ///< counting sort by cell
  void search_wide_pairs(const Particles& p, const CellGrid& g, int threads);  ///< extra_start_, extra_j_
  void search_rows(const Particles& p, const std::vector<WallSegment>& walls, const CellGrid& g, double skin,
                   int threads, bool track_roll, std::int32_t n_old);  ///< into chunks_, count_, wcount_
  void carry_pair_history(std::int32_t i, std::size_t row_begin, std::int32_t n_old, bool track_roll, Chunk& ch) const;
  void search_row_walls(std::int32_t i, double x, double y, double wall_reach, const std::vector<WallSegment>& walls,
                        std::int32_t n_old, bool track_roll, Chunk& ch);
  void join_chunks(std::int32_t n, int threads, bool track_roll);  ///< CSR rows from the chunks in thread order
  void index_cross_pairs(std::int32_t n, int threads);

  // Scratch reused between builds.
  std::vector<std::int32_t> cell_of_, cell_start_, cell_items_, count_, wcount_;
  std::vector<double> cell_x_, cell_y_, cell_r_;  // positions and radii in cell order
  std::vector<std::int32_t> old_start_, old_j_, old_wstart_, old_wseg_;
  std::vector<double> old_xi_, old_roll_, old_wxi_, old_wroll_;
  std::vector<Chunk> chunks_;
  std::vector<std::pair<std::int32_t, std::int32_t>> cross_scratch_;
  std::vector<char> cell_wide_;  // s_i > skin/2, in cell order
  std::vector<double> speed2_, reach_;
  std::vector<std::int32_t> wide_i_, extra_start_, extra_j_;
  std::vector<std::vector<std::pair<std::int32_t, std::int32_t>>> extra_chunk_;
  std::vector<std::pair<std::int32_t, std::int32_t>> extra_;
};

}  // namespace silo::dem
