// The kernel (normalisation, gradient) and the SPH rates of docs/model.md Sect. 4
// on lattice blocks whose answers are known: a body at rest, a uniform
// expansion, a rigid rotation (the Jaumann rate co-rotates S), and pairwise
// momentum conservation on a random set.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cell_grid.hpp"
#include "kernel.hpp"
#include "lattice.hpp"
#include "lattice_block.hpp"
#include "material.hpp"
#include "reference_rates.hpp"
#include "rng.hpp"
#include "solver.hpp"
#include "sph_material.hpp"
#include "sph_rates.hpp"

using namespace dustsph;

namespace {

using namespace test_block;

// The particle nearest the origin: far from the free surfaces.
std::size_t centre(const Particles& p) {
  std::size_t best = 0;
  double r_best = 1e30;
  for (std::size_t a = 0; a < p.size(); ++a) {
    double r = std::hypot(p.pos[0][a], p.pos[1][a], p.pos[2][a]);
    if (r < r_best) r_best = r, best = a;
  }
  return best;
}

template <bool Correct = false, bool MassContinuity = false>
Rates elastic_rates(const Particles& p, double alpha = 0) {
  ElasticLaw law{1e5, 5e4, kRhoS};
  SphParams sp;
  sp.h = kH, sp.alpha = alpha, sp.beta = 0, sp.dx = kDx;
  CellGrid grid;
  grid.build(p.pos, kH / 2);
  StageScratch s;
  Rates r;
  evaluate_rates<ElasticLaw, false, false, false, Correct, MassContinuity>(p, grid, 2, law, sp, s, r);
  return r;
}

}  // namespace

TEST(Kernel, NormalisedOverItsSupport) {
  CubicSpline w(kH);
  // 4 pi int_0^h r^2 W(r) dr = 1 (Simpson, 2000 intervals).
  const int n = 2000;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    double r = kH * i / n, f = 4 * M_PI * r * r * w.value(r);
    sum += f * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
  }
  EXPECT_NEAR(sum * kH / n / 3, 1.0, 1e-10);
  EXPECT_EQ(w.value(kH), 0.0);
  EXPECT_EQ(w.value(1.5 * kH), 0.0);
}

TEST(Kernel, DerivativeMatchesFiniteDifference) {
  CubicSpline w(kH);
  for (double q : {0.1, 0.3, 0.5, 0.7, 0.95}) {
    double r = q * kH, e = 1e-7 * kH;
    double fd = (w.value(r + e) - w.value(r - e)) / (2 * e);
    EXPECT_NEAR(w.derivative(r), fd, 1e-6 * std::abs(fd)) << q;
    EXPECT_NEAR(w.value_nonzero(r), w.value(r), 1e-12 * w.value(0.0));
    EXPECT_NEAR(w.gradient_factor_nonzero(r), w.derivative(r) / r, 1e-12 * std::abs(fd / r));
  }
  // Continuous at q = 1/2 and finite as r -> 0.
  EXPECT_NEAR(w.value(0.5 * kH * (1 - 1e-12)), w.value(0.5 * kH * (1 + 1e-12)), 1e-6 * w.value(0.5 * kH));
  EXPECT_TRUE(std::isfinite(w.gradient_factor_nonzero(0.0)));
}

TEST(Kernel, LatticeSumIsNearOne) {
  // sum_b dx^3 W_ab on the cubic lattice with h = 3.75 dx (about 220 neighbours).
  CubicSpline w(kH);
  double sum = 0;
  int neighbours = 0;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j)
      for (int k = -4; k <= 4; ++k) {
        double r = kDx * std::sqrt(double(i * i + j * j + k * k));
        sum += kDx * kDx * kDx * w.value(r);
        neighbours += r < kH;
      }
  EXPECT_NEAR(sum, 1.0, 0.01);
  EXPECT_GT(neighbours, 200);
  EXPECT_LT(neighbours, 260);
}

TEST(SphRates, BodyAtRestFeelsNoForceInside) {
  Particles p = lattice_block(12);
  Rates r = elastic_rates(p);
  std::size_t a = centre(p);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(r.dvel[d][a], 0.0, 1e-9);
  EXPECT_NEAR(r.drho[a], 0.0, 1e-9);
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(r.dS[c][a], 0.0, 1e-6);
}

TEST(SphRates, UniformExpansionGivesContinuityAndStrainRate) {
  Particles p = lattice_block(12);
  const double eps = 2.0;  // v = eps x [1/s]
  for (std::size_t a = 0; a < p.size(); ++a)
    for (int d = 0; d < 3; ++d) p.vel[d][a] = eps * p.pos[d][a];
  Rates r = elastic_rates(p);
  std::size_t a = centre(p);
  // d rho/dt = -rho div v = -3 eps rho; the deviatoric strain rate vanishes.
  EXPECT_NEAR(r.drho[a], -3 * eps * p.density[a], 0.02 * 3 * eps * p.density[a]);
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(r.dS[c][a], 0.0, 1e-3 * 5e4 * eps);
}

