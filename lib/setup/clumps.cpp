#include "clumps.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cell_grid.hpp"
#include "error.hpp"
#include "kernel.hpp"
#include "rng.hpp"

namespace dustsph {

ClumpReport seed_clumps(Particles& p, const ClumpParams& c) {
  const std::size_t n = p.size();
  // The visiting order: one Fisher-Yates shuffle of stream 0.
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = std::uint32_t(i);
  Rng shuffle(c.seed, 0);
  for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[shuffle.below(i)]);

  CellGrid grid;
  grid.build(p.pos, c.radius);
  const double r2 = c.radius * c.radius;
  const double lo = std::max(c.phi_lo, 0.0), hi = std::min(c.phi_hi, 1.0);

  std::vector<double> phi_new(n, 0.0);
  std::vector<std::int64_t> clump(n, -1);
  ClumpReport report;
  report.phi_lowest = 1, report.phi_highest = 0;
  std::size_t outside_example = 0;
  double outside_value = 0;

  for (std::uint32_t a : order) {
    if (clump[a] >= 0) continue;
    const std::int64_t k = std::int64_t(report.clumps++);
    const double base = p.density[a] / c.rho_s;
    Rng draw(c.seed, std::uint64_t(k) + 1);  // z_k: a stream a clump
    double phi = base + c.sigma * draw.normal();
    if (phi < lo || phi > hi) {
      if (report.outside++ == 0) outside_example = std::size_t(k), outside_value = phi;
      if (c.policy == "clip") {
        phi = std::clamp(phi, lo, hi);
      } else if (c.policy == "redraw") {
        int tries = 0;
        while (phi < lo || phi > hi) {
          if (++tries > 10000)
            throw Error("clumps.policy = \"redraw\" found no filling factor in [" + std::to_string(lo) + ", " +
                        std::to_string(hi) + "] in 10000 draws; clumps.sigma is too wide");
          phi = base + c.sigma * draw.normal();
          ++report.redraws;
        }
      }
    }
    report.phi_lowest = std::min(report.phi_lowest, phi);
    report.phi_highest = std::max(report.phi_highest, phi);
    const double xa = p.pos[0][a], ya = p.pos[1][a], za = p.pos[2][a];
    std::int64_t cell = grid.cell_of(xa, ya, za);
    grid.for_each_neighbour_cell(std::size_t(cell), 1, [&](std::uint32_t b0, std::uint32_t b1) {
      for (std::uint32_t s = b0; s < b1; ++s) {
        std::uint32_t b = grid.order()[s];
        if (clump[b] >= 0 || p.body[b] != p.body[a]) continue;
        double dx = p.pos[0][b] - xa, dy = p.pos[1][b] - ya, dz = p.pos[2][b] - za;
        if (dx * dx + dy * dy + dz * dz <= r2) {
          clump[b] = k;
          phi_new[b] = phi;
        }
      }
    });
  }
  if (report.outside > 0 && c.policy == "error") {
    std::ostringstream s;
    s << report.outside << " of " << report.clumps << " clumps drew a filling factor outside [" << lo << ", " << hi
      << "] (the material model's phi_min, phi_max), e.g. clump " << outside_example << ": " << outside_value
      << "; set clumps.policy = \"redraw\" (truncated Gaussian) or \"clip\"";
    throw Error(s.str(), "clumps.sigma");
  }
  for (std::size_t i = 0; i < n; ++i) {
    p.density[i] = phi_new[i] * c.rho_s;
    p.phi0[i] = phi_new[i];
    p.clump[i] = clump[i];
  }
  return report;
}

Spread measure_spread(const std::vector<double>& phi, const std::vector<double>& w, int bins) {
  Spread s;
  double sw = 0, swx = 0;
  for (std::size_t i = 0; i < phi.size(); ++i) sw += w[i], swx += w[i] * phi[i];
  s.mean = swx / sw;
  double var = 0;
  for (std::size_t i = 0; i < phi.size(); ++i) var += w[i] * (phi[i] - s.mean) * (phi[i] - s.mean);
  s.sigma_std = std::sqrt(var / sw);
  if (s.sigma_std <= 1e-12 * s.mean) return s;  // homogeneous: no width

  const double lo = s.mean - 4 * s.sigma_std, width = 8 * s.sigma_std / bins;
  std::vector<double> hist(bins, 0.0);
  for (std::size_t i = 0; i < phi.size(); ++i) {
    long b = long(std::floor((phi[i] - lo) / width));
    if (b >= 0 && b < bins) hist[b] += w[i];
  }
  int peak = int(std::max_element(hist.begin(), hist.end()) - hist.begin());
  double half = 0.5 * hist[peak];
  auto centre = [&](double b) { return lo + (b + 0.5) * width; };
  int l = peak, r = peak;
  while (l > 0 && hist[l - 1] >= half) --l;
  while (r < bins - 1 && hist[r + 1] >= half) ++r;
  // Interpolate where the histogram crosses half maximum.
  double xl = l > 0 ? centre(l - 1) + (half - hist[l - 1]) / (hist[l] - hist[l - 1]) * width : centre(l);
  double xr = r < bins - 1 ? centre(r) + (hist[r] - half) / (hist[r] - hist[r + 1]) * width : centre(r);
  s.sigma_fwhm = (xr - xl) / (2 * std::sqrt(2 * std::log(2.0)));
  return s;
}

std::vector<double> smoothed_filling_factor(const Particles& p, double rho_s, double h) {
  const std::size_t n = p.size();
  CellGrid grid;
  grid.build(p.pos, h);
  CubicSpline kernel(h);
  std::vector<double> out(n);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t a = 0; a < n; ++a) {
    std::int64_t cell = grid.cell_of(p.pos[0][a], p.pos[1][a], p.pos[2][a]);
    double num = 0, den = 0;
    grid.for_each_neighbour_cell(std::size_t(cell), 1, [&](std::uint32_t b0, std::uint32_t b1) {
      for (std::uint32_t s = b0; s < b1; ++s) {
        std::uint32_t b = grid.order()[s];
        if (p.body[b] != p.body[a]) continue;
        double r = std::sqrt(std::pow(p.pos[0][b] - p.pos[0][a], 2) + std::pow(p.pos[1][b] - p.pos[1][a], 2) +
                             std::pow(p.pos[2][b] - p.pos[2][a], 2));
        double vw = p.mass[b] / p.density[b] * kernel.value(r);
        num += vw * p.density[b] / rho_s;
        den += vw;
      }
    });
    out[a] = num / den;
  }
  return out;
}

}  // namespace dustsph
