// The energy ledger's material pieces (docs/collide.md, "The energy ledger")
// and miluphcuda's conventions as switches (sph_material.hpp, sph_rates.hpp):
// the elastic-line energy against its integral, the memory-gated reset, the
// stored modulus, the correction of every kernel gradient (exact for linear
// fields, momentum conserving) and the strain-rate weight m_b/rho_a.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cell_grid.hpp"
#include "lattice_block.hpp"
#include "material.hpp"
#include "rng.hpp"
#include "sph_material.hpp"
#include "sph_rates.hpp"

using namespace dustsph;

namespace {

using namespace test_block;

PorousLaw porous_law() { return PorousLaw{PorousMaterial(PorousParams{}), kRhoS, true}; }

Particles jittered_block(int n_side, double jitter) {
  Particles p = lattice_block(n_side);
  Rng rng(7);
  for (std::size_t a = 0; a < p.size(); ++a)
    for (int d = 0; d < 3; ++d) p.pos[d][a] += jitter * kDx * (rng.uniform() - 0.5);
  return p;
}

std::size_t centre(const Particles& p, double c) {
  std::size_t best = 0;
  double r_best = 1e30;
  for (std::size_t a = 0; a < p.size(); ++a) {
    double r = std::hypot(p.pos[0][a] - c, p.pos[1][a] - c, p.pos[2][a] - c);
    if (r < r_best) r_best = r, best = a;
  }
  return best;
}

template <bool Correct>
Rates elastic_rates(const Particles& p, const SphParams& sp) {
  ElasticLaw law{1e5, 5e4, kRhoS};
  CellGrid grid;
  grid.build(p.pos, kH / 2);
  StageScratch s;
  Rates r;
  evaluate_rates<ElasticLaw, true, false, false, Correct, false>(p, grid, 2, law, sp, s, r);
  return r;
}

SphParams params() {
  SphParams sp;
  sp.h = kH, sp.alpha = 1, sp.beta = 2, sp.dx = kDx;
  return sp;
}

}  // namespace

// E_b = -int p dV along the elastic line p = K (rho/rho0 - 1), V = m/rho:
// the closed form against Simpson's rule, in compression and in tension.
TEST(Ledger, ElasticLineEnergyIsTheIntegralOfPdV) {
  const double m = 1e-5, K = 1.3e5, rho0 = 700;
  for (double rho : {650.0, 699.0, 701.0, 800.0, 1100.0}) {
    const int n = 2000;
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
      const double r = rho0 + (rho - rho0) * i / n;
      const double f = K * (r / rho0 - 1.0) * m / (r * r);  // p dV/drho with dV = -m/rho^2 drho, sign below
      sum += f * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
    }
    const double integral = sum * (rho - rho0) / n / 3;
    EXPECT_NEAR(elastic_line_energy(m, K, rho, rho0), integral, 1e-9 * std::abs(integral)) << rho;
    EXPECT_GT(elastic_line_energy(m, K, rho, rho0), 0.0) << rho;
  }
}

// The memory gate (miluphcuda's Sirono pressure): a particle recompressed
// below its last compaction density is only capped at Sigma, not reset; beyond
// it, it is reset and rho_c+ follows; tension moves rho_c- alone.
TEST(Conventions, MemoryGatedResetOnlyBeyondTheLastYield) {
  PorousLaw law = porous_law();
  law.memory_gate = true;
  const double phi0 = 0.35;
  const double rho_c_plus = law.material.phi_c_plus(phi0) * kRhoS;
  EXPECT_NEAR(rho_c_plus / kRhoS, 0.350688, 1e-6);  // docs/model.md Sect. 2
  double S[6] = {0, 0, 0, 0, 0, 0};
  // Beyond rho_c+: reset, and rho_c+ moves to the current density.
  double ref = phi0, cp = rho_c_plus, cm = 689.0;
  CommitOutcome o;
  EXPECT_TRUE(law.commit(0.36 * kRhoS, ref, S, &o, &cp, &cm));
  EXPECT_EQ(o.regime, Regime::Compaction);
  EXPECT_GT(ref, phi0);
  EXPECT_EQ(cp, 0.36 * kRhoS);
  EXPECT_EQ(cm, 689.0);
  // The default law resets at the same trial.
  double ref_default = phi0;
  porous_law().commit(0.36 * kRhoS, ref_default, S);
  EXPECT_EQ(ref, ref_default);
  // Back below the new rho_c+ with a trial still above Sigma (an old phi0):
  // the pressure is capped, phi0 and rho_c+ stay.
  double ref_old = phi0, cp_high = 0.37 * kRhoS;
  EXPECT_TRUE(law.commit(0.36 * kRhoS, ref_old, S, &o, &cp_high, &cm));
  EXPECT_EQ(o.regime, Regime::Compaction);
  EXPECT_EQ(ref_old, phi0);
  EXPECT_EQ(cp_high, 0.37 * kRhoS);
  // Tension above rho_c-: capped at T, no reset.
  double ref_t = 0.45, cm_t = 689.0, cp_t = 900.0;
  const double rho_t = 0.43 * kRhoS;  // far below the line of 0.45: trial < T
  EXPECT_TRUE(law.commit(rho_t, ref_t, S, &o, &cp_t, &cm_t));
  EXPECT_EQ(o.regime, Regime::Tension);
  EXPECT_EQ(ref_t, 0.45);
  EXPECT_EQ(cm_t, 689.0);
  // Below rho_c-: reset, rho_c- follows, rho_c+ stays.
  double cm_low = 0.44 * kRhoS;
  EXPECT_TRUE(law.commit(rho_t, ref_t, S, &o, &cp_t, &cm_low));
  EXPECT_LT(ref_t, 0.45);
  EXPECT_EQ(cm_low, rho_t);
  EXPECT_EQ(cp_t, 900.0);
}

