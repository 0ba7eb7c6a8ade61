// The SPH right-hand side (docs/model.md Sect. 4): one gather loop over the
// neighbours of each particle evaluates, together,
//   continuity      d rho_a/dt = -rho_a tr(grad v)_a
//                   (= rho_a sum_b (m_b/rho_b) v_ab . grad W_ab)
//   velocity grad.  (grad v)_a = sum_b (m_b/rho_b) (v_b - v_a) (x) grad W_ab
//   momentum        d v_a/dt = sum_b m_b (sigma_a/rho_a^2 + sigma_b/rho_b^2
//                               + f_ab^n (R_a + R_b) - Pi_ab I) . grad W_ab
//   Jaumann rate    dS/dt = 2 mu (D - tr(D) I/3) + W S - S W  (Sect. 3)
// with sigma = -p I + S (paper Eq. 3). The stress is known at the start of a
// stage, so one pass suffices. Each particle writes only its own rates, so
// the result is the same bits for any number of threads. The production
// scene's terms (viscosity, with or without the switch, and nothing else)
// run a hand-vectorised pair loop (pair_sums_avx512.hpp) with the same
// formulas, which differs from the generic loop by rounding only; with
// sph.pair_precision = "single" its pair terms are float
// (pair_sums_avx512_single.hpp), everything after the pair sums double.
//
// Template flags select the optional terms once at start-up; a disabled term
// is compiled out of the pair loop. Two formulation alternatives of docs/model.md
// Sect. 4 are flags as well (docs/collide.md, docs/outcome.md):
//   Correct         the kernel-gradient (tensorial) correction of the velocity
//                   gradient, (grad v)_a = G_a M_a^-1 with
//                   M_a = sum_b (m_b/rho_b) (x_b - x_a) (x) grad W_ab, exact
//                   for a linear velocity field also where the kernel is
//                   truncated (free surfaces, cracks); continuity and strain
//                   rate both use it. As in miluphcuda, M_a^-1 falls back to
//                   the identity where M_a is near singular.
//   MassContinuity  d rho_a/dt = sum_b m_b v_ab . grad W_ab instead of
//                   rho_a sum_b (m_b/rho_b) v_ab . grad W_ab.
//   Switch          Balsara's (1995) switch of the artificial viscosity:
//                   Pi_ab is scaled by (f_a + f_b)/2 with
//                   f = |div v| / (|div v| + |curl v| + 1e-4 c/h), so that
//                   it acts in compression and not in shear; div v and
//                   curl v come from a velocity-gradient pass before the
//                   pair loop (the same stage's velocities). With
//                   SphParams::lagged_switch the factors come instead from
//                   the previous evaluation's raw velocity gradient, which
//                   the pair loop sums anyway (Rates::av_switch), and the
//                   pass runs only when there is none (the first step).
#pragma once
#include <Eigen/Dense>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "cell_grid.hpp"
#include "kernel.hpp"
#include "neighbour_records.hpp"
#include "neighbour_selection.hpp"
#include "pair_sums_avx512.hpp"
#include "pair_sums_avx512_single.hpp"
#include "particles.hpp"

