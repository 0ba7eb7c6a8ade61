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
  auto& keyed = keyed_;  // kept between builds: no allocation a step
  keyed.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) keyed[i] = {key_of(pos[0][i], pos[1][i], pos[2][i]), std::uint32_t(i)};
  // Already sorted (the common case after a permutation): skip the sort.
  if (!std::is_sorted(keyed.begin(), keyed.end())) std::sort(keyed.begin(), keyed.end());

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

void CellGrid::mark_permuted() {
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = std::uint32_t(i);
  sorted_ = true;
}

std::int64_t CellGrid::cell_of(double x, double y, double z) const { return find(key_of(x, y, z)); }

}  // namespace dustsph
