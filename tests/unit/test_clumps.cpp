// The clump pattern (lib/setup/clumps.*, paper Sect. 3.3, docs/model.md Sect. 5): one
// seed, one pattern for every phi_sigma; every particle in one clump within
// R_c of its seed; the out-of-range policies; the spread measures.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "clumps.hpp"
#include "error.hpp"
#include "lattice.hpp"
#include "rng.hpp"

using namespace dustsph;

namespace {

constexpr double kDx = 2.6e-3, kRc = 9.75e-3, kRhoS = 2000, kPhiI = 0.35;

// Two lattice spheres closer than R_c, so that the body rule matters.
Particles two_bodies() {
  Particles p;
  BodyState s;
  s.mass = kPhiI * kRhoS * kDx * kDx * kDx, s.density = kPhiI * kRhoS, s.phi0 = kPhiI;
  add_sphere(p, {0, 0, 0}, 0.03, kDx, s);
  s.body = 1;
  add_sphere(p, {-0.052, 0.001, 0}, 0.02, kDx, s);
  return p;
}

ClumpParams params(double sigma, std::uint64_t seed = 1, const std::string& policy = "error") {
  ClumpParams c;
  c.sigma = sigma, c.radius = kRc, c.seed = seed, c.policy = policy, c.rho_s = kRhoS;
  return c;
}

double sq(double x) { return x * x; }

}  // namespace

TEST(Clumps, SameSeedSamePatternForEverySigma) {
  Particles a = two_bodies(), b = two_bodies();
  ClumpReport ra = seed_clumps(a, params(0.01)), rb = seed_clumps(b, params(0.05));
  EXPECT_EQ(ra.clumps, rb.clumps);
  EXPECT_EQ(a.clump, b.clump);
  // The same z per particle: (phi - phi_i) / phi_sigma agrees.
  for (std::size_t i = 0; i < a.size(); ++i) {
    double za = (a.density[i] / kRhoS - kPhiI) / 0.01, zb = (b.density[i] / kRhoS - kPhiI) / 0.05;
    ASSERT_NEAR(za, zb, 1e-9) << i;
  }
  // And the same seed again gives the same bits.
  Particles c = two_bodies();
  seed_clumps(c, params(0.05));
  EXPECT_EQ(c.density, b.density);
  EXPECT_EQ(c.phi0, b.phi0);
}

TEST(Clumps, AnotherSeedAnotherPattern) {
  Particles a = two_bodies(), b = two_bodies();
  seed_clumps(a, params(0.02, 1));
  seed_clumps(b, params(0.02, 2));
  EXPECT_NE(a.clump, b.clump);
  EXPECT_NE(a.density, b.density);
}

TEST(Clumps, EveryParticleInOneClumpWithinRcOfItsSeed) {
  Particles p = two_bodies();
  const Particles before = p;
  ClumpReport r = seed_clumps(p, params(0.03));
  ASSERT_GT(r.clumps, 10u);
  std::map<std::int64_t, std::vector<std::size_t>> members;
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_GE(p.clump[i], 0) << i;
    ASSERT_LT(p.clump[i], std::int64_t(r.clumps)) << i;
    members[p.clump[i]].push_back(i);
  }
  EXPECT_EQ(members.size(), r.clumps);  // no index unused
  for (const auto& [k, m] : members) {
    // One body and one filling factor a clump.
    for (std::size_t i : m) {
      ASSERT_EQ(p.body[i], p.body[m[0]]) << "clump " << k;
      ASSERT_EQ(p.density[i], p.density[m[0]]) << "clump " << k;
    }
    // Some member (the seed) has every other member within R_c.
    bool has_seed = false;
    for (std::size_t s : m) {
      bool all_near = true;
      for (std::size_t i : m)
        all_near = all_near && sq(p.pos[0][i] - p.pos[0][s]) + sq(p.pos[1][i] - p.pos[1][s]) +
                                       sq(p.pos[2][i] - p.pos[2][s]) <=
                                   kRc * kRc * (1 + 1e-12);
      if (all_near) {
        has_seed = true;
        break;
      }
    }
    EXPECT_TRUE(has_seed) << "clump " << k << " of " << m.size() << " members";
  }
  // Masses stay; density and phi0 become phi~ rho_s and phi~.
  EXPECT_EQ(p.mass, before.mass);
  EXPECT_EQ(p.pos, before.pos);
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_DOUBLE_EQ(p.phi0[i] * kRhoS, p.density[i]);
  EXPECT_NE(p.density, before.density);
}

