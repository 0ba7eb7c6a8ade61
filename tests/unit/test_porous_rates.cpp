// The pair loop with the porous material (PorousLaw, docs/model.md Sects. 1-4)
// against a hand computation for five particles: the pressure of each from
// paper Eqs. 5-7 and 9 written out here (one particle on each branch of
// Eq. 9), the rates from the SPH sums of docs/model.md Sect. 4 by brute force
// (reference_rates.hpp). The artificial viscosity alone (the production
// scene's terms: the vector pair loop where the build has AVX-512), then
// with the artificial stress and XSPH (the generic loop); and the solver
// that a scene builds (lib/sph/solver.cpp): its physics, its rates and its
// end-of-step commit of Eq. 9.
#include <gtest/gtest.h>

#include <cmath>

#include "cell_grid.hpp"
#include "material.hpp"
#include "reference_rates.hpp"
#include "scene.hpp"
#include "solver.hpp"
#include "sph_material.hpp"
#include "sph_rates.hpp"

using namespace dustsph;
using namespace dustsph_test;

namespace {

constexpr double kH = 3.75e-3, kDx = 1e-3, kRhoS = 2000;

// docs/model.md Sect. 1, the paper's constants.
double K(double phi) { return 4.5e3 * std::pow(phi / 0.15, 4); }  // Eq. 5
double Sigma(double phi) {                                          // Eq. 6
  const double f = std::max(phi, 0.12 + 0.005);
  return 260 * std::pow((0.58 - 0.12) / (0.58 - f) - 1, 0.58 * std::log(10.0));
}
double T(double phi) { return -std::pow(10.0, 2.8 + 1.48 * phi); }  // Eq. 7

enum Branch { kElastic, kCompaction, kTension };

// Eq. 9 with the committed phi0 (docs/model.md Sect. 2): the elastic trial
// K(phi0) (phi/phi0 - 1), limited to [T(phi), Sigma(phi)].
double pressure(double phi, double phi0, Branch* branch) {
  const double p = K(phi0) * (phi / phi0 - 1);
  *branch = p > Sigma(phi) ? kCompaction : p < T(phi) ? kTension : kElastic;
  return *branch == kCompaction ? Sigma(phi) : *branch == kTension ? T(phi) : p;
}

// Five particles, a to e: e lies beyond h of a and c but within h of b and d.
Particles five(bool diagonal_stress) {
  const double x[5][3] = {{0, 0, 0}, {1.0e-3, 0.2e-3, -0.1e-3}, {-0.3e-3, 1.4e-3, 0.5e-3},
                          {2.4e-3, 1.9e-3, 0.3e-3}, {4.5e-3, 0, 0}};
  const double v[5][3] = {{0.8, -0.3, 0.1}, {-0.6, 0.4, 0.2}, {0.3, -0.9, -0.4}, {-0.2, 0.1, 0.7}, {-1.1, 0.5, -0.3}};
  // (phi, phi0): a compacts (p = Sigma), b elastic in tension, c breaks
  // (p = T), d elastic in compression, e at rest (p = 0)
  const double phi[5][2] = {{0.351, 0.35}, {0.347, 0.35}, {0.34, 0.35}, {0.3605, 0.36}, {0.35, 0.35}};
  Particles p;
  p.resize(5);
  for (std::size_t a = 0; a < 5; ++a) {
    p.id[a] = a, p.body[a] = 0, p.clump[a] = -1;
    for (int d = 0; d < 3; ++d) p.pos[d][a] = x[a][d], p.vel[d][a] = v[a][d];
    p.mass[a] = 0.35 * kRhoS * kDx * kDx * kDx * (1 + 0.1 * double(a));
    p.density[a] = phi[a][0] * kRhoS, p.phi0[a] = phi[a][1];
    // S traceless, within the yield surface (Y(0.35) = 735 Pa)
    const double s = 20.0 * double(a + 1);
    p.stress[XX][a] = s, p.stress[YY][a] = -0.4 * s, p.stress[ZZ][a] = -0.6 * s;
    p.stress[XY][a] = diagonal_stress ? 0 : 0.3 * s, p.stress[XZ][a] = diagonal_stress ? 0 : -0.2 * s;
    p.stress[YZ][a] = diagonal_stress ? 0 : 0.5 * s;
  }
  return p;
}

// The hand values of each particle (docs/model.md Sects. 1-2): p from Eq. 9,
// mu = K(phi)/2, c = sqrt(K(phi)/rho), c_L = sqrt((K + 4 mu/3)/rho).
ReferenceInputs hand_inputs(const Particles& p, std::vector<Branch>& branch) {
  ReferenceInputs in;
  branch.resize(p.size());
  for (std::size_t a = 0; a < p.size(); ++a) {
    const double rho = p.density[a], phi = rho / kRhoS, k = K(phi);
    in.pressure.push_back(pressure(phi, p.phi0[a], &branch[a]));
    in.shear_modulus.push_back(k / 2);
    in.bulk_speed.push_back(std::sqrt(k / rho));
    in.long_speed.push_back(std::sqrt((k + 4.0 / 3.0 * k / 2) / rho));
  }
  return in;
}

template <bool ArtificialStress, bool Xsph>
Rates porous_rates(const Particles& p, const SphParams& sp) {
  PorousLaw law{PorousMaterial(PorousParams{}), kRhoS, true};
  CellGrid grid;
  grid.build(p.pos, kH / 2);
  StageScratch s;
  Rates r;
  evaluate_rates<PorousLaw, true, ArtificialStress, Xsph, false, false>(p, grid, 2, law, sp, s, r);
  return r;
}

// |x - y| <= tol max(|y|) over the particles, for each array.
void expect_close(const std::vector<double>& x, const std::vector<double>& y, double tol, const char* what) {
  double scale = 0;
  for (double v : y) scale = std::max(scale, std::abs(v));
  ASSERT_GT(scale, 0) << what;
  for (std::size_t a = 0; a < y.size(); ++a) EXPECT_NEAR(x[a], y[a], tol * scale) << what << " of particle " << a;
}

void expect_rates(const Rates& r, const ReferenceRates& ref, bool xsph) {
  const char* dv[3] = {"dv_x/dt", "dv_y/dt", "dv_z/dt"};
  const char* dx[3] = {"XSPH dx/dt", "XSPH dy/dt", "XSPH dz/dt"};
  const char* ds[6] = {"dS_xx/dt", "dS_xy/dt", "dS_xz/dt", "dS_yy/dt", "dS_yz/dt", "dS_zz/dt"};
  for (int d = 0; d < 3; ++d) expect_close(r.dvel[d], ref.dvel[d], 1e-12, dv[d]);
  if (xsph)
    for (int d = 0; d < 3; ++d) expect_close(r.dpos[d], ref.dpos[d], 1e-12, dx[d]);
  expect_close(r.drho, ref.drho, 1e-12, "drho/dt");
  for (int c = 0; c < 6; ++c) expect_close(r.dS[c], ref.dS[c], 1e-12, ds[c]);
  expect_close(r.signal, ref.signal, 1e-12, "signal speed");
}

}  // namespace

