// The fragment catalogue: the energy split E_t + E_r + E_l = sum m v^2 / 2
// (docs/model.md Sect. 6) on a rigidly rotating blob, single particles, pairs,
// collinear fragments and random fragments; the other columns.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>

#include "error.hpp"
#include "fragments.hpp"

using namespace dustsph;

namespace {

Particles make(std::size_t n) {
  Particles p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) p.id[i] = i, p.mass[i] = 1, p.density[i] = 700, p.phi0[i] = 0.35;
  return p;
}

double kinetic(const Particles& p, const std::vector<std::int64_t>& frag, std::int64_t f) {
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (frag[i] == f) e += 0.5 * p.mass[i] * (p.vel[0][i] * p.vel[0][i] + p.vel[1][i] * p.vel[1][i] + p.vel[2][i] * p.vel[2][i]);
  return e;
}

std::array<double, 3> cross(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

}  // namespace

TEST(Fragments, RigidlyRotatingBlob) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 0.05);
  std::uniform_real_distribution<double> um(0.5, 1.5);
  const std::size_t n = 500;
  Particles p = make(n);
  const std::array<double, 3> w = {3.0, -1.0, 2.0}, v0 = {10.0, 0.5, -2.0};
  double m_sum = 0, r_sum[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    p.mass[i] = um(rng);
    for (int d = 0; d < 3; ++d) p.pos[d][i] = 1.0 + d + g(rng);
    m_sum += p.mass[i];
    for (int d = 0; d < 3; ++d) r_sum[d] += p.mass[i] * p.pos[d][i];
  }
  // v = V + w x (r - R), and I w . w / 2 summed independently.
  double rot_want = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::array<double, 3> r = {p.pos[0][i] - r_sum[0] / m_sum, p.pos[1][i] - r_sum[1] / m_sum,
                               p.pos[2][i] - r_sum[2] / m_sum};
    std::array<double, 3> u = cross(w, r);
    for (int d = 0; d < 3; ++d) p.vel[d][i] = v0[d] + u[d];
    rot_want += 0.5 * p.mass[i] * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  }
  std::vector<std::int64_t> frag(n, 0);
  FragmentCatalogue c = build_catalogue(p, frag, 1, 2000.0);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.n_particles[0], std::int64_t(n));
  EXPECT_NEAR(c.mass[0], m_sum, 1e-12 * m_sum);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(c.velocity[0][d], v0[d], 1e-12);
  EXPECT_NEAR(c.energy_rotational[0], rot_want, 1e-12 * rot_want);
  EXPECT_NEAR(c.energy_librational[0], 0.0, 1e-12 * rot_want);
  const double v2 = v0[0] * v0[0] + v0[1] * v0[1] + v0[2] * v0[2];
  EXPECT_NEAR(c.energy_translational[0], 0.5 * m_sum * v2, 1e-12 * m_sum * v2);
  const double e = kinetic(p, frag, 0);
  EXPECT_NEAR(c.energy(0), e, 1e-13 * e);
  EXPECT_NEAR(c.mean_filling_factor[0], 0.35, 1e-14);
}

TEST(Fragments, SingleParticles) {
  Particles p = make(3);
  for (std::size_t i = 0; i < 3; ++i) {
    p.mass[i] = 0.1 * (i + 1);
    p.density[i] = 500 + 100 * i;
    for (int d = 0; d < 3; ++d) p.pos[d][i] = i * 7.0 + d, p.vel[d][i] = 0.3 * (d + 1) - i;
  }
  std::vector<std::int64_t> frag = {2, 0, 1};
  FragmentCatalogue c = build_catalogue(p, frag, 3, 2000.0);
  for (std::int64_t f = 0; f < 3; ++f) {
    std::size_t i = std::size_t(std::find(frag.begin(), frag.end(), f) - frag.begin());
    EXPECT_EQ(c.n_particles[f], 1);
    EXPECT_EQ(c.energy_rotational[f], 0.0);
    EXPECT_NEAR(c.energy_librational[f], 0.0, 1e-15);
    EXPECT_NEAR(c.energy(f), kinetic(p, frag, f), 1e-15);
    EXPECT_NEAR(c.mean_filling_factor[f], p.density[i] / 2000.0, 1e-15);
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(c.centre_of_mass[f][d], p.pos[d][i], 1e-14);
  }
}

TEST(Fragments, TwoParticlesSplitIntoSpinAndStretch) {
  // Reduced mass mu, relative velocity u, axis e: E_r = mu |u_perp|^2 / 2,
  // E_l = mu (u . e)^2 / 2 (the singular axis carries no rotation).
  Particles p = make(2);
  p.mass = {0.3, 0.7};
  const double axis[3] = {1 / std::sqrt(3.0), -1 / std::sqrt(3.0), 1 / std::sqrt(3.0)};
  for (int d = 0; d < 3; ++d) p.pos[d][0] = 0.2 + 0.01 * axis[d], p.pos[d][1] = 0.2 - 0.02 * axis[d];
  p.vel[0] = {1.0, -2.0};
  p.vel[1] = {0.5, 3.0};
  p.vel[2] = {-1.5, 0.25};
  std::vector<std::int64_t> frag = {0, 0};
  FragmentCatalogue c = build_catalogue(p, frag, 1, 2000.0);
  const double mu = 0.3 * 0.7 / 1.0;
  double u[3], ue = 0, u2 = 0;
  for (int d = 0; d < 3; ++d) u[d] = p.vel[d][0] - p.vel[d][1], ue += u[d] * axis[d], u2 += u[d] * u[d];
  EXPECT_NEAR(c.energy_rotational[0], 0.5 * mu * (u2 - ue * ue), 1e-12);
  EXPECT_NEAR(c.energy_librational[0], 0.5 * mu * ue * ue, 1e-12);
  EXPECT_NEAR(c.energy(0), kinetic(p, frag, 0), 1e-13);
}

