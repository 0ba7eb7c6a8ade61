// The material laws as the SPH loop sees them (docs/model.md Sects. 1-3): one
// small policy class each, chosen once at start-up so that the per-pair loop
// has no branch on the material.
#pragma once
#include <cmath>
#include <limits>

#include "material.hpp"
#include "particles.hpp"

namespace dustsph {

// What the end-of-step commit did to one particle, for the energy ledger:
// the branch of Eq. 9 its phi0 reset took (Elastic: none) and the von Mises
// factor applied to S (1: none).
struct CommitOutcome {
  Regime regime = Regime::Elastic;
  double shear_factor = 1.0;
};

// The elastic energies of one particle [J] (docs/collide.md, "The energy
// ledger"), for the volume V = m/rho:
//   bulk   E_b = -int_V0^V p dV' along the elastic line p = K0' (rho/rho0 - 1)
//          of the reference density rho0 and the fixed modulus K0':
//          E_b = (m K0' / rho0) (ln(1 + e) - e/(1 + e)),  e = rho/rho0 - 1,
//          V0 K0' e^2 / 2 for small e;
//   shear  E_s = V S:S / (4 mu) = S:S g, g = V / (4 mu), the strain energy
//          of the deviatoric stress of an isotropic linear elastic solid
//          (g = 0 without shear stiffness, where S stays 0). With a modulus
//          that follows the state (mu = K(phi)/2) E_s is not conserved by
//          the Jaumann rate even without yielding: the ledger books the
//          change of g at fixed S apart (integrator.hpp, EnergyLedger).
inline double elastic_line_energy(double mass, double modulus, double rho, double rho0) {
  const double e = rho / rho0 - 1.0;
  return mass * modulus / rho0 * (std::log1p(e) - e / (1.0 + e));
}
// S:S for S in file order (xx xy xz yy yz zz).
inline double stress_square(const double* S) {
  return S[0] * S[0] + S[3] * S[3] + S[5] * S[5] + 2.0 * (S[1] * S[1] + S[2] * S[2] + S[4] * S[4]);
}

// Per-particle constitutive values for one stage.
struct ConstitutiveState {
  double pressure;       // p [Pa]
  double shear_modulus;  // mu [Pa]
  double bulk_speed;     // sqrt(K/rho) [m/s], for the artificial viscosity
  double long_speed;     // sqrt((K + 4 mu/3)/rho) [m/s], for the Courant limit
  double shear_strength; // Y(phi) [Pa] of the von Mises limiter (infinite without one)
};

// The von Mises limiter S <- f S (docs/model.md Sect. 3). The paper's form,
// f = Y^2/(3 J2), pulls a yielded state inside the yield surface; the
// square-root form, f = Y/sqrt(3 J2), returns it onto the surface (the
// usual radial return). The paper's form is the default; the other is a
// measured alternative (docs/outcome.md).
enum class YieldLimiter { Paper, SquareRoot };

// The porosity model: p from Eq. 9 with the committed phi0 (docs/model.md Sect. 2).
// The sound speed of the artificial viscosity: the elastic bulk speed
// sqrt(K(phi)/rho) everywhere (docs/model.md Sect. 4), or, where the elastic trial
// has left [T, Sigma] and the particle moves on a plastic path of Eq. 9, the
// speed of that path, sqrt(dp/drho) = sqrt(|dSigma/dphi| / rho_s) (or dT/dphi):
// the speed at which a compaction or tension wave actually runs.
enum class ViscositySpeed { Bulk, Tangent };

// Two conventions of miluphcuda's Sirono porosity code (the same group's
// public code; docs/collide.md, "The group's conventions"), each a switch:
//   memory_gate     phi0 is reset only beyond the densities of the last yield
//                   (rho >= rho_c+ in compaction, rho <= rho_c- in tension;
//                   Particles::yield_density_*), which the reset moves;
//                   inside them the pressure is only capped at Sigma or T.
//                   rho_c- is not moved by compaction, as in miluphcuda.
//   stored_modulus  the shear modulus and the sound speed from the bulk
//                   modulus stored at the last yield, K(phi) of that moment
//                   (Particles::yield_modulus), instead of K(phi) now.
struct PorousLaw {
  static constexpr double kNoLimit = std::numeric_limits<double>::infinity();
  PorousMaterial material;
  double rho_s;
  bool plastic;
  YieldLimiter limiter = YieldLimiter::Paper;
  ViscositySpeed av_speed = ViscositySpeed::Bulk;
  bool memory_gate = false, stored_modulus = false;
  bool has_history() const { return memory_gate || stored_modulus; }
  // The history arrays' start (docs/model.md Sect. 2): the critical densities of
  // each particle's elastic window, rho_c+- = phi_c+-(phi0) rho_s, and K(phi0).
  void init_history(Particles& p) const {
    const std::size_t n = p.size();
    if (memory_gate && p.yield_density_plus.size() != n) {
      p.yield_density_plus.resize(n), p.yield_density_minus.resize(n);
      for (std::size_t a = 0; a < n; ++a) {
        p.yield_density_plus[a] = material.phi_c_plus(p.phi0[a]) * rho_s;
        p.yield_density_minus[a] = material.phi_c_minus(p.phi0[a]) * rho_s;
      }
    }
    if (stored_modulus && p.yield_modulus.size() != n) {
      p.yield_modulus.resize(n);
      for (std::size_t a = 0; a < n; ++a) p.yield_modulus[a] = material.bulk_modulus(p.phi0[a]);
    }
  }
  ConstitutiveState evaluate_at(const Particles& p, std::size_t a) const {
    return evaluate(p.density[a], p.phi0[a], stored_modulus ? p.yield_modulus[a] : 0.0);
  }
  // Sigma(phi) and T(phi) are evaluated once, for the pressure and for Y.
  // k_stored > 0: the stored modulus of mu and c (stored_modulus).
  ConstitutiveState evaluate(double rho, double phi0, double k_stored = 0.0) const {
    double phi = rho / rho_s;
    double k = k_stored > 0 ? k_stored : material.bulk_modulus(phi);
    double mu = material.params().shear_ratio * k;
    Regime path;
    // (without plasticity a window of +-infinity, which never binds)
    const PorousMaterial::Strengths limits =
        plastic ? material.strengths(phi) : PorousMaterial::Strengths{kNoLimit, -kNoLimit};
    const double p = material.pressure(phi, phi0, &limits, &path);
    double c_av = std::sqrt(k / rho);
    if (av_speed == ViscositySpeed::Tangent && path == Regime::Compaction)
      c_av = std::min(c_av, std::sqrt(material.compressive_slope(phi) / rho_s));
    else if (av_speed == ViscositySpeed::Tangent && path == Regime::Tension)
      c_av = std::min(c_av, std::sqrt(-material.tensile_slope(phi) / rho_s));
    return {p, mu, c_av, std::sqrt((k + 4.0 / 3.0 * mu) / rho), PorousMaterial::shear_strength(limits)};
  }
  // End of step: phi0 reset (Sect. 2) and the von Mises limiter (Sect. 3),
  // S <- f S, f = min(Y^2 / (3 J2), 1) or its square root. Returns true when
  // the particle yielded; `out`, if given, says how.
  // With the history switches, particle a's history is read and moved.
  bool commit_at(Particles& p, std::size_t a, double* S, CommitOutcome* out) const {
    if (!has_history()) return commit(p.density[a], p.phi0[a], S, out);
    return commit(p.density[a], p.phi0[a], S, out, memory_gate ? &p.yield_density_plus[a] : nullptr,
                  memory_gate ? &p.yield_density_minus[a] : nullptr, stored_modulus ? &p.yield_modulus[a] : nullptr);
  }
  bool commit(double rho, double& phi0, double* S, CommitOutcome* out = nullptr, double* rho_c_plus = nullptr,
              double* rho_c_minus = nullptr, double* k_stored = nullptr) const {
    if (!plastic) return false;
    double phi = rho / rho_s;
    const PorousMaterial::Strengths limits = material.strengths(phi);
    Regime regime;
    material.pressure(phi, phi0, &limits, &regime);
    // The memory gate: a reset only beyond the last yield's density.
    const bool reset = (regime == Regime::Compaction && (!rho_c_plus || rho >= *rho_c_plus)) ||
                       (regime == Regime::Tension && (!rho_c_minus || rho <= *rho_c_minus));
    if (reset) {
      material.commit(phi, phi0, limits, regime);
      if (rho_c_plus && regime == Regime::Compaction) *rho_c_plus = rho;
      if (rho_c_minus && regime == Regime::Tension) *rho_c_minus = rho;
      if (k_stored) *k_stored = material.bulk_modulus(phi);
    }
    const double f = yield_factor(PorousMaterial::shear_strength(limits), S);
    if (f < 1.0)
      for (int c = 0; c < 6; ++c) S[c] *= f;
    if (out) out->regime = regime, out->shear_factor = f;
    return f < 1.0 || regime != Regime::Elastic;
  }
  // The elastic energies (above) of a particle: the bulk one on the elastic
  // line of Eq. 9 through phi0, with K(phi0) (docs/model.md Sect. 2), the shear
  // one with mu = K(phi)/2 of the current phi (Sect. 1) or of the stored K.
  double bulk_energy_at(const Particles& p, std::size_t a) const {
    return elastic_line_energy(p.mass[a], material.bulk_modulus(p.phi0[a]), p.density[a], p.phi0[a] * rho_s);
  }
  double shear_compliance_at(const Particles& p, std::size_t a) const {
    const double k = stored_modulus ? p.yield_modulus[a] : material.bulk_modulus(p.density[a] / rho_s);
    const double mu = material.params().shear_ratio * k;
    return mu > 0 ? p.mass[a] / (4.0 * p.density[a] * mu) : 0.0;
  }
  // The von Mises factor f of S (docs/model.md Sect. 3; 1 inside the yield
  // surface), given Y = sqrt(Sigma(phi) |T(phi)|) of the current phi
  // (ConstitutiveState::shear_strength, paper Eq. 8).
  double yield_factor(double y, const double* S) const {
    if (!plastic) return 1.0;
    const double j2 = 0.5 * (S[0] * S[0] + S[3] * S[3] + S[5] * S[5]) + S[1] * S[1] + S[2] * S[2] + S[4] * S[4];
    if (!(3.0 * j2 > y * y)) return 1.0;
    const double f = y * y / (3.0 * j2);
    return limiter == YieldLimiter::SquareRoot ? std::sqrt(f) : f;
  }
};

// Linear elasticity, p = K (rho/rho0 - 1) with rho0 = phi0 rho_s: for the
// validation scenes; it never touches the porosity model.
struct ElasticLaw {
  double bulk_modulus, shear_modulus, rho_s;
  ConstitutiveState evaluate(double rho, double phi0) const {
    return {bulk_modulus * (rho / (phi0 * rho_s) - 1.0), shear_modulus, std::sqrt(bulk_modulus / rho),
            std::sqrt((bulk_modulus + 4.0 / 3.0 * shear_modulus) / rho), std::numeric_limits<double>::infinity()};
  }
  bool commit(double, double&, double*, CommitOutcome* = nullptr) const { return false; }
  double yield_factor(double, const double*) const { return 1.0; }
  bool has_history() const { return false; }
  void init_history(Particles&) const {}
  ConstitutiveState evaluate_at(const Particles& p, std::size_t a) const { return evaluate(p.density[a], p.phi0[a]); }
  bool commit_at(Particles&, std::size_t, double*, CommitOutcome*) const { return false; }
  double bulk_energy_at(const Particles& p, std::size_t a) const {
    return elastic_line_energy(p.mass[a], bulk_modulus, p.density[a], p.phi0[a] * rho_s);
  }
  double shear_compliance_at(const Particles& p, std::size_t a) const {
    return shear_modulus > 0 ? p.mass[a] / (4.0 * p.density[a] * shear_modulus) : 0.0;
  }
};

}  // namespace dustsph
