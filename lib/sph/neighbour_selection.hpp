// The neighbour selection of the gather loops (docs/model.md Sect. 4): for each
// particle, the particles of the block of cells around its cell that lie
// closer than the support h, in a fixed candidate order, so that every sum
// over them is the same bits for any number of threads and any particle
// order.
//
// The test r^2 < h^2 is made in single precision, sixteen candidates a
// vector, on positions relative to a particle of the cell (so the values are
// at most a few h and their rounding is known), and in double precision,
// exactly as the sums see the positions, for the few candidates whose single
// precision r^2 lies within a band around h^2 wider than its rounding error:
// the selection is the double-precision one, candidate for candidate
// (docs/performance-log.md, "The rounds of the step").
#pragma once
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "cell_grid.hpp"

namespace dustsph {

// The neighbours of one particle: their indices, in candidate order (one
// buffer per thread), with room for the vector selection's overhang. The
// compiler's loops take them 64-bit, as wide as the doubles they fetch: the
// eight lanes then take one 512-bit register a value (with 32-bit indices
// GCC splits each value over two 256-bit registers and spills its sums;
// docs/performance-log.md, "The rounds of the step"). The hand-written pair loop, which reads them one by
// one, takes them 32-bit, as the selection makes them.
template <class Index>
struct NeighbourList {
  std::vector<Index> index;
  void reserve(std::size_t n) {
    if (index.size() < n + 16) index.resize(n + 16);
  }
};

// The candidates of one cell: the particles of the (2 reach + 1)^3 block of
// cells around it, in a fixed order (the block's runs of cells, each in cell
// order), copied once a cell as their indices and their positions relative
// to the cell's first particle, in single precision.
class CandidateBuffer {
 public:
  std::size_t size = 0;  // number of candidates

  // The candidates of cell c for the support sqrt(h2) [m].
  void load(const CellGrid& grid, std::size_t c, int reach, double h2, const std::vector<double>& px,
            const std::vector<double>& py, const std::vector<double>& pz) {
    const auto& order = grid.order();
    const std::uint32_t a0 = order[grid.begin(c)];
    x0_ = px[a0], y0_ = py[a0], z0_ = pz[a0];
    size = 0;
    grid.for_each_block_run(c, reach, cursor_, [&](std::uint32_t b0, std::uint32_t b1) {
      const std::size_t end = size + (b1 - b0);
      if (index_.size() < end + kWidth) grow(2 * end + kWidth);
#if defined(__AVX512F__)
      if (grid.sorted())  // a run of consecutive particles: a vector copy
        copy_run(b0, b1, px.data(), py.data(), pz.data());
      else
#endif
        for (std::uint32_t k = b0, q = std::uint32_t(size); k < b1; ++k, ++q) {
          const std::uint32_t b = order[k];
          index_[q] = b;
          x_[q] = float(px[b] - x0_), y_[q] = float(py[b] - y0_), z_[q] = float(pz[b] - z0_);
        }
      size = end;
    });
    // Far-away padding to a whole vector: no lane needs a mask.
    for (std::size_t q = size; q < size + kWidth; ++q) index_[q] = 0, x_[q] = y_[q] = z_[q] = kFar;
    set_band(h2, (reach + 1) * grid.cell_size());
  }

  // Writes the candidates closer than the support sqrt(h2) of load() to
  // (xa, ya, za) to `out`, in candidate order (a particle there is among
  // them: r = 0); returns their number. The test is r^2 < h2 with
  // r^2 = fma(dz, dz, fma(dy, dy, dx dx)) in double precision from
  // (px, py, pz), the arrays the candidates were loaded from. `out` has room
  // for size + 16 entries (the vector selection's overhang).
  template <class Index>
  std::size_t select(double xa, double ya, double za, const std::vector<double>& px, const std::vector<double>& py,
                     const std::vector<double>& pz, Index* out) const {
    const double h2 = h2_;
    static_assert(std::is_same_v<Index, std::int64_t> || std::is_same_v<Index, std::uint32_t>);
    std::size_t m = 0;
#if defined(__AVX512F__)
    const __m512 lo = _mm512_set1_ps(band_lo_), hi = _mm512_set1_ps(band_hi_);
    const __m512 ua = _mm512_set1_ps(float(xa - x0_)), va = _mm512_set1_ps(float(ya - y0_)),
                 wa = _mm512_set1_ps(float(za - z0_));
    for (std::size_t k = 0; k < size; k += kWidth) {
      const __m512 dx = _mm512_sub_ps(ua, _mm512_loadu_ps(x_.data() + k));
      const __m512 dy = _mm512_sub_ps(va, _mm512_loadu_ps(y_.data() + k));
      const __m512 dz = _mm512_sub_ps(wa, _mm512_loadu_ps(z_.data() + k));
      const __m512 r2 = _mm512_fmadd_ps(dz, dz, _mm512_fmadd_ps(dy, dy, _mm512_mul_ps(dx, dx)));
      __mmask16 keep = _mm512_cmp_ps_mask(r2, lo, _CMP_LT_OQ);
      // The candidates in the band: the double-precision test decides.
      __mmask16 near = _mm512_cmp_ps_mask(r2, hi, _CMP_LT_OQ) & __mmask16(~keep);
      while (near) {
        const int l = __builtin_ctz(near);
        near = __mmask16(near & (near - 1));
        if (exact_r2(xa, ya, za, px, py, pz, index_[k + std::size_t(l)]) < h2) keep = __mmask16(keep | (1u << l));
      }
      // The kept 32-bit indices, compressed and stored unmasked; for 64-bit
      // output widened in two halves of eight first.
      const __m512i ids = _mm512_maskz_compress_epi32(
          keep, _mm512_loadu_si512(reinterpret_cast<const void*>(index_.data() + k)));
      if constexpr (sizeof(Index) == 4) {
        _mm512_storeu_si512(out + m, ids);
      } else {
        // (The zero-masked forms with every lane kept compile to the same
        // instructions as the plain ones, which GCC 12 wrongly reports as
        // reading an uninitialised register.)
        _mm512_storeu_si512(out + m,
                            _mm512_maskz_cvtepu32_epi64(0xff, _mm512_maskz_extracti64x4_epi64(0xff, ids, 0)));
        _mm512_storeu_si512(out + m + 8,
                            _mm512_maskz_cvtepu32_epi64(0xff, _mm512_maskz_extracti64x4_epi64(0xff, ids, 1)));
      }
      m += std::size_t(__builtin_popcount(keep));
    }
#else
    for (std::size_t k = 0; k < size; ++k) {
      out[m] = Index(index_[k]);
      m += exact_r2(xa, ya, za, px, py, pz, index_[k]) < h2;
    }
#endif
    return m;
  }