TEST(SphRates, RigidRotationCoRotatesStress) {
  Particles p = lattice_block(12);
  const double w = 3.0;  // rotation about z [rad/s]: v = w (-y, x, 0)
  const double S0[6] = {100, 40, -20, -60, 10, -40};
  for (std::size_t a = 0; a < p.size(); ++a) {
    p.vel[0][a] = -w * p.pos[1][a];
    p.vel[1][a] = w * p.pos[0][a];
    for (int c = 0; c < 6; ++c) p.stress[c][a] = S0[c];
  }
  Rates r = elastic_rates(p);
  std::size_t a = centre(p);
  // Spin tensor W_xy = -w; dS/dt = W S - S W.
  const double Wxy = -w;
  const double Sxx = S0[XX], Sxy = S0[XY], Sxz = S0[XZ], Syy = S0[YY], Syz = S0[YZ];
  const double want[6] = {2 * Wxy * Sxy, Wxy * (Syy - Sxx), Wxy * Syz, -2 * Wxy * Sxy, -Wxy * Sxz, 0.0};
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(r.dS[c][a], want[c], 0.02 * 600) << "component " << c;
  EXPECT_NEAR(r.drho[a], 0.0, 1e-6 * p.density[a]);
}

TEST(SphRates, PairwiseMomentumConservation) {
  // A jittered block with random velocities, densities and stresses: the
  // momentum rate sum_a m_a dv_a vanishes to round-off (docs/model.md Sect. 4).
  Particles p = lattice_block(10);
  Rng rng(7);
  for (std::size_t a = 0; a < p.size(); ++a) {
    for (int d = 0; d < 3; ++d) {
      p.pos[d][a] += 0.2 * kDx * (rng.uniform() - 0.5);
      p.vel[d][a] = rng.uniform() - 0.5;
    }
    p.density[a] *= 1 + 0.01 * (rng.uniform() - 0.5);
    for (int c = 0; c < 6; ++c) p.stress[c][a] = 100 * (rng.uniform() - 0.5);
  }
  Rates r = elastic_rates(p, 1.0);
  double sum[3] = {0, 0, 0}, scale = 0;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (int d = 0; d < 3; ++d) sum[d] += p.mass[a] * r.dvel[d][a], scale += std::abs(p.mass[a] * r.dvel[d][a]);
  for (int d = 0; d < 3; ++d) EXPECT_LT(std::abs(sum[d]), 1e-13 * scale);
}


TEST(SphRates, CorrectedGradientIsExactForLinearFieldAtTheSurface) {
  // v = A x with a general (non-symmetric) A: at the centre of a face of the
  // block, where the kernel is truncated, the raw SPH gradient is far off,
  // the corrected one is A to round-off; inside both agree with A.
  Particles p = lattice_block(12);
  const double A[3][3] = {{1.0, 0.4, -0.3}, {0.2, -0.5, 0.7}, {-0.6, 0.1, 0.8}};  // [1/s]
  for (std::size_t a = 0; a < p.size(); ++a)
    for (int i = 0; i < 3; ++i)
      p.vel[i][a] = A[i][0] * p.pos[0][a] + A[i][1] * p.pos[1][a] + A[i][2] * p.pos[2][a];
  std::size_t corner = 0;  // the face particle nearest the +x face centre
  auto face_score = [&](std::size_t a) { return p.pos[0][a] - std::abs(p.pos[1][a]) - std::abs(p.pos[2][a]); };
  for (std::size_t a = 0; a < p.size(); ++a)
    if (face_score(a) > face_score(corner)) corner = a;
  const double div = A[0][0] + A[1][1] + A[2][2];
  Rates raw = elastic_rates(p), fixed = elastic_rates<true>(p);
  const double rho = p.density[corner];
  EXPECT_NEAR(fixed.drho[corner], -rho * div, 1e-9 * rho);
  EXPECT_GT(std::abs(raw.drho[corner] + rho * div), 0.2 * rho * std::abs(div));
  // dS_xy/dt = 2 mu D_xy with S = 0: D_xy = (A_xy + A_yx)/2.
  EXPECT_NEAR(fixed.dS[XY][corner], 2 * 5e4 * 0.5 * (A[0][1] + A[1][0]), 1e-6);
  const std::size_t a = centre(p);
  EXPECT_NEAR(fixed.drho[a], -p.density[a] * div, 1e-9 * p.density[a]);
}

