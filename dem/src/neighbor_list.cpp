#include "silo/dem/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <tuple>

namespace silo::dem {

namespace {

// The cell-ordered copies the pair search reads, as raw pointers: through the members the
// compiler reloads them after every push_back into a chunk.
struct CellView {
  const double* x;
  const double* y;
  const double* r;
  const std::int32_t* items;
  const std::int32_t* start;
  const char* wide;
  std::int32_t nx, ny;
};

// Row i's pairs with the particles of reach skin/2 in the 3 x 3 cells around cell (cx, cy):
// ascending cell, then ascending index within a cell, only j > i. A wide particle's pairs are
// found by the wide one (search_wide_pairs).
inline void search_narrow_row(const CellView& v, std::int32_t i, std::int32_t cx, std::int32_t cy, double xi, double yi,
                              double ri, double skin, std::vector<std::int32_t>& out) {
  const std::int32_t x_lo = std::max(0, cx - 1), x_hi = std::min(v.nx - 1, cx + 1);
  for (std::int32_t yy = std::max(0, cy - 1); yy <= std::min(v.ny - 1, cy + 1); ++yy) {
    // The three cells of a grid row are contiguous in cell order: one range.
    const std::int32_t s_end = v.start[yy * v.nx + x_hi + 1];
    for (std::int32_t s = v.start[yy * v.nx + x_lo]; s < s_end; ++s) {
      const double dx = v.x[s] - xi, dy = v.y[s] - yi, cut = ri + v.r[s] + skin;
      if (dx * dx + dy * dy < cut * cut && v.items[s] > i && !v.wide[s]) out.push_back(v.items[s]);
    }
  }
}

}  // namespace

void NeighborList::build(const Particles& p, const std::vector<WallSegment>& walls, double skin, int threads,
                         bool track_roll, bool adaptive) {
  const std::int32_t n = static_cast<std::int32_t>(p.size());
  const std::int32_t n_old = keep_old_lists();
  ++builds;
  start.assign(n + 1, 0);
  wstart.assign(n + 1, 0);
  assign_reach(p, skin, adaptive);
  x0.assign(p.x.begin(), p.x.end());
  y0.assign(p.y.begin(), p.y.end());
  if (n == 0) {
    clear_lists();
    return;
  }
  const CellGrid grid = cell_grid(p, skin);
  sort_into_cells(p, grid, 0.5 * skin);
  threads = std::max(1, threads);
  search_wide_pairs(p, grid, threads);
  search_rows(p, walls, grid, skin, threads, track_roll, n_old);
  join_chunks(n, threads, track_roll);
  index_cross_pairs(n, threads);
}

std::int32_t NeighborList::keep_old_lists() {
  // The old lists are kept to look up the history of the pairs that stay.
  std::swap(old_start_, start);
  std::swap(old_j_, j);
  std::swap(old_xi_, xi);
  std::swap(old_roll_, roll);
  std::swap(old_wstart_, wstart);
  std::swap(old_wseg_, wseg);
  std::swap(old_wxi_, wxi);
  std::swap(old_wroll_, wroll);
  return old_start_.empty() ? 0 : static_cast<std::int32_t>(old_start_.size()) - 1;
}

void NeighborList::assign_reach(const Particles& p, double skin, bool adaptive) {
  const std::int32_t n = static_cast<std::int32_t>(p.size());
  // Reach of each particle. A pair not listed is at least s_i + s_j apart at the build, and
  // closes by at most |dr_i| + |dr_j| < s_i + s_j before the next one: no contact is missed
  // whatever the s_i; they only set how long the list lasts (about s_i / |v_i|) and its size.
  const double half = 0.5 * skin, reach_max = 4.0 * half;
  reach_.assign(n, half);
  wide_i_.clear();
  if (adaptive && n > 0) {
    speed2_.resize(n);
    for (std::int32_t i = 0; i < n; ++i) speed2_[i] = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i];
    const double vmax2 = *std::max_element(speed2_.begin(), speed2_.end());
    std::nth_element(speed2_.begin(), speed2_.begin() + n / 2, speed2_.end());
    // v_ref = max(v_max / 4, 2 v_median) (squared): the fastest lasts as long as a particle at
    // v_ref (the cap of 4 skin/2 makes a lower v_ref useless), and the bulk, up to twice the
    // median speed, keeps skin/2, so that a settled bed does not pay for longer lists (ex2
    // settled packing: 1 v_median costs 4% more CPU, 2 and 4 v_median nothing; ex2 filling,
    // first 12 s: 4635 rebuilds with 4 v_median, 4251 with 2, 3402 with 1; bench/dem_results.md).
    const double vref2 = std::max(vmax2 / 16.0, 4.0 * speed2_[n / 2]);
    for (std::int32_t i = 0; i < n; ++i) {
      const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i];
      if (!(v2 > vref2)) continue;
      // Same lifetime as a particle at v_ref: s_i / |v_i| = (skin/2) / v_ref.
      const double s_i = std::min(reach_max, half * std::sqrt(v2 / vref2));
      if (s_i > half) {
        reach_[i] = s_i;
        wide_i_.push_back(i);
      }
    }
  }
  wide = static_cast<std::int64_t>(wide_i_.size());
  reach2.resize(n);
  for (std::int32_t i = 0; i < n; ++i) reach2[i] = reach_[i] * reach_[i];
}