TEST(Clumps, ZeroSigmaKeepsTheBodyHomogeneous) {
  Particles p = two_bodies();
  seed_clumps(p, params(0.0));
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(p.density[i], kPhiI * kRhoS);
    ASSERT_GE(p.clump[i], 0);
  }
}

TEST(Clumps, PolicyErrorStopsWithAMessage) {
  Particles p = two_bodies();
  const Particles before = p;
  try {
    seed_clumps(p, params(0.3));
    ADD_FAILURE() << "no error for phi_sigma = 0.3";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("clumps.policy"), std::string::npos) << e.what();
    EXPECT_EQ(e.where(), "clumps.sigma");
  }
  EXPECT_EQ(p.density, before.density);  // nothing half-done
}

TEST(Clumps, PolicyRedrawStaysInRangeWithTheSamePattern) {
  Particles p = two_bodies(), q = two_bodies();
  ClumpReport r = seed_clumps(p, params(0.3, 1, "redraw"));
  seed_clumps(q, params(0.01));
  EXPECT_GT(r.outside, 0u);
  EXPECT_GE(r.redraws, r.outside);
  EXPECT_EQ(p.clump, q.clump);
  for (double rho : p.density) {
    ASSERT_GE(rho / kRhoS, 0.12);
    ASSERT_LE(rho / kRhoS, 0.58);
  }
  EXPECT_GE(r.phi_lowest, 0.12);
  EXPECT_LE(r.phi_highest, 0.58);
}

TEST(Clumps, PolicyClipClampsToTheRange) {
  Particles p = two_bodies();
  ClumpReport r = seed_clumps(p, params(0.3, 1, "clip"));
  EXPECT_GT(r.outside, 0u);
  EXPECT_EQ(r.redraws, 0u);
  std::size_t at_lo = 0, at_hi = 0;
  for (double rho : p.density) {
    double phi = rho / kRhoS;
    ASSERT_GE(phi, 0.12);
    ASSERT_LE(phi, 0.58);
    at_lo += phi == 0.12, at_hi += phi == 0.58;
  }
  EXPECT_GT(at_lo, 0u);
  EXPECT_GT(at_hi, 0u);
  EXPECT_EQ(r.phi_lowest, 0.12);
  EXPECT_EQ(r.phi_highest, 0.58);
}

TEST(Clumps, MeasureSpreadRecoversASampledGaussian) {
  for (double sigma : {0.01, 0.03}) {
    SCOPED_TRACE(sigma);
    Rng rng(11, 0);
    std::vector<double> phi(400000), w(400000, 1.0);
    for (auto& x : phi) x = kPhiI + sigma * rng.normal();
    Spread s = measure_spread(phi, w);
    EXPECT_NEAR(s.mean, kPhiI, 1e-3 * sigma);
    EXPECT_NEAR(s.sigma_std, sigma, 0.01 * sigma);
    EXPECT_NEAR(s.sigma_fwhm, sigma, 0.03 * sigma);
  }
}

TEST(Clumps, MeasureSpreadWeighsByVolume) {
  // Two values, the second with three times the weight: mean 0.3 + 0.75 * 0.1,
  // variance 0.1^2 * 0.25 * 0.75.
  Spread s = measure_spread({0.3, 0.4}, {1.0, 3.0});
  EXPECT_NEAR(s.mean, 0.375, 1e-15);
  EXPECT_NEAR(s.sigma_std, 0.1 * std::sqrt(0.1875), 1e-15);
  Spread h = measure_spread({0.35, 0.35, 0.35}, {1, 2, 3});
  EXPECT_NEAR(h.sigma_std, 0.0, 1e-15);
  EXPECT_EQ(h.sigma_fwhm, 0.0);
}

TEST(Clumps, SmoothedFillingFactorOfAHomogeneousBodyIsPhiI) {
  Particles p = two_bodies();
  std::vector<double> s = smoothed_filling_factor(p, kRhoS, 3.75 * kDx);
  for (double x : s) ASSERT_NEAR(x, kPhiI, 1e-14);
  // With clumps it is narrower than the raw distribution.
  seed_clumps(p, params(0.05));
  std::vector<double> phi(p.size()), w(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) phi[i] = p.density[i] / kRhoS, w[i] = p.mass[i] / p.density[i];
  EXPECT_LT(measure_spread(smoothed_filling_factor(p, kRhoS, 3.75 * kDx), w).sigma_std,
            measure_spread(phi, w).sigma_std);
}
