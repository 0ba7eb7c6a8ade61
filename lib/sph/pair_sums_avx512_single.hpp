// The production scene's pair loop (pair_sums_avx512.hpp: the same formulas,
// term by term, docs/model.md Sect. 4) in single precision, sixteen pairs a
// 512-bit register instead of eight (sph.pair_precision = "single").
// The physics is a copy of the double loop's, in float intrinsics: one
// template for both gave the double loop's bits but a 1.8 % slower step (its
// constants held as vectors, seven more register moves), and one that
// broadcast scalars where they are used changed the double loop's
// contractions, and so its bits (docs/performance-log.md, "The pair loop in single precision"). A change to one
// loop's formulas is a change to both.
//
// What is single and what is not (docs/performance.md, "The pair loop in
// single precision"):
//   - each neighbour's values come from a record of sixteen floats
//     (NeighbourRecordsSingle), the positions and velocities relative to
//     the records' reference point (RecordOrigin), so x_ab and v_ab are the
//     differences of two floats of the bodies' extent and velocity spread;
//   - the kernel, its gradient, the viscosity and every pair term are float;
//   - each lane's partial sums are float (about 15 to 25 terms a lane at
//     the paper's h = 3.75 dx), and the sixteen lanes are reduced in double
//     in a fixed order;
//   - everything after the pair sums (the Jaumann rate, the continuity's
//     rho_a tr G, the ledger's powers, the time integration, the density
//     and the stress) stays double.
// fl(a - b) = -fl(b - a), so x_ab, r, grad W_ab and the symmetric sums of
// a pair are exactly antisymmetric or symmetric in a and b, as in double;
// pairwise momentum conservation then fails only by the float rounding of
// each particle's sums.
//
// The neighbour list (which holds a itself once) is padded to a multiple of
// sixteen with a: a pair (a, a) adds exact zeros. The result depends only on
// the neighbour list: the same bits for any number of threads.
#pragma once
#if defined(__AVX512F__)
#include <immintrin.h>

#include <cstddef>
#include <cstdint>

#include "neighbour_records.hpp"
#include "pair_sums_avx512.hpp"  // PairConstants, PairSums

