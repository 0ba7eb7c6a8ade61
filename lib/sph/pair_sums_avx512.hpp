// The pair loop of the production scene in AVX-512 registers: the raw
// velocity gradient and the acceleration of one particle a, with the
// artificial viscosity and optionally Balsara's switch, over its neighbours
// (docs/model.md Sect. 4; the same formulas as the generic loop of sph_rates.hpp,
// term by term):
//   (grad v)_a = -sum_b V_b v_ab (x) grad W_ab,   V_b = m_b / rho_b
//   dv_a/dt   =  sum_b m_b (sigma_a/rho_a^2 + sigma_b/rho_b^2 - Pi_ab I) . grad W_ab
//   mu_max    =  max_b (-mu_ab), the viscous signal of the Courant limit,
//   sum_b m_b Pi_ab v_ab . grad W_ab, the energy ledger's viscous power / m_a.
//
// Why by hand: the compiler's loop fetches each of sixteen values of each
// neighbour with a scalar load and an insert, more than half of its
// instructions (docs/performance-log.md, "The rounds of the step"). Here the neighbours come eight at a
// time as records (neighbour_records.hpp): sixteen aligned 512-bit loads and
// two 8 x 8 transposes give the sixteen values of eight neighbours.
//
// The neighbour list (which holds a itself once, see for_each_neighbourhood)
// is padded to a multiple of eight with a as well: a
// pair (a, a) adds exact zeros (x_aa = v_aa = 0, grad W = F x_aa = 0, and
// mu = 0), so no lane needs a mask. The sums are reduced in a fixed order,
// so the result depends only on the neighbour list: the same bits for any
// number of threads. It differs from the generic loop's by rounding (the
// order of the lanes' partial sums and of the contracted products).
#pragma once
#if defined(__AVX512F__)
#include <immintrin.h>

#include <cstddef>
#include <cstdint>

#include "kernel.hpp"
#include "neighbour_records.hpp"