void NeighborList::clear_lists() {
  j.clear();
  xi.clear();
  roll.clear();
  react.clear();
  max_row = 0;
  chunks = 1;
  bound.assign({0, 0});
  cross_start.assign({0, 0});
  cross_k.clear();
  cross_j.clear();
  wseg.clear();
  wxi.clear();
  wroll.clear();
  wfx.clear();
  wfy.clear();
  wcx.clear();
  wcy.clear();
}

NeighborList::CellGrid NeighborList::cell_grid(const Particles& p, double skin) const {
  // Cell grid over the particles' bounding box; cells at least 2 r_max + skin wide.
  const std::int32_t n = static_cast<std::int32_t>(p.size());
  double xmin = p.x[0], xmax = p.x[0], ymin = p.y[0], ymax = p.y[0], rmax = p.r[0];
  for (std::int32_t i = 1; i < n; ++i) {
    xmin = std::min(xmin, p.x[i]);
    xmax = std::max(xmax, p.x[i]);
    ymin = std::min(ymin, p.y[i]);
    ymax = std::max(ymax, p.y[i]);
    rmax = std::max(rmax, p.r[i]);
  }
  double h = 2.0 * rmax + skin;
  auto ncell = [&](double hh) {
    return std::pair<std::int64_t, std::int64_t>{static_cast<std::int64_t>((xmax - xmin) / hh) + 1,
                                                 static_cast<std::int64_t>((ymax - ymin) / hh) + 1};
  };
  auto [nx, ny] = ncell(h);
  while (nx * ny > 4 * static_cast<std::int64_t>(n) + 64) {  // a stray particle: coarser cells
    h *= 1.5;
    std::tie(nx, ny) = ncell(h);
  }
  return CellGrid{xmin, ymin, 1.0 / h, rmax, static_cast<std::int32_t>(nx), static_cast<std::int32_t>(ny)};
}

void NeighborList::sort_into_cells(const Particles& p, const CellGrid& g, double half) {
  const std::int32_t n = static_cast<std::int32_t>(p.size());
  cell_of_.resize(n);
  cell_start_.assign(static_cast<std::size_t>(g.nx) * g.ny + 1, 0);
  for (std::int32_t i = 0; i < n; ++i) {
    const auto cx = std::min(g.nx - 1, static_cast<std::int32_t>((p.x[i] - g.xmin) * g.inv_h));
    const auto cy = std::min(g.ny - 1, static_cast<std::int32_t>((p.y[i] - g.ymin) * g.inv_h));
    cell_of_[i] = cy * g.nx + cx;
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_items_.resize(n);
  cell_x_.resize(n);
  cell_y_.resize(n);
  cell_r_.resize(n);
  cell_wide_.resize(n);
  count_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::int32_t i = 0; i < n; ++i) {  // ascending i per cell
    const std::int32_t s = count_[cell_of_[i]]++;
    cell_items_[s] = i;
    // A copy in cell order, so that the search streams through memory instead of gathering.
    cell_x_[s] = p.x[i];
    cell_y_[s] = p.y[i];
    cell_r_[s] = p.r[i];
    cell_wide_[s] = reach_[i] > half ? 1 : 0;
  }
}

