// A brute-force reference of the SPH rates (docs/model.md Sect. 4), written from
// the formulas and independent of lib/sph/sph_rates.hpp: every pair (a, b) with
// r_ab < h, no cells, no SIMD, no precomputed sigma/rho^2. The caller gives
// each particle's constitutive values (pressure, sound speeds, shear
// modulus) and, optionally, its Balsara factor and artificial stress, so
// that the material law is computed by hand in the test and not by the code
// under test. O(N^2): for a few particles to a few thousand.
#pragma once
#include <array>
#include <cmath>
#include <vector>

#include "particles.hpp"

namespace dustsph_test {

struct ReferenceInputs {
  std::vector<double> pressure, bulk_speed, long_speed, shear_modulus;  // per particle [Pa, m/s, m/s, Pa]
  std::vector<double> factor;                // Balsara factor f_a (empty: none, f = 1)
  std::array<std::vector<double>, 6> R;      // artificial stress / rho^2 (empty: none)
};

struct ReferenceParams {
  double h = 0, alpha = 0, beta = 0;  // viscosity off unless alpha or beta
  double art_n = 4, dx = 0;           // f_ab = (W(r)/W(dx))^n where R is given
  double xsph = 0;                    // XSPH epsilon (0: none)
};

struct ReferenceRates {
  std::array<std::vector<double>, 3> dvel, dpos;
  std::vector<double> drho, signal;
  std::array<std::vector<double>, 6> dS;
  std::vector<std::array<double, 9>> G;  // (grad v)_a, row-major dv_i/dx_j
};

// The cubic spline of docs/model.md Sect. 4 with support h:
// W = 8/(pi h^3) w(q), w = 1 - 6q^2 + 6q^3 (q <= 1/2), 2 (1 - q)^3 (q <= 1).
inline double ref_w(double r, double h) {
  const double q = r / h, c = 8.0 / (M_PI * h * h * h);
  if (q <= 0.5) return c * (1 - 6 * q * q + 6 * q * q * q);
  if (q <= 1) return c * 2 * (1 - q) * (1 - q) * (1 - q);
  return 0;
}
// dW/dr = 8/(pi h^4) w'(q), w' = -12 q + 18 q^2 (q <= 1/2), -6 (1 - q)^2 (q <= 1).
inline double ref_dw(double r, double h) {
  const double q = r / h, c = 8.0 / (M_PI * h * h * h * h);
  if (q <= 0.5) return c * (-12 * q + 18 * q * q);
  if (q <= 1) return c * -6 * (1 - q) * (1 - q);
  return 0;
}

inline ReferenceRates reference_rates(const dustsph::Particles& p, const ReferenceInputs& in,
                                      const ReferenceParams& rp) {
  const std::size_t n = p.size();
  const double h = rp.h;
  const bool art = !in.R[0].empty(), sw = !in.factor.empty();
  const int sym[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
  ReferenceRates out;
  for (auto& c : out.dvel) c.assign(n, 0.0);
  for (auto& c : out.dpos) c.assign(n, 0.0);
  for (auto& c : out.dS) c.assign(n, 0.0);
  out.drho.assign(n, 0.0), out.signal.assign(n, 0.0), out.G.assign(n, {});
  // sigma_a / rho_a^2 with sigma = -p I + S (paper Eq. 3)
  auto sigma_over_rho2 = [&](std::size_t a, int i, int j) {
    double S = p.stress[sym[i][j]][a];
    return (S - (i == j ? in.pressure[a] : 0.0)) / (p.density[a] * p.density[a]);
  };
  for (std::size_t a = 0; a < n; ++a) {
    double G[3][3] = {}, acc[3] = {}, xs[3] = {}, mu_max = 0;
    for (std::size_t b = 0; b < n; ++b) {
      if (b == a) continue;
      double x[3], v[3];  // x_ab, v_ab
      for (int d = 0; d < 3; ++d) x[d] = p.pos[d][a] - p.pos[d][b], v[d] = p.vel[d][a] - p.vel[d][b];
      const double r = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
      if (!(r < h)) continue;
      double gw[3];  // grad_a W_ab = W'(r) x_ab / r
      for (int d = 0; d < 3; ++d) gw[d] = ref_dw(r, h) * x[d] / r;
      const double Vb = p.mass[b] / p.density[b];
      // (grad v)_a = sum_b V_b (v_b - v_a) (x) grad W_ab
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) G[i][j] += Vb * -v[i] * gw[j];
      // Monaghan & Gingold (1983): approaching pairs only.
      double Pi = 0;
      const double vx = v[0] * x[0] + v[1] * x[1] + v[2] * x[2];
      if ((rp.alpha != 0 || rp.beta != 0) && vx < 0) {
        const double mu = h * vx / (r * r + 0.01 * h * h);
        const double c_ab = 0.5 * (in.bulk_speed[a] + in.bulk_speed[b]);
        const double rho_ab = 0.5 * (p.density[a] + p.density[b]);
        Pi = (-rp.alpha * c_ab * mu + rp.beta * mu * mu) / rho_ab;
        if (sw) Pi *= 0.5 * (in.factor[a] + in.factor[b]);
        mu_max = std::max(mu_max, -mu);
      }
      const double fn = art ? std::pow(ref_w(r, h) / ref_w(rp.dx, h), rp.art_n) : 0.0;
      // d v_a/dt = sum_b m_b (sigma_a/rho_a^2 + sigma_b/rho_b^2 + f^n (R_a + R_b) - Pi I) . grad W_ab
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          double T = sigma_over_rho2(a, i, j) + sigma_over_rho2(b, i, j) - (i == j ? Pi : 0.0);
          if (art) T += fn * (in.R[sym[i][j]][a] + in.R[sym[i][j]][b]);
          acc[i] += p.mass[b] * T * gw[j];
        }
      // XSPH: sum_b m_b / rho_ab W_ab (v_b - v_a)
      const double w = p.mass[b] / (0.5 * (p.density[a] + p.density[b])) * ref_w(r, h);
      for (int d = 0; d < 3; ++d) xs[d] -= w * v[d];
    }
    for (int d = 0; d < 3; ++d) {
      out.dvel[d][a] = acc[d];
      out.dpos[d][a] = p.vel[d][a] + rp.xsph * xs[d];
    }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) out.G[a][3 * i + j] = G[i][j];
    // continuity: d rho_a/dt = rho_a sum_b V_b v_ab . grad W_ab = -rho_a tr(grad v)_a
    const double tr = G[0][0] + G[1][1] + G[2][2];
    out.drho[a] = -p.density[a] * tr;
    // Jaumann rate (docs/model.md Sect. 3): 2 mu (D - tr D I/3) + W S - S W, with
    // D = (G + G^T)/2, W = (G - G^T)/2, the matrix products written out.
    double Sm[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Sm[i][j] = p.stress[sym[i][j]][a];
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) {
        double D = 0.5 * (G[i][j] + G[j][i]) - (i == j ? tr / 3 : 0.0);
        double WS = 0;
        for (int k = 0; k < 3; ++k) WS += 0.5 * (G[i][k] - G[k][i]) * Sm[k][j] - Sm[i][k] * 0.5 * (G[k][j] - G[j][k]);
        out.dS[sym[i][j]][a] = 2 * in.shear_modulus[a] * D + WS;
      }
    // signal speed: c_L + 0.6 (alpha c_a + beta max_b |mu_ab|) (Monaghan 1992)
    out.signal[a] = in.long_speed[a] + 0.6 * (rp.alpha * in.bulk_speed[a] + rp.beta * mu_max);
  }
  return out;
}

}  // namespace dustsph_test
