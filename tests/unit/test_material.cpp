// The material model against the reference table of docs/model.md Sect. 1 and the
// critical filling factors of Sect. 2 (relative 1e-4).
#include <gtest/gtest.h>

#include "material.hpp"
#include "sph_material.hpp"

using namespace dustsph;

namespace {
struct Row { double phi, sigma, t, y, k; };
const Row kTable[] = {
    {0.100, 0.62904, -887.16, 23.623, 888.89},   {0.125, 0.62904, -966.05, 24.651, 2170.1},
    {0.150, 7.4246, -1052.0, 88.376, 4500},      {0.200, 32.453, -1247.4, 201.20, 14222},
    {0.300, 144.12, -1753.9, 502.75, 72000},     {0.350, 260.00, -2079.7, 735.34, 1.3339e5},
    {0.400, 469.07, -2466.0, 1075.5, 2.2756e5},  {0.500, 2083.0, -3467.4, 2687.5, 5.5556e5},
    {0.570, 41960, -4401.5, 13590, 9.3831e5},
};
void expect_rel(double got, double want, double tol = 1e-4) { EXPECT_NEAR(got, want, tol * std::abs(want)); }
}  // namespace

TEST(Material, ReferenceTable) {
  PorousMaterial m{PorousParams{}};
  for (const Row& r : kTable) {
    SCOPED_TRACE(r.phi);
    expect_rel(m.compressive_strength(r.phi), r.sigma);
    expect_rel(m.tensile_strength(r.phi), r.t);
    expect_rel(m.shear_strength(r.phi), r.y);
    expect_rel(m.bulk_modulus(r.phi), r.k);
    expect_rel(m.shear_modulus(r.phi), 0.5 * r.k);
  }
}

TEST(Material, SigmaInfiniteAtPhiMax) {
  PorousMaterial m{PorousParams{}};
  EXPECT_TRUE(std::isinf(m.compressive_strength(0.58)));
  EXPECT_TRUE(std::isinf(m.compressive_strength(0.7)));
}

TEST(Material, SoundSpeeds) {
  // docs/model.md Sect. 1: 13.8 and 17.8 m/s at 0.35; 28.7 and 37.0 m/s at 0.57.
  PorousMaterial m{PorousParams{}};
  auto bulk = [&](double phi) { return std::sqrt(m.bulk_modulus(phi) / (phi * 2000)); };
  auto lon = [&](double phi) {
    return std::sqrt((m.bulk_modulus(phi) + 4.0 / 3.0 * m.shear_modulus(phi)) / (phi * 2000));
  };
  EXPECT_NEAR(bulk(0.35), 13.8, 0.05);
  EXPECT_NEAR(lon(0.35), 17.8, 0.05);
  EXPECT_NEAR(bulk(0.57), 28.7, 0.05);
  EXPECT_NEAR(lon(0.57), 37.0, 0.05);
}

TEST(Material, CriticalFillingFactors) {
  PorousMaterial m{PorousParams{}};
  EXPECT_NEAR(m.phi_c_minus(0.35), 0.344642, 1e-6);
  EXPECT_NEAR(m.phi_c_plus(0.35), 0.350688, 1e-6);
}

TEST(Material, ElasticInsideWindowKeepsPhi0) {
  PorousMaterial m{PorousParams{}};
  double phi0 = 0.35;
  Regime r;
  double p = m.commit(0.3502, phi0, r);
  EXPECT_EQ(r, Regime::Elastic);
  EXPECT_DOUBLE_EQ(phi0, 0.35);
  EXPECT_NEAR(p, m.bulk_modulus(0.35) * (0.3502 / 0.35 - 1), 1e-9);
}

TEST(Material, CompactionResetsPhi0OntoElasticLine) {
  PorousMaterial m{PorousParams{}};
  double phi0 = 0.35, phi = 0.40;
  Regime r;
  double p = m.commit(phi, phi0, r);
  EXPECT_EQ(r, Regime::Compaction);
  EXPECT_DOUBLE_EQ(p, m.compressive_strength(phi));
  // The elastic line through (phi, Sigma(phi)) of the new phi0.
  EXPECT_NEAR(m.bulk_modulus(phi0) * (phi / phi0 - 1), m.compressive_strength(phi), 1e-9 * p);
  EXPECT_GT(phi0, 0.35);
  EXPECT_LT(phi0, phi);
}