namespace dustsph {

namespace avx512f {

// Zero-masked forms with every lane kept (see avx512::unpacklo).
inline __m512 unpacklo(__m512 a, __m512 b) { return _mm512_maskz_unpacklo_ps(0xffff, a, b); }
inline __m512 unpackhi(__m512 a, __m512 b) { return _mm512_maskz_unpackhi_ps(0xffff, a, b); }
inline __m512 unpacklo64(__m512 a, __m512 b) {
  return _mm512_castpd_ps(avx512::unpacklo(_mm512_castps_pd(a), _mm512_castps_pd(b)));
}
inline __m512 unpackhi64(__m512 a, __m512 b) {
  return _mm512_castpd_ps(avx512::unpackhi(_mm512_castps_pd(a), _mm512_castps_pd(b)));
}
template <int Imm>
inline __m512 lanes(__m512 a, __m512 b) { return _mm512_maskz_shuffle_f32x4(0xffff, a, b, Imm); }
inline __m512 sqrt(__m512 a) { return _mm512_maskz_sqrt_ps(0xffff, a); }
inline __m512 min(__m512 a, __m512 b) { return _mm512_maskz_min_ps(0xffff, a, b); }
inline __m512 max(__m512 a, __m512 b) { return _mm512_maskz_max_ps(0xffff, a, b); }

// The sixteen lanes as two vectors of eight doubles, lanes 0-7 and 8-15
// (through memory: GCC 12 reports the casts to 256 bits as reads of an
// uninitialised register).
struct Halves {
  __m512d low, high;
};
inline Halves halves(__m512 v) {
  alignas(64) float l[16];
  _mm512_store_ps(l, v);
  return {_mm512_maskz_cvtps_pd(0xff, _mm256_load_ps(l)), _mm512_maskz_cvtps_pd(0xff, _mm256_load_ps(l + 8))};
}
// The sum and the largest of the sixteen lanes, in double, in a fixed order.
inline double sum(__m512 v) {
  const Halves x = halves(v);
  return avx512::sum(_mm512_add_pd(x.low, x.high));
}
inline double largest(__m512 v) {
  const Halves x = halves(v);
  return avx512::largest(avx512::max(x.low, x.high));
}

// The sixteen fields of the records idx[0 .. 16) into f[0 .. 16), f[k]
// holding field k of the sixteen neighbours: interleave 32-bit values of
// pairs of records, then 64-bit pairs, which leaves field 4 L + m of records
// 4 j .. 4 j + 3 in 128-bit lane L of u[4 j + m]; a 4 x 4 transpose of the
// 128-bit lanes then gathers each field's four lanes.
inline void transpose16(const NeighbourRecordsSingle& rec, const std::uint32_t* idx, __m512* f) {
  __m512 a[16], t[16], u[16];
  for (int i = 0; i < 16; ++i) a[i] = _mm512_load_ps(rec.record(std::size_t(idx[i])));
  for (int i = 0; i < 8; ++i) {
    t[2 * i] = unpacklo(a[2 * i], a[2 * i + 1]);      // fields 4L, 4L+1 of records 2i, 2i+1
    t[2 * i + 1] = unpackhi(a[2 * i], a[2 * i + 1]);  // fields 4L+2, 4L+3
  }
  for (int j = 0; j < 4; ++j) {
    u[4 * j + 0] = unpacklo64(t[4 * j], t[4 * j + 2]);
    u[4 * j + 1] = unpackhi64(t[4 * j], t[4 * j + 2]);
    u[4 * j + 2] = unpacklo64(t[4 * j + 1], t[4 * j + 3]);
    u[4 * j + 3] = unpackhi64(t[4 * j + 1], t[4 * j + 3]);
  }
  for (int m = 0; m < 4; ++m) {
    const __m512 v0 = lanes<0x44>(u[m], u[4 + m]), v1 = lanes<0xEE>(u[m], u[4 + m]);
    const __m512 v2 = lanes<0x44>(u[8 + m], u[12 + m]), v3 = lanes<0xEE>(u[8 + m], u[12 + m]);
    f[m] = lanes<0x88>(v0, v2), f[4 + m] = lanes<0xDD>(v0, v2);
    f[8 + m] = lanes<0x88>(v1, v3), f[12 + m] = lanes<0xDD>(v1, v3);
  }
}

}  // namespace avx512f

// The sums of particle a over the neighbours idx[0 .. m16), m16 a multiple
// of sixteen (padded with a); ra is a's own record.
template <bool Switch>
inline void pair_sums_avx512_single(const NeighbourRecordsSingle& rec, const std::uint32_t* idx, std::size_t m16,
                                    const float* ra, const PairConstants& k, PairSums& out) {
  using namespace avx512f;
  const __m512 xa = _mm512_set1_ps(ra[kRecX]), ya = _mm512_set1_ps(ra[kRecY]), za = _mm512_set1_ps(ra[kRecZ]);
  const __m512 vxa = _mm512_set1_ps(ra[kRecVx]), vya = _mm512_set1_ps(ra[kRecVy]), vza = _mm512_set1_ps(ra[kRecVz]);
  const __m512 rho_a = _mm512_set1_ps(ra[kRecRho]), ca = _mm512_set1_ps(ra[kRecC]);
  const __m512 swa = _mm512_set1_ps(ra[kRecSwitch]);
  const __m512 Pa0 = _mm512_set1_ps(ra[kRecP0]), Pa1 = _mm512_set1_ps(ra[kRecP1]), Pa2 = _mm512_set1_ps(ra[kRecP2]);
  const __m512 Pa3 = _mm512_set1_ps(ra[kRecP3]), Pa4 = _mm512_set1_ps(ra[kRecP4]), Pa5 = _mm512_set1_ps(ra[kRecP5]);
  const __m512 inv_h = _mm512_set1_ps(float(k.inv_h)), inv_h2 = _mm512_set1_ps(float(k.inv_h * k.inv_h));
  const __m512 norm = _mm512_set1_ps(float(k.norm)), h = _mm512_set1_ps(float(k.h));
  const __m512 eta2 = _mm512_set1_ps(float(k.eta2));
  const __m512 neg_alpha = _mm512_set1_ps(float(-k.alpha)), beta = _mm512_set1_ps(float(k.beta));
  const __m512 one = _mm512_set1_ps(1.0f), half = _mm512_set1_ps(0.5f), zero = _mm512_setzero_ps();
  __m512 G0 = zero, G1 = zero, G2 = zero, G3 = zero, G4 = zero, G5 = zero, G6 = zero, G7 = zero, G8 = zero;
  __m512 ax = zero, ay = zero, az = zero, mu_max = zero, visc = zero;
  for (std::size_t q = 0; q < m16; q += 16) {
    __m512 f[16];
    transpose16(rec, idx + q, f);
    const __m512 dx = _mm512_sub_ps(xa, f[kRecX]), dy = _mm512_sub_ps(ya, f[kRecY]),
                 dz = _mm512_sub_ps(za, f[kRecZ]);  // x_ab
    const __m512 r2 = _mm512_fmadd_ps(dz, dz, _mm512_fmadd_ps(dy, dy, _mm512_mul_ps(dx, dx)));
    const __m512 r = avx512f::sqrt(r2);
    // F = (dW/dr)/r, CubicSpline::gradient_factor_nonzero
    const __m512 qh = _mm512_mul_ps(r, inv_h), t = _mm512_sub_ps(one, qh);
    const __m512 inner = _mm512_mul_ps(inv_h2, _mm512_fmadd_ps(_mm512_set1_ps(18.0f), qh, _mm512_set1_ps(-12.0f)));
    const __m512 outer =
        _mm512_div_ps(_mm512_mul_ps(inv_h, _mm512_mul_ps(_mm512_mul_ps(_mm512_set1_ps(-6.0f), t), t)), r);
    const __mmask16 inside = _mm512_cmp_ps_mask(qh, half, _CMP_LE_OQ);
    const __m512 F = _mm512_mul_ps(norm, _mm512_mask_blend_ps(inside, outer, inner));
    const __m512 gx = _mm512_mul_ps(F, dx), gy = _mm512_mul_ps(F, dy), gz = _mm512_mul_ps(F, dz);  // grad_a W_ab
    const __m512 ux = _mm512_sub_ps(vxa, f[kRecVx]), uy = _mm512_sub_ps(vya, f[kRecVy]),
                 uz = _mm512_sub_ps(vza, f[kRecVz]);  // v_ab
    const __m512 Vb = _mm512_div_ps(f[kRecMass], f[kRecRho]);
    // (v_b - v_a) (x) grad W = -v_ab (x) grad W
    const __m512 Vux = _mm512_mul_ps(Vb, ux), Vuy = _mm512_mul_ps(Vb, uy), Vuz = _mm512_mul_ps(Vb, uz);
    G0 = _mm512_fnmadd_ps(Vux, gx, G0), G1 = _mm512_fnmadd_ps(Vux, gy, G1), G2 = _mm512_fnmadd_ps(Vux, gz, G2);
    G3 = _mm512_fnmadd_ps(Vuy, gx, G3), G4 = _mm512_fnmadd_ps(Vuy, gy, G4), G5 = _mm512_fnmadd_ps(Vuy, gz, G5);
    G6 = _mm512_fnmadd_ps(Vuz, gx, G6), G7 = _mm512_fnmadd_ps(Vuz, gy, G7), G8 = _mm512_fnmadd_ps(Vuz, gz, G8);
    // Monaghan & Gingold (1983), docs/model.md Sect. 4: only approaching pairs.
    const __m512 vdotx = _mm512_fmadd_ps(uz, dz, _mm512_fmadd_ps(uy, dy, _mm512_mul_ps(ux, dx)));
    const __m512 mu = _mm512_div_ps(_mm512_mul_ps(h, avx512f::min(vdotx, zero)), _mm512_add_ps(r2, eta2));
    const __m512 c_ab = _mm512_mul_ps(half, _mm512_add_ps(ca, f[kRecC]));
    const __m512 rho_ab = _mm512_mul_ps(half, _mm512_add_ps(rho_a, f[kRecRho]));
    const __m512 Pi_raw = _mm512_div_ps(
        _mm512_fmadd_ps(_mm512_mul_ps(neg_alpha, c_ab), mu, _mm512_mul_ps(_mm512_mul_ps(beta, mu), mu)), rho_ab);
    __m512 Pi = Pi_raw, sw = one;
    if (Switch) {
      sw = _mm512_mul_ps(half, _mm512_add_ps(swa, f[kRecSwitch]));
      Pi = _mm512_mul_ps(Pi_raw, sw);
    }
    mu_max = avx512f::max(mu_max, _mm512_sub_ps(zero, mu));
    const __m512 Txx = _mm512_sub_ps(_mm512_add_ps(Pa0, f[kRecP0]), Pi);
    const __m512 Txy = _mm512_add_ps(Pa1, f[kRecP1]), Txz = _mm512_add_ps(Pa2, f[kRecP2]);
    const __m512 Tyy = _mm512_sub_ps(_mm512_add_ps(Pa3, f[kRecP3]), Pi);
    const __m512 Tyz = _mm512_add_ps(Pa4, f[kRecP4]);
    const __m512 Tzz = _mm512_sub_ps(_mm512_add_ps(Pa5, f[kRecP5]), Pi);
    const __m512 mb = f[kRecMass];
    const __m512 visc_term = _mm512_mul_ps(_mm512_mul_ps(mb, Pi_raw), _mm512_mul_ps(F, vdotx));
    visc = Switch ? _mm512_fmadd_ps(visc_term, sw, visc) : _mm512_add_ps(visc_term, visc);
    ax = _mm512_fmadd_ps(mb, _mm512_fmadd_ps(Txz, gz, _mm512_fmadd_ps(Txy, gy, _mm512_mul_ps(Txx, gx))), ax);
    ay = _mm512_fmadd_ps(mb, _mm512_fmadd_ps(Tyz, gz, _mm512_fmadd_ps(Tyy, gy, _mm512_mul_ps(Txy, gx))), ay);
    az = _mm512_fmadd_ps(mb, _mm512_fmadd_ps(Tzz, gz, _mm512_fmadd_ps(Tyz, gy, _mm512_mul_ps(Txz, gx))), az);
  }
  const __m512 Gs[9] = {G0, G1, G2, G3, G4, G5, G6, G7, G8};
  for (int c = 0; c < 9; ++c) out.G[c] = sum(Gs[c]);
  out.acc[0] = sum(ax), out.acc[1] = sum(ay), out.acc[2] = sum(az);
  out.mu_max = largest(mu_max);
  out.visc_power = sum(visc);
}

}  // namespace dustsph
#endif
