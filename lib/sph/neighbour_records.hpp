// Each particle's values as its neighbours' pair loops read them, one record
// of sixteen values a particle, 64-byte aligned: x, v, m, rho, then
// sigma/rho^2, the viscosity's sound speed c and Balsara's factor f. In
// double (NeighbourRecords) a record is 128 bytes, two cache lines, and the
// vector pair loop (pair_sums_avx512.hpp) loads eight records' lines and
// transposes them in registers, instead of fetching each value of each
// neighbour on its own. In single precision (NeighbourRecordsSingle, for
// pair_sums_avx512_single.hpp) a record is one cache line, sixteen records
// one 16 x 16 transpose; its positions and velocities are stored relative
// to a reference point (RecordOrigin), so that their rounding is set by the
// bodies' extent and the velocities' spread, not by where they lie.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dustsph {

// The fields of a record, in order.
enum RecordField {
  kRecX, kRecY, kRecZ, kRecVx, kRecVy, kRecVz, kRecMass, kRecRho,      // a double record's first line
  kRecP0, kRecP1, kRecP2, kRecP3, kRecP4, kRecP5, kRecC, kRecSwitch,  // sigma/rho^2 (StressComponent order), c, f
  kRecFields
};

template <class T>
class BasicNeighbourRecords {
 public:
  void resize(std::size_t n) {
    constexpr std::size_t pad = 64 / sizeof(T);
    if (storage_.size() != n * kRecFields + pad) storage_.assign(n * kRecFields + pad, T(0));
    const auto addr = reinterpret_cast<std::uintptr_t>(storage_.data());
    base_ = storage_.data() + ((64 - addr % 64) % 64) / sizeof(T);
  }
  T* record(std::size_t a) { return base_ + a * kRecFields; }
  const T* record(std::size_t a) const { return base_ + a * kRecFields; }

 private:
  std::vector<T> storage_;
  T* base_ = nullptr;
};

using NeighbourRecords = BasicNeighbourRecords<double>;
using NeighbourRecordsSingle = BasicNeighbourRecords<float>;

// The reference point of a record's position [m] and velocity [m/s]: 0 for
// the double records (the particles' own values); for the single-precision
// ones the middle of the bounding boxes of the positions and of the
// velocities. A min and a max are exact in any order of reduction, so the
// records are the same bits for any number of threads and particle order.
struct RecordOrigin {
  double x[3] = {0, 0, 0}, v[3] = {0, 0, 0};
};

}  // namespace dustsph
