// The lattice bodies (lib/setup/lattice.*, docs/model.md Sect. 5): the paper scene's
// particle counts and mass, the gap between the bodies, the impact
// parameter, and the box and ring geometries.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cell_grid.hpp"
#include "error.hpp"
#include "lattice.hpp"
#include "scene.hpp"

using namespace dustsph;

namespace {

std::size_t count_body(const Particles& p, int body) {
  std::size_t n = 0;
  for (auto b : p.body) n += b == body;
  return n;
}

// Mean position of one body.
std::array<double, 3> centroid(const Particles& p, int body) {
  std::array<double, 3> c{0, 0, 0};
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.body[i] == body) {
      for (int d = 0; d < 3; ++d) c[d] += p.pos[d][i];
      ++n;
    }
  for (auto& x : c) x /= double(n);
  return c;
}

// Smallest distance between a particle of body 0 and one of body 1, searched
// within `reach` (cells of edge `reach`, their 3^3 block): infinity when no
// pair lies within it, so that a bound on the result is not met by the
// search's reach.
double min_distance_between_bodies(const Particles& p, double reach) {
  CellGrid grid;
  grid.build(p.pos, reach);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.body[a] != 1) continue;
    std::int64_t c = grid.cell_of(p.pos[0][a], p.pos[1][a], p.pos[2][a]);
    grid.for_each_neighbour_cell(std::size_t(c), 1, [&](std::uint32_t b0, std::uint32_t b1) {
      for (std::uint32_t s = b0; s < b1; ++s) {
        std::uint32_t b = grid.order()[s];
        if (p.body[b] != 0) continue;
        double r = std::hypot(p.pos[0][a] - p.pos[0][b], p.pos[1][a] - p.pos[1][b], p.pos[2][a] - p.pos[2][b]);
        best = std::min(best, r);
      }
    });
  }
  return best;
}

}  // namespace

TEST(Lattice, PaperSceneCountsAndMass) {
  Scene s;  // the defaults are the paper scene (pipelines/scenes/paper.toml)
  Particles p = build_bodies(s);
  const std::size_t nt = count_body(p, 0), np = count_body(p, 1);
  EXPECT_EQ(nt, 238329u);
  EXPECT_EQ(np, 51483u);
  // Within 0.1% of the paper's 238,238 and 51,477 (Sect. 4).
  EXPECT_LT(std::abs(double(nt) - 238238.0) / 238238.0, 1e-3);
  EXPECT_LT(std::abs(double(np) - 51477.0) / 51477.0, 1e-3);
  // m = phi_i rho_s dx^3 = 1.2303e-5 kg (docs/model.md Sect. 5).
  for (double m : p.mass) ASSERT_NEAR(m, 1.2303e-5, 1e-9);
  EXPECT_DOUBLE_EQ(p.mass[0], 0.35 * 2000 * std::pow(2.6e-3, 3));
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_DOUBLE_EQ(p.density[i], 700.0);
    ASSERT_DOUBLE_EQ(p.phi0[i], 0.35);
    ASSERT_EQ(p.id[i], i);
    ASSERT_EQ(p.clump[i], -1);
  }
  // Target at rest, projectile at v0 along +x towards it.
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(p.vel[0][i], p.body[i] ? 10.0 : 0.0);
    ASSERT_EQ(p.vel[1][i], 0.0);
    ASSERT_EQ(p.vel[2][i], 0.0);
  }
  // Total mass: the paper's 3.56 kg of the merged body.
  EXPECT_NEAR(double(p.size()) * p.mass[0], 3.56, 0.01);
}

TEST(Lattice, BodiesStartMoreThanHApart) {
  Scene s;
  s.set("lattice.spacing=5.2e-3");
  s.set("sph.smoothing_length=19.5e-3");
  for (const char* b : {"0.0", "0.05", "0.12"}) {
    SCOPED_TRACE(b);
    s.set(std::string("projectile.impact_parameter=") + b);
    Particles p = build_bodies(s);
    const double h = s.real("sph.smoothing_length");
    double d = min_distance_between_bodies(p, 3 * h);
    EXPECT_GT(d, h);
    EXPECT_LT(d, 2 * h);  // but not far: the gap is 1.1 h between the spheres
  }
}

TEST(Lattice, PaperBodiesStartMoreThanHApart) {
  // The spheres' surfaces are projectile.gap h = 1.1 h apart (lib/setup/lattice.cpp),
  // and the outermost lattice points lie within a spacing of each surface:
  // the nearest pair is more than h apart and less than 1.1 h + 2 dx.
  Scene s;
  Particles p = build_bodies(s);
  const double h = s.real("sph.smoothing_length"), dx = s.real("lattice.spacing");
  ASSERT_DOUBLE_EQ(s.real("projectile.gap"), 1.1);
  const double d = min_distance_between_bodies(p, 3 * h);
  EXPECT_GT(d, h);
  EXPECT_LT(d, 1.1 * h + 2 * dx);
}