TEST(SphRates, MassContinuityAgreesWithVolumeFormOnUniformDensity) {
  // With rho_b = rho_a the two continuity forms are the same sum.
  Particles p = lattice_block(12);
  for (std::size_t a = 0; a < p.size(); ++a)
    for (int d = 0; d < 3; ++d) p.vel[d][a] = 2.0 * p.pos[d][a];
  Rates vol = elastic_rates(p), mass = elastic_rates<false, true>(p);
  for (std::size_t a = 0; a < p.size(); ++a) EXPECT_NEAR(mass.drho[a], vol.drho[a], 1e-9 * std::abs(vol.drho[a]) + 1e-9);
  // With a density jump they differ: mass weights carry the neighbour's density.
  for (std::size_t a = 0; a < p.size(); ++a)
    if (p.pos[0][a] > 0.1 * kDx) p.density[a] *= 1.3;
  vol = elastic_rates(p), mass = elastic_rates<false, true>(p);
  double diff = 0;
  for (std::size_t a = 0; a < p.size(); ++a) diff = std::max(diff, std::abs(mass.drho[a] - vol.drho[a]));
  EXPECT_GT(diff, 1.0);
}

namespace {

// Balsara's factor f = |div v| / (|div v| + |curl v| + 1e-4 c/h) of every
// particle, as the pair loop sees it.
std::vector<double> balsara_factor(const Particles& p) {
  ElasticLaw law{1e5, 5e4, kRhoS};
  SphParams sp;
  sp.h = kH, sp.dx = kDx;
  CellGrid grid;
  grid.build(p.pos, kH / 2);
  StageScratch s;
  Rates r;
  evaluate_rates<ElasticLaw, true, false, false, false, false, true>(p, grid, 2, law, sp, s, r);
  return s.av_switch;
}

}  // namespace

TEST(SphRates, BalsaraSwitchIsOneInCompressionAndZeroInRotation) {
  // Rates of some 100/s, so that the regulariser 1e-4 c/h (0.3/s here) is
  // below the tolerance.
  Particles p = lattice_block(12);
  const std::size_t a = centre(p);
  for (std::size_t b = 0; b < p.size(); ++b)
    for (int d = 0; d < 3; ++d) p.vel[d][b] = -200.0 * p.pos[d][b];  // v = -eps x: div v = -600/s, curl v = 0
  EXPECT_NEAR(balsara_factor(p)[a], 1.0, 1e-3);
  for (std::size_t b = 0; b < p.size(); ++b)  // v = w (-y, x, 0): div v = 0, |curl v| = 2 w
    p.vel[0][b] = -300.0 * p.pos[1][b], p.vel[1][b] = 300.0 * p.pos[0][b], p.vel[2][b] = 0.0;
  EXPECT_NEAR(balsara_factor(p)[a], 0.0, 1e-3);
  for (std::size_t b = 0; b < p.size(); ++b)  // shear v = (g y, 0, 0): div 0, |curl| = g
    p.vel[0][b] = 500.0 * p.pos[1][b], p.vel[1][b] = 0.0;
  EXPECT_NEAR(balsara_factor(p)[a], 0.0, 1e-3);
  for (std::size_t b = 0; b < p.size(); ++b)  // compression plus rotation, |div| = |curl|: f = 1/2
    p.vel[0][b] = -100.0 * p.pos[0][b] - 150.0 * p.pos[1][b], p.vel[1][b] = -100.0 * p.pos[1][b] + 150.0 * p.pos[0][b],
    p.vel[2][b] = -100.0 * p.pos[2][b];
  EXPECT_NEAR(balsara_factor(p)[a], 0.5, 0.01);
}

