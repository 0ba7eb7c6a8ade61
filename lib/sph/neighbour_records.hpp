// Each particle's values as its neighbours' pair loops read them, one record
// of sixteen doubles (128 bytes, two cache lines) a particle, 64-byte
// aligned: x, v, m, rho in the first line; sigma/rho^2, the viscosity's
// sound speed c and Balsara's factor f in the second. The vector pair loop
// (pair_sums_avx512.hpp) loads eight records' lines and transposes them in
// registers, instead of fetching each value of each neighbour on its own.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dustsph {

// The fields of a record, in order.
enum RecordField {
  kRecX, kRecY, kRecZ, kRecVx, kRecVy, kRecVz, kRecMass, kRecRho,      // first cache line
  kRecP0, kRecP1, kRecP2, kRecP3, kRecP4, kRecP5, kRecC, kRecSwitch,  // sigma/rho^2 (StressComponent order), c, f
  kRecFields
};

class NeighbourRecords {
 public:
  void resize(std::size_t n) {
    if (storage_.size() != n * kRecFields + 8) storage_.assign(n * kRecFields + 8, 0.0);
    const auto addr = reinterpret_cast<std::uintptr_t>(storage_.data());
    base_ = storage_.data() + ((64 - addr % 64) % 64) / sizeof(double);
  }
  double* record(std::size_t a) { return base_ + a * kRecFields; }
  const double* record(std::size_t a) const { return base_ + a * kRecFields; }

 private:
  std::vector<double> storage_;
  double* base_ = nullptr;
};

}  // namespace dustsph
