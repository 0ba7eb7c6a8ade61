#include "power_law_fit.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace dustsph {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Points {
  const std::vector<double>& log_x;
  const std::vector<double>& y;
};

// Residuals r_i = exp(kappa (ln x_i - ln mu)) - y_i; parameters (kappa, ln mu).
int residuals(const gsl_vector* p, void* data, gsl_vector* r) {
  const Points& d = *static_cast<const Points*>(data);
  const double kappa = gsl_vector_get(p, 0), log_mu = gsl_vector_get(p, 1);
  for (std::size_t i = 0; i < d.y.size(); ++i)
    gsl_vector_set(r, i, std::exp(kappa * (d.log_x[i] - log_mu)) - d.y[i]);
  return GSL_SUCCESS;
}

int jacobian(const gsl_vector* p, void* data, gsl_matrix* j) {
  const Points& d = *static_cast<const Points*>(data);
  const double kappa = gsl_vector_get(p, 0), log_mu = gsl_vector_get(p, 1);
  for (std::size_t i = 0; i < d.y.size(); ++i) {
    const double f = std::exp(kappa * (d.log_x[i] - log_mu));
    gsl_matrix_set(j, i, 0, f * (d.log_x[i] - log_mu));
    gsl_matrix_set(j, i, 1, -kappa * f);
  }
  return GSL_SUCCESS;
}

}  // namespace

PowerLawFit::PowerLawFit() : kappa(kNaN), kappa_err(kNaN), mu(kNaN), mu_err(kNaN), chi2(kNaN) {}

void cumulative_distribution(const std::vector<double>& masses, PowerLawFit& out) {
  std::vector<double> m = masses;
  std::sort(m.begin(), m.end());
  const double total = std::accumulate(m.begin(), m.end(), 0.0);
  out.mass.clear(), out.x.clear(), out.y.clear();
  double cumulative = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    cumulative += m[i];
    // The point sits at the last (largest) member of a group of equal masses.
    const bool last_of_group = i + 1 == m.size() || m[i + 1] - m[i] > kSameMass * m[i + 1];
    if (!last_of_group) continue;
    out.mass.push_back(m[i]);
    out.x.push_back(m[i] / total);
    out.y.push_back(cumulative / total);
  }
  if (!out.y.empty()) out.y.back() = 1.0;  // exactly, not to round-off
}

PowerLawFit fit_power_law(const std::vector<double>& masses) {
  PowerLawFit fit;
  cumulative_distribution(masses, fit);
  fit_distribution(fit);
  return fit;
}

void fit_distribution(PowerLawFit& fit) {
  fit.ok = false;
  fit.kappa = fit.kappa_err = fit.mu = fit.mu_err = fit.chi2 = kNaN;
  fit.iterations = 0;
  const std::size_t n = fit.x.size();
  fit.y_fit.assign(n, kNaN);
  if (fit.y.size() != n) {
    fit.status = "no fit: the distribution has x and y of different lengths";
    return;
  }
  if (n < kMinFitPoints) {
    fit.status = "no fit: " + std::to_string(n) + " distinct power-law masses (at least " +
                 std::to_string(kMinFitPoints) + " needed)";
    return;
  }

  // Start from the straight line through (ln x, ln y): ln y = kappa (ln x - ln mu).
  std::vector<double> log_x(n), log_y(n);
  for (std::size_t i = 0; i < n; ++i) log_x[i] = std::log(fit.x[i]), log_y[i] = std::log(fit.y[i]);
  const double mx = std::accumulate(log_x.begin(), log_x.end(), 0.0) / double(n);
  const double my = std::accumulate(log_y.begin(), log_y.end(), 0.0) / double(n);
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < n; ++i) sxy += (log_x[i] - mx) * (log_y[i] - my), sxx += (log_x[i] - mx) * (log_x[i] - mx);
  double kappa0 = sxx > 0 ? sxy / sxx : 1.0;
  if (!(kappa0 > 0) || !std::isfinite(kappa0)) kappa0 = 1.0;
  const double log_mu0 = mx - my / kappa0;

  gsl_set_error_handler_off();  // report a failure, never abort
  Points points{log_x, fit.y};
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = residuals;
  fdf.df = jacobian;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = 2;
  fdf.params = &points;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, 2);
  gsl_vector* p0 = gsl_vector_alloc(2);
  gsl_matrix* covar = gsl_matrix_alloc(2, 2);
  gsl_vector_set(p0, 0, kappa0);
  gsl_vector_set(p0, 1, log_mu0);
  int info = 0;
  int status = gsl_multifit_nlinear_init(p0, &fdf, w);
  if (status == GSL_SUCCESS) status = gsl_multifit_nlinear_driver(500, 1e-12, 1e-12, 0.0, nullptr, nullptr, &info, w);
  if (status == GSL_SUCCESS) {
    const gsl_vector* p = gsl_multifit_nlinear_position(w);
    const gsl_vector* r = gsl_multifit_nlinear_residual(w);
    status = gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, covar);
    double chi2 = 0;
    gsl_blas_ddot(r, r, &chi2);
    const double scale = chi2 / double(n - 2);
    const double kappa = gsl_vector_get(p, 0), mu = std::exp(gsl_vector_get(p, 1));
    // mu = exp(ln mu): its error is mu times that of ln mu (exact for the
    // linearised covariance).
    const double kappa_err = std::sqrt(gsl_matrix_get(covar, 0, 0) * scale);
    const double mu_err = mu * std::sqrt(gsl_matrix_get(covar, 1, 1) * scale);
    if (status == GSL_SUCCESS && std::isfinite(kappa) && std::isfinite(mu) && std::isfinite(kappa_err) &&
        std::isfinite(mu_err)) {
      fit.ok = true;
      fit.status = "ok";
      fit.kappa = kappa, fit.mu = mu, fit.kappa_err = kappa_err, fit.mu_err = mu_err, fit.chi2 = chi2;
      fit.iterations = std::int64_t(gsl_multifit_nlinear_niter(w));
      for (std::size_t i = 0; i < n; ++i) fit.y_fit[i] = std::pow(fit.x[i] / mu, kappa);
    } else {
      fit.status = "no fit: the fit gave non-finite parameters or errors";
    }
  } else {
    fit.status = std::string("no fit: the least-squares fit failed (") + gsl_strerror(status) + ")";
  }
  gsl_matrix_free(covar);
  gsl_vector_free(p0);
  gsl_multifit_nlinear_free(w);
}

}  // namespace dustsph
