// pairkernel: the reference figure for collide's pair loop (docs/performance.md).
// A plain gather form of the same pair physics on a cubic lattice block, in
// double precision: for every particle a and every neighbour b within the
// support h, the cubic-spline gradient, continuity, the velocity gradient
// (3 x 3), the momentum rate with (sigma_a/rho_a^2 + sigma_b/rho_b^2 - Pi_ab I)
// . grad W and the Monaghan-Gingold viscosity (docs/model.md Sect. 4). The
// neighbour list (CSR) is built once and not timed; the best of `repeats`
// passes is reported.
//   pairkernel [n_side] [h/dx] [repeats]     (default 66 3.75 5)
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  const int n_side = argc > 1 ? std::atoi(argv[1]) : 66;
  const double h = argc > 2 ? std::atof(argv[2]) : 3.75;  // support, in units of dx = 1
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 5;
  const std::size_t n = std::size_t(n_side) * n_side * n_side;
  std::vector<double> x(n), y(n), z(n), vx(n), vy(n), vz(n), rho(n), m(n, 1.0), c(n, 1.0);
  std::vector<double> P[6];
  for (auto& v : P) v.resize(n);
  for (std::size_t i = 0; i < n; ++i) {  // a slightly perturbed lattice in motion
    x[i] = double(i % n_side) + 1e-3 * std::sin(0.7 * i);
    y[i] = double((i / n_side) % n_side) + 1e-3 * std::cos(0.3 * i);
    z[i] = double(i / (std::size_t(n_side) * n_side));
    vx[i] = 1e-3 * std::sin(0.11 * i), vy[i] = 1e-3 * std::cos(0.17 * i), vz[i] = 0;
    rho[i] = 1.0 + 1e-3 * std::sin(0.23 * i);
    for (int k = 0; k < 6; ++k) P[k][i] = 1e-3 * (k + 1) * std::sin(double(i + k));
  }
  // Neighbours within h from a cell list of edge h (not timed).
  const int nc = int(std::ceil(n_side / h)) + 1;
  auto cell = [&](double v) { return std::clamp(int(v / h), 0, nc - 1); };
  std::vector<std::vector<std::uint32_t>> cells(std::size_t(nc) * nc * nc);
  for (std::size_t i = 0; i < n; ++i) cells[(std::size_t(cell(z[i])) * nc + cell(y[i])) * nc + cell(x[i])].push_back(i);
  std::vector<std::size_t> start(n + 1, 0);
  std::vector<std::uint32_t> nb;
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = cell(x[i]), cy = cell(y[i]), cz = cell(z[i]);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int X = cx + dx, Y = cy + dy, Z = cz + dz;
          if (X < 0 || Y < 0 || Z < 0 || X >= nc || Y >= nc || Z >= nc) continue;
          for (std::uint32_t j : cells[(std::size_t(Z) * nc + Y) * nc + X]) {
            const double rx = x[i] - x[j], ry = y[i] - y[j], rz = z[i] - z[j];
            if (j != i && rx * rx + ry * ry + rz * rz < h * h) nb.push_back(j);
          }
        }
    start[i + 1] = nb.size();
  }
  std::vector<double> drho(n), ax(n), ay(n), az(n), L(9 * n);
  const double alpha = 1.0, beta = 2.0, eta2 = 0.01 * h * h, norm = 8.0 / (M_PI * h * h * h);
  double best = 1e30;
  for (int rep = 0; rep < repeats; ++rep) {
    const double t0 = omp_get_wtime();
#pragma omp parallel for schedule(dynamic, 256)
    for (std::size_t a = 0; a < n; ++a) {
      double dr = 0, fx = 0, fy = 0, fz = 0, G[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
      for (std::size_t k = start[a]; k < start[a + 1]; ++k) {
        const std::uint32_t b = nb[k];
        const double rx = x[a] - x[b], ry = y[a] - y[b], rz = z[a] - z[b];
        const double r2 = rx * rx + ry * ry + rz * rz, r = std::sqrt(r2), q = r / h;
        const double dW = q <= 0.5 ? norm / h * (-12.0 * q + 18.0 * q * q) : norm / h * (-6.0 * (1 - q) * (1 - q));
        const double F = dW / r, gx = F * rx, gy = F * ry, gz = F * rz;  // grad_a W_ab
        const double ux = vx[a] - vx[b], uy = vy[a] - vy[b], uz = vz[a] - vz[b];
        dr += m[b] * (ux * gx + uy * gy + uz * gz);
        const double V = m[b] / rho[b];
        G[0] -= V * ux * gx, G[1] -= V * ux * gy, G[2] -= V * ux * gz;
        G[3] -= V * uy * gx, G[4] -= V * uy * gy, G[5] -= V * uy * gz;
        G[6] -= V * uz * gx, G[7] -= V * uz * gy, G[8] -= V * uz * gz;
        const double vr = ux * rx + uy * ry + uz * rz;
        double Pi = 0;
        if (vr < 0) {
          const double mu = h * vr / (r2 + eta2);
          Pi = (-alpha * 0.5 * (c[a] + c[b]) * mu + beta * mu * mu) / (0.5 * (rho[a] + rho[b]));
        }
        const double Txx = P[0][a] + P[0][b] - Pi, Txy = P[1][a] + P[1][b], Txz = P[2][a] + P[2][b];
        const double Tyy = P[3][a] + P[3][b] - Pi, Tyz = P[4][a] + P[4][b], Tzz = P[5][a] + P[5][b] - Pi;
        fx += m[b] * (Txx * gx + Txy * gy + Txz * gz);
        fy += m[b] * (Txy * gx + Tyy * gy + Tyz * gz);
        fz += m[b] * (Txz * gx + Tyz * gy + Tzz * gz);
      }
      drho[a] = dr, ax[a] = fx, ay[a] = fy, az[a] = fz;
      for (int k = 0; k < 9; ++k) L[9 * a + k] = G[k];
    }
    best = std::min(best, omp_get_wtime() - t0);
  }
  double check = 0;
  for (std::size_t a = 0; a < n; a += 97) check += ax[a] + drho[a] + L[9 * a];
  std::printf("particles\t%zu\nthreads\t%d\nneighbours_per_particle\t%.1f\nseconds_per_pass\t%.4f\n"
              "interactions_per_second\t%.4g\nchecksum\t%.6g\n",
              n, omp_get_max_threads(), double(nb.size()) / double(n), best, double(nb.size()) / best, check);
}
