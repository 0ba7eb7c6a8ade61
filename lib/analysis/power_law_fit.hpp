// The cumulative mass distribution of the power-law population and its fit
// (paper Eq. 11, docs/model.md Sect. 6):
//   m_cum(m) / m_pw = (m / (mu m_pw))^kappa,
// one point per distinct pw mass m (masses within a relative 1e-9 of each
// other are one): x = m / m_pw, y = (total mass of the pw fragments of mass
// <= m) / m_pw, so y = 1 at the largest. Fitted by unweighted nonlinear
// least squares (GSL trust region, parameters kappa and ln mu); standard
// errors sqrt(diag C) with C = (J^T J)^-1 chi^2 / (n - 2).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace dustsph {

inline constexpr double kSameMass = 1e-9;  // relative: masses this close are one point
inline constexpr std::size_t kMinFitPoints = 3;

struct PowerLawFit {
  std::vector<double> mass;   // the distinct masses m [kg], ascending
  std::vector<double> x, y;   // the distribution fitted [1]
  std::vector<double> y_fit;  // (x / mu)^kappa at each point (NaN without a fit)
  bool ok = false;
  std::string status;  // "ok", or why there is no fit
  double kappa, kappa_err, mu, mu_err;  // NaN without a fit
  double chi2;                          // sum of squared residuals (NaN without a fit)
  std::int64_t iterations = 0;
  PowerLawFit();
};

// The points of the distribution of `masses` (any order, all > 0).
void cumulative_distribution(const std::vector<double>& masses, PowerLawFit& out);

// Fits the points already in out.x, out.y (both > 0) and fills the rest of
// `out`. Fewer than kMinFitPoints points: no fit.
void fit_distribution(PowerLawFit& out);

// The distribution and its fit. Fewer than kMinFitPoints distinct masses, or
// a fit that does not converge: ok = false, NaN parameters, status says why.
PowerLawFit fit_power_law(const std::vector<double>& masses);

}  // namespace dustsph
