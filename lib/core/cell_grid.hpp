// Neighbour search in O(N) on an unbounded domain (docs/model.md Sect. 4):
// particles are binned into cubic cells whose integer coordinates are packed
// into a 63-bit key (21 bits an axis, wrapping), sorted by key, and found
// through an open-addressing hash table. Memory grows with the number of
// occupied cells, never with the bounding box, so a particle 1 km away costs
// one cell. Keys that wrap onto each other only add candidates that the
// caller's distance test rejects.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace dustsph {

class CellGrid {
 public:
  // Bins the points (x = pos[0], ...) into cells of edge `cell` [m].
  void build(const std::array<std::vector<double>, 3>& pos, double cell);

  double cell_size() const { return cell_; }
  std::size_t cells() const { return cell_key_.size(); }
  // Particle indices sorted by cell; cell c holds order()[begin(c) .. end(c)).
  const std::vector<std::uint32_t>& order() const { return order_; }
  std::uint32_t begin(std::size_t c) const { return start_[c]; }
  std::uint32_t end(std::size_t c) const { return start_[c + 1]; }
  // Marks the particle arrays as permuted by order(): order() becomes identity.
  void mark_permuted();

  // Calls f(begin, end) for each occupied cell within `reach` cells of cell c
  // along every axis (the (2 reach + 1)^3 block), in a fixed order.
  template <class F>
  void for_each_neighbour_cell(std::size_t c, int reach, F&& f) const {
    std::uint64_t k = cell_key_[c];
    std::int64_t ix = std::int64_t(k >> 42) & kMask, iy = std::int64_t(k >> 21) & kMask, iz = std::int64_t(k) & kMask;
    for (int dx = -reach; dx <= reach; ++dx)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dz = -reach; dz <= reach; ++dz) {
          std::int64_t n = find(pack(ix + dx, iy + dy, iz + dz));
          if (n >= 0) f(start_[n], start_[n + 1]);
        }
  }
  // The same block as runs of particles: cells adjacent along z that are
  // also adjacent in the cell order (keys ascend, z fastest) are one call
  // f(begin, end); the particles come in the same order as from
  // for_each_neighbour_cell. The next cell of a run is checked by its key,
  // so most of the block needs no hash lookup.
  template <class F>
  void for_each_neighbour_run(std::size_t c, int reach, F&& f) const {
    std::uint64_t k = cell_key_[c];
    std::int64_t ix = std::int64_t(k >> 42) & kMask, iy = std::int64_t(k >> 21) & kMask, iz = std::int64_t(k) & kMask;
    const std::int64_t ncell = std::int64_t(cell_key_.size());
    for (int dx = -reach; dx <= reach; ++dx)
      for (int dy = -reach; dy <= reach; ++dy) {
        std::int64_t first = -1, last = -1;
        for (int dz = -reach; dz <= reach; ++dz) {
          const std::uint64_t key = pack(ix + dx, iy + dy, iz + dz);
          const std::int64_t n = (last >= 0 && last + 1 < ncell && cell_key_[last + 1] == key) ? last + 1 : find(key);
          if (n >= 0 && last >= 0 && n == last + 1) {
            last = n;
            continue;
          }
          if (first >= 0) f(start_[first], start_[last + 1]);
          first = last = n;  // -1 when the cell is empty
        }
        if (first >= 0) f(start_[first], start_[last + 1]);
      }
  }
  // What for_each_block_run keeps from one call to the next: for each column
  // (dx, dy) of the block around the last cell, the range [lo, hi) of the
  // cells it holds, as indices into the cells (one cursor per thread).
  struct BlockCursor {
    std::int64_t cell = -1;  // the cell the ranges are for; -1: none
    std::vector<std::int64_t> lo, hi;
  };
  // The runs of for_each_neighbour_run (the same particles in the same
  // order), for a caller that visits cells in ascending order. Within a
  // column of the block the cells iz - reach .. iz + reach are consecutive in
  // key order (z fastest), so each column is one range of cells; when cell c
  // lies in the same (x, y) column as the cursor's cell, above it, each
  // range moves up by comparisons of neighbouring keys, which are in cache,
  // instead of a hash lookup a column. Where the z range wraps (negative
  // coordinates) the block is found as for_each_neighbour_run finds it.
  template <class F>
  void for_each_block_run(std::size_t c, int reach, BlockCursor& cur, F&& f) const {
    const std::uint64_t k = cell_key_[c];
    const std::int64_t ix = std::int64_t(k >> 42) & kMask, iy = std::int64_t(k >> 21) & kMask, iz = std::int64_t(k) & kMask;
    if (iz < reach || iz > kMask - reach) {
      cur.cell = -1;
      for_each_neighbour_run(c, reach, f);
      return;
    }
    const std::size_t columns = std::size_t(2 * reach + 1) * std::size_t(2 * reach + 1);
    const bool advance = cur.cell >= 0 && std::int64_t(c) > cur.cell && cur.lo.size() == columns &&
                         (cell_key_[std::size_t(cur.cell)] >> 21) == (k >> 21);
    cur.lo.resize(columns), cur.hi.resize(columns);
    const std::int64_t ncell = std::int64_t(cell_key_.size());
    std::size_t j = 0;
    for (int dx = -reach; dx <= reach; ++dx)
      for (int dy = -reach; dy <= reach; ++dy, ++j) {
        const std::uint64_t kmin = pack(ix + dx, iy + dy, iz - reach), kmax = kmin + std::uint64_t(2 * reach);
        std::int64_t lo, hi;
        if (advance) {
          lo = cur.lo[j], hi = cur.hi[j];
          while (lo < ncell && cell_key_[std::size_t(lo)] < kmin) ++lo;
          hi = std::max(hi, lo);
        } else {
          lo = hi = std::lower_bound(cell_key_.begin(), cell_key_.end(), kmin) - cell_key_.begin();
        }
        while (hi < ncell && cell_key_[std::size_t(hi)] <= kmax) ++hi;
        cur.lo[j] = lo, cur.hi[j] = hi;
        if (lo < hi) f(start_[std::size_t(lo)], start_[std::size_t(hi)]);
      }
    cur.cell = std::int64_t(c);
  }
  // True when the particle arrays are in cell order (order() is identity).
  bool sorted() const { return sorted_; }
  // The cell of a point; -1 if no particle is there.
  std::int64_t cell_of(double x, double y, double z) const;

 private:
  static constexpr std::int64_t kMask = (1 << 21) - 1;
  static std::uint64_t pack(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
    return (std::uint64_t(ix & kMask) << 42) | (std::uint64_t(iy & kMask) << 21) | std::uint64_t(iz & kMask);
  }
  std::uint64_t key_of(double x, double y, double z) const;
  std::int64_t find(std::uint64_t key) const {
    std::size_t slot = hash(key);
    while (true) {
      std::int64_t c = table_[slot];
      if (c < 0) return -1;
      if (cell_key_[c] == key) return c;
      slot = (slot + 1) & (table_.size() - 1);
    }
  }
  std::size_t hash(std::uint64_t key) const { return std::size_t((key * 0x9E3779B97F4A7C15ull) >> shift_); }

  double cell_ = 0;
  int shift_ = 63;
  std::vector<std::uint32_t> order_;
  std::vector<std::uint64_t> cell_key_;  // one per occupied cell, ascending
  std::vector<std::uint32_t> start_;     // cells() + 1 offsets into order_
  std::vector<std::int64_t> table_;      // hash slot -> cell, -1 empty
  bool sorted_ = false;
  // (key, particle) in order, build's scratch; after mark_permuted() entry i
  // is particle i's key of that build (keyed_matches_), so the next build
  // sorts only the particles whose cell changed (sort_keyed).
  using Keyed = std::pair<std::uint64_t, std::uint32_t>;
  std::vector<Keyed> keyed_, moved_;
  std::vector<std::uint64_t> keys_;
  bool keyed_matches_ = false;
  void sort_keyed(const std::array<std::vector<double>, 3>& pos);
};

}  // namespace dustsph