TEST(SphRates, LaggedSwitchFactorIsThePassFactorOfTheSameState) {
  // The factor the pair loop leaves for the next evaluation (the lagged
  // switch) is the one the switch's own pass computes on the same state: the
  // same sums (tr G and the antisymmetric part of the raw gradient), summed
  // in another order. A first evaluation without factors runs the pass.
  Rng rng(5);
  Particles p = lattice_block(10);
  for (std::size_t a = 0; a < p.size(); ++a)
    for (int d = 0; d < 3; ++d) {
      p.pos[d][a] += 0.2 * kDx * (rng.uniform() - 0.5);
      p.vel[d][a] = -150.0 * p.pos[d][a] + 80.0 * p.pos[(d + 1) % 3][a] + 0.5 * (rng.uniform() - 0.5);
    }
  ElasticLaw law{1e5, 5e4, kRhoS};
  SphParams sp;
  sp.h = kH, sp.dx = kDx, sp.lagged_switch = true;
  CellGrid grid;
  grid.build(p.pos, kH / 2);
  StageScratch s;
  Rates r;
  evaluate_rates<ElasticLaw, true, false, false, false, false, true>(p, grid, 2, law, sp, s, r);
  const std::vector<double> pass = s.av_switch;
  ASSERT_EQ(r.av_switch.size(), p.size());
  double diff = 0, mean = 0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    diff = std::max(diff, std::abs(r.av_switch[a] - pass[a]));
    mean += pass[a] / double(p.size());
  }
  EXPECT_LT(diff, 1e-12);
  EXPECT_GT(mean, 0.1);  // not all 0 or all 1
  EXPECT_LT(mean, 0.9);
  // The next evaluation applies these factors: with the velocities changed,
  // its rates are those of the pass's factors of the previous state, as the
  // brute-force sums of docs/model.md Sect. 4 with those factors give them
  // (reference_rates.hpp; the elastic law's p = K (rho/(phi0 rho_s) - 1),
  // c = sqrt(K/rho), c_L = sqrt((K + 4 mu/3)/rho) by hand), and not those of
  // the new state's own factors.
  Rates again = r;
  for (std::size_t a = 0; a < p.size(); ++a) p.vel[0][a] += 40.0 * p.pos[1][a];
  evaluate_rates<ElasticLaw, true, false, false, false, false, true>(p, grid, 2, law, sp, s, again);
  for (std::size_t a = 0; a < p.size(); ++a) ASSERT_EQ(s.av_switch[a], r.av_switch[a]);
  dustsph_test::ReferenceInputs in;
  for (std::size_t a = 0; a < p.size(); ++a) {
    in.pressure.push_back(1e5 * (p.density[a] / (p.phi0[a] * kRhoS) - 1));
    in.bulk_speed.push_back(std::sqrt(1e5 / p.density[a]));
    in.long_speed.push_back(std::sqrt((1e5 + 4.0 / 3.0 * 5e4) / p.density[a]));
    in.shear_modulus.push_back(5e4);
  }
  dustsph_test::ReferenceParams rp;
  rp.h = kH, rp.alpha = sp.alpha, rp.beta = sp.beta;
  in.factor = pass;
  const dustsph_test::ReferenceRates lagged_ref = dustsph_test::reference_rates(p, in, rp);
  SphParams own = sp;
  own.lagged_switch = false;
  StageScratch s_own;
  Rates r_own;
  evaluate_rates<ElasticLaw, true, false, false, false, false, true>(p, grid, 2, law, own, s_own, r_own);
  in.factor = s_own.av_switch;
  const dustsph_test::ReferenceRates own_ref = dustsph_test::reference_rates(p, in, rp);
  double scale = 0, gap = 0, gap_own = 0, gap_own_code = 0;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (int d = 0; d < 3; ++d) {
      scale = std::max(scale, std::abs(lagged_ref.dvel[d][a]));
      gap = std::max(gap, std::abs(again.dvel[d][a] - lagged_ref.dvel[d][a]));
      gap_own = std::max(gap_own, std::abs(again.dvel[d][a] - own_ref.dvel[d][a]));
      gap_own_code = std::max(gap_own_code, std::abs(r_own.dvel[d][a] - own_ref.dvel[d][a]));
    }
  EXPECT_LT(gap, 1e-12 * scale);
  EXPECT_LT(gap_own_code, 1e-12 * scale);  // the switch's own pass: the reference with its factors
  EXPECT_GT(gap_own, 1e-4 * scale);        // and the two sets of factors give other rates
}