 private:
  static constexpr std::size_t kWidth = 16;  // candidates a vector
  static constexpr float kFar = 1e18f;       // the padding's coordinate [m]: r^2 ~ 1e36, finite

  // The band [lo, hi) of single-precision r^2 around h2 that the double
  // test decides, for candidates within E [m] of the cell's first particle
  // along each axis ((reach + 1) cells: the block, and the cell's own
  // particles). Each relative coordinate (at most E) is rounded once
  // (eps E), their differences (at most about h near the threshold) once
  // more (eps h), and the sum of the squares three times (3 eps h^2), so that
  //   |r^2_single - r^2| <= eps (4 sqrt(3) h E + 2 sqrt(3) h^2 + 3 h^2),
  // eps = 2^-24. The band is 16 times wider than the first two terms'
  // bound together with the third's; h2 itself is far above the band.
  void set_band(double h2, double extent) {
    const double h = std::sqrt(h2), eps = 0x1p-24;
    const double band = 16.0 * eps * (7.0 * h * extent + 7.0 * h2);
    h2_ = h2, band_lo_ = float(h2 - band), band_hi_ = float(h2 + band);
  }
  static double exact_r2(double xa, double ya, double za, const std::vector<double>& px,
                         const std::vector<double>& py, const std::vector<double>& pz, std::uint32_t b) {
    const double dx = xa - px[b], dy = ya - py[b], dz = za - pz[b];
    return std::fma(dz, dz, std::fma(dy, dy, dx * dx));
  }
#if defined(__AVX512F__)
  // The run [b0, b1) of the arrays in cell order: eight a vector; the last,
  // partial one loads masked and stores whole (the buffer has room for a
  // vector beyond its end). (The conversion's zero-masked form with every
  // lane kept compiles to the plain one, which GCC 12 wrongly reports as
  // reading an uninitialised register.)
  void copy_run(std::uint32_t b0, std::uint32_t b1, const double* __restrict px, const double* __restrict py,
                const double* __restrict pz) {
    const std::size_t n = b1 - b0;
    std::uint32_t* __restrict idx = index_.data() + size;
    float *__restrict cx = x_.data() + size, *__restrict cy = y_.data() + size, *__restrict cz = z_.data() + size;
    const __m512d ox = _mm512_set1_pd(x0_), oy = _mm512_set1_pd(y0_), oz = _mm512_set1_pd(z0_);
    __m256i id = _mm256_add_epi32(_mm256_set1_epi32(int(b0)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    const __m256i eight = _mm256_set1_epi32(8);
    for (std::size_t i = 0; i < n; i += 8, id = _mm256_add_epi32(id, eight)) {
      const __mmask8 live = n - i >= 8 ? __mmask8(0xff) : __mmask8((1u << (n - i)) - 1);
      const std::size_t b = b0 + i;
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(idx + i), id);
      _mm256_storeu_ps(cx + i, _mm512_maskz_cvtpd_ps(0xff, _mm512_sub_pd(_mm512_maskz_loadu_pd(live, px + b), ox)));
      _mm256_storeu_ps(cy + i, _mm512_maskz_cvtpd_ps(0xff, _mm512_sub_pd(_mm512_maskz_loadu_pd(live, py + b), oy)));
      _mm256_storeu_ps(cz + i, _mm512_maskz_cvtpd_ps(0xff, _mm512_sub_pd(_mm512_maskz_loadu_pd(live, pz + b), oz)));
    }
  }
#endif
  void grow(std::size_t n) { index_.resize(n), x_.resize(n), y_.resize(n), z_.resize(n); }

  std::vector<std::uint32_t> index_;  // the candidates' particle indices
  std::vector<float> x_, y_, z_;      // their positions relative to (x0, y0, z0) [m]
  double x0_ = 0, y0_ = 0, z0_ = 0;   // the cell's first particle [m]
  double h2_ = 0;                     // the support squared [m^2]
  float band_lo_ = 0, band_hi_ = 0;   // set_band [m^2]
  CellGrid::BlockCursor cursor_;      // the block of the previous cell
};

}  // namespace dustsph