TEST(PorousRates, TheHandPressuresCoverEveryBranchOfEq9) {
  // The five particles' pressures sit on the three branches of Eq. 9, and
  // the material's pressure is the hand one (paper Eqs. 5-7, 9).
  Particles p = five(false);
  std::vector<Branch> branch;
  ReferenceInputs in = hand_inputs(p, branch);
  EXPECT_EQ(branch[0], kCompaction);
  EXPECT_EQ(branch[1], kElastic);
  EXPECT_EQ(branch[2], kTension);
  EXPECT_EQ(branch[3], kElastic);
  EXPECT_GT(in.pressure[3], 0);
  EXPECT_LT(in.pressure[1], 0);
  EXPECT_EQ(in.pressure[4], 0);
  PorousMaterial m{PorousParams{}};
  for (std::size_t a = 0; a < p.size(); ++a)
    EXPECT_NEAR(m.pressure(p.density[a] / kRhoS, p.phi0[a], true), in.pressure[a], 1e-9 * std::abs(in.pressure[a]))
        << a;
  // Sigma(0.351) = 263 Pa (the compaction branch), T(0.34) = -2010 Pa (tension)
  EXPECT_NEAR(in.pressure[0], 263.0, 1.0);
  EXPECT_NEAR(in.pressure[2], -2010.0, 2.0);
}

