#include "fourpop_io.hpp"

#include <cstdio>

#include "error.hpp"
#include "h5.hpp"

namespace dustsph {
namespace {

std::string g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

void write_fourpop_file(const std::string& path, const FourpopResult& r) {
  const FourPopulations& p = r.populations;
  const PowerLawFit& fit = r.fit;
  write_atomically(path, [&](const std::string& tmp) {
    h5::Handle f = h5::create(tmp);
    h5::set_attr(f, "format", std::string(kFourpopFormat));
    h5::set_attr(f, "format_version", kFourpopFormatVersion);
    h5::set_attr(f, "source", r.source);
    h5::set_attr(f, "time", r.time);
    h5::set_attr(f, "step", r.step);
    h5::set_attr(f, "state", r.state);
    h5::set_attr(f, "t_end", r.t_end);
    h5::set_attr(f, "n_particles", r.n_particles);
    h5::set_attr(f, "n_fragments", r.n_fragments);
    h5::set_attr(f, "units",
                 std::string("m*: kg; E*: J; N*, phi_sigma, kappa*, mu*: 1; v0: m/s; time: s"));
    h5::set_attr(f, "phi_sigma", r.phi_sigma);
    h5::set_attr(f, "v0", r.v0);
    h5::set_attr(f, "m_target", r.masses.target);
    h5::set_attr(f, "m_projectile", r.masses.projectile);
    h5::set_attr(f, "m1", p.first.mass);
    h5::set_attr(f, "E1", p.first.energy);
    h5::set_attr(f, "m2", p.second.mass);
    h5::set_attr(f, "E2", p.second.energy);
    h5::set_attr(f, "m_pw", p.power_law.mass);
    h5::set_attr(f, "E_pw", p.power_law.energy);
    h5::set_attr(f, "N_pw", p.power_law.count);
    h5::set_attr(f, "m_sr", p.sub_resolution.mass);
    h5::set_attr(f, "E_sr", p.sub_resolution.energy);
    h5::set_attr(f, "N_sr", p.sub_resolution.count);
    h5::set_attr(f, "E_tot", p.energy_total);
    // NaN only here, and only with fit_status other than "ok".
    h5::set_attr(f, "kappa", fit.kappa);
    h5::set_attr(f, "kappa_err", fit.kappa_err);
    h5::set_attr(f, "mu", fit.mu);
    h5::set_attr(f, "mu_err", fit.mu_err);
    h5::set_attr(f, "fit_status", fit.status);
    h5::set_attr(f, "fit_points", std::int64_t(fit.x.size()));
    h5::set_attr(f, "fit_chi2", fit.chi2);
    h5::set_attr(f, "fit_iterations", fit.iterations);
    h5::set_attr(f, "outcome", r.outcome.name);
    h5::set_attr(f, "outcome_reason", r.outcome.reason);
    h5::set_attr(f, "outcome_tolerance", kOutcomeTolerance);
    {
      h5::Handle grp = h5::create_group(f, "populations");
      h5::set_attr(grp, "order", std::string("1, 2, pw, sr"));
      const Population* all[4] = {&p.first, &p.second, &p.power_law, &p.sub_resolution};
      std::vector<double> mass, energy;
      std::vector<std::int64_t> count;
      for (const Population* q : all) mass.push_back(q->mass), energy.push_back(q->energy), count.push_back(q->count);
      h5::write(grp, "mass", mass, "kg");
      h5::write(grp, "energy", energy, "J");
      h5::write(grp, "count", count, "1");
    }
    {
      h5::Handle grp = h5::create_group(f, "power_law");
      h5::set_attr(grp, "model", std::string("y = (x / mu)^kappa (paper Eq. 11)"));
      h5::write(grp, "fragment_mass", p.power_law_masses, "kg");
      h5::write(grp, "mass", fit.mass, "kg");
      h5::write(grp, "x", fit.x, "1");
      h5::write(grp, "y", fit.y, "1");
      h5::write(grp, "y_fit", fit.y_fit, "1");
    }
    {
      h5::Handle grp = h5::create_group(f, "parameters");
      h5::set_attr(grp, "toml", r.parameters);
    }
    write_provenance(f, r.provenance);
    if (H5Fflush(f, H5F_SCOPE_GLOBAL) < 0) throw Error("cannot write file", tmp);
  });
}

std::string format_tables(const FourpopResult& r) {
  const FourPopulations& p = r.populations;
  const PowerLawFit& fit = r.fit;
  std::string s;
  s += "#table2\tphi_sigma\tv0\tE_tot\tm1\tE1\tm2\tE2\tm_pw\tE_pw\tN_pw\tm_sr\tE_sr\tN_sr\n";
  s += "table2\t" + g(r.phi_sigma) + "\t" + g(r.v0) + "\t" + g(p.energy_total) + "\t" + g(p.first.mass) + "\t" +
       g(p.first.energy) + "\t" + g(p.second.mass) + "\t" + g(p.second.energy) + "\t" + g(p.power_law.mass) + "\t" +
       g(p.power_law.energy) + "\t" + std::to_string(p.power_law.count) + "\t" + g(p.sub_resolution.mass) + "\t" +
       g(p.sub_resolution.energy) + "\t" + std::to_string(p.sub_resolution.count) + "\n";
  s += "#table3\tphi_sigma\tv0\tkappa\tkappa_err\tmu\tmu_err\n";
  s += "table3\t" + g(r.phi_sigma) + "\t" + g(r.v0) + "\t" + g(fit.kappa) + "\t" + g(fit.kappa_err) + "\t" +
       g(fit.mu) + "\t" + g(fit.mu_err) + "\n";
  s += "outcome\t" + r.outcome.name + "\t" + r.outcome.reason + "\n";
  return s;
}

}  // namespace dustsph
