// fof: friends-of-friends fragments and their catalogue (docs/model.md Sect. 6).
// Writes the input's particles with /particles/fragment and the catalogue
// in /fragments (docs/fof-fourpop.md).
#include <omp.h>

#include <cstdio>

#include "fof.hpp"
#include "fragment_io.hpp"
#include "fragments.hpp"
#include "h5.hpp"
#include "particle_io.hpp"
#include "stages.hpp"
#include "tool.hpp"

using namespace dustsph;

int main(int argc, char** argv) {
  Tool tool("fof", "fof: find the fragments (friends-of-friends) and write their catalogue", Tool::Input::One);
  return tool.run(argc, argv, [](Tool& t) {
    double t_start = omp_get_wtime();
    ParticleFile pf = read_particle_file(t.input());
    Scene scene = t.scene(pf.parameters);
    t.check_output_path();
    CatalogueInfo info;
    info.linking_length = scene.real("fof.linking_length");
    info.rho_s = scene.real("material.rho_s");
    // How far the run got, from the data: a checkpoint is not an outcome.
    std::vector<std::string> lineage;
    for (const auto& r : pf.provenance) lineage.push_back(r.tool);
    const RunStage stage = run_stage(t.input(), pf.time, lineage, scene);
    if (stage.state == "intermediate") t.warn(stage.describe() + " (" + t.input() + ")");
    double t_read = omp_get_wtime();

    Particles& p = pf.particles;
    FofResult fof = friends_of_friends(p.pos, p.mass, info.linking_length);
    double t_fof = omp_get_wtime();
    FragmentCatalogue cat = build_catalogue(p, fof.fragment, fof.n_fragments, info.rho_s);
    double t_cat = omp_get_wtime();

    p.fragment = std::move(fof.fragment);
    pf.parameters = scene.to_toml();
    pf.provenance.push_back(t.provenance());
    write_particle_file(t.output(), pf, [&](hid_t f) {
      write_catalogue(f, cat, info);
      h5::Handle g = h5::open_group(f, "/fragments", t.output());
      h5::set_attr(g, "run_state", stage.state);
      h5::set_attr(g, "stop_reason", stage.stop_reason);
      h5::set_attr(g, "t_end", stage.t_end);
    });
    double t_end = omp_get_wtime();

    std::int64_t singles = 0;
    for (auto c : cat.n_particles) singles += c == 1;
    t.info("timing: read " + std::to_string(t_read - t_start) + " s, grid " + std::to_string(fof.timing.grid) +
           " s, union-find " + std::to_string(fof.timing.union_find) + " s, labels " +
           std::to_string(fof.timing.labels) + " s, catalogue " + std::to_string(t_cat - t_fof) + " s, write " +
           std::to_string(t_end - t_cat) + " s, total " + std::to_string(t_end - t_start) + " s, " +
           std::to_string(omp_get_max_threads()) + " threads");
    if (!t.quiet())
      std::printf("fof: %zu particles, %zu %s (%lld single %s), largest %lld particles %.5g kg, "
                  "linking length %.4g m; %s\n",
                  p.size(), cat.size(), cat.size() == 1 ? "fragment" : "fragments", static_cast<long long>(singles),
                  singles == 1 ? "particle" : "particles", static_cast<long long>(cat.n_particles[0]), cat.mass[0],
                  info.linking_length, stage.describe().c_str());
  });
}
