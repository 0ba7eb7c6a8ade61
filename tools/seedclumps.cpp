// seedclumps: Gaussian filling-factor inhomogeneity in clumps of radius R_c
// (paper Sect. 3.3, docs/model.md Sect. 5). Reports the FWHM-derived width of the
// result beside the algorithmic phi_sigma (the paper's Table 1).
#include <cstdio>

#include "clumps.hpp"
#include "error.hpp"
#include "particle_io.hpp"
#include "stages.hpp"
#include "tool.hpp"

using namespace dustsph;

int main(int argc, char** argv) {
  Tool tool("seedclumps", "seedclumps: give the bodies a Gaussian filling-factor pattern in clumps",
            Tool::Input::One);
  return tool.run(argc, argv, [](Tool& t) {
    ParticleFile pf = read_particle_file(t.input());
    Scene scene = t.scene(pf.parameters);
    t.check_output_path();
    ClumpParams c;
    c.sigma = scene.real("clumps.sigma");
    c.radius = scene.real("clumps.radius");
    c.seed = std::uint64_t(scene.integer("clumps.seed"));
    c.policy = scene.string("clumps.policy");
    c.phi_lo = scene.real("material.phi_min");
    c.phi_hi = scene.real("material.phi_max");
    c.rho_s = scene.real("material.rho_s");
    if (!(c.phi_lo < c.phi_hi))
      throw Error("material.phi_min must be below material.phi_max (the range of the clumps' filling factors)",
                  scene.location_of({"material.phi_min", "material.phi_max"}));
    check_filling_factors(scene);

    ClumpReport r = seed_clumps(pf.particles, c);
    const Particles& p = pf.particles;
    std::vector<double> phi(p.size()), volume(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) phi[i] = p.density[i] / c.rho_s, volume[i] = p.mass[i] / p.density[i];
    Spread raw = measure_spread(phi, volume);
    Spread smooth = measure_spread(smoothed_filling_factor(p, c.rho_s, pf.smoothing_length), volume);

    pf.parameters = scene.to_toml();
    pf.provenance.push_back(t.provenance(std::int64_t(c.seed)));
    write_particle_file(t.output(), pf, [&](hid_t f) {
      h5::Handle g = h5::create_group(f, "clumps");
      h5::set_attr(g, "n_clumps", std::int64_t(r.clumps));
      h5::set_attr(g, "n_outside_range", std::int64_t(r.outside));
      h5::set_attr(g, "n_redraws", std::int64_t(r.redraws));
      h5::set_attr(g, "policy", c.policy);
      h5::set_attr(g, "sigma_algorithmic", c.sigma);
      h5::set_attr(g, "sigma_std", raw.sigma_std);
      h5::set_attr(g, "sigma_fwhm", raw.sigma_fwhm);
      h5::set_attr(g, "sigma_fwhm_smoothed", smooth.sigma_fwhm);
      h5::set_attr(g, "phi_mean", raw.mean);
    });
    if (r.outside > 0)
      t.warn(std::to_string(r.outside) + " of " + std::to_string(r.clumps) + " clumps drew phi outside [" +
             std::to_string(c.phi_lo) + ", " + std::to_string(c.phi_hi) + "]; policy " + c.policy + " applied");
    if (!t.quiet()) {
      std::printf("sigma_algorithmic\tsigma_std\tsigma_fwhm\tsigma_fwhm_smoothed\tclumps\tphi_min\tphi_max\n");
      std::printf("%.4f\t%.5f\t%.5f\t%.5f\t%zu\t%.4f\t%.4f\n", c.sigma, raw.sigma_std, raw.sigma_fwhm,
                  smooth.sigma_fwhm, r.clumps, r.phi_lowest, r.phi_highest);
    }
  });
}