void NeighborList::search_wide_pairs(const Particles& p, const CellGrid& g, int threads) {
  // Pairs with a wide particle: found by the one with the larger (s, index), which searches
  // the cells within 2 r_max + 2 s_i (enough, since the other's reach is not larger), and
  // stored as (lower index, higher index) in the row of the lower one, after its other pairs.
  const std::int32_t n = static_cast<std::int32_t>(p.size());
  extra_start_.assign(n + 1, 0);
  extra_j_.clear();
  if (wide_i_.empty()) return;
  if (static_cast<int>(extra_chunk_.size()) < threads) extra_chunk_.resize(threads);
  for (auto& e : extra_chunk_) e.clear();
  const std::int32_t nw_i = static_cast<std::int32_t>(wide_i_.size());
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    auto& out = extra_chunk_[t];
    for (std::int32_t q = nw_i * t / nt; q < nw_i * (t + 1) / nt; ++q) {
      const std::int32_t i = wide_i_[q];
      const double xi_ = p.x[i], yi_ = p.y[i], ri = p.r[i], si = reach_[i];
      const std::int32_t c = cell_of_[i];
      const std::int32_t cx = c % g.nx, cy = c / g.nx;
      const auto ring = static_cast<std::int32_t>(std::ceil((2.0 * g.rmax + 2.0 * si) * g.inv_h));
      const std::int32_t x_lo = std::max(0, cx - ring), x_hi = std::min(g.nx - 1, cx + ring);
      for (std::int32_t yy = std::max(0, cy - ring); yy <= std::min(g.ny - 1, cy + ring); ++yy) {
        const std::int32_t s_end = cell_start_[yy * g.nx + x_hi + 1];
        for (std::int32_t s = cell_start_[yy * g.nx + x_lo]; s < s_end; ++s) {
          const std::int32_t jj = cell_items_[s];
          const double sj = reach_[jj];
          if (jj == i || sj > si || (sj == si && jj > i)) continue;  // the other one owns it
          const double dx = cell_x_[s] - xi_, dy = cell_y_[s] - yi_, cut = ri + cell_r_[s] + si + sj;
          if (dx * dx + dy * dy < cut * cut) out.push_back({std::min(i, jj), std::max(i, jj)});
        }
      }
    }
  }
  extra_.clear();
  for (int t = 0; t < threads; ++t) extra_.insert(extra_.end(), extra_chunk_[t].begin(), extra_chunk_[t].end());
  std::sort(extra_.begin(), extra_.end());  // rows ascending j: independent of the threads
  extra_j_.resize(extra_.size());
  for (std::size_t q = 0; q < extra_.size(); ++q) {
    ++extra_start_[extra_[q].first + 1];
    extra_j_[q] = extra_[q].second;
  }
  for (std::int32_t i = 0; i < n; ++i) extra_start_[i + 1] += extra_start_[i];
}

// inline, as search_row_walls: both run once per row inside search_rows, and out of line
// their calls cost the build 3% (the settled ex2 packing, one thread).
inline void NeighborList::carry_pair_history(std::int32_t i, std::size_t row_begin, std::int32_t n_old, bool track_roll,
                                             Chunk& ch) const {
  // History from the old row of i (indices are stable: particles are only appended).
  for (std::size_t q = row_begin; q < ch.j.size(); ++q) {
    double h_xi = 0.0, h_roll = 0.0;
    if (i < n_old) {
      for (std::int32_t o = old_start_[i]; o < old_start_[i + 1]; ++o) {
        if (old_j_[o] == ch.j[q]) {
          h_xi = old_xi_[o];
          if (track_roll && !old_roll_.empty()) h_roll = old_roll_[o];
          break;
        }
      }
    }
    ch.xi.push_back(h_xi);
    if (track_roll) ch.roll.push_back(h_roll);
  }
}

inline void NeighborList::search_row_walls(std::int32_t i, double xi_, double yi_, double wall_reach,
                                           const std::vector<WallSegment>& walls, std::int32_t n_old, bool track_roll,
                                           Chunk& ch) {
  for (std::int32_t s = 0; s < static_cast<std::int32_t>(walls.size()); ++s) {
    const WallSegment& w = walls[s];
    if (!w.active) continue;
    double qx, qy, wnx, wny, ov;
    if (!wall_contact(w, xi_, yi_, wall_reach, wnx, wny, ov, qx, qy)) continue;
    double h_xi = 0.0, h_roll = 0.0;
    if (i < n_old) {
      for (std::int32_t o = old_wstart_[i]; o < old_wstart_[i + 1]; ++o) {
        if (old_wseg_[o] == s) {
          h_xi = old_wxi_[o];
          if (track_roll && !old_wroll_.empty()) h_roll = old_wroll_[o];
          break;
        }
      }
    }
    ch.wseg.push_back(s);
    ch.wxi.push_back(h_xi);
    if (track_roll) ch.wroll.push_back(h_roll);
    ++wcount_[i];
  }
}

