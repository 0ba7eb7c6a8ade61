// fourpop: the four-population model of a fof output (docs/model.md Sect. 6,
// paper Sect. 4): population masses and energies, the power-law fit of
// Eq. 11, the outcome class; a file of its own and the rows of the paper's
// Tables 2 and 3 on stdout (docs/fof-fourpop.md).
#include <iostream>

#include "error.hpp"
#include "fourpop.hpp"
#include "fourpop_io.hpp"
#include "fragment_io.hpp"
#include "h5.hpp"
#include "particle_io.hpp"
#include "power_law_fit.hpp"
#include "stages.hpp"
#include "tool.hpp"

using namespace dustsph;

namespace {

// The catalogue must describe the particles it came with.
void check_consistent(const Particles& p, const FragmentCatalogue& cat, const std::string& path) {
  if (p.fragment.empty()) throw Error("missing dataset /particles/fragment (run fof first)", path);
  std::vector<std::int64_t> count(cat.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fragment[i] < 0 || std::size_t(p.fragment[i]) >= cat.size())
      throw Error("/particles/fragment of particle " + std::to_string(i) + " is not a fragment of /fragments", path);
    ++count[std::size_t(p.fragment[i])];
  }
  for (std::size_t f = 0; f < cat.size(); ++f)
    if (count[f] != cat.n_particles[f])
      throw Error("/fragments/n_particles of fragment " + std::to_string(f) + " does not match /particles/fragment",
                  path);
}

CollisionMasses body_masses(const Particles& p) {
  CollisionMasses c;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int from = p.body[i] == 0 ? 0 : 1;
    (from == 0 ? c.target : c.projectile) += p.mass[i];
    if (p.fragment[i] == 0) c.first[from] += p.mass[i];
    if (p.fragment[i] == 1) c.second[from] += p.mass[i];
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  Tool tool("fourpop", "fourpop: the four-population model of a fragment catalogue (fof output)",
            Tool::Input::One);
  return tool.run(argc, argv, [](Tool& t) {
    ParticleFile pf = read_particle_file(t.input());
    FragmentCatalogue cat;
    {
      h5::Handle f = h5::open_read(t.input());
      cat = read_catalogue(f, t.input());
    }
    check_consistent(pf.particles, cat, t.input());
    Scene scene = t.scene(pf.parameters);
    t.check_output_path();

    FourpopResult r;
    r.source = t.input();
    r.time = pf.time;
    r.step = pf.step;
    r.n_particles = std::int64_t(pf.particles.size());
    r.n_fragments = std::int64_t(cat.size());
    // The labels come from the data's own parameters (a --set of them is
    // refused by Tool::scene: they belong to earlier stages).
    r.phi_sigma = scene.real("clumps.sigma");
    r.v0 = scene.real("projectile.velocity");
    std::vector<std::string> lineage;
    for (const auto& p : pf.provenance) lineage.push_back(p.tool);
    const RunStage stage = run_stage(t.input(), pf.time, lineage, scene);
    r.state = stage.state;
    r.t_end = stage.t_end;
    r.masses = body_masses(pf.particles);
    r.populations = split_populations(cat);
    r.fit = fit_power_law(r.populations.power_law_masses);
    r.outcome = classify_outcome(r.populations, r.masses);
    r.parameters = scene.to_toml();
    r.provenance = pf.provenance;
    r.provenance.push_back(t.provenance());
    write_fourpop_file(t.output(), r);

    if (!r.fit.ok) t.warn("power-law fit: " + r.fit.status);
    if (stage.state == "intermediate")
      t.warn("the outcome '" + r.outcome.name + "' is not the run's: " + stage.describe() + " (" + t.input() + ")");
    t.info("outcome: " + r.outcome.name + " (" + r.outcome.reason + "); " + stage.describe());
    std::cout << format_tables(r);
  });
}