namespace dustsph {

struct SphParams {
  double h = 0;          // smoothing length = kernel support [m]
  double alpha = 1, beta = 2;  // artificial viscosity (Monaghan & Gingold 1983)
  double art_eps = 0, art_n = 4;  // artificial stress (Gray, Monaghan & Swift 2001)
  double dx = 0;         // initial particle spacing, for f_ab = W(r)/W(dx)
  double xsph = 0;       // XSPH epsilon
  // The rates see S scaled onto the yield surface (the law's limiter) where
  // the stored S lies outside it: the leapfrog's one evaluation is on a
  // predicted state that the end-of-step commit has not limited.
  bool yield_limited_rates = false;
  // Balsara's factors from the previous evaluation (Rates::av_switch) rather
  // than from a pass of their own (sph.av_switch = "balsara_lagged").
  bool lagged_switch = false;
  // With the lagged switch: the factor f_a = alpha_a / alpha is a
  // time-dependent coefficient of each particle (sph.av_switch =
  // "morris_monaghan", time_dependent_factor) instead of Balsara's, with its
  // floor f_min = sph.av_alpha_min / alpha and decay length l.
  bool time_dependent_av = false;
  double av_factor_min = 0.1, av_decay_length = 0.2;
  // With the time-dependent coefficient: the factor applied is the
  // coefficient times Balsara's (lagged) factor ("morris_monaghan_balsara"),
  // the coefficient carried of its own (Rates::av_coefficient).
  bool time_dependent_balsara = false;
  // The vector pair loop where it covers the scene's terms (vector_pairs());
  // false runs the generic loop, the reference of the unit tests.
  bool vector_pairs = true;
  // The vector pair loop in single precision (sph.pair_precision =
  // "single", pair_sums_avx512_single.hpp); the sums after it stay double.
  bool single_pairs = false;
  // The strain rate's neighbour weight (sph.strain_rate_weight): false,
  // m_b/rho_b as the continuity's (docs/model.md Sect. 4); true, m_b/rho_a as
  // miluphcuda's and as the momentum equation's own (docs/collide.md, the
  // energy ledger): (grad v)_a = -(1/rho_a) sum_b m_b v_ab (x) grad W_ab.
  // The continuity keeps its form. The generic loop only.
  bool own_strain_weight = false;
  // The momentum equation's stress term (sph.momentum): false, m_b
  // (sigma_a/rho_a^2 + sigma_b/rho_b^2) (paper Eq. 6); true, m_b (sigma_a +
  // sigma_b)/(rho_a rho_b), which with the default's weights m_b/rho_b in
  // the continuity and the strain rate conserves energy exactly in the
  // semi-discrete system (docs/collide.md, the energy ledger). The
  // viscosity and the artificial stress keep their form. The generic loop
  // only; not with sph.gradient_correction = all.
  bool symmetric_momentum = false;
  // With the Correct flag: false corrects the velocity gradient only
  // (sph.gradient_correction = velocity); true corrects every kernel
  // gradient of the pair loop (= all, miluphcuda's TENSORIAL_CORRECTION):
  // particle a's stress term with C_a grad W, b's with C_b grad W, the
  // viscosity, continuity and strain rate with the mean (C_a + C_b)/2 grad W,
  // C = M^-1 from a pass of its own (correction_matrices).
  bool correct_all = false;
};

// Time derivatives of the state, and what the step-size control needs.
struct Rates {
  std::array<std::vector<double>, 3> dvel;  // [m/s^2]
  std::array<std::vector<double>, 3> dpos;  // XSPH velocity [m/s] (only with XSPH)
  std::vector<double> drho;                 // [kg/m^3/s]
  std::array<std::vector<double>, 6> dS;    // [Pa/s]
  std::vector<double> signal;               // c_L + viscous signal speed [m/s]
  // Lagged switch only: Balsara's factor f_a [1] from this evaluation's raw
  // velocity gradient, the factor of the next evaluation. The integrator
  // permutes it with the particles and carries it through a checkpoint.
  std::vector<double> av_switch;
  // Time-dependent viscosity only: the step [s] over which this evaluation
  // advances each factor (set by the integrator before the evaluation; 0 at
  // the first, which starts every factor at its floor).
  double av_step = 0;
  // Time-dependent viscosity with Balsara's factor only: the coefficient
  // f_a = alpha_a / alpha [1] (av_switch is then the product), carried and
  // permuted as av_switch.
  std::vector<double> av_coefficient;
  // The energy ledger's powers of each particle [W] (docs/collide.md):
  // the pressure's work on its volume, p (m/rho^2) d rho/dt, and its half of
  // the artificial viscosity's dissipation,
  //   (m_a/2) sum_b m_b Pi_ab v_ab . grad W_ab  (>= 0),
  // the rate at which the viscosity's share of the momentum equation takes
  // kinetic energy out (its pairwise sum is exactly that share); the
  // deviatoric stress's work on its volume, V (f S) : D' with the S the
  // momentum equation sees (f the von Mises factor, stress_scale below) and
  // the strain rate of the Jaumann rate; and that f itself [1].
  // With artificial stress, its half of that term's work,
  //   -(m_a/2) sum_b m_b f_ab^n (R_a + R_b) : (v_ab (x) grad W_ab),
  // the rate at which it takes kinetic energy out (empty without it).
  std::vector<double> power_pressure, power_viscous, power_shear, stress_scale, power_art_stress;
  // The rate of the particle's kinetic energy, m_a v_a . dv_a/dt [W], with
  // the velocity this evaluation saw (set by the integrator after the
  // rates): the semi-discrete equations' side of the ledger's balance. A
  // kinematic particle's holds its whole semi-discrete balance instead
  // (Integrator::freeze_kinematic).
  std::vector<double> power_kinetic;
  std::size_t interactions = 0;             // pairs evaluated (a, b), b != a (not the zero pair (a, a))
  void resize(std::size_t n, bool xsph) {
    for (auto& c : dvel) c.resize(n);
    for (auto& c : dpos) c.resize(xsph ? n : 0);
    drho.resize(n);
    for (auto& c : dS) c.resize(n);
    signal.resize(n);
    power_pressure.resize(n);
    power_viscous.resize(n);
    power_shear.resize(n);
    stress_scale.resize(n);
    power_kinetic.resize(n);
  }
  void resize_art_stress(std::size_t n) { power_art_stress.resize(n); }
  void clear_art_stress() {
    power_art_stress.clear();
  }
};

// Per-particle values computed once per stage before the pair loop.
struct StageScratch {
  std::array<std::vector<double>, 6> P;  // sigma / rho^2 (sigma / rho with the symmetric momentum)
  // The factor of the neighbour's P in the pair's stress term, k_b:
  // T_ab = P_a k_b + P_b k_a, with k = 1 (standard momentum, T = P_a + P_b
  // exactly) or 1/rho (symmetric, T = (sigma_a + sigma_b)/(rho_a rho_b)).
  std::vector<double> momentum_factor;
  std::array<std::vector<double>, 6> R;  // artificial stress / rho^2
  std::vector<double> vol, bulk_speed, shear_modulus, long_speed;
  std::vector<double> pressure;      // p [Pa], for the ledger's pressure power
  std::vector<double> stress_scale;  // the von Mises factor the rates apply to S (1: none)
  std::vector<double> av_switch;  // Balsara factor f_a (Switch only)
  std::vector<double> av_coefficient;  // the time-dependent coefficient (with Balsara's factor only)
  std::array<std::vector<double>, 6> C;  // correction matrix C_a = M_a^-1, symmetric (correct_all only)
  NeighbourRecords records;       // the vector pair loop's view of each particle
  NeighbourRecordsSingle records_single;  // the same in single precision (SphParams::single_pairs)
};

// Calls f(a, nb, m) for every particle a with the indices nb[0 .. m) of the
// particles closer than sqrt(h2), in candidate order, a itself among them,
// and returns the number of pairs (a, b), b != a. Every loop over nb adds
// exact zeros for the pair (a, a) (x_aa = v_aa = 0, so grad W_aa = 0 and
// mu_aa = 0), so a needs no test of its own in the selection. The cells are
// shared among the threads; each particle is visited once, by one thread,
// so f may write particle a's values. The indices are Index, 64-bit unless
// the caller asks for 32 (NeighbourList).
template <class Index = std::int64_t, class F>
std::size_t for_each_neighbourhood(const Particles& p, const CellGrid& grid, int reach, double h2, F&& f) {
  const auto& order = grid.order();
  const auto &x = p.pos[0], &y = p.pos[1], &z = p.pos[2];
  std::size_t pairs = 0;
#pragma omp parallel reduction(+ : pairs)
  {
    CandidateBuffer cb;
    NeighbourList<Index> nb;
    // Chunks of consecutive cells, so that most cells follow the previous
    // one in their column and the cursor spares the block's lookups.
#pragma omp for schedule(dynamic, 64)
    for (std::size_t c = 0; c < grid.cells(); ++c) {
      cb.load(grid, c, reach, h2, x, y, z);
      nb.reserve(cb.size);
      for (std::uint32_t k = grid.begin(c); k < grid.end(c); ++k) {
        const std::uint32_t a = order[k];
        const std::size_t m = cb.select(x[a], y[a], z[a], x, y, z, nb.index.data());
        pairs += m - 1;
        f(a, nb.index.data(), m);
      }
    }
  }
  return pairs;
}

// The inverse C = M^-1 of the symmetric M (xx xy xz yy yz zz), written to
// inv (same order); false, and inv untouched, where M is near singular (a
// particle with few, one-sided neighbours), with the bounds of miluphcuda:
// det M in [0.2, 5] and no entry of M^-1 beyond 5 in modulus.
inline bool correction_inverse(double m0, double m1, double m2, double m3, double m4, double m5, double* inv6) {
  const double c0 = m3 * m5 - m4 * m4, c1 = m2 * m4 - m1 * m5, c2 = m1 * m4 - m2 * m3;
  const double det = m0 * c0 + m1 * c1 + m2 * c2;
  if (!(det >= 0.2 && det <= 5.0)) return false;
  const double id = 1.0 / det;
  const double i0 = c0 * id, i1 = c1 * id, i2 = c2 * id;
  const double i3 = (m0 * m5 - m2 * m2) * id, i4 = (m1 * m2 - m0 * m4) * id, i5 = (m0 * m3 - m1 * m1) * id;
  for (double v : {i0, i1, i2, i3, i4, i5})
    if (std::abs(v) > 5.0) return false;
  inv6[0] = i0, inv6[1] = i1, inv6[2] = i2, inv6[3] = i3, inv6[4] = i4, inv6[5] = i5;
  return true;
}

// G <- G M^-1: the kernel-gradient correction of the velocity gradient; the
// raw gradient is kept where M is near singular (correction_inverse).
inline void correct_gradient(double m0, double m1, double m2, double m3, double m4, double m5, double* G) {
  double ci[6];
  if (!correction_inverse(m0, m1, m2, m3, m4, m5, ci)) return;
  const double i0 = ci[0], i1 = ci[1], i2 = ci[2], i3 = ci[3], i4 = ci[4], i5 = ci[5];
  const double inv[9] = {i0, i1, i2, i1, i3, i4, i2, i4, i5};
  double out[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      out[3 * r + c] = G[3 * r] * inv[c] + G[3 * r + 1] * inv[3 + c] + G[3 * r + 2] * inv[6 + c];
  for (int k = 0; k < 9; ++k) G[k] = out[k];
}

// The Jaumann rate of the deviatoric stress (docs/model.md Sect. 3),
//   dS/dt = 2 mu (D - tr(D) I/3) + W S - S W,
// from the velocity gradient G (G[3 i + j] = dv_i/dx_j [1/s]), 2 mu [Pa] and
// the S the rates see, f S [Pa] (S indexed by StressComponent, f the yield
// factor), written to dS [Pa/s].
inline void jaumann_rate(const double* G, double two_mu, double f, const double* S, double* dS) {
  // Strain rate D and rotation rate W.
  const double tr3 = (G[0] + G[4] + G[8]) / 3.0;
  const double Dxx = G[0] - tr3, Dyy = G[4] - tr3, Dzz = G[8] - tr3;
  const double Dxy = 0.5 * (G[1] + G[3]), Dxz = 0.5 * (G[2] + G[6]), Dyz = 0.5 * (G[5] + G[7]);
  const double Wxy = 0.5 * (G[1] - G[3]), Wxz = 0.5 * (G[2] - G[6]), Wyz = 0.5 * (G[5] - G[7]);
  const double Sxx = f * S[XX], Sxy = f * S[XY], Sxz = f * S[XZ];
  const double Syy = f * S[YY], Syz = f * S[YZ], Szz = f * S[ZZ];
  // (W S - S W)_ij with W antisymmetric: W_yx = -W_xy etc.
  dS[XX] = two_mu * Dxx + 2.0 * (Wxy * Sxy + Wxz * Sxz);
  dS[YY] = two_mu * Dyy + 2.0 * (-Wxy * Sxy + Wyz * Syz);
  dS[ZZ] = two_mu * Dzz + 2.0 * (-Wxz * Sxz - Wyz * Syz);
  dS[XY] = two_mu * Dxy + Wxy * (Syy - Sxx) + Wxz * Syz + Wyz * Sxz;
  dS[XZ] = two_mu * Dxz + Wxz * (Szz - Sxx) + Wxy * Syz - Wyz * Sxy;
  dS[YZ] = two_mu * Dyz + Wyz * (Szz - Syy) - Wxy * Sxz - Wxz * Sxy;
}

// S : D' [W/m^3] for the velocity gradient G (as jaumann_rate) and S.
inline double deviatoric_power(const double* G, const double* S) {
  const double tr3 = (G[0] + G[4] + G[8]) / 3.0;
  return S[XX] * (G[0] - tr3) + S[YY] * (G[4] - tr3) + S[ZZ] * (G[8] - tr3) +
         S[XY] * (G[1] + G[3]) + S[XZ] * (G[2] + G[6]) + S[YZ] * (G[5] + G[7]);
}

// Balsara's (1995) factor f = |div v| / (|div v| + |curl v| + 1e-4 c/h)
// (docs/model.md Sect. 4, Switch above), from div v [1/s], curl v [1/s], the
// sound speed c [m/s] and h [m]; the 1e-4 c/h keeps it finite at rest.
inline double balsara_factor(double div, double curl_x, double curl_y, double curl_z, double c, double h) {
  const double adiv = std::abs(div);
  const double acurl = std::sqrt(curl_x * curl_x + curl_y * curl_y + curl_z * curl_z);
  return adiv / (adiv + acurl + 1e-4 * c / h);
}

// A time-dependent viscosity coefficient alpha_a of each particle, one of the
// viscosity choices docs/model.md Sects. 4 and 8 leave open (Morris &
// Monaghan 1997, with the source bounded by alpha as Rosswog et al. 2000 do),
// as the factor f_a = alpha_a / alpha of the viscosity (beta with it):
//   df/dt = -(f - f_min) / tau + S (1 - f),  tau = h / (l c),  S = max(-div v, 0),
// so that converging flow (the compaction front) raises the coefficient to
// alpha within a few 1/S, and it decays to the floor over tau, l = 0.2 by
// default (five sound crossings of h), where the flow diverges or shears
// (the rebound). Over a step dt with tau and S frozen the equation is linear
// in f, solved exactly: f moves towards f_eq = (f_min/tau + S) / (1/tau + S)
// by the fraction 1 - exp(-dt (1/tau + S)), and stays in [f_min, 1] for any
// dt (no stiff limit). [f, f_min: 1; div: 1/s; c: m/s; h: m; dt: s]
inline double time_dependent_factor(double f, double div, double c, double h, double f_min, double l, double dt) {
  const double decay = l * c / h, source = std::max(-div, 0.0);
  const double rate = decay + source;
  if (!(rate > 0.0)) return f;
  const double f_eq = (decay * f_min + source) / rate;
  return f - (f_eq - f) * std::expm1(-rate * dt);  // f exactly at dt = 0
}

// Balsara's (1995) factor f_a for every particle from the raw SPH velocity
// gradient of docs/model.md Sect. 4 (a gather pass of its own, before the pair loop
// of evaluate_rates, since the pair loop needs f_b of every neighbour). Only
// div v and curl v are summed, in SIMD lanes like the pair loop:
//   div v  = -sum_b V_b F_ab v_ab . x_ab,  curl v = sum_b V_b F_ab v_ab x x_ab
// with grad W_ab = F_ab x_ab.
inline void balsara_factors(const Particles& p, const CellGrid& grid, int reach, double h, StageScratch& s) {
  const std::size_t n = p.size();
  s.av_switch.resize(n);
  const CubicSpline kernel(h);
  const auto &x = p.pos[0], &y = p.pos[1], &z = p.pos[2];
  const double* __restrict vx = p.vel[0].data();
  const double* __restrict vy = p.vel[1].data();
  const double* __restrict vz = p.vel[2].data();
  const double* __restrict vol = s.vol.data();
  const auto gradient_pass = [&](std::uint32_t a, const std::int64_t* __restrict bidx, std::size_t m) {
    const double xa = x[a], ya = y[a], za = z[a], vxa = vx[a], vya = vy[a], vza = vz[a];
    double div = 0, curl_x = 0, curl_y = 0, curl_z = 0;
#pragma omp simd simdlen(8) reduction(+ : div, curl_x, curl_y, curl_z)
    for (std::size_t q = 0; q < m; ++q) {
      const std::int64_t b = bidx[q];
      const double dx = xa - x[b], dy = ya - y[b], dz = za - z[b];  // x_ab
      const double r2 = std::fma(dz, dz, std::fma(dy, dy, dx * dx));
      const double VF = vol[b] * kernel.gradient_factor_nonzero(std::sqrt(r2));
      const double ux = vxa - vx[b], uy = vya - vy[b], uz = vza - vz[b];  // v_ab
      div -= VF * (ux * dx + uy * dy + uz * dz);
      curl_x += VF * (uy * dz - uz * dy);
      curl_y += VF * (uz * dx - ux * dz);
      curl_z += VF * (ux * dy - uy * dx);
    }
    s.av_switch[a] = balsara_factor(div, curl_x, curl_y, curl_z, s.bulk_speed[a], h);
  };
  for_each_neighbourhood(p, grid, reach, h * h, gradient_pass);
}

// The correction matrices C_a = M_a^-1 of every particle (identity where M_a
// is near singular), M_a = sum_b V_b (x_b - x_a) (x) grad W_ab
// = -sum_b V_b F_ab x_ab (x) x_ab: a gather pass before the pair loop, which
// needs C_b of every neighbour (SphParams::correct_all).
inline void correction_matrices(const Particles& p, const CellGrid& grid, int reach, double h, StageScratch& s) {
  const std::size_t n = p.size();
  for (auto& c : s.C) c.resize(n);
  const CubicSpline kernel(h);
  const auto &x = p.pos[0], &y = p.pos[1], &z = p.pos[2];
  const double* __restrict vol = s.vol.data();
  const auto pass = [&](std::uint32_t a, const std::int64_t* __restrict bidx, std::size_t m) {
    const double xa = x[a], ya = y[a], za = z[a];
    double M0 = 0, M1 = 0, M2 = 0, M3 = 0, M4 = 0, M5 = 0;
#pragma omp simd simdlen(8) reduction(+ : M0, M1, M2, M3, M4, M5)
    for (std::size_t q = 0; q < m; ++q) {
      const std::int64_t b = bidx[q];
      const double dx = xa - x[b], dy = ya - y[b], dz = za - z[b];
      const double r2 = std::fma(dz, dz, std::fma(dy, dy, dx * dx));
      const double VF = -vol[b] * kernel.gradient_factor_nonzero(std::sqrt(r2));
      M0 += VF * dx * dx, M1 += VF * dx * dy, M2 += VF * dx * dz;
      M3 += VF * dy * dy, M4 += VF * dy * dz, M5 += VF * dz * dz;
    }
    double c[6] = {1, 0, 0, 1, 0, 1};
    correction_inverse(M0, M1, M2, M3, M4, M5, c);
    for (int k = 0; k < 6; ++k) s.C[k][a] = c[k];
  };
  for_each_neighbourhood(p, grid, reach, h * h, pass);
}

// The per-particle values of one evaluation, before its pair loop: sigma/rho^2
// (paper Eq. 3, with S limited to the yield surface when the scheme asks for
// it, docs/model.md Sect. 3), V = m/rho, the sound speeds and the shear modulus
// of the law (docs/model.md Sects. 1-2), and with ArtificialStress the tensile
// correction R (Gray et al. 2001).
template <class Law, bool ArtificialStress>
void stage_values(const Particles& p, const Law& law, const SphParams& sp, StageScratch& s) {
  const std::size_t n = p.size();
  for (auto& c : s.P) c.resize(n);
  if (ArtificialStress)
    for (auto& c : s.R) c.resize(n);
  s.vol.resize(n), s.bulk_speed.resize(n), s.shear_modulus.resize(n), s.long_speed.resize(n);
  s.pressure.resize(n);
  s.stress_scale.resize(n);
  s.momentum_factor.resize(n);

#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    const double rho = p.density[a];
    const auto st = law.evaluate_at(p, a);
    // sigma/rho^2, or sigma/rho with the symmetric momentum (momentum_factor).
    const double inv_rho2 = sp.symmetric_momentum ? 1.0 / rho : 1.0 / (rho * rho);
    s.momentum_factor[a] = sp.symmetric_momentum ? 1.0 / rho : 1.0;
    double S[6];
    for (int c = 0; c < 6; ++c) S[c] = p.stress[c][a];
    // The rates see S within the yield surface, as they see p on the branch
    // of Eq. 9, when the scheme asks for it (SphParams::yield_limited_rates).
    const double f = sp.yield_limited_rates ? law.yield_factor(st.shear_strength, S) : 1.0;
    s.stress_scale[a] = f;
    for (double& c : S) c *= f;
    // sigma = -p I + S (Eq. 3), stored as sigma / rho^2.
    s.P[XX][a] = (S[XX] - st.pressure) * inv_rho2;
    s.P[YY][a] = (S[YY] - st.pressure) * inv_rho2;
    s.P[ZZ][a] = (S[ZZ] - st.pressure) * inv_rho2;
    s.P[XY][a] = S[XY] * inv_rho2;
    s.P[XZ][a] = S[XZ] * inv_rho2;
    s.P[YZ][a] = S[YZ] * inv_rho2;
    s.vol[a] = p.mass[a] / rho;
    s.pressure[a] = st.pressure;
    s.bulk_speed[a] = st.bulk_speed;
    s.long_speed[a] = st.long_speed;
    s.shear_modulus[a] = st.shear_modulus;
    if (ArtificialStress) {
      // R = -eps sigma'/rho^2 on the tensile principal axes (Gray et al. 2001).
      Eigen::Matrix3d sig;
      sig << s.P[XX][a], s.P[XY][a], s.P[XZ][a], s.P[XY][a], s.P[YY][a], s.P[YZ][a], s.P[XZ][a], s.P[YZ][a],
          s.P[ZZ][a];
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(sig);
      Eigen::Vector3d r = eig.eigenvalues().unaryExpr([&](double l) { return l > 0 ? -sp.art_eps * l : 0.0; });
      Eigen::Matrix3d R = eig.eigenvectors() * r.asDiagonal() * eig.eigenvectors().transpose();
      s.R[XX][a] = R(0, 0), s.R[XY][a] = R(0, 1), s.R[XZ][a] = R(0, 2);
      s.R[YY][a] = R(1, 1), s.R[YZ][a] = R(1, 2), s.R[ZZ][a] = R(2, 2);
    }
  }
}

// Each particle's record for the vector pair loops (neighbour_records.hpp):
// x - o.x, v - o.v, m, rho, sigma/rho^2, the viscosity's sound speed and
// Balsara's factor (1 without the switch), rounded to T.
template <class T>
void fill_records(const Particles& p, const StageScratch& s, bool with_switch, const RecordOrigin& o,
                  BasicNeighbourRecords<T>& records) {
  const std::size_t n = p.size();
  records.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    T* r = records.record(a);
    for (int d = 0; d < 3; ++d)
      r[kRecX + d] = T(p.pos[d][a] - o.x[d]), r[kRecVx + d] = T(p.vel[d][a] - o.v[d]);
    r[kRecMass] = T(p.mass[a]), r[kRecRho] = T(p.density[a]);
    for (std::size_t c = 0; c < 6; ++c) r[kRecP0 + c] = T(s.P[c][a]);
    r[kRecC] = T(s.bulk_speed[a]);
    r[kRecSwitch] = with_switch ? T(s.av_switch[a]) : T(1);
  }
}