// The stored modulus: mu and the sound speed from K at the last yield; the
// reset stores K(phi) of that moment.
TEST(Conventions, StoredModulusSetsShearModulusAndSoundSpeed) {
  PorousLaw law = porous_law();
  law.stored_modulus = true;
  const double rho = 0.40 * kRhoS, k_stored = 1.0e5;
  const ConstitutiveState st = law.evaluate(rho, 0.40, k_stored);
  EXPECT_DOUBLE_EQ(st.shear_modulus, 0.5 * k_stored);
  EXPECT_DOUBLE_EQ(st.bulk_speed, std::sqrt(k_stored / rho));
  const ConstitutiveState now = law.evaluate(rho, 0.40);
  EXPECT_NEAR(now.shear_modulus, 0.5 * 2.2756e5, 1e-4 * 0.5 * 2.2756e5);  // K(0.4), docs/model.md Sect. 1
  double S[6] = {0, 0, 0, 0, 0, 0}, ref = 0.35, k = k_stored;
  law.commit(0.36 * kRhoS, ref, S, nullptr, nullptr, nullptr, &k);
  EXPECT_DOUBLE_EQ(k, law.material.bulk_modulus(0.36));
}

// The correction matrix: C M = I for a face particle's M (the kernel
// truncated on one side), the identity outside miluphcuda's bounds; with
// every gradient corrected the pair forces stay antisymmetric (each
// particle's stress goes with its own C, the viscosity with the mean), so
// momentum is conserved to round-off on a jittered block with density jumps.
TEST(Conventions, CorrectionOfEveryGradientInvertsMAndConservesMomentum) {
  Particles p = jittered_block(9, 0.3);
  // The particle on the -x face nearest the face's centre.
  std::size_t corner = 0;
  double x_min = 1e30;
  for (std::size_t a = 0; a < p.size(); ++a) x_min = std::min(x_min, p.pos[0][a]);
  double best = 1e30;
  for (std::size_t a = 0; a < p.size(); ++a) {
    const double d = std::hypot(p.pos[0][a] - x_min, p.pos[1][a], p.pos[2][a]);
    if (p.pos[0][a] < x_min + 0.5 * kDx && d < best) best = d, corner = a;
  }
  const CubicSpline kernel(kH);
  double M[6] = {0, 0, 0, 0, 0, 0};
  for (std::size_t b = 0; b < p.size(); ++b) {
    const double d[3] = {p.pos[0][corner] - p.pos[0][b], p.pos[1][corner] - p.pos[1][b],
                         p.pos[2][corner] - p.pos[2][b]};
    const double r = std::hypot(d[0], d[1], d[2]);
    if (b == corner || r >= kH) continue;
    const double VF = -p.mass[b] / p.density[b] * kernel.gradient_factor_nonzero(r);
    M[0] += VF * d[0] * d[0], M[1] += VF * d[0] * d[1], M[2] += VF * d[0] * d[2];
    M[3] += VF * d[1] * d[1], M[4] += VF * d[1] * d[2], M[5] += VF * d[2] * d[2];
  }
  double C[6];
  ASSERT_TRUE(correction_inverse(M[0], M[1], M[2], M[3], M[4], M[5], C));
  const double Mf[9] = {M[0], M[1], M[2], M[1], M[3], M[4], M[2], M[4], M[5]};
  const double Cf[9] = {C[0], C[1], C[2], C[1], C[3], C[4], C[2], C[4], C[5]};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double e = 0;
      for (int k = 0; k < 3; ++k) e += Mf[3 * i + k] * Cf[3 * k + j];
      EXPECT_NEAR(e, i == j ? 1.0 : 0.0, 1e-12) << i << j;
    }
  EXPECT_GT(std::abs(C[0] - 1.0), 0.1);  // the face's M is far from I
  double unused[6];
  EXPECT_FALSE(correction_inverse(0.1, 0, 0, 1, 0, 1, unused));  // det M = 0.1 < 0.2
  EXPECT_FALSE(correction_inverse(10, 0, 0, 0.1, 0, 1, unused));  // an entry of M^-1 = 10 > 5

  Rng rng(3);
  for (std::size_t a = 0; a < p.size(); ++a) {
    for (int d = 0; d < 3; ++d) p.vel[d][a] = 0.5 * (rng.uniform() - 0.5);
    p.density[a] *= 1.0 + 0.2 * (rng.uniform() - 0.5);
    for (int c = 0; c < 6; ++c) p.stress[c][a] = 50.0 * (rng.uniform() - 0.5);
  }
  SphParams sp = params();
  sp.correct_all = true;
  const Rates r = elastic_rates<true>(p, sp);
  double P[3] = {0, 0, 0}, scale = 0;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (int d = 0; d < 3; ++d) P[d] += p.mass[a] * r.dvel[d][a], scale += std::abs(p.mass[a] * r.dvel[d][a]);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(P[d], 0.0, 1e-13 * scale) << d;
  // and the forces differ from the uncorrected ones (the correction acts)
  sp.correct_all = false;
  const Rates raw = elastic_rates<false>(p, sp);
  EXPECT_GT(std::abs(r.dvel[0][corner] - raw.dvel[0][corner]), 1e-3 * std::abs(raw.dvel[0][corner]));
}

