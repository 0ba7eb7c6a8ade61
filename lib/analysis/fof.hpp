// Friends-of-friends fragment finder (docs/model.md Sect. 6; paper Sect. 2:
// "two fragments are separate once their particles no longer interact").
//
// Two particles are friends when their distance is strictly below the
// linking length l:  |x_a - x_b| < l  (tested as the squared distance
// against l^2). A fragment is a connected component of the friendship graph.
// A cell list of cell edge l (CellGrid) and union-find make the search O(N).
//
// Fragments are numbered by decreasing mass, 0 = the most massive; equal
// masses are ordered by the smallest particle index they contain. The
// partition and the numbering do not depend on the thread count.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace dustsph {

// Wall-clock split of one search [s].
struct FofTiming {
  double grid = 0;        // binning into the cell list
  double union_find = 0;  // linking within and between cells
  double labels = 0;      // component masses, ordering, numbering
};

struct FofResult {
  std::vector<std::int64_t> fragment;  // per particle, 0 = most massive
  std::int64_t n_fragments = 0;
  FofTiming timing;
};

// The friendship test, shared by the finder and its tests.
inline bool are_friends(double dx, double dy, double dz, double linking_length_squared) {
  return dx * dx + dy * dy + dz * dz < linking_length_squared;
}

// The full search with its timing. Throws dustsph::Error if the linking
// length is not finite and positive or the arrays differ in length.
FofResult friends_of_friends(const std::array<std::vector<double>, 3>& pos, const std::vector<double>& mass,
                             double linking_length);

// Each particle's fragment index (the entry point collide uses for its census).
std::vector<std::int64_t> find_fragments(const std::array<std::vector<double>, 3>& pos,
                                         const std::vector<double>& mass, double linking_length);

}  // namespace dustsph