TEST(SphRates, TimeDependentFactorSolvesItsEquationExactly) {
  // df/dt = -(f - f_min)/tau + S (1 - f) with tau = h/(l c), S = max(-div v, 0):
  // against a fine explicit integration (RK4, 1e5 steps) of the same equation.
  const double h = 0.02, c = 30.0, l = 0.2, f_min = 0.1;
  const auto rk4 = [&](double f, double div, double dt) {
    const double decay = l * c / h, S = std::max(-div, 0.0);
    const auto rhs = [&](double g) { return -decay * (g - f_min) + S * (1.0 - g); };
    const int n = 100000;
    const double k = dt / n;
    for (int i = 0; i < n; ++i) {
      const double k1 = rhs(f), k2 = rhs(f + 0.5 * k * k1), k3 = rhs(f + 0.5 * k * k2), k4 = rhs(f + k * k3);
      f += k / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return f;
  };
  for (double div : {-2000.0, -50.0, 0.0, 300.0})
    for (double f0 : {0.1, 0.55, 1.0})
      EXPECT_NEAR(time_dependent_factor(f0, div, c, h, f_min, l, 4e-3), rk4(f0, div, 4e-3), 1e-10) << div << " " << f0;
  // Converging flow raises the factor towards 1, diverging flow lets it decay
  // towards the floor with the time tau = h/(l c) (here 3.33 ms).
  EXPECT_GT(time_dependent_factor(0.1, -2000.0, c, h, f_min, l, 1e-3), 0.8);
  const double tau = h / (l * c);
  EXPECT_NEAR(time_dependent_factor(1.0, 500.0, c, h, f_min, l, tau), f_min + (1 - f_min) * std::exp(-1.0), 1e-12);
  // A stiff step (dt far beyond 1/S and tau) lands on the equilibrium, inside [f_min, 1].
  const double S = 1e6, eq = (l * c / h * f_min + S) / (l * c / h + S);
  EXPECT_NEAR(time_dependent_factor(0.1, -S, c, h, f_min, l, 1.0), eq, 1e-15);
  EXPECT_NEAR(time_dependent_factor(0.1, 0.0, c, h, f_min, l, 1e3), f_min, 1e-16);
  EXPECT_EQ(time_dependent_factor(0.7, -10.0, c, h, f_min, l, 0.0), 0.7);  // no step, no change
}

TEST(SphRates, TimeDependentFactorsStartAtTheFloorAndAdvanceOverTheStep) {
  // The first evaluation applies the floor everywhere; each evaluation leaves
  // the factor it applied, advanced over Rates::av_step with its own div v.
  Rng rng(9);
  Particles p = lattice_block(10);
  for (std::size_t a = 0; a < p.size(); ++a)
    for (int d = 0; d < 3; ++d) {
      p.pos[d][a] += 0.2 * kDx * (rng.uniform() - 0.5);
      p.vel[d][a] = -150.0 * p.pos[d][a] + 0.5 * (rng.uniform() - 0.5);  // converging: div v ~ -450/s
    }
  ElasticLaw law{1e5, 5e4, kRhoS};
  SphParams sp;
  sp.h = kH, sp.dx = kDx, sp.lagged_switch = true, sp.time_dependent_av = true;
  sp.av_factor_min = 0.1, sp.av_decay_length = 0.2;
  CellGrid grid;
  grid.build(p.pos, kH / 2);
  StageScratch s;
  Rates r;
  evaluate_rates<ElasticLaw, true, false, false, false, false, true>(p, grid, 2, law, sp, s, r);
  for (std::size_t a = 0; a < p.size(); ++a) ASSERT_EQ(s.av_switch[a], 0.1);  // applied: the floor
  for (std::size_t a = 0; a < p.size(); ++a) ASSERT_EQ(r.av_switch[a], 0.1);  // av_step 0: unchanged
  r.av_step = 2e-3;
  Rates first = r;
  evaluate_rates<ElasticLaw, true, false, false, false, false, true>(p, grid, 2, law, sp, s, r);
  const std::size_t a = centre(p);
  // The gradient's trace at a, from the unswitched rates of the same state
  // (-drho/rho = div v), and the factor that follows from it.
  const double div = -r.drho[a] / p.density[a];
  EXPECT_LT(div, -300.0);
  EXPECT_NEAR(r.av_switch[a], time_dependent_factor(0.1, div, std::sqrt(1e5 / p.density[a]), kH, 0.1, 0.2, 2e-3),
              1e-12);
  EXPECT_GT(r.av_switch[a], 0.3);  // well above the floor after S dt ~ 0.9
  // The applied factor scales the viscosity's dissipation: at the floor it is
  // a tenth of the full coefficient's.
  SphParams full = sp;
  full.lagged_switch = false, full.time_dependent_av = false;
  StageScratch s_full;
  Rates r_full;
  evaluate_rates<ElasticLaw, true, false, false, false, false, false>(p, grid, 2, law, full, s_full, r_full);
  EXPECT_NEAR(first.power_viscous[a], 0.1 * r_full.power_viscous[a], 1e-9 * std::abs(r_full.power_viscous[a]));
}

TEST(SphRates, NeighbourSelectionEqualsTheDistanceTest) {
  // The selection (with AVX-512 in single precision, the band around h^2 in
  // double) keeps exactly the candidates with r^2 < h^2 in double
  // precision, a itself among them, in candidate order, for blocks whose
  // sizes are and are not multiples of the vector width; with the arrays in
  // cell order and not.
  Rng rng(11);
  Particles p = lattice_block(9);
  for (std::size_t a = 0; a < p.size(); ++a)
    for (int d = 0; d < 3; ++d) p.pos[d][a] += 0.3 * kDx * (rng.uniform() - 0.5);
  for (int sorted = 0; sorted < 2; ++sorted) {
    CellGrid grid;
    grid.build(p.pos, kH / 2);
    if (sorted) {
      p.permute(grid.order());
      grid.build(p.pos, kH / 2);
    }
    ASSERT_EQ(grid.sorted(), bool(sorted));
    CandidateBuffer cb;
    NeighbourList<std::int64_t> nb;
    NeighbourList<std::uint32_t> nb32;  // the vector pair loop's width
    std::size_t total = 0;
    for (std::size_t c = 0; c < grid.cells(); ++c) {
      cb.load(grid, c, 2, kH * kH, p.pos[0], p.pos[1], p.pos[2]);
      nb.reserve(cb.size), nb32.reserve(cb.size);
      std::vector<std::uint32_t> cand;
      grid.for_each_neighbour_cell(c, 2, [&](std::uint32_t b0, std::uint32_t b1) {
        for (std::uint32_t t = b0; t < b1; ++t) cand.push_back(grid.order()[t]);
      });
      ASSERT_EQ(cb.size, cand.size());
      for (std::uint32_t k = grid.begin(c); k < grid.end(c); ++k) {
        const std::uint32_t a = grid.order()[k];
        std::vector<std::uint32_t> want;
        for (std::uint32_t b : cand) {
          const double dx = p.pos[0][a] - p.pos[0][b], dy = p.pos[1][a] - p.pos[1][b], dz = p.pos[2][a] - p.pos[2][b];
          if (std::fma(dz, dz, std::fma(dy, dy, dx * dx)) < kH * kH) want.push_back(b);
        }
        const std::size_t m = cb.select(p.pos[0][a], p.pos[1][a], p.pos[2][a], p.pos[0], p.pos[1],
                                        p.pos[2], nb.index.data());
        ASSERT_EQ(std::vector<std::uint32_t>(nb.index.begin(), nb.index.begin() + m), want);
        const std::size_t m32 = cb.select(p.pos[0][a], p.pos[1][a], p.pos[2][a], p.pos[0], p.pos[1],
                                          p.pos[2], nb32.index.data());
        ASSERT_EQ(std::vector<std::uint32_t>(nb32.index.begin(), nb32.index.begin() + m32), want);
        total += m;
      }
    }
    EXPECT_GT(total, 100 * p.size());  // about 230 neighbours inside
  }
}

TEST(SphRates, NeighbourSelectionDecidesTheBandInDoublePrecision) {
  // Candidates at r = h (1 + d) for d from -1e-6 to 1e-6, around a particle
  // far from the origin (so that the positions' own rounding is coarse):
  // kept exactly when r^2 < h^2 in double precision, whatever single
  // precision makes of them.
  Particles p;
  const double x0 = 1234.5678, y0 = -0.3, z0 = 17.25;
  std::vector<double> want_r2;
  p.resize(1);
  p.pos[0][0] = x0, p.pos[1][0] = y0, p.pos[2][0] = z0;
  Rng rng(5);
  for (int i = 0; i < 400; ++i) {
    const double d = 1e-6 * (2 * rng.uniform() - 1) * (i % 4 == 0 ? 1e-6 : 1.0);
    const double th = M_PI * rng.uniform(), ph = 2 * M_PI * rng.uniform(), r = kH * (1 + d);
    const std::size_t b = p.size();
    p.resize(b + 1);
    p.pos[0][b] = x0 + r * std::sin(th) * std::cos(ph);
    p.pos[1][b] = y0 + r * std::sin(th) * std::sin(ph);
    p.pos[2][b] = z0 + r * std::cos(th);
  }
  CellGrid grid;
  grid.build(p.pos, kH / 2);
  const std::int64_t c = grid.cell_of(x0, y0, z0);
  ASSERT_GE(c, 0);
  CandidateBuffer cb;
  NeighbourList<std::int64_t> nb;
  cb.load(grid, std::size_t(c), 2, kH * kH, p.pos[0], p.pos[1], p.pos[2]);
  nb.reserve(cb.size);
  std::vector<std::uint32_t> cand, want;
  grid.for_each_neighbour_cell(std::size_t(c), 2, [&](std::uint32_t b0, std::uint32_t b1) {
    for (std::uint32_t t = b0; t < b1; ++t) cand.push_back(grid.order()[t]);
  });
  for (std::uint32_t b : cand) {
    const double dx = x0 - p.pos[0][b], dy = y0 - p.pos[1][b], dz = z0 - p.pos[2][b];
    if (std::fma(dz, dz, std::fma(dy, dy, dx * dx)) < kH * kH) want.push_back(b);
  }
  const std::size_t m = cb.select(x0, y0, z0, p.pos[0], p.pos[1], p.pos[2], nb.index.data());
  EXPECT_EQ(std::vector<std::uint32_t>(nb.index.begin(), nb.index.begin() + m), want);
  EXPECT_GT(want.size(), 150u);        // about half of the 400 inside, and the particle itself
  EXPECT_LT(want.size(), 250u);
}

TEST(SphRates, SameBitsInAnyParticleOrder) {
  // The rates of a shuffled set equal those of the same set in cell order,
  // bit for bit (the sorted and the unsorted path gather the same
  // neighbours in the same order).
  Particles p = lattice_block(8);
  Rng rng(13);
  for (std::size_t a = 0; a < p.size(); ++a) {
    for (int d = 0; d < 3; ++d) p.pos[d][a] += 0.2 * kDx * (rng.uniform() - 0.5), p.vel[d][a] = rng.uniform() - 0.5;
    for (int c = 0; c < 6; ++c) p.stress[c][a] = 100 * (rng.uniform() - 0.5);
  }
  std::vector<std::uint32_t> shuffle(p.size());
  for (std::size_t i = 0; i < shuffle.size(); ++i) shuffle[i] = std::uint32_t((i * 7919) % shuffle.size());
  p.permute(shuffle);
  Rates unsorted = elastic_rates(p, 1.0);
  CellGrid grid;
  grid.build(p.pos, kH / 2);
  ASSERT_FALSE(grid.sorted());
  Particles q = p;
  q.permute(grid.order());
  Rates sorted = elastic_rates(q, 1.0);
  for (std::size_t i = 0; i < q.size(); ++i) {
    const std::uint32_t a = grid.order()[i];
    for (int d = 0; d < 3; ++d) ASSERT_EQ(sorted.dvel[d][i], unsorted.dvel[d][a]);
    ASSERT_EQ(sorted.drho[i], unsorted.drho[a]);
    for (int c = 0; c < 6; ++c) ASSERT_EQ(sorted.dS[c][i], unsorted.dS[c][a]);
  }
}

namespace {

// The rates of the production scene's terms (viscosity, with or without
// Balsara's switch) on a jittered block with random velocities, densities
// and stresses, from the vector pair loop or from the generic loop.
template <bool Switch>
Rates viscous_rates(const Particles& p, bool vector_pairs, bool single_pairs = false) {
  ElasticLaw law{1e5, 5e4, kRhoS};
  SphParams sp;
  sp.h = kH, sp.alpha = 1, sp.beta = 2, sp.dx = kDx, sp.vector_pairs = vector_pairs, sp.single_pairs = single_pairs;
  CellGrid grid;
  grid.build(p.pos, kH / 2);
  StageScratch s;
  Rates r;
  evaluate_rates<ElasticLaw, true, false, false, false, false, Switch>(p, grid, 2, law, sp, s, r);
  return r;
}

Particles jittered_block(int n_side, std::uint64_t seed) {
  Particles p = lattice_block(n_side);
  Rng rng(seed);
  for (std::size_t a = 0; a < p.size(); ++a) {
    for (int d = 0; d < 3; ++d) p.pos[d][a] += 0.2 * kDx * (rng.uniform() - 0.5), p.vel[d][a] = rng.uniform() - 0.5;
    p.density[a] *= 1 + 0.01 * (rng.uniform() - 0.5);
    for (int c = 0; c < 6; ++c) p.stress[c][a] = 100 * (rng.uniform() - 0.5);
  }
  return p;
}

// max_a |x_a - y_a| / max_a |y_a|
double relative_gap(const std::vector<double>& x, const std::vector<double>& y) {
  double gap = 0, scale = 0;
  for (std::size_t a = 0; a < y.size(); ++a) gap = std::max(gap, std::abs(x[a] - y[a])), scale = std::max(scale, std::abs(y[a]));
  return gap / scale;
}

template <bool Switch>
void expect_vector_loop_matches_generic() {
  const Particles p = jittered_block(9, 21);
  const Rates vec = viscous_rates<Switch>(p, true), gen = viscous_rates<Switch>(p, false);
  for (int d = 0; d < 3; ++d) EXPECT_LT(relative_gap(vec.dvel[d], gen.dvel[d]), 1e-13) << "dv/dt " << d;
  EXPECT_LT(relative_gap(vec.drho, gen.drho), 1e-13);
  for (int c = 0; c < 6; ++c) EXPECT_LT(relative_gap(vec.dS[c], gen.dS[c]), 1e-13) << "dS/dt " << c;
  EXPECT_LT(relative_gap(vec.signal, gen.signal), 1e-14);
  EXPECT_EQ(vec.interactions, gen.interactions);
  // Pairwise momentum conservation holds in the vector loop as well.
  double sum[3] = {0, 0, 0}, scale = 0;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (int d = 0; d < 3; ++d) sum[d] += p.mass[a] * vec.dvel[d][a], scale += std::abs(p.mass[a] * vec.dvel[d][a]);
  for (int d = 0; d < 3; ++d) EXPECT_LT(std::abs(sum[d]), 1e-13 * scale);
}

}  // namespace

TEST(SphRates, VectorPairLoopMatchesTheGenericLoop) {
  // The same rates to round-off (the order of the sums differs), with the
  // switch and without. A build without AVX-512 has no vector loop (both
  // runs would take the generic one): a skip, not a pass. .ci/run builds
  // the unit tests for the machine and for generic x86-64, so that where
  // the machine has AVX-512 both loops are compiled and tested.
  if (!vector_pairs<true, false, false, false, false>())
    GTEST_SKIP() << "built without AVX-512 (__AVX512F__): no vector pair loop to compare";
  expect_vector_loop_matches_generic<true>();
  expect_vector_loop_matches_generic<false>();
}

namespace {

// The single-precision pair loop against the double one on the jittered
// block: each rate within `tol` of the largest of its kind, and momentum
// conserved to the float rounding of the sums.
template <bool Switch>
void expect_single_loop_near_double(const Particles& p, double tol) {
  const Rates one = viscous_rates<Switch>(p, true, true), dbl = viscous_rates<Switch>(p, true, false);
  for (int d = 0; d < 3; ++d) EXPECT_LT(relative_gap(one.dvel[d], dbl.dvel[d]), tol) << "dv/dt " << d;
  EXPECT_LT(relative_gap(one.drho, dbl.drho), tol);
  for (int c = 0; c < 6; ++c) EXPECT_LT(relative_gap(one.dS[c], dbl.dS[c]), tol) << "dS/dt " << c;
  EXPECT_LT(relative_gap(one.signal, dbl.signal), tol);
  EXPECT_LT(relative_gap(one.power_viscous, dbl.power_viscous), tol);
  EXPECT_EQ(one.interactions, dbl.interactions);
  double sum[3] = {0, 0, 0}, scale = 0;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (int d = 0; d < 3; ++d) sum[d] += p.mass[a] * one.dvel[d][a], scale += std::abs(p.mass[a] * one.dvel[d][a]);
  // momentum: the float rounding of each particle's sums, 9e-10 of sum |m a| measured
  for (int d = 0; d < 3; ++d) EXPECT_LT(std::abs(sum[d]), std::min(tol, 1e-8) * scale) << "momentum " << d;
}

}  // namespace

TEST(SphRates, SinglePrecisionPairLoopNearTheDoubleOne) {
  // Float pair terms and lane sums, reduced in double (sph.pair_precision =
  // "single"): the rates within 2e-6 of the largest (2.6e-7 measured), on
  // the block as it is and moved 1 m from the origin at 12.5 m/s (the
  // records are relative to the bodies' bounding boxes, so neither moves
  // the rounding).
  if (!vector_pairs<true, false, false, false, false>())
    GTEST_SKIP() << "built without AVX-512 (__AVX512F__): no vector pair loop";
  Particles p = jittered_block(9, 21);
  expect_single_loop_near_double<true>(p, 2e-6);
  expect_single_loop_near_double<false>(p, 2e-6);
  for (std::size_t a = 0; a < p.size(); ++a) p.pos[0][a] += 1.0, p.vel[0][a] += 12.5;
  expect_single_loop_near_double<true>(p, 2e-6);
}

namespace {

// Each particle's sums depend only on its neighbours and their order, not
// on where the particles lie in the arrays (nor on the threads): the vector
// loop in double or in single precision, on a shuffled block and on the
// same block sorted by cell.
void expect_vector_loop_same_bits_in_any_order(bool single) {
  Particles p = jittered_block(8, 13);
  std::vector<std::uint32_t> shuffle(p.size());
  for (std::size_t i = 0; i < shuffle.size(); ++i) shuffle[i] = std::uint32_t((i * 7919) % shuffle.size());
  p.permute(shuffle);
  Rates unsorted = viscous_rates<true>(p, true, single);
  CellGrid grid;
  grid.build(p.pos, kH / 2);
  ASSERT_FALSE(grid.sorted());
  Particles q = p;
  q.permute(grid.order());
  Rates sorted = viscous_rates<true>(q, true, single);
  for (std::size_t i = 0; i < q.size(); ++i) {
    const std::uint32_t a = grid.order()[i];
    for (int d = 0; d < 3; ++d) ASSERT_EQ(sorted.dvel[d][i], unsorted.dvel[d][a]);
    ASSERT_EQ(sorted.drho[i], unsorted.drho[a]);
    for (int c = 0; c < 6; ++c) ASSERT_EQ(sorted.dS[c][i], unsorted.dS[c][a]);
  }
}

}  // namespace

TEST(SphRates, SinglePrecisionPairLoopSameBitsInAnyParticleOrder) {
  if (!vector_pairs<true, false, false, false, false>())
    GTEST_SKIP() << "built without AVX-512 (__AVX512F__): no vector pair loop";
  expect_vector_loop_same_bits_in_any_order(true);
}

TEST(SphRates, VectorPairLoopSameBitsInAnyParticleOrder) {
  expect_vector_loop_same_bits_in_any_order(false);
}