// The double loop's records: the origin at 0, so the values are the
// particles' own (x - 0 is x exactly).
inline void write_records(const Particles& p, StageScratch& s, bool with_switch) {
  fill_records(p, s, with_switch, RecordOrigin{}, s.records);
}

// The single-precision records: positions and velocities relative to the
// middle of their bounding boxes (RecordOrigin), then rounded once to float.
inline void write_records_single(const Particles& p, StageScratch& s, bool with_switch) {
  const std::size_t n = p.size();
  const std::array<const std::vector<double>*, 6> field = {&p.pos[0], &p.pos[1], &p.pos[2],
                                                           &p.vel[0], &p.vel[1], &p.vel[2]};
  double mid[6];
  for (int d = 0; d < 6; ++d) {
    double l = std::numeric_limits<double>::infinity(), u = -l;
    const double* __restrict w = field[d]->data();
#pragma omp parallel for schedule(static) reduction(min : l) reduction(max : u)
    for (std::size_t a = 0; a < n; ++a) l = std::min(l, w[a]), u = std::max(u, w[a]);
    mid[d] = n ? 0.5 * (l + u) : 0.0;
  }
  RecordOrigin o;
  for (int d = 0; d < 3; ++d) o.x[d] = mid[d], o.v[d] = mid[3 + d];
  fill_records(p, s, with_switch, o, s.records_single);
}

