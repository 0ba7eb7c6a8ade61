// The cubic B-spline kernel (Monaghan & Lattanzio 1985) with its support
// radius equal to the smoothing length h (docs/model.md Sect. 4, choice):
//   W(r, h) = 8/(pi h^3) w(r/h),
//   w(q) = 1 - 6 q^2 + 6 q^3 (q <= 1/2), 2 (1 - q)^3 (1/2 < q <= 1), 0 beyond.
#pragma once
#include <cmath>

namespace dustsph {

class CubicSpline {
 public:
  explicit CubicSpline(double h) : h_(h), inv_h_(1.0 / h), norm_(8.0 / (M_PI * h * h * h)) {}
  double support() const { return h_; }
  double inv_h() const { return inv_h_; }  // 1/h [1/m]
  double norm() const { return norm_; }    // 8/(pi h^3) [1/m^3]
  // W(r) [1/m^3]
  double value(double r) const {
    double q = r * inv_h_;
    if (q >= 1.0) return 0.0;
    if (q <= 0.5) return norm_ * (1.0 - 6.0 * q * q + 6.0 * q * q * q);
    double t = 1.0 - q;
    return norm_ * 2.0 * t * t * t;
  }
  // dW/dr [1/m^4]
  double derivative(double r) const {
    double q = r * inv_h_;
    if (q >= 1.0) return 0.0;
    if (q <= 0.5) return norm_ * inv_h_ * (-12.0 * q + 18.0 * q * q);
    double t = 1.0 - q;
    return norm_ * inv_h_ * (-6.0 * t * t);
  }

  // Branch-free forms for 0 <= r < h (the pair loop's neighbours), which
  // compile to SIMD selects. gradient_factor_nonzero is (dW/dr) / r, so that
  // grad_a W_ab = gradient_factor_nonzero(r) x_ab [1/m^5]; finite at r = 0
  // (the limit -12 norm / h^2).
  double value_nonzero(double r) const {
    const double q = r * inv_h_, t = 1.0 - q;
    const double inner = 1.0 - 6.0 * q * q + 6.0 * q * q * q, outer = 2.0 * t * t * t;
    return norm_ * (q <= 0.5 ? inner : outer);
  }
  double gradient_factor_nonzero(double r) const {
    const double q = r * inv_h_, t = 1.0 - q;
    const double inner = inv_h_ * inv_h_ * (-12.0 + 18.0 * q), outer = inv_h_ * (-6.0 * t * t) / r;
    return norm_ * (q <= 0.5 ? inner : outer);
  }

 private:
  double h_, inv_h_, norm_;
};

}  // namespace dustsph