TEST(Lattice, ImpactParameterOffsetsTheProjectile) {
  Scene s;
  s.set("lattice.spacing=5.2e-3");
  s.set("projectile.impact_parameter=0.07");
  Particles p = build_bodies(s);
  auto t = centroid(p, 0), q = centroid(p, 1);
  const double rt = 0.10, rp = 0.06, gap = 1.1 * 9.75e-3, b = 0.07;
  EXPECT_NEAR(t[0], 0, 1e-12);
  EXPECT_NEAR(t[1], 0, 1e-12);
  // The offset perpendicular to the velocity (+x) is b ...
  EXPECT_NEAR(q[1] - t[1], b, 1e-12);
  EXPECT_NEAR(q[2] - t[2], 0, 1e-12);
  // ... the projectile comes from -x, and the centres are rt + rp + gap apart.
  EXPECT_LT(q[0], 0);
  EXPECT_NEAR(std::hypot(q[0] - t[0], q[1] - t[1]), rt + rp + gap, 1e-12);
}

TEST(Lattice, AMissIsAnError) {
  Scene s;
  s.set("projectile.impact_parameter=0.16");
  EXPECT_THROW(build_bodies(s), Error);
}

TEST(Lattice, SpacingLargerThanABodyIsAnError) {
  Scene s;
  s.set("lattice.spacing=0.08");  // above the projectile's 0.06 m
  EXPECT_THROW(build_bodies(s), Error);
  s.set("scene.geometry=sphere");  // one sphere of 0.10 m: fine
  EXPECT_NO_THROW(build_bodies(s));
}

TEST(Lattice, SphereIsSymmetricAndCentred) {
  Particles p;
  BodyState st;
  st.mass = 1, st.density = 1, st.phi0 = 0.35;
  // Radius 2 dx: the 33 points with i^2 + j^2 + k^2 <= 4, surface points included.
  EXPECT_EQ(add_sphere(p, {1.0, -2.0, 3.0}, 2.0, 1.0, st), 33u);
  auto c = centroid(p, 0);
  EXPECT_NEAR(c[0], 1.0, 1e-15);
  EXPECT_NEAR(c[1], -2.0, 1e-15);
  EXPECT_NEAR(c[2], 3.0, 1e-15);
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_LE(std::hypot(p.pos[0][i] - 1, p.pos[1][i] + 2, p.pos[2][i] - 3), 2.0 + 1e-12);
}

TEST(Lattice, BoxCount) {
  Scene s;
  s.set("scene.geometry=box");  // 0.1 x 0.02 x 0.02 m on 2.6 mm: round(38.46) x round(7.69)^2
  Particles p = build_bodies(s);
  EXPECT_EQ(p.size(), 38u * 8u * 8u);
  auto c = centroid(p, 0);
  for (double x : c) EXPECT_NEAR(x, 0, 1e-15);
  s.set("box.size=[0.026, 0.0052, 0.0026]");
  EXPECT_EQ(build_bodies(s).size(), 10u * 2u * 1u);
  s.set("box.size=[0.026, 0.0052]");
  EXPECT_THROW(build_bodies(s), Error);
}

TEST(Lattice, RingCount) {
  Scene s;
  s.set("scene.geometry=rings");
  Particles p = build_bodies(s);
  const std::size_t n0 = count_body(p, 0), n1 = count_body(p, 1);
  EXPECT_EQ(n0, n1);
  // About the annulus volume over dx^3: pi (0.04^2 - 0.03^2) * 4 layers / dx^2.
  const double dx = 2.6e-3, expected = M_PI * (0.04 * 0.04 - 0.03 * 0.03) / (dx * dx) * 4;
  EXPECT_NEAR(double(n0), expected, 0.03 * expected);
  // Every point lies in its annulus; the rings move towards each other.
  auto c0 = centroid(p, 0), c1 = centroid(p, 1);
  EXPECT_LT(c0[0], 0);
  EXPECT_NEAR(c1[0], -c0[0], 1e-12);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& c = p.body[i] ? c1 : c0;
    double r = std::hypot(p.pos[0][i] - c[0], p.pos[1][i] - c[1]);
    EXPECT_GE(r, 0.03 * (1 - 1e-9));
    EXPECT_LE(r, 0.04 * (1 + 1e-9));
    EXPECT_LE(std::abs(p.pos[2][i]), 0.005);
    EXPECT_EQ(p.vel[0][i], p.body[i] ? -0.059 : 0.059);
  }
  // The rings do not touch: more than h between them.
  EXPECT_GT(min_distance_between_bodies(p, 0.03), 9.75e-3);
}