// The vector pair loop (pair_sums_avx512.hpp) covers the production scene's
// terms: the artificial viscosity with or without Balsara's switch, and
// none of the other optional terms. Every other combination, and a build
// without AVX-512, runs the generic loop.
#if defined(__AVX512F__)
constexpr bool kAvx512 = true;
#else
constexpr bool kAvx512 = false;
#endif
constexpr bool vector_pairs(bool viscosity, bool art_stress, bool xsph, bool correct, bool mass_continuity) {
  return kAvx512 && viscosity && !art_stress && !xsph && !correct && !mass_continuity;
}
template <bool Viscosity, bool ArtificialStress, bool Xsph, bool Correct, bool MassContinuity>
constexpr bool vector_pairs() {
  return vector_pairs(Viscosity, ArtificialStress, Xsph, Correct, MassContinuity);
}

template <class Law, bool Viscosity, bool ArtificialStress, bool Xsph, bool Correct, bool MassContinuity,
          bool Switch = false>
void evaluate_rates(const Particles& p, const CellGrid& grid, int reach, const Law& law, const SphParams& sp,
                    StageScratch& s, Rates& out) {
  const std::size_t n = p.size();
  stage_values<Law, ArtificialStress>(p, law, sp, s);
  out.resize(n, Xsph);
  if (ArtificialStress) out.resize_art_stress(n);
  else out.clear_art_stress();

  // The factors this evaluation applies: the previous evaluation's (lagged
  // switch), or the pass's on the current velocities.
  const bool lagged = Switch && sp.lagged_switch;
  if (Switch) {
    const bool both = sp.time_dependent_balsara;
    if (lagged && out.av_switch.size() == n && (!both || out.av_coefficient.size() == n)) {
      s.av_switch.swap(out.av_switch);
      if (both) s.av_coefficient.swap(out.av_coefficient);
    } else if (sp.time_dependent_av && !both) {
      s.av_switch.assign(n, sp.av_factor_min);
    } else {
      balsara_factors(p, grid, reach, sp.h, s);
      if (both) {  // the coefficient's floor times the pass's factor
        s.av_coefficient.assign(n, sp.av_factor_min);
        for (double& f : s.av_switch) f *= sp.av_factor_min;
      }
    }
    if (both) out.av_coefficient.resize(n);
  }
  if (lagged) out.av_switch.resize(n);
  const bool correct_all = Correct && sp.correct_all;
  if (correct_all) correction_matrices(p, grid, reach, sp.h, s);
  constexpr bool kVector = vector_pairs<Viscosity, ArtificialStress, Xsph, Correct, MassContinuity>();
  const bool vector = kVector && sp.vector_pairs && !sp.own_strain_weight && !sp.symmetric_momentum;
  const bool single = vector && sp.single_pairs;
  if (single) write_records_single(p, s, Switch);
  else if (vector) write_records(p, s, Switch);

  const CubicSpline kernel(sp.h);
  const double h = sp.h, h2 = h * h, eta2 = 0.01 * h2;
#if defined(__AVX512F__)
  const PairConstants pair_constants{h, eta2, sp.alpha, sp.beta, kernel.inv_h(), kernel.norm()};
#endif
  const double inv_w_dx = ArtificialStress ? 1.0 / kernel.value(sp.dx) : 0.0;
  const auto &x = p.pos[0], &y = p.pos[1], &z = p.pos[2];
  const auto &vx = p.vel[0], &vy = p.vel[1], &vz = p.vel[2];

  // The neighbours within the support are selected branch-free; then the
  // physics, branch-free, in SIMD lanes: for the production scene's terms
  // in the vector pair loop (pair_sums_avx512.hpp, the neighbours' values
  // from their records), otherwise in the generic loop below, the
  // neighbours' values gathered straight from the particle arrays.
  // The vector pair loop takes the neighbours' indices 32-bit, the generic
  // loop 64-bit: each is compiled for its own.
  const auto pair_loop = [&](std::uint32_t a, auto* __restrict bidx, std::size_t m) {
    const double xa = x[a], ya = y[a], za = z[a];
    const double vxa = vx[a], vya = vy[a], vza = vz[a], rho_a = p.density[a];
    const double Pa0 = s.P[0][a], Pa1 = s.P[1][a], Pa2 = s.P[2][a], Pa3 = s.P[3][a], Pa4 = s.P[4][a],
                 Pa5 = s.P[5][a];
    double Ra[6] = {0, 0, 0, 0, 0, 0};
    if (ArtificialStress)
      for (int q = 0; q < 6; ++q) Ra[q] = s.R[q][a];
    const double ca = s.bulk_speed[a];
    const double swa = Switch ? s.av_switch[a] : 1.0;
    double G0 = 0, G1 = 0, G2 = 0, G3 = 0, G4 = 0, G5 = 0, G6 = 0, G7 = 0, G8 = 0;  // dv_i/dx_j
    double ax = 0, ay = 0, az = 0, mu_max = 0, wx = 0, wy = 0, wz = 0;
    double M0 = 0, M1 = 0, M2 = 0, M3 = 0, M4 = 0, M5 = 0;  // M_a (symmetric: xx xy xz yy yz zz)
    double div_mass = 0;                                   // sum_b m_b v_ab . grad W_ab
    double visc_power = 0;                                 // sum_b m_b Pi_ab v_ab . grad W_ab
    double art_power = 0;  // sum_b m_b f^n (R_a + R_b) : (v_ab (x) grad W_ab)
    double div_vol = 0;    // sum_b V_b v_ab . grad W_ab (the continuity's, with own strain weights)
#if defined(__AVX512F__)
    if constexpr (sizeof(*bidx) == 4) {
      // The list padded to whole vectors (16 pairs in float, 8 in double)
      // with a itself: pairs (a, a) add zeros.
      const std::size_t padded = single ? (m + 15) & ~std::size_t(15) : (m + 7) & ~std::size_t(7);
      for (std::size_t q = m; q < padded; ++q) bidx[q] = a;
      PairSums sums;
      if (single)
        pair_sums_avx512_single<Switch>(s.records_single, bidx, padded, s.records_single.record(a), pair_constants,
                                        sums);
      else
        pair_sums_avx512<Switch>(s.records, bidx, padded, s.records.record(a), pair_constants, sums);
      G0 = sums.G[0], G1 = sums.G[1], G2 = sums.G[2], G3 = sums.G[3], G4 = sums.G[4], G5 = sums.G[5];
      G6 = sums.G[6], G7 = sums.G[7], G8 = sums.G[8];
      ax = sums.acc[0], ay = sums.acc[1], az = sums.acc[2], mu_max = sums.mu_max;
      visc_power = sums.visc_power;
    } else
#endif
    {
      const double* __restrict vol = s.vol.data();
      const double* __restrict mass = p.mass.data();
      const double* __restrict rho = p.density.data();
      const double* __restrict c_bulk = s.bulk_speed.data();
      const double* __restrict P0 = s.P[0].data();
      const double* __restrict P1 = s.P[1].data();
      const double* __restrict P2 = s.P[2].data();
      const double* __restrict P3 = s.P[3].data();
      const double* __restrict P4 = s.P[4].data();
      const double* __restrict P5 = s.P[5].data();
      const double* __restrict strain_weight = sp.own_strain_weight ? mass : vol;  // m_b or V_b
      const double* __restrict kmom = s.momentum_factor.data();  // k_b of T_ab = P_a k_b + P_b k_a
      const double ka = kmom[a];
      // The correction of every gradient (SphParams::correct_all): C_a here,
      // C_b from the pass's arrays.
      const bool all = Correct && sp.correct_all;
      const double Ca0 = all ? s.C[0][a] : 1.0, Ca1 = all ? s.C[1][a] : 0.0, Ca2 = all ? s.C[2][a] : 0.0;
      const double Ca3 = all ? s.C[3][a] : 1.0, Ca4 = all ? s.C[4][a] : 0.0, Ca5 = all ? s.C[5][a] : 1.0;
      const double* __restrict C0 = all ? s.C[0].data() : nullptr;
      const double* __restrict C1 = all ? s.C[1].data() : nullptr;
      const double* __restrict C2 = all ? s.C[2].data() : nullptr;
      const double* __restrict C3 = all ? s.C[3].data() : nullptr;
      const double* __restrict C4 = all ? s.C[4].data() : nullptr;
      const double* __restrict C5 = all ? s.C[5].data() : nullptr;
#pragma omp simd simdlen(8) reduction(+ : G0, G1, G2, G3, G4, G5, G6, G7, G8, ax, ay, az, wx, wy, wz, M0, M1, M2, M3, M4, M5, \
                              div_mass, visc_power, art_power, div_vol) reduction(max : mu_max)
      for (std::size_t q = 0; q < m; ++q) {
        const std::int64_t b = bidx[q];
        const double dx = xa - x[b], dy = ya - y[b], dz = za - z[b];  // x_ab
        // the same r^2 as the selection's
        const double r2 = std::fma(dz, dz, std::fma(dy, dy, dx * dx));
        const double r = std::sqrt(r2);
        const double F = kernel.gradient_factor_nonzero(r);
        const double gx = F * dx, gy = F * dy, gz = F * dz;  // grad_a W_ab
        const double ux = vxa - vx[b], uy = vya - vy[b], uz = vza - vz[b];  // v_ab
        const double Vb = vol[b], Wb = strain_weight[b];
        // With every gradient corrected: a's C_a grad W, b's C_b grad W and
        // their mean (which stays antisymmetric in a and b); otherwise all grad W.
        double gax = gx, gay = gy, gaz = gz, gbx = gx, gby = gy, gbz = gz, sx = gx, sy = gy, sz = gz;
        if (Correct && all) {
          gax = Ca0 * gx + Ca1 * gy + Ca2 * gz, gay = Ca1 * gx + Ca3 * gy + Ca4 * gz;
          gaz = Ca2 * gx + Ca4 * gy + Ca5 * gz;
          gbx = C0[b] * gx + C1[b] * gy + C2[b] * gz, gby = C1[b] * gx + C3[b] * gy + C4[b] * gz;
          gbz = C2[b] * gx + C4[b] * gy + C5[b] * gz;
          sx = 0.5 * (gax + gbx), sy = 0.5 * (gay + gby), sz = 0.5 * (gaz + gbz);
        }
        // (v_b - v_a) (x) grad W = -v_ab (x) grad W
        G0 -= Wb * ux * sx, G1 -= Wb * ux * sy, G2 -= Wb * ux * sz;
        G3 -= Wb * uy * sx, G4 -= Wb * uy * sy, G5 -= Wb * uy * sz;
        G6 -= Wb * uz * sx, G7 -= Wb * uz * sy, G8 -= Wb * uz * sz;
        div_vol += Vb * (ux * sx + uy * sy + uz * sz);
        if (Correct) {  // (x_b - x_a) (x) grad W = -F x_ab (x) x_ab
          const double VF = -Vb * F;
          M0 += VF * dx * dx, M1 += VF * dx * dy, M2 += VF * dx * dz;
          M3 += VF * dy * dy, M4 += VF * dy * dz, M5 += VF * dz * dz;
        }
        if (MassContinuity) div_mass += mass[b] * (ux * sx + uy * sy + uz * sz);
        // T_ab = P_a k_b + P_b k_a: P_a + P_b to the bit where k = 1 (x * 1 is exact).
        const double kb = kmom[b];
        double Txx = Pa0 * kb + P0[b] * ka, Txy = Pa1 * kb + P1[b] * ka, Txz = Pa2 * kb + P2[b] * ka;
        double Tyy = Pa3 * kb + P3[b] * ka, Tyz = Pa4 * kb + P4[b] * ka, Tzz = Pa5 * kb + P5[b] * ka;
        if (ArtificialStress) {
          const double fn = std::pow(kernel.value_nonzero(r) * inv_w_dx, sp.art_n);
          Txx += fn * (Ra[XX] + s.R[XX][b]), Txy += fn * (Ra[XY] + s.R[XY][b]);
          Txz += fn * (Ra[XZ] + s.R[XZ][b]), Tyy += fn * (Ra[YY] + s.R[YY][b]);
          Tyz += fn * (Ra[YZ] + s.R[YZ][b]), Tzz += fn * (Ra[ZZ] + s.R[ZZ][b]);
          const double Qxx = Ra[XX] + s.R[XX][b], Qxy = Ra[XY] + s.R[XY][b], Qxz = Ra[XZ] + s.R[XZ][b];
          const double Qyy = Ra[YY] + s.R[YY][b], Qyz = Ra[YZ] + s.R[YZ][b], Qzz = Ra[ZZ] + s.R[ZZ][b];
          if (Correct && all) {  // v_ab . (R_a C_a grad W + R_b C_b grad W)
            const double* Rb[6] = {&s.R[XX][b], &s.R[XY][b], &s.R[XZ][b], &s.R[YY][b], &s.R[YZ][b], &s.R[ZZ][b]};
            art_power += mass[b] * fn *
                         (ux * (Ra[XX] * gax + Ra[XY] * gay + Ra[XZ] * gaz + *Rb[0] * gbx + *Rb[1] * gby + *Rb[2] * gbz) +
                          uy * (Ra[XY] * gax + Ra[YY] * gay + Ra[YZ] * gaz + *Rb[1] * gbx + *Rb[3] * gby + *Rb[4] * gbz) +
                          uz * (Ra[XZ] * gax + Ra[YZ] * gay + Ra[ZZ] * gaz + *Rb[2] * gbx + *Rb[4] * gby + *Rb[5] * gbz));
          } else {
            art_power += mass[b] * fn *
                         (Qxx * ux * gx + Qyy * uy * gy + Qzz * uz * gz + Qxy * (ux * gy + uy * gx) +
                          Qxz * (ux * gz + uz * gx) + Qyz * (uy * gz + uz * gy));
          }
        }
        double Pi = 0.0, Pi_raw = 0.0, sw = 1.0;
        if (Viscosity) {
          // Monaghan & Gingold (1983), docs/model.md Sect. 4: only approaching
          // pairs (v_ab . x_ab < 0); mu = 0 otherwise, so Pi = 0.
          const double vdotx = ux * dx + uy * dy + uz * dz;
          const double mu = h * std::min(vdotx, 0.0) / (r2 + eta2);
          const double c_ab = 0.5 * (ca + c_bulk[b]);
          const double rho_ab = 0.5 * (rho_a + rho[b]);
          Pi_raw = (-sp.alpha * c_ab * mu + sp.beta * mu * mu) / rho_ab;
          Pi = Pi_raw;
          if (Switch) sw = 0.5 * (swa + s.av_switch[b]), Pi *= sw;
          Txx -= Pi, Tyy -= Pi, Tzz -= Pi;
          mu_max = std::max(mu_max, -mu);
          // v_ab . grad W_ab = F v_ab . x_ab (the mean corrected gradient with
          // all). From Pi_raw and sw, not Pi: a further use of the product Pi
          // would keep the compiler from contracting the subtractions above
          // into fused multiply-adds and change the rates' rounding.
          visc_power += mass[b] * Pi_raw * ((Correct && all) ? ux * sx + uy * sy + uz * sz : F * vdotx) * sw;
        }
        const double mb = mass[b];
        if (Correct && all) {
          // m_b (sigma_a/rho_a^2 C_a + sigma_b/rho_b^2 C_b) grad W - m_b Pi (C_a + C_b)/2 grad W,
          // the artificial stress with each particle's own C as its stress.
          const double Pis = Pi_raw * sw;  // Pi, from its factors (above)
          double Ax = Pa0 * gax + Pa1 * gay + Pa2 * gaz + P0[b] * gbx + P1[b] * gby + P2[b] * gbz - Pis * sx;
          double Ay = Pa1 * gax + Pa3 * gay + Pa4 * gaz + P1[b] * gbx + P3[b] * gby + P4[b] * gbz - Pis * sy;
          double Az = Pa2 * gax + Pa4 * gay + Pa5 * gaz + P2[b] * gbx + P4[b] * gby + P5[b] * gbz - Pis * sz;
          if (ArtificialStress) {
            const double fn = std::pow(kernel.value_nonzero(r) * inv_w_dx, sp.art_n);
            Ax += fn * (Ra[XX] * gax + Ra[XY] * gay + Ra[XZ] * gaz + s.R[XX][b] * gbx + s.R[XY][b] * gby + s.R[XZ][b] * gbz);
            Ay += fn * (Ra[XY] * gax + Ra[YY] * gay + Ra[YZ] * gaz + s.R[XY][b] * gbx + s.R[YY][b] * gby + s.R[YZ][b] * gbz);
            Az += fn * (Ra[XZ] * gax + Ra[YZ] * gay + Ra[ZZ] * gaz + s.R[XZ][b] * gbx + s.R[YZ][b] * gby + s.R[ZZ][b] * gbz);
          }
          ax += mb * Ax, ay += mb * Ay, az += mb * Az;
        } else {
          ax += mb * (Txx * gx + Txy * gy + Txz * gz);
          ay += mb * (Txy * gx + Tyy * gy + Tyz * gz);
          az += mb * (Txz * gx + Tyz * gy + Tzz * gz);
        }
        if (Xsph) {
          const double w = mb / (0.5 * (rho_a + rho[b])) * kernel.value_nonzero(r);
          wx -= w * ux, wy -= w * uy, wz -= w * uz;
        }
      }
    }
    double G[9] = {G0, G1, G2, G3, G4, G5, G6, G7, G8};
    if (sp.own_strain_weight)
      for (double& g : G) g /= rho_a;
    G0 = G[0], G4 = G[4], G8 = G[8], G1 = G[1], G2 = G[2], G3 = G[3], G5 = G[5], G6 = G[6], G7 = G[7];
    // The next evaluation's factor (lagged switch), from the raw gradient:
    // div v = tr G, curl v = (G_zy - G_yz, G_xz - G_zx, G_yx - G_xy).
    // With the time-dependent coefficient, the factor of this evaluation
    // advanced over the integrator's step with this evaluation's div v.
    // The time-dependent coefficient advances over the integrator's step
    // (from the factor applied, or from its own array when Balsara's factor
    // multiplies it); Balsara's factor comes from this gradient. Without the
    // coefficient it is 1 and the product is Balsara's factor exactly.
    if (lagged) {
      const double div = G0 + G4 + G8;
      const double coefficient =
          sp.time_dependent_av ? time_dependent_factor(sp.time_dependent_balsara ? s.av_coefficient[a] : swa, div, ca, h,
                                                       sp.av_factor_min, sp.av_decay_length, out.av_step)
                               : 1.0;
      if (sp.time_dependent_balsara) out.av_coefficient[a] = coefficient;
      const bool with_balsara = !sp.time_dependent_av || sp.time_dependent_balsara;
      out.av_switch[a] = with_balsara ? coefficient * balsara_factor(div, G7 - G5, G2 - G6, G3 - G1, ca, h) : coefficient;
    }
    if (Correct && !sp.correct_all) correct_gradient(M0, M1, M2, M3, M4, M5, G);
    out.dvel[0][a] = ax, out.dvel[1][a] = ay, out.dvel[2][a] = az;
    if (Xsph) out.dpos[0][a] = vxa + sp.xsph * wx, out.dpos[1][a] = vya + sp.xsph * wy,
              out.dpos[2][a] = vza + sp.xsph * wz;
    out.drho[a] = MassContinuity ? div_mass
                  : sp.own_strain_weight ? rho_a * div_vol
                                         : -rho_a * (G[0] + G[4] + G[8]);
    out.power_pressure[a] = s.pressure[a] * s.vol[a] / rho_a * out.drho[a];
    out.power_viscous[a] = 0.5 * p.mass[a] * visc_power;
    if (ArtificialStress) out.power_art_stress[a] = -0.5 * p.mass[a] * art_power;
    double Sa[6], dSa[6];
    for (int c = 0; c < 6; ++c) Sa[c] = p.stress[c][a];
    jaumann_rate(G, 2.0 * s.shear_modulus[a], s.stress_scale[a], Sa, dSa);
    out.power_shear[a] = s.vol[a] * s.stress_scale[a] * deviatoric_power(G, Sa);
    out.stress_scale[a] = s.stress_scale[a];
    for (int c = 0; c < 6; ++c) out.dS[c][a] = dSa[c];
    // Signal speed for the Courant limit (Monaghan 1992 form).
    out.signal[a] = s.long_speed[a] + (Viscosity ? 0.6 * (sp.alpha * ca + sp.beta * mu_max) : 0.0);
  };
  if constexpr (kVector) {
    if (vector) {
      out.interactions = for_each_neighbourhood<std::uint32_t>(p, grid, reach, h2, pair_loop);
      return;
    }
  }
  out.interactions = for_each_neighbourhood<std::int64_t>(p, grid, reach, h2, pair_loop);
}

}  // namespace dustsph
