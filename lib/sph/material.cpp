#include "material.hpp"

#include <algorithm>
#include <cmath>

#include "error.hpp"
#include "scene.hpp"

namespace dustsph {

PorousParams PorousParams::from(const Scene& s) {
  PorousParams p;
  p.rho_s = s.real("material.rho_s");
  p.K0 = s.real("material.K0");
  p.phi_rbd = s.real("material.phi_rbd");
  p.gamma = s.real("material.gamma");
  p.shear_ratio = s.real("material.shear_ratio");
  p.p_m = s.real("material.p_m");
  p.delta = s.real("material.delta");
  p.phi_min = s.real("material.phi_min");
  p.phi_max = s.real("material.phi_max");
  p.epsilon = s.real("material.epsilon");
  p.tensile_a = s.real("material.tensile_a");
  p.tensile_b = s.real("material.tensile_b");
  if (!(p.phi_min + p.epsilon < p.phi_max))
    throw Error("material.phi_min + material.epsilon must be below material.phi_max", s.location_of({"material.phi_min", "material.epsilon", "material.phi_max"}));
  return p;
}

ElasticParams ElasticParams::from(const Scene& s) {
  return {s.real("material.bulk_modulus"), s.real("material.shear_modulus"), s.real("material.rho_s")};
}

PorousMaterial::PorousMaterial(const PorousParams& p) : p_(p), exponent_(p.delta * kLn10) {
  if (p.gamma >= 1 && p.gamma <= 16 && p.gamma == std::floor(p.gamma)) integer_gamma_ = int(p.gamma);
}

double PorousMaterial::reset_reference(double phi, double limit, double x) const {
  // F(x) = x (1 + limit/K(x)) - phi, F'(x) = 1 + (1 - gamma) limit/K(x).
  for (int it = 0; it < 50; ++it) {
    double r = limit / bulk_modulus(x);
    double f = x * (1.0 + r) - phi;
    double df = 1.0 + (1.0 - p_.gamma) * r;
    double step = f / df;
    x -= step;
    if (std::abs(step) <= 1e-13 * x) break;
  }
  return x;
}

double PorousMaterial::commit(double phi, double& phi0, const Strengths& limits, Regime& regime) const {
  // The trial and its branch as inside a step; off the elastic window phi0 is
  // reset onto the elastic line through (phi, Sigma) or (phi, T).
  const double p = pressure(phi, phi0, &limits, &regime);
  if (regime != Regime::Elastic) phi0 = reset_reference(phi, p, phi0);
  return p;
}

namespace {
// The first root of f away from x0 in direction dir (+1 or -1): march with
// doubling steps until f changes sign, then bisect. NaN if none in (lo, hi).
template <class F>
double first_root(F f, double x0, int dir, double lo, double hi) {
  double f0 = f(x0), step = 1e-9, a = x0, b = x0;
  while (true) {
    b = x0 + dir * step;
    if (b <= lo || b >= hi) return std::numeric_limits<double>::quiet_NaN();
    if ((f(b) > 0) != (f0 > 0)) break;
    a = b;
    step *= 2;
  }
  double fa = f(a);
  for (int it = 0; it < 200 && std::abs(b - a) > 1e-15; ++it) {
    double m = 0.5 * (a + b), fm = f(m);
    if ((fm > 0) == (fa > 0)) a = m, fa = fm;
    else b = m;
  }
  return 0.5 * (a + b);
}
}  // namespace

double PorousMaterial::phi_c_plus(double phi0) const {
  double k = bulk_modulus(phi0);
  auto f = [&](double phi) { return k * (phi / phi0 - 1.0) - compressive_strength(phi); };
  return first_root(f, phi0, +1, 0.0, p_.phi_max);
}

double PorousMaterial::phi_c_minus(double phi0) const {
  double k = bulk_modulus(phi0);
  auto f = [&](double phi) { return k * (phi / phi0 - 1.0) - tensile_strength(phi); };
  return first_root(f, phi0, -1, 0.0, 1.0);
}

}  // namespace dustsph