TEST(PorousRates, ViscousRatesMatchAHandComputation) {
  // The production scene's terms: Eq. 9's pressure, S, the artificial
  // viscosity (alpha = 1, beta = 2); the vector pair loop runs where the
  // build has AVX-512, the generic loop otherwise (and always as well here).
  Particles p = five(false);
  std::vector<Branch> branch;
  ReferenceInputs in = hand_inputs(p, branch);
  ReferenceParams rp;
  rp.h = kH, rp.alpha = 1, rp.beta = 2;
  const ReferenceRates ref = reference_rates(p, in, rp);
  for (bool vector : {true, false}) {
    SCOPED_TRACE(vector ? "vector pair loop (where built)" : "generic pair loop");
    SphParams sp;
    sp.h = kH, sp.alpha = 1, sp.beta = 2, sp.dx = kDx, sp.vector_pairs = vector;
    const Rates r = porous_rates<false, false>(p, sp);
    expect_rates(r, ref, false);
    // a sees b, c and d (e lies beyond h), b and d all four others, c sees
    // a, b and d, e sees b and d: 16 pairs (a, b), b != a
    EXPECT_EQ(r.interactions, 16u);
  }
  // The viscosity acts: without it a's acceleration differs.
  ReferenceParams none = rp;
  none.alpha = none.beta = 0;
  const ReferenceRates ref0 = reference_rates(p, in, none);
  EXPECT_GT(std::abs(ref0.dvel[0][0] - ref.dvel[0][0]), 1e-3 * std::abs(ref.dvel[0][0]));
}

TEST(PorousRates, ArtificialStressAndXsphMatchAHandComputation) {
  // With the artificial stress (Gray, Monaghan & Swift 2001: R = -eps sigma/rho^2
  // on the tensile principal axes, f_ab = (W(r)/W(dx))^n) and XSPH
  // (dx/dt = v_a + eps sum_b m_b/rho_ab W_ab (v_b - v_a)). S is diagonal, so
  // the principal axes are x, y, z and R_ii = -eps max(sigma_ii, 0)/rho^2.
  Particles p = five(true);
  std::vector<Branch> branch;
  ReferenceInputs in = hand_inputs(p, branch);
  const double eps = 0.3;
  for (int c = 0; c < 6; ++c) in.R[c].assign(p.size(), 0.0);
  int tensile = 0;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (int c : {XX, YY, ZZ}) {
      const double sigma = p.stress[c][a] - in.pressure[a];
      in.R[c][a] = -eps * std::max(sigma, 0.0) / (p.density[a] * p.density[a]);
      tensile += sigma > 0;
    }
  EXPECT_GT(tensile, 3);  // the stress acts on several particles
  ReferenceParams rp;
  rp.h = kH, rp.alpha = 1, rp.beta = 2, rp.art_n = 4, rp.dx = kDx, rp.xsph = 0.5;
  const ReferenceRates ref = reference_rates(p, in, rp);
  SphParams sp;
  sp.h = kH, sp.alpha = 1, sp.beta = 2, sp.dx = kDx, sp.art_eps = eps, sp.art_n = 4, sp.xsph = 0.5;
  const Rates r = porous_rates<true, true>(p, sp);
  expect_rates(r, ref, true);
  // Both terms act: without them the rates differ.
  ReferenceInputs plain = in;
  for (auto& c : plain.R) c.clear();
  ReferenceParams rp0 = rp;
  rp0.xsph = 0;
  const ReferenceRates ref0 = reference_rates(p, plain, rp0);
  double gap_acc = 0, gap_pos = 0, scale_acc = 0;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (int d = 0; d < 3; ++d) {
      gap_acc = std::max(gap_acc, std::abs(ref.dvel[d][a] - ref0.dvel[d][a]));
      scale_acc = std::max(scale_acc, std::abs(ref.dvel[d][a]));
      gap_pos = std::max(gap_pos, std::abs(ref.dpos[d][a] - p.vel[d][a]));
    }
  EXPECT_GT(gap_acc, 1e-3 * scale_acc);
  EXPECT_GT(gap_pos, 1e-3);
}