namespace dustsph {

// The constants of the pair physics.
struct PairConstants {
  double h, eta2, alpha, beta;  // support [m], 0.01 h^2 [m^2], viscosity [1]
  double inv_h, norm;           // of the kernel, CubicSpline's own
};

// The sums of one particle.
struct PairSums {
  double G[9];       // raw velocity gradient, G[3 i + j] = dv_i/dx_j [1/s]
  double acc[3];     // [m/s^2]
  double mu_max;     // [m/s]
  double visc_power; // sum_b m_b Pi_ab v_ab . grad W_ab [W/kg]
};

namespace avx512 {

// The plain intrinsics of these shuffles start from an undefined register,
// which GCC 12 wrongly reports as read uninitialised; the zero-masked forms
// with every lane kept compile to the same instructions.
inline __m512d unpacklo(__m512d a, __m512d b) { return _mm512_maskz_unpacklo_pd(0xff, a, b); }
inline __m512d unpackhi(__m512d a, __m512d b) { return _mm512_maskz_unpackhi_pd(0xff, a, b); }
template <int Imm>
inline __m512d lanes(__m512d a, __m512d b) { return _mm512_maskz_shuffle_f64x2(0xff, a, b, Imm); }
inline __m512d sqrt(__m512d a) { return _mm512_maskz_sqrt_pd(0xff, a); }
inline __m512d min(__m512d a, __m512d b) { return _mm512_maskz_min_pd(0xff, a, b); }
inline __m512d max(__m512d a, __m512d b) { return _mm512_maskz_max_pd(0xff, a, b); }
// The sum and the largest of the eight lanes, in a fixed order.
inline double sum(__m512d v) {
  alignas(64) double l[8];
  _mm512_store_pd(l, v);
  return ((l[0] + l[4]) + (l[2] + l[6])) + ((l[1] + l[5]) + (l[3] + l[7]));
}
inline double largest(__m512d v) {
  alignas(64) double l[8];
  _mm512_store_pd(l, v);
  double m = l[0];
  for (int i = 1; i < 8; ++i) m = l[i] > m ? l[i] : m;
  return m;
}

// Fields first .. first + 7 of the records of idx[0 .. 8) into f[0 .. 8),
// f[k] holding field first + k of the eight neighbours: unpack pairs of
// records, then exchange 128-bit lanes twice.
inline void transpose8(const NeighbourRecords& rec, const std::uint32_t* idx, int first, __m512d* f) {
  __m512d a[8], t[8], u[8];
  for (int i = 0; i < 8; ++i) a[i] = _mm512_load_pd(rec.record(std::size_t(idx[i])) + first);
  for (int i = 0; i < 4; ++i) {
    t[2 * i] = unpacklo(a[2 * i], a[2 * i + 1]);      // fields 0 2 4 6 of records 2i, 2i+1
    t[2 * i + 1] = unpackhi(a[2 * i], a[2 * i + 1]);  // fields 1 3 5 7
  }
  for (int g = 0; g < 8; g += 4) {  // records 0-3, then 4-7; fields (0,4) (2,6) (1,5) (3,7)
    u[g + 0] = lanes<0x88>(t[g + 0], t[g + 2]);
    u[g + 1] = lanes<0xDD>(t[g + 0], t[g + 2]);
    u[g + 2] = lanes<0x88>(t[g + 1], t[g + 3]);
    u[g + 3] = lanes<0xDD>(t[g + 1], t[g + 3]);
  }
  f[0] = lanes<0x88>(u[0], u[4]), f[4] = lanes<0xDD>(u[0], u[4]);
  f[2] = lanes<0x88>(u[1], u[5]), f[6] = lanes<0xDD>(u[1], u[5]);
  f[1] = lanes<0x88>(u[2], u[6]), f[5] = lanes<0xDD>(u[2], u[6]);
  f[3] = lanes<0x88>(u[3], u[7]), f[7] = lanes<0xDD>(u[3], u[7]);
}

}  // namespace avx512

// The sums of particle a over the neighbours idx[0 .. m8), m8 a multiple of
// eight (padded with a); ra is a's own record.
template <bool Switch>
inline void pair_sums_avx512(const NeighbourRecords& rec, const std::uint32_t* idx, std::size_t m8, const double* ra,
                             const PairConstants& k, PairSums& out) {
  using namespace avx512;
  const __m512d xa = _mm512_set1_pd(ra[kRecX]), ya = _mm512_set1_pd(ra[kRecY]), za = _mm512_set1_pd(ra[kRecZ]);
  const __m512d vxa = _mm512_set1_pd(ra[kRecVx]), vya = _mm512_set1_pd(ra[kRecVy]), vza = _mm512_set1_pd(ra[kRecVz]);
  const __m512d rho_a = _mm512_set1_pd(ra[kRecRho]), ca = _mm512_set1_pd(ra[kRecC]);
  const __m512d swa = _mm512_set1_pd(ra[kRecSwitch]);
  const __m512d Pa0 = _mm512_set1_pd(ra[kRecP0]), Pa1 = _mm512_set1_pd(ra[kRecP1]), Pa2 = _mm512_set1_pd(ra[kRecP2]);
  const __m512d Pa3 = _mm512_set1_pd(ra[kRecP3]), Pa4 = _mm512_set1_pd(ra[kRecP4]), Pa5 = _mm512_set1_pd(ra[kRecP5]);
  const __m512d inv_h = _mm512_set1_pd(k.inv_h), inv_h2 = _mm512_set1_pd(k.inv_h * k.inv_h);
  const __m512d norm = _mm512_set1_pd(k.norm), h = _mm512_set1_pd(k.h), eta2 = _mm512_set1_pd(k.eta2);
  const __m512d neg_alpha = _mm512_set1_pd(-k.alpha), beta = _mm512_set1_pd(k.beta);
  const __m512d one = _mm512_set1_pd(1.0), half = _mm512_set1_pd(0.5), zero = _mm512_setzero_pd();
  __m512d G0 = zero, G1 = zero, G2 = zero, G3 = zero, G4 = zero, G5 = zero, G6 = zero, G7 = zero, G8 = zero;
  __m512d ax = zero, ay = zero, az = zero, mu_max = zero, visc = zero;
  for (std::size_t q = 0; q < m8; q += 8) {
    __m512d f[16];
    transpose8(rec, idx + q, 0, f);
    transpose8(rec, idx + q, 8, f + 8);
    const __m512d dx = _mm512_sub_pd(xa, f[kRecX]), dy = _mm512_sub_pd(ya, f[kRecY]),
                  dz = _mm512_sub_pd(za, f[kRecZ]);  // x_ab
    const __m512d r2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
    const __m512d r = avx512::sqrt(r2);
    // F = (dW/dr)/r, CubicSpline::gradient_factor_nonzero
    const __m512d qh = _mm512_mul_pd(r, inv_h), t = _mm512_sub_pd(one, qh);
    const __m512d inner = _mm512_mul_pd(inv_h2, _mm512_fmadd_pd(_mm512_set1_pd(18.0), qh, _mm512_set1_pd(-12.0)));
    const __m512d outer =
        _mm512_div_pd(_mm512_mul_pd(inv_h, _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(-6.0), t), t)), r);
    const __mmask8 inside = _mm512_cmp_pd_mask(qh, half, _CMP_LE_OQ);
    const __m512d F = _mm512_mul_pd(norm, _mm512_mask_blend_pd(inside, outer, inner));
    const __m512d gx = _mm512_mul_pd(F, dx), gy = _mm512_mul_pd(F, dy), gz = _mm512_mul_pd(F, dz);  // grad_a W_ab
    const __m512d ux = _mm512_sub_pd(vxa, f[kRecVx]), uy = _mm512_sub_pd(vya, f[kRecVy]),
                  uz = _mm512_sub_pd(vza, f[kRecVz]);  // v_ab
    const __m512d Vb = _mm512_div_pd(f[kRecMass], f[kRecRho]);
    // (v_b - v_a) (x) grad W = -v_ab (x) grad W
    const __m512d Vux = _mm512_mul_pd(Vb, ux), Vuy = _mm512_mul_pd(Vb, uy), Vuz = _mm512_mul_pd(Vb, uz);
    G0 = _mm512_fnmadd_pd(Vux, gx, G0), G1 = _mm512_fnmadd_pd(Vux, gy, G1), G2 = _mm512_fnmadd_pd(Vux, gz, G2);
    G3 = _mm512_fnmadd_pd(Vuy, gx, G3), G4 = _mm512_fnmadd_pd(Vuy, gy, G4), G5 = _mm512_fnmadd_pd(Vuy, gz, G5);
    G6 = _mm512_fnmadd_pd(Vuz, gx, G6), G7 = _mm512_fnmadd_pd(Vuz, gy, G7), G8 = _mm512_fnmadd_pd(Vuz, gz, G8);
    // Monaghan & Gingold (1983), docs/model.md Sect. 4: only approaching pairs.
    const __m512d vdotx = _mm512_fmadd_pd(uz, dz, _mm512_fmadd_pd(uy, dy, _mm512_mul_pd(ux, dx)));
    const __m512d mu = _mm512_div_pd(_mm512_mul_pd(h, avx512::min(vdotx, zero)), _mm512_add_pd(r2, eta2));
    const __m512d c_ab = _mm512_mul_pd(half, _mm512_add_pd(ca, f[kRecC]));
    const __m512d rho_ab = _mm512_mul_pd(half, _mm512_add_pd(rho_a, f[kRecRho]));
    const __m512d Pi_raw = _mm512_div_pd(
        _mm512_fmadd_pd(_mm512_mul_pd(neg_alpha, c_ab), mu, _mm512_mul_pd(_mm512_mul_pd(beta, mu), mu)), rho_ab);
    __m512d Pi = Pi_raw, sw = one;
    if (Switch) {
      sw = _mm512_mul_pd(half, _mm512_add_pd(swa, f[kRecSwitch]));
      Pi = _mm512_mul_pd(Pi_raw, sw);
    }
    mu_max = avx512::max(mu_max, _mm512_sub_pd(zero, mu));
    const __m512d Txx = _mm512_sub_pd(_mm512_add_pd(Pa0, f[kRecP0]), Pi);
    const __m512d Txy = _mm512_add_pd(Pa1, f[kRecP1]), Txz = _mm512_add_pd(Pa2, f[kRecP2]);
    const __m512d Tyy = _mm512_sub_pd(_mm512_add_pd(Pa3, f[kRecP3]), Pi);
    const __m512d Tyz = _mm512_add_pd(Pa4, f[kRecP4]);
    const __m512d Tzz = _mm512_sub_pd(_mm512_add_pd(Pa5, f[kRecP5]), Pi);
    const __m512d mb = f[kRecMass];
    // The ledger's viscous power from Pi_raw and the switch factor, not from
    // Pi itself: a fourth use of the product Pi would keep the compiler from
    // contracting its three subtractions above into fused multiply-adds,
    // and change the rates' rounding.
    const __m512d visc_term = _mm512_mul_pd(_mm512_mul_pd(mb, Pi_raw), _mm512_mul_pd(F, vdotx));
    visc = Switch ? _mm512_fmadd_pd(visc_term, sw, visc) : _mm512_add_pd(visc_term, visc);
    ax = _mm512_fmadd_pd(mb, _mm512_fmadd_pd(Txz, gz, _mm512_fmadd_pd(Txy, gy, _mm512_mul_pd(Txx, gx))), ax);
    ay = _mm512_fmadd_pd(mb, _mm512_fmadd_pd(Tyz, gz, _mm512_fmadd_pd(Tyy, gy, _mm512_mul_pd(Txy, gx))), ay);
    az = _mm512_fmadd_pd(mb, _mm512_fmadd_pd(Tzz, gz, _mm512_fmadd_pd(Tyz, gy, _mm512_mul_pd(Txz, gx))), az);
  }
  const __m512d Gs[9] = {G0, G1, G2, G3, G4, G5, G6, G7, G8};
  for (int c = 0; c < 9; ++c) out.G[c] = sum(Gs[c]);
  out.acc[0] = sum(ax), out.acc[1] = sum(ay), out.acc[2] = sum(az);
  out.mu_max = largest(mu_max);
  out.visc_power = sum(visc);
}

}  // namespace dustsph
#endif