void NeighborList::search_rows(const Particles& p, const std::vector<WallSegment>& walls, const CellGrid& g,
                               double skin, int threads, bool track_roll, std::int32_t n_old) {
  // Rows in parallel: each thread fills its own chunk for a contiguous range of i, then the
  // chunks are joined in thread order (join_chunks), so the lists do not depend on timing.
  const std::int32_t n = static_cast<std::int32_t>(p.size());
  const double half = 0.5 * skin;
  if (static_cast<int>(chunks_.size()) < threads) chunks_.resize(threads);
  for (auto& ch : chunks_) ch.clear();  // a runtime may give fewer threads than asked: no stale chunks
  count_.assign(n, 0);
  wcount_.assign(n, 0);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    const std::int32_t lo = static_cast<std::int32_t>(static_cast<std::int64_t>(n) * t / nt);
    const std::int32_t hi = static_cast<std::int32_t>(static_cast<std::int64_t>(n) * (t + 1) / nt);
    Chunk& ch = chunks_[t];
    const CellView view{cell_x_.data(),     cell_y_.data(),    cell_r_.data(), cell_items_.data(),
                        cell_start_.data(), cell_wide_.data(), g.nx,           g.ny};
    const std::int32_t nx = g.nx;  // a local: through g it is reloaded after every push_back
    const std::int32_t* cell_of = cell_of_.data();
    const std::int32_t* xs = extra_start_.data();
    const std::int32_t* xj = extra_j_.data();
    ch.clear();
    for (std::int32_t i = lo; i < hi; ++i) {
      const double xi_ = p.x[i], yi_ = p.y[i], ri = p.r[i];
      const std::int32_t c = cell_of[i];
      const std::size_t row_begin = ch.j.size();
      const double si = reach_[i];
      if (!(si > half)) search_narrow_row(view, i, c % nx, c / nx, xi_, yi_, ri, skin, ch.j);
      for (std::int32_t q = xs[i]; q < xs[i + 1]; ++q) ch.j.push_back(xj[q]);
      // Row order: cells in a fixed order, ascending index within a cell, then the pairs with
      // wide particles by ascending j. It depends only on the state, not on the thread count,
      // so the force sums do not either.
      count_[i] = static_cast<std::int32_t>(ch.j.size() - row_begin);
      carry_pair_history(i, row_begin, n_old, track_roll, ch);
      // Wall candidates within r_i + s_i + skin/2 (walls may move skin/4 between rebuilds).
      search_row_walls(i, xi_, yi_, si > half ? ri + si + half : ri + skin, walls, n_old, track_roll, ch);
    }
  }
}

void NeighborList::join_chunks(std::int32_t n, int threads, bool track_roll) {
  max_row = 0;
  for (std::int32_t i = 0; i < n; ++i) {
    max_row = std::max(max_row, count_[i]);
    start[i + 1] = start[i] + count_[i];
    wstart[i + 1] = wstart[i] + wcount_[i];
  }
  const std::size_t np = static_cast<std::size_t>(start[n]);
  const std::size_t nw = static_cast<std::size_t>(wstart[n]);
  // Without rolling resistance the rolling history is not kept at all (empty arrays).
  j.resize(np);
  xi.resize(np);
  roll.resize(track_roll ? np : 0);
  // Not cleared: the step writes react[k] of every cross pair before (C) reads it.
  react.resize(np);
  wseg.resize(nw);
  wxi.resize(nw);
  wroll.resize(track_roll ? nw : 0);
  wfx.assign(nw, 0.0);
  wfy.assign(nw, 0.0);
  wcx.assign(nw, 0.0);
  wcy.assign(nw, 0.0);
  std::size_t off = 0, woff = 0;
  for (int t = 0; t < threads; ++t) {
    const Chunk& ch = chunks_[t];
    std::copy(ch.j.begin(), ch.j.end(), j.begin() + off);
    std::copy(ch.xi.begin(), ch.xi.end(), xi.begin() + off);
    if (track_roll) std::copy(ch.roll.begin(), ch.roll.end(), roll.begin() + off);
    off += ch.j.size();
    std::copy(ch.wseg.begin(), ch.wseg.end(), wseg.begin() + woff);
    std::copy(ch.wxi.begin(), ch.wxi.end(), wxi.begin() + woff);
    if (track_roll) std::copy(ch.wroll.begin(), ch.wroll.end(), wroll.begin() + woff);
    woff += ch.wseg.size();
  }
}

void NeighborList::index_cross_pairs(std::int32_t n, int threads) {
  // Chunks (one per thread) and the cross pairs of each, ordered by (j, k).
  chunks = threads;
  bound.resize(chunks + 1);
  for (std::int32_t c = 0; c <= chunks; ++c)
    bound[c] = static_cast<std::int32_t>(static_cast<std::int64_t>(n) * c / chunks);
  cross_start.assign(chunks + 1, 0);
  cross_k.clear();
  cross_j.clear();
  std::vector<std::pair<std::int32_t, std::int32_t>>& jk = cross_scratch_;
  for (std::int32_t c = 0; c < chunks; ++c) {
    jk.clear();
    // Pairs whose j lies in chunk c and i in an earlier chunk.
    for (std::int32_t i = 0; i < bound[c]; ++i)
      for (std::int32_t k = start[i]; k < start[i + 1]; ++k)
        if (j[k] >= bound[c] && j[k] < bound[c + 1]) jk.push_back({j[k], k});
    std::sort(jk.begin(), jk.end());
    for (const auto& [jj, k] : jk) {
      cross_j.push_back(jj);
      cross_k.push_back(k);
    }
    cross_start[c + 1] = static_cast<std::int32_t>(cross_k.size());
  }
}

}  // namespace silo::dem
