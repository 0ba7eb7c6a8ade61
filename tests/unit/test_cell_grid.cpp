// The hashed cell list (lib/core/cell_grid.*): the neighbour pairs it yields equal
// a brute-force O(N^2) search, on an unbounded domain (docs/model.md Sect. 4).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "cell_grid.hpp"
#include "rng.hpp"

using namespace dustsph;

namespace {

using Pairs = std::set<std::pair<std::uint32_t, std::uint32_t>>;
using Points = std::array<std::vector<double>, 3>;

double dist(const Points& x, std::size_t a, std::size_t b) {
  return std::hypot(x[0][a] - x[0][b], x[1][a] - x[1][b], x[2][a] - x[2][b]);
}

Pairs brute_force(const Points& x, double r) {
  Pairs out;
  for (std::size_t a = 0; a < x[0].size(); ++a)
    for (std::size_t b = a + 1; b < x[0].size(); ++b)
      if (dist(x, a, b) <= r) out.insert({std::uint32_t(a), std::uint32_t(b)});
  return out;
}

Pairs with_grid(const Points& x, double r) {
  CellGrid grid;
  grid.build(x, r);
  Pairs out;
  for (std::size_t c = 0; c < grid.cells(); ++c)
    for (std::uint32_t s = grid.begin(c); s < grid.end(c); ++s) {
      std::uint32_t a = grid.order()[s];
      grid.for_each_neighbour_cell(c, 1, [&](std::uint32_t b0, std::uint32_t b1) {
        for (std::uint32_t t = b0; t < b1; ++t) {
          std::uint32_t b = grid.order()[t];
          if (a < b && dist(x, a, b) <= r) out.insert({a, b});
        }
      });
    }
  return out;
}

void add(Points& x, double px, double py, double pz) {
  x[0].push_back(px);
  x[1].push_back(py);
  x[2].push_back(pz);
}

// n points uniform in a cube of edge `size` centred on c.
void cloud(Points& x, Rng& rng, std::size_t n, std::array<double, 3> c, double size) {
  for (std::size_t i = 0; i < n; ++i)
    add(x, c[0] + size * (rng.uniform() - 0.5), c[1] + size * (rng.uniform() - 0.5),
        c[2] + size * (rng.uniform() - 0.5));
}

}  // namespace

TEST(CellGrid, PairsEqualBruteForce) {
  Rng rng(7, 0);
  Points x;
  const double h = 0.01;
  cloud(x, rng, 1500, {0, 0, 0}, 0.08);           // a dense body around the origin
  cloud(x, rng, 200, {-0.03, -0.05, -0.02}, 0.02);  // negative coordinates
  cloud(x, rng, 100, {1000.0, 0, 0}, 0.03);         // a fragment 1 km away
  cloud(x, rng, 100, {-700.0, -1200.0, 3.0}, 0.03);  // and one far on the other side
  add(x, 0.0, 0.0, 0.0), add(x, h, 0.0, 0.0);      // a pair at exactly h
  Pairs want = brute_force(x, h), got = with_grid(x, h);
  EXPECT_GT(want.size(), 1000u);  // the test has pairs to find
  EXPECT_EQ(got, want);
  EXPECT_TRUE(got.count({std::uint32_t(x[0].size() - 2), std::uint32_t(x[0].size() - 1)}));
}

TEST(CellGrid, PointsOnCellBoundaries) {
  // Lattice points fall exactly on cell faces: the paper's lattice, cell = h.
  Points x;
  const double dx = 2.6e-3, h = 3.75 * dx;
  for (int i = -6; i <= 6; ++i)
    for (int j = -6; j <= 6; ++j)
      for (int k = -6; k <= 6; ++k) add(x, i * dx, j * dx, k * dx);
  EXPECT_EQ(with_grid(x, h), brute_force(x, h));
}

TEST(CellGrid, WrappedKeysAddNoFalsePairs) {
  // 2^21 cells apart, two points share a key; they must not become neighbours.
  Points x;
  const double h = 0.01, wrap = double(1 << 21) * h;
  add(x, 0.001, 0.001, 0.001);
  add(x, 0.001 + wrap, 0.001, 0.001);
  add(x, 0.005, 0.001, 0.001);
  add(x, 0.001, 0.001 - wrap, 0.004);
  Pairs got = with_grid(x, h);
  EXPECT_EQ(got, brute_force(x, h));
  EXPECT_EQ(got.size(), 1u);
}

