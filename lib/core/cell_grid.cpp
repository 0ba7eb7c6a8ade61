#include "cell_grid.hpp"

#include <algorithm>
#include <cmath>

#include "error.hpp"

namespace dustsph {

std::uint64_t CellGrid::key_of(double x, double y, double z) const {
  double inv = 1.0 / cell_;
  return pack(std::int64_t(std::floor(x * inv)), std::int64_t(std::floor(y * inv)), std::int64_t(std::floor(z * inv)));
}

void CellGrid::build(const std::array<std::vector<double>, 3>& pos, double cell) {
  if (!(cell > 0)) throw Error("internal: cell size must be positive");
  cell_ = cell;
  std::size_t n = pos[0].size();
  if (n >= (std::size_t(1) << 32)) throw Error("more than 2^32 particles are not supported");
  sort_keyed(pos);
  const auto& keyed = keyed_;

  order_.resize(n);
  cell_key_.clear();
  start_.clear();
  sorted_ = true;
  for (std::size_t i = 0; i < n; ++i) {
    order_[i] = keyed[i].second;
    sorted_ &= order_[i] == i;
    if (i == 0 || keyed[i].first != keyed[i - 1].first) {
      cell_key_.push_back(keyed[i].first);
      start_.push_back(std::uint32_t(i));
    }
  }
  start_.push_back(std::uint32_t(n));

  std::size_t size = 16;
  shift_ = 60;
  while (size < 2 * cell_key_.size()) size <<= 1, --shift_;
  table_.assign(size, -1);
  for (std::size_t c = 0; c < cell_key_.size(); ++c) {
    std::size_t slot = hash(cell_key_[c]);
    while (table_[slot] >= 0) slot = (slot + 1) & (size - 1);
    table_[slot] = std::int64_t(c);
  }
}

// keyed_ <- the (key, particle) pairs of `pos`, ascending. The pairs are
// distinct, so their order is unique and any way of sorting them gives the
// same grid. After a permutation into the previous build's order
// (mark_permuted) the particles whose key is unchanged are already in
// order; only those that changed cell since are sorted, then merged in:
// O(n) and a sort of the few, instead of a sort of all n.
void CellGrid::sort_keyed(const std::array<std::vector<double>, 3>& pos) {
  const std::size_t n = pos[0].size();
  keys_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) keys_[i] = key_of(pos[0][i], pos[1][i], pos[2][i]);
  if (keyed_matches_ && keyed_.size() == n) {
    // The kept ones packed to the front of keyed_, in order; the moved ones
    // sorted apart; then merged from the back, where neither is overwritten
    // before it is read.
    moved_.clear();
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Keyed e{keys_[i], std::uint32_t(i)};
      if (e.first == keyed_[i].first) keyed_[kept++] = e;
      else moved_.push_back(e);
    }
    std::sort(moved_.begin(), moved_.end());
    std::size_t out = n, from_kept = kept, from_moved = moved_.size();
    while (from_moved > 0)
      keyed_[--out] = (from_kept > 0 && moved_[from_moved - 1] < keyed_[from_kept - 1]) ? keyed_[--from_kept]
                                                                                      : moved_[--from_moved];
  } else {
    keyed_.resize(n);
    for (std::size_t i = 0; i < n; ++i) keyed_[i] = {keys_[i], std::uint32_t(i)};
    if (!std::is_sorted(keyed_.begin(), keyed_.end())) std::sort(keyed_.begin(), keyed_.end());
  }
  keyed_matches_ = false;
}

void CellGrid::mark_permuted() {
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = std::uint32_t(i);
  sorted_ = true;
  keyed_matches_ = true;
}

std::int64_t CellGrid::cell_of(double x, double y, double z) const { return find(key_of(x, y, z)); }

}  // namespace dustsph