TEST(PorousRates, TheSceneBuildsThePorousSolverAndItsCommit) {
  // The defaults (pipelines/scenes/paper.toml's physics) at this test's h:
  // the porous law with plasticity, the viscosity and the lagged switch.
  Scene scene;
  scene.set("sph.smoothing_length=3.75e-3");
  scene.set("lattice.spacing=1e-3");
  EXPECT_EQ(make_solver(scene, kDx)->describe(),
            "porous dust (plastic), artificial viscosity, Balsara switch (lagged by one step)");
  scene.set("sph.av_switch=none");
  const std::unique_ptr<Solver> solver = make_solver(scene, kDx);
  EXPECT_EQ(solver->describe(), "porous dust (plastic), artificial viscosity");
  EXPECT_EQ(solver->smoothing_length(), kH);
  EXPECT_FALSE(solver->xsph());
  // Its rates are the hand computation's with the scene's alpha and beta.
  Particles p = five(false);
  std::vector<Branch> branch;
  const ReferenceInputs in = hand_inputs(p, branch);
  ReferenceParams rp;
  rp.h = kH, rp.alpha = scene.real("sph.alpha"), rp.beta = scene.real("sph.beta");
  ASSERT_GT(rp.alpha, 0);
  CellGrid grid;
  grid.build(p.pos, solver->cell_size());
  Rates r;
  solver->rates(p, grid, r);
  expect_rates(r, reference_rates(p, in, rp), false);
  // The commit (docs/model.md Sect. 2): a particle past Sigma gets the phi0 of
  // the elastic line through (phi, Sigma(phi)), phi0 = phi / (1 + Sigma/K(phi0));
  // one past T the phi0 of the line through (phi, T(phi)), above phi
  // (permanent rarefaction); the elastic ones keep theirs, and S (inside the
  // yield surface) is untouched.
  Particles q = p;
  EXPECT_EQ(solver->commit(q), 2u);
  const double phi_a = p.density[0] / kRhoS, phi_c = p.density[2] / kRhoS;
  EXPECT_NEAR(q.phi0[0], phi_a / (1 + Sigma(phi_a) / K(q.phi0[0])), 1e-10);
  EXPECT_GT(q.phi0[0], p.phi0[0]);
  EXPECT_LT(q.phi0[0], phi_a);
  EXPECT_NEAR(q.phi0[2], phi_c / (1 + T(phi_c) / K(q.phi0[2])), 1e-10);
  EXPECT_GT(q.phi0[2], phi_c);
  EXPECT_LT(q.phi0[2], p.phi0[2]);
  for (std::size_t a : {1, 3, 4}) EXPECT_EQ(q.phi0[a], p.phi0[a]) << a;
  for (std::size_t a = 0; a < 5; ++a)
    for (int c = 0; c < 6; ++c) EXPECT_EQ(q.stress[c][a], p.stress[c][a]);
  // and the pressure on the new elastic line is the strength: Sigma(phi_a), T(phi_c)
  EXPECT_NEAR(K(q.phi0[0]) * (phi_a / q.phi0[0] - 1), Sigma(phi_a), 1e-6 * Sigma(phi_a));
  EXPECT_NEAR(K(q.phi0[2]) * (phi_c / q.phi0[2] - 1), T(phi_c), 1e-6 * -T(phi_c));
}