TEST(CellGrid, OrderIsAPermutationAndCellsAreCompact) {
  Rng rng(3, 1);
  Points x;
  cloud(x, rng, 5000, {0.5, -0.5, 0}, 0.1);
  cloud(x, rng, 10, {1e3, 1e3, 1e3}, 1e-3);
  CellGrid grid;
  grid.build(x, 0.01);
  std::vector<std::uint32_t> o = grid.order();
  std::sort(o.begin(), o.end());
  for (std::size_t i = 0; i < o.size(); ++i) ASSERT_EQ(o[i], i);
  // Memory follows the occupied cells: about 10^3 in the cloud plus one far away,
  // not the (2e5)^3 of the bounding box.
  EXPECT_LE(grid.cells(), 1331u + 8u);
  EXPECT_EQ(grid.end(grid.cells() - 1), 5010u);
  // Every particle is found in its own cell.
  for (std::size_t c = 0; c < grid.cells(); ++c)
    for (std::uint32_t s = grid.begin(c); s < grid.end(c); ++s) {
      std::uint32_t a = grid.order()[s];
      ASSERT_EQ(grid.cell_of(x[0][a], x[1][a], x[2][a]), std::int64_t(c));
    }
  EXPECT_EQ(grid.cell_of(-50, -50, -50), -1);
}

TEST(CellGrid, RunsCoverTheBlockInTheSameOrder) {
  // for_each_neighbour_run merges cells adjacent along z, and
  // for_each_block_run follows a cursor through cells seen in ascending order
  // in chunks (as the threads of the force loop see them); both must yield
  // the particles of for_each_neighbour_cell, in the same order, also across
  // the wrap of the keys at negative coordinates, with holes in the block,
  // and for more than one reach.
  Rng rng(5, 2);
  Points x;
  cloud(x, rng, 3000, {0.0, 0.0, 0.0}, 0.12);  // straddles cell index 0
  cloud(x, rng, 40, {0.3, 0.3, 0.3}, 0.05);   // sparse: many empty cells
  CellGrid grid;
  grid.build(x, 0.01);
  for (int reach : {1, 2, 3}) {
    CellGrid::BlockCursor cursor[2];
    std::size_t listed = 0;
    for (std::size_t c = 0; c < grid.cells(); ++c) {
      std::vector<std::uint32_t> by_cell, by_run, by_cursor;
      const auto append = [](std::vector<std::uint32_t>& v) {
        return [&v](std::uint32_t b0, std::uint32_t b1) {
          for (std::uint32_t t = b0; t < b1; ++t) v.push_back(t);
        };
      };
      grid.for_each_neighbour_cell(c, reach, append(by_cell));
      grid.for_each_neighbour_run(c, reach, append(by_run));
      grid.for_each_block_run(c, reach, cursor[(c / 7) % 2], append(by_cursor));
      ASSERT_EQ(by_run, by_cell) << "cell " << c << ", reach " << reach;
      ASSERT_EQ(by_cursor, by_cell) << "cell " << c << ", reach " << reach;
      listed += by_cell.size();
    }
    EXPECT_GT(listed, 3040u);  // more than the cells' own particles
  }
}

TEST(CellGrid, SortedOnlyWhenTheArraysAreInCellOrder) {
  Rng rng(7, 1);
  Points x;
  cloud(x, rng, 500, {0, 0, 0}, 0.1);
  CellGrid grid;
  grid.build(x, 0.01);
  EXPECT_FALSE(grid.sorted());
  Points y = x;
  for (int d = 0; d < 3; ++d)
    for (std::size_t i = 0; i < x[0].size(); ++i) y[d][i] = x[d][grid.order()[i]];
  grid.build(y, 0.01);
  EXPECT_TRUE(grid.sorted());
}

TEST(CellGrid, AfterAPermutationOnlyTheMovedAreSortedAndTheGridIsAFreshOnes) {
  // The integrator's cycle: build, permute the arrays into order(),
  // mark_permuted(), move the particles, build again. The second build sorts
  // only the particles whose cell changed; its order and cells must be those
  // of a fresh grid built on the same positions.
  Rng rng(11, 1);
  Points x;
  cloud(x, rng, 4000, {0.05, -0.02, 0.0}, 0.1);
  CellGrid grid;
  grid.build(x, 0.01);
  for (int round = 0; round < 4; ++round) {
    Points y = x;
    for (int d = 0; d < 3; ++d)
      for (std::size_t i = 0; i < x[0].size(); ++i) y[d][i] = x[d][grid.order()[i]];
    grid.mark_permuted();
    // Most stay in their cells; some cross into a neighbour, a few jump far.
    for (std::size_t i = 0; i < y[0].size(); ++i)
      for (int d = 0; d < 3; ++d) y[d][i] += (i % 97 == 0 ? 0.05 : 0.002) * (rng.uniform() - 0.5);
    grid.build(y, 0.01);
    CellGrid fresh;
    fresh.build(y, 0.01);
    ASSERT_EQ(grid.order(), fresh.order()) << "round " << round;
    ASSERT_EQ(grid.cells(), fresh.cells());
    for (std::size_t c = 0; c <= grid.cells(); ++c) ASSERT_EQ(grid.begin(c), fresh.begin(c));
    EXPECT_EQ(grid.sorted(), fresh.sorted());
    x = y;
  }
}