TEST(Fragments, CollinearParticles) {
  // Along a line e: I = I_line (1 - e e^T), L perpendicular to e,
  // E_r = |L|^2 / (2 I_line).
  Particles p = make(5);
  const double e[3] = {0.6, 0.0, 0.8};
  const double s[5] = {-0.3, -0.1, 0.05, 0.2, 0.4};
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> uv(-1, 1);
  for (std::size_t i = 0; i < 5; ++i) {
    p.mass[i] = 0.5 + 0.25 * i;
    for (int d = 0; d < 3; ++d) p.pos[d][i] = 5.0 + s[i] * e[d], p.vel[d][i] = uv(rng);
  }
  std::vector<std::int64_t> frag(5, 0);
  FragmentCatalogue c = build_catalogue(p, frag, 1, 2000.0);
  double m = 0, ms = 0;
  for (std::size_t i = 0; i < 5; ++i) m += p.mass[i], ms += p.mass[i] * s[i];
  const double sc = ms / m;
  std::array<double, 3> l = {0, 0, 0};
  double i_line = 0;
  for (std::size_t i = 0; i < 5; ++i) {
    std::array<double, 3> r, v;
    for (int d = 0; d < 3; ++d) r[d] = (s[i] - sc) * e[d], v[d] = p.vel[d][i] - c.velocity[0][d];
    std::array<double, 3> rv = cross(r, v);
    for (int d = 0; d < 3; ++d) l[d] += p.mass[i] * rv[d];
    i_line += p.mass[i] * (s[i] - sc) * (s[i] - sc);
  }
  const double want = (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]) / (2 * i_line);
  EXPECT_NEAR(c.energy_rotational[0], want, 1e-12 * want);
  EXPECT_GE(c.energy_librational[0], -1e-14);
  EXPECT_NEAR(c.energy(0), kinetic(p, frag, 0), 1e-13);
}

TEST(Fragments, EnergySumOnRandomFragmentsAndThreadIndependence) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1, 1), um(0.1, 2);
  const std::size_t n = 3000;
  Particles p = make(n);
  std::vector<std::int64_t> frag(n);
  for (std::size_t i = 0; i < n; ++i) {
    frag[i] = std::int64_t(i % 37 == 0 ? 0 : 1 + (i * 7919) % 50);  // sizes 1 .. many
    p.mass[i] = um(rng);
    for (int d = 0; d < 3; ++d) p.pos[d][i] = 100 * frag[i] + u(rng), p.vel[d][i] = 20 + 5 * u(rng);
  }
  int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  FragmentCatalogue a = build_catalogue(p, frag, 51, 2000.0);
  omp_set_num_threads(3);
  FragmentCatalogue b = build_catalogue(p, frag, 51, 2000.0);
  omp_set_num_threads(saved);
  for (std::int64_t f = 0; f < 51; ++f) {
    const double e = kinetic(p, frag, f);
    EXPECT_NEAR(a.energy(f), e, 1e-13 * e);
    EXPECT_GE(a.energy_librational[f], -1e-12 * (a.energy_rotational[f] + a.energy_librational[f]));
    EXPECT_EQ(a.energy_librational[f], b.energy_librational[f]);
    EXPECT_EQ(a.mass[f], b.mass[f]);
  }
}

TEST(Fragments, RejectsBadIndices) {
  Particles p = make(3);
  EXPECT_THROW(build_catalogue(p, {0, 1, 3}, 3, 2000.0), Error);   // out of range
  EXPECT_THROW(build_catalogue(p, {0, 0, 2}, 3, 2000.0), Error);   // fragment 1 empty
  EXPECT_THROW(build_catalogue(p, {0, 0}, 1, 2000.0), Error);      // wrong length
}

TEST(Fragments, RotationalEnergyOfSingularTensors) {
  EXPECT_EQ(rotational_energy({1, 2, 3}, {0, 0, 0, 0, 0, 0}), 0.0);
  // I = diag(0, 2, 2) with L = (0, 2, 4): (4 + 16) / (2 * 2) = 5.
  EXPECT_NEAR(rotational_energy({0, 2, 4}, {0, 0, 0, 2, 0, 2}), 5.0, 1e-14);
  // Full rank: I = diag(1, 2, 4), L = (1, 2, 4): (1 + 2 + 4) / 2.
  EXPECT_NEAR(rotational_energy({1, 2, 4}, {1, 0, 0, 2, 0, 4}), 3.5, 1e-14);
}
