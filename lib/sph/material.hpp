// The SiO2 dust of docs/model.md Sect. 1 (paper Eqs. 5-8) and the hydrostatic
// pressure with memory of Sect. 2 (paper Eq. 9). SI units throughout.
#pragma once
#include <cmath>
#include <limits>

namespace dustsph {

class Scene;

struct PorousParams {
  double rho_s = 2000;      // matrix density [kg/m^3]
  double K0 = 4.5e3;        // bulk modulus at phi_rbd [Pa]
  double phi_rbd = 0.15;
  double gamma = 4;
  double shear_ratio = 0.5; // mu / K
  double p_m = 260;         // [Pa]
  double delta = 0.58;
  double phi_min = 0.12, phi_max = 0.58, epsilon = 0.005;
  double tensile_a = 2.8, tensile_b = 1.48;
  static PorousParams from(const Scene& s);  // checks phi_min + epsilon < phi_max
};

// Result of the plastic update of docs/model.md Sect. 2.
enum class Regime { Elastic = 0, Compaction = 1, Tension = 2 };

class PorousMaterial {
 public:
  explicit PorousMaterial(const PorousParams& p);

  // K(phi) = K0 (phi/phi_rbd)^gamma  (paper Eq. 5); an integer gamma (the
  // paper's 4) by multiplications, which cost a tenth of a pow.
  double bulk_modulus(double phi) const {
    const double x = phi / p_.phi_rbd;
    if (integer_gamma_ == 0) return p_.K0 * std::pow(x, p_.gamma);
    double xn = x;
    for (int k = 1; k < integer_gamma_; ++k) xn *= x;
    return p_.K0 * xn;
  }
  double shear_modulus(double phi) const { return p_.shear_ratio * bulk_modulus(phi); }
  // Sigma(phi) (paper Eq. 6, with the extensions of docs/model.md Sect. 1)
  double compressive_strength(double phi) const {
    if (phi >= p_.phi_max) return std::numeric_limits<double>::infinity();
    double f = std::max(phi, p_.phi_min + p_.epsilon);
    return p_.p_m * std::pow((p_.phi_max - p_.phi_min) / (p_.phi_max - f) - 1.0, exponent_);
  }
  // T(phi) = -10^(2.8 + 1.48 phi) Pa  (paper Eq. 7), negative
  double tensile_strength(double phi) const { return -std::exp(kLn10 * (p_.tensile_a + p_.tensile_b * phi)); }
  // Sigma(phi) and T(phi) together, for the callers that need both at one phi.
  struct Strengths {
    double sigma, tension;  // [Pa]; tension < 0
  };
  Strengths strengths(double phi) const { return {compressive_strength(phi), tensile_strength(phi)}; }
  // dSigma/dphi and dT/dphi [Pa]: the derivatives of paper Eqs. 6 and 7, the
  // slopes of the plastic paths of Eq. 9 (docs/model.md Sects. 1-2).
  double compressive_slope(double phi) const {
    if (phi >= p_.phi_max) return std::numeric_limits<double>::infinity();
    if (phi <= p_.phi_min + p_.epsilon) return 0.0;
    const double g = (p_.phi_max - p_.phi_min) / (p_.phi_max - phi);
    return compressive_strength(phi) * exponent_ * g / ((g - 1.0) * (p_.phi_max - phi));
  }
  double tensile_slope(double phi) const { return kLn10 * p_.tensile_b * tensile_strength(phi); }
  // Y(phi) = sqrt(Sigma |T|)  (paper Eq. 8)
  double shear_strength(double phi) const { return shear_strength(strengths(phi)); }
  static double shear_strength(const Strengths& s) { return std::sqrt(s.sigma * -s.tension); }

  // Pressure inside a step: the elastic trial from the committed phi0,
  // limited to [T(phi), Sigma(phi)] when plastic (docs/model.md Sect. 2, choice).
  // `path`, if given, says which branch of Eq. 9 the pressure is on.
  double pressure(double phi, double phi0, bool plastic, Regime* path = nullptr) const {
    if (!plastic) return pressure(phi, phi0, nullptr, path);
    const Strengths limits = strengths(phi);
    return pressure(phi, phi0, &limits, path);
  }
  // The same with the window [T(phi), Sigma(phi)] given (null: elastic).
  double pressure(double phi, double phi0, const Strengths* limits, Regime* path) const {
    const double p = bulk_modulus(phi0) * (phi / phi0 - 1.0);
    Regime r = Regime::Elastic;
    double out = p;
    if (limits) {
      if (p > limits->sigma) out = limits->sigma, r = Regime::Compaction;
      else if (p < limits->tension) out = limits->tension, r = Regime::Tension;
    }
    if (path) *path = r;
    return out;
  }
  // The end-of-step update: the pressure, and phi0 reset on the elastic line
  // through (phi, Sigma) or (phi, T) when the trial leaves the window
  // (limits = strengths(phi)).
  double commit(double phi, double& phi0, Regime& regime) const { return commit(phi, phi0, strengths(phi), regime); }
  double commit(double phi, double& phi0, const Strengths& limits, Regime& regime) const;

  // Critical filling factors of the elastic window of phi0 (Eq. 9).
  double phi_c_plus(double phi0) const;
  double phi_c_minus(double phi0) const;

  const PorousParams& params() const { return p_; }

 private:
  // Solves phi0 = phi / (1 + limit / K(phi0)) for phi0 by Newton's method.
  double reset_reference(double phi, double limit, double phi0_start) const;
  static constexpr double kLn10 = 2.302585092994045684;  // ln 10
  PorousParams p_;
  double exponent_;       // Delta ln 10
  int integer_gamma_ = 0;  // gamma where it is an integer in [1, 16], else 0
};

// Linear elastic solid for the validation scenes: p = K (rho/rho0 - 1).
struct ElasticParams {
  double bulk_modulus = 1e7, shear_modulus = 5e6, rho_s = 2000;
  static ElasticParams from(const Scene& s);
};

}  // namespace dustsph