TEST(Material, TensionRarefiesPermanently) {
  PorousMaterial m{PorousParams{}};
  double phi0 = 0.35, phi = 0.33;
  Regime r;
  double p = m.commit(phi, phi0, r);
  EXPECT_EQ(r, Regime::Tension);
  EXPECT_DOUBLE_EQ(p, m.tensile_strength(phi));
  EXPECT_GT(phi0, phi);  // docs/model.md Sect. 2: phi0 > phi
  EXPECT_LT(phi0, 0.35);
  EXPECT_NEAR(m.bulk_modulus(phi0) * (phi / phi0 - 1), m.tensile_strength(phi), 1e-9 * std::abs(p));
}

TEST(Material, StagePressureIsClamped) {
  PorousMaterial m{PorousParams{}};
  EXPECT_DOUBLE_EQ(m.pressure(0.40, 0.35, true), m.compressive_strength(0.40));
  EXPECT_DOUBLE_EQ(m.pressure(0.30, 0.35, true), m.tensile_strength(0.30));
  EXPECT_NEAR(m.pressure(0.40, 0.35, false), m.bulk_modulus(0.35) * (0.40 / 0.35 - 1), 1e-6);
}

// The von Mises limiter of docs/model.md Sect. 3 on a pure shear S_xy = s with
// J2 = s^2 = 4 Y^2 / 3 at phi 0.35 (Y = 735.34 Pa): the paper's form scales S
// by Y^2/(3 J2) = 1/4, leaving J2 = Y^2/12; the square-root form scales by 1/2,
// leaving J2 = Y^2/3 (on the yield surface). Below the surface neither acts.
TEST(Material, VonMisesLimiterForms) {
  const double rho = 0.35 * 2000, y = 735.34;
  for (YieldLimiter form : {YieldLimiter::Paper, YieldLimiter::SquareRoot}) {
    PorousLaw law{PorousMaterial{PorousParams{}}, 2000, true, form};
    double phi0 = 0.35, s = 2.0 * y / std::sqrt(3.0);
    double S[6] = {0, s, 0, 0, 0, 0};  // xx, xy, xz, yy, yz, zz
    EXPECT_TRUE(law.commit(rho, phi0, S));
    double want = form == YieldLimiter::Paper ? 0.25 * s : 0.5 * s;
    expect_rel(S[1], want, 1e-3);
    double inside[6] = {0, 0.5 * y, 0, 0, 0, 0};
    EXPECT_FALSE(law.commit(rho, phi0, inside));
    EXPECT_EQ(inside[1], 0.5 * y);
  }
}

TEST(Material, PlasticPathSlopesMatchFiniteDifferences) {
  // dSigma/dphi and dT/dphi, used for the viscosity's sound speed on a
  // plastic path (sph.av_sound_speed = tangent), against central differences.
  PorousMaterial m{PorousParams{}};
  for (double phi : {0.2, 0.3, 0.35, 0.45, 0.55}) {
    const double d = 1e-6;
    const double fd_s = (m.compressive_strength(phi + d) - m.compressive_strength(phi - d)) / (2 * d);
    const double fd_t = (m.tensile_strength(phi + d) - m.tensile_strength(phi - d)) / (2 * d);
    EXPECT_NEAR(m.compressive_slope(phi), fd_s, 1e-6 * std::abs(fd_s)) << phi;
    EXPECT_NEAR(m.tensile_slope(phi), fd_t, 1e-6 * std::abs(fd_t)) << phi;
  }
  // Constant Sigma below phi_min + epsilon: no slope; Sigma = inf at phi_max.
  EXPECT_EQ(m.compressive_slope(0.1), 0.0);
  EXPECT_TRUE(std::isinf(m.compressive_slope(0.58)));
  // At phi = 0.35 the compaction path is slow: sqrt(Sigma'/rho_s) about 1.2 m/s
  // against the elastic bulk speed of 13.8 m/s (docs/model.md Sect. 1).
  EXPECT_NEAR(std::sqrt(m.compressive_slope(0.35) / 2000.0), 1.23, 0.01);
}