// The strain-rate weight m_b/rho_a: (grad v)_a = -(1/rho_a) sum_b m_b v_ab (x)
// grad W_ab. On a block of uniform density it equals the default's; where
// every neighbour is 1.25 times denser the default's V_b = m_b/rho_b makes
// the strain rate 1.25 times smaller; the continuity keeps its own form.
TEST(Conventions, OwnStrainWeightMatchesTheNeighbourWeightAtUniformDensity) {
  Particles p = jittered_block(8, 0.0);
  for (std::size_t a = 0; a < p.size(); ++a) p.vel[0][a] = 0.2 * p.pos[1][a];  // shear
  SphParams sp = params();
  sp.alpha = 0, sp.beta = 0;
  Rates neighbour = elastic_rates<false>(p, sp);
  sp.own_strain_weight = true;
  Rates own = elastic_rates<false>(p, sp);
  const std::size_t c = centre(p, 0.0);
  EXPECT_NEAR(own.dS[XY][c], neighbour.dS[XY][c], 1e-9 * std::abs(neighbour.dS[XY][c]));
  EXPECT_GT(std::abs(neighbour.dS[XY][c]), 0.0);
  // A denser neighbourhood: the own weight scales the strain rate by rho_b/rho_a.
  for (std::size_t a = 0; a < p.size(); ++a)
    if (a != c) p.density[a] *= 1.25;
  sp.own_strain_weight = false;
  neighbour = elastic_rates<false>(p, sp);
  sp.own_strain_weight = true;
  own = elastic_rates<false>(p, sp);
  EXPECT_NEAR(own.dS[XY][c] / neighbour.dS[XY][c], 1.25, 1e-9);
  EXPECT_NEAR(own.drho[c], neighbour.drho[c], 1e-12 * p.density[c] * 0.2);  // rho |grad v| scale
}

// The semi-discrete energy balance of one evaluation (docs/collide.md, "The
// discretisation's share"): the kinetic energy's rate sum_a m_a v_a . dv_a/dt
// plus the powers the ledger books (pressure, deviatoric stress, viscosity)
// is 0 to rounding with the momentum equation's weights m_b/rho_a in the
// continuity and the strain rate, and not 0 with the default's m_b/rho_b
// where the density is not uniform.
// Switch: Balsara's switch (its own pass) on the viscosity, or the viscosity
// everywhere; symmetric: sph.momentum = symmetric. momentum: |sum_a m_a dv_a/dt|
// (each component's largest), against the same scale.
namespace {
template <bool MassContinuity, bool Switch = false>
double semi_discrete_imbalance(const Particles& p, bool own_weight, double& scale, bool symmetric = false,
                               double* momentum = nullptr) {
  ElasticLaw law{1e5, 5e4, kRhoS};
  CellGrid grid;
  grid.build(p.pos, kH / 2);
  StageScratch s;
  Rates r;
  SphParams sp = params();
  sp.own_strain_weight = own_weight;
  sp.symmetric_momentum = symmetric;
  evaluate_rates<ElasticLaw, true, false, false, false, MassContinuity, Switch>(p, grid, 2, law, sp, s, r);
  double sum = 0, P[3] = {0, 0, 0};
  scale = 0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    double kin = 0;
    for (int d = 0; d < 3; ++d) kin += p.mass[a] * p.vel[d][a] * r.dvel[d][a], P[d] += p.mass[a] * r.dvel[d][a];
    sum += kin + r.power_pressure[a] + r.power_shear[a] + r.power_viscous[a];
    scale += std::abs(kin);
  }
  if (momentum) *momentum = std::max({std::abs(P[0]), std::abs(P[1]), std::abs(P[2])});
  return sum;
}

