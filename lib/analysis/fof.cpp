#include "fof.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "cell_grid.hpp"
#include "error.hpp"

namespace dustsph {
namespace {

// Union-find over sorted positions. A root is always linked under the
// smaller root, and path halving only shortens chains, so parent[k] <= k
// holds throughout: the result is the same whatever order the links come in.
struct UnionFind {
  std::vector<std::uint32_t> parent;

  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), std::uint32_t(0)); }
  std::uint32_t find(std::uint32_t a) {
    while (parent[a] != a) {
      parent[a] = parent[parent[a]];
      a = parent[a];
    }
    return a;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a < b) parent[b] = a;
    else if (b < a) parent[a] = b;
  }
  // Each position's root, in one ascending pass (valid because parent[k] <= k).
  std::vector<std::uint32_t> roots() const {
    std::vector<std::uint32_t> r(parent.size());
    for (std::size_t k = 0; k < parent.size(); ++k) r[k] = parent[k] == k ? std::uint32_t(k) : r[parent[k]];
    return r;
  }
};

}  // namespace

FofResult friends_of_friends(const std::array<std::vector<double>, 3>& pos, const std::vector<double>& mass,
                             double linking_length) {
  if (!(linking_length > 0) || !std::isfinite(linking_length))
    throw Error("the linking length must be finite and positive");
  const std::size_t n = mass.size();
  if (pos[0].size() != n || pos[1].size() != n || pos[2].size() != n)
    throw Error("internal: friends_of_friends got position and mass arrays of different lengths");
  FofResult result;
  if (n == 0) return result;
  const double l2 = linking_length * linking_length;

  // Cell list of edge l: every friend of a particle lies in its own cell or
  // one of the 26 around it.
  double t0 = omp_get_wtime();
  CellGrid grid;
  grid.build(pos, linking_length);
  const std::vector<std::uint32_t>& order = grid.order();
  const std::size_t cells = grid.cells();
  std::vector<double> x(n), y(n), z(n);  // positions in cell order
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) x[k] = pos[0][order[k]], y[k] = pos[1][order[k]], z[k] = pos[2][order[k]];
  double t1 = omp_get_wtime();

  // 1. Links within each cell. A cell's union-find touches only its own
  // positions, so cells are independent and run in parallel.
  UnionFind uf(n);
  std::vector<std::uint8_t> one_component(n, 0);  // at each cell's first position
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t c = 0; c < cells; ++c) {
    const std::uint32_t b = grid.begin(c), e = grid.end(c);
    for (std::uint32_t a = b + 1; a < e; ++a)
      for (std::uint32_t q = b; q < a; ++q)
        if (are_friends(x[a] - x[q], y[a] - y[q], z[a] - z[q], l2)) uf.unite(a, q);
    bool single = true;
    const std::uint32_t root = uf.find(b);
    for (std::uint32_t a = b + 1; a < e && single; ++a) single = uf.find(a) == root;
    one_component[b] = single;
  }

  // 2. Links between neighbouring cells, each pair once (from the cell that
  // comes first). Two cells that are each one component need one link, and
  // none once they are already joined: in a body, almost every pair of cells
  // is settled by a find or two.
  for (std::size_t c = 0; c < cells; ++c) {
    const std::uint32_t b = grid.begin(c), e = grid.end(c);
    grid.for_each_neighbour_cell(c, 1, [&](std::uint32_t nb, std::uint32_t ne) {
      if (nb <= b) return;  // the pair is handled from the other cell (or is this cell)
      if (one_component[b] && one_component[nb]) {
        if (uf.find(b) == uf.find(nb)) return;
        for (std::uint32_t a = b; a < e; ++a)
          for (std::uint32_t q = nb; q < ne; ++q)
            if (are_friends(x[a] - x[q], y[a] - y[q], z[a] - z[q], l2)) {
              uf.unite(a, q);
              return;
            }
        return;
      }
      for (std::uint32_t a = b; a < e; ++a)
        for (std::uint32_t q = nb; q < ne; ++q)
          if (are_friends(x[a] - x[q], y[a] - y[q], z[a] - z[q], l2)) uf.unite(a, q);
    });
  }
  double t2 = omp_get_wtime();

  // 3. Components in particle-index order: component masses summed in that
  // order, each component known by the smallest index it holds.
  std::vector<std::uint32_t> root = uf.roots();
  std::vector<std::uint32_t> root_of(n);  // per particle (original index)
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) root_of[order[k]] = root[k];
  std::vector<std::int64_t> component_of_root(n, -1), component(n);
  std::vector<double> component_mass;
  for (std::size_t i = 0; i < n; ++i) {
    std::int64_t& c = component_of_root[root_of[i]];
    if (c < 0) {
      c = std::int64_t(component_mass.size());
      component_mass.push_back(0.0);
    }
    component_mass[std::size_t(c)] += mass[i];
    component[i] = c;
  }
  const std::size_t nc = component_mass.size();
  std::vector<std::size_t> rank(nc);
  std::iota(rank.begin(), rank.end(), std::size_t(0));
  // Decreasing mass; ties by the smallest particle index (components are
  // numbered by their smallest index, so a stable sort keeps that order).
  std::stable_sort(rank.begin(), rank.end(),
                   [&](std::size_t a, std::size_t b) { return component_mass[a] > component_mass[b]; });
  std::vector<std::int64_t> number(nc);
  for (std::size_t r = 0; r < nc; ++r) number[rank[r]] = std::int64_t(r);
  result.fragment.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) result.fragment[i] = number[std::size_t(component[i])];
  result.n_fragments = std::int64_t(nc);
  double t3 = omp_get_wtime();
  result.timing = {t1 - t0, t2 - t1, t3 - t2};
  return result;
}

std::vector<std::int64_t> find_fragments(const std::array<std::vector<double>, 3>& pos,
                                         const std::vector<double>& mass, double linking_length) {
  return friends_of_friends(pos, mass, linking_length).fragment;
}

}  // namespace dustsph