// The jittered block of the balance tests: random velocities, densities
// within +-10 % and traceless random stresses.
Particles disordered_block() {
  Particles p = jittered_block(9, 0.3);
  Rng rng(5);
  for (std::size_t a = 0; a < p.size(); ++a) {
    for (int d = 0; d < 3; ++d) p.vel[d][a] = 0.5 * (rng.uniform() - 0.5);
    p.density[a] *= 1.0 + 0.2 * (rng.uniform() - 0.5);
    for (int c = 0; c < 6; ++c) p.stress[c][a] = 50.0 * (rng.uniform() - 0.5);
    p.stress[ZZ][a] = -p.stress[XX][a] - p.stress[YY][a];  // S is traceless
  }
  return p;
}
}  // namespace

TEST(Ledger, SemiDiscreteBalanceClosesWithTheMomentumWeights) {
  const Particles p = disordered_block();
  double scale = 0;
  const double consistent = semi_discrete_imbalance<true>(p, true, scale);
  EXPECT_LT(std::abs(consistent), 1e-12 * scale) << consistent << " of " << scale;
  const double own_default = semi_discrete_imbalance<false>(p, false, scale);
  EXPECT_GT(std::abs(own_default), 1e-3 * scale) << own_default << " of " << scale;
}

// The two controls of the clump effect (docs/outcome/dissipation.md): the
// energy-consistent weights close the balance with the viscosity everywhere
// (above) and with Balsara's switch alike, since the switch scales Pi_ab by
// the symmetric (f_a + f_b)/2; and the default's weights m_b/rho_b close it
// with the momentum equation m_b (sigma_a + sigma_b)/(rho_a rho_b)
// (sph.momentum = symmetric), with and without the switch, conserving
// momentum as well.
TEST(Ledger, SemiDiscreteBalanceClosesWithTheConsistentWeightsUnderTheSwitch) {
  const Particles p = disordered_block();
  double scale = 0;
  const double consistent = semi_discrete_imbalance<true, true>(p, true, scale);
  EXPECT_LT(std::abs(consistent), 1e-12 * scale) << consistent << " of " << scale;
  const double standard = semi_discrete_imbalance<false, true>(p, false, scale);
  EXPECT_GT(std::abs(standard), 1e-3 * scale) << standard << " of " << scale;
}

TEST(Ledger, SemiDiscreteBalanceClosesWithTheSymmetricMomentum) {
  const Particles p = disordered_block();
  double scale = 0, momentum = 0;
  const double noswitch = semi_discrete_imbalance<false, false>(p, false, scale, true, &momentum);
  EXPECT_LT(std::abs(noswitch), 1e-12 * scale) << noswitch << " of " << scale;
  EXPECT_LT(momentum, 1e-12 * scale);
  const double with_switch = semi_discrete_imbalance<false, true>(p, false, scale, true, &momentum);
  EXPECT_LT(std::abs(with_switch), 1e-12 * scale) << with_switch << " of " << scale;
  EXPECT_LT(momentum, 1e-12 * scale);
  // With the symmetric momentum the energy-consistent weights no longer match:
  const double mixed = semi_discrete_imbalance<true, false>(p, true, scale, true);
  EXPECT_GT(std::abs(mixed), 1e-3 * scale) << mixed << " of " << scale;
}

// The symmetric momentum differs from the standard one where the density is
// not uniform, by the factor (rho_a^2 + rho_b^2)/(2 rho_a rho_b) of a pair's
// stress term: on a uniform block the two give the same rates.
TEST(Conventions, SymmetricMomentumEqualsTheStandardOneAtUniformDensity) {
  Particles p = jittered_block(8, 0.0);
  Rng rng(7);
  for (std::size_t a = 0; a < p.size(); ++a)
    for (int c = 0; c < 6; ++c) p.stress[c][a] = 50.0 * (rng.uniform() - 0.5);
  SphParams sp = params();
  const Rates standard = elastic_rates<false>(p, sp);
  sp.symmetric_momentum = true;
  const Rates symmetric = elastic_rates<false>(p, sp);
  const std::size_t c = centre(p, 0.0);
  for (int d = 0; d < 3; ++d)
    EXPECT_NEAR(symmetric.dvel[d][c], standard.dvel[d][c], 1e-9 * std::abs(standard.dvel[0][c]) + 1e-12) << d;
  EXPECT_GT(std::abs(standard.dvel[0][c]), 0.0);
  EXPECT_EQ(symmetric.drho[c], standard.drho[c]);  // the continuity is untouched
}
