// sphbench: times the force evaluation and the integrator step of collide on
// a scene built in memory (default: the paper's 290,000 particles), for
// `make bench` and docs/performance.md. Reports interactions per second, the
// split of a step into neighbour search, force loop and integration, and the
// peak resident memory per particle.
#include <omp.h>
#include <sys/resource.h>

#include <cstdio>

#include "clumps.hpp"
#include "integrator.hpp"
#include "lattice.hpp"
#include "scene.hpp"
#include "solver.hpp"
#include "tool.hpp"

using namespace dustsph;

int main(int argc, char** argv) {
  Tool tool("sphbench", "sphbench: time collide's force evaluation and step on a scene", Tool::Input::None);
  int steps = 3;
  tool.app().add_option("--steps", steps, "integrator steps to time (default 3)");
  tool.app().get_option("--output")->required(false);
  return tool.run(argc, argv, [&](Tool& t) {
    Scene scene = t.scene();
    Particles p = build_bodies(scene);
    if (scene.real("clumps.sigma") > 0) {
      ClumpParams c;
      c.sigma = scene.real("clumps.sigma");
      c.radius = scene.real("clumps.radius");
      c.seed = std::uint64_t(scene.integer("clumps.seed"));
      c.policy = "clip";
      seed_clumps(p, c);
    }
    IntegratorParams ip = IntegratorParams::from(scene);
    Integrator integrator(make_solver(scene, scene.real("lattice.spacing")), ip);
    std::printf("particles\t%zu\nthreads\t%d\nphysics\t%s\n", p.size(), omp_get_max_threads(),
                integrator.solver().describe().c_str());
    integrator.step(p, 1.0);  // warm-up: allocation, first sort
    StepResult total;
    auto cpu_seconds = [] {
      struct rusage u;
      getrusage(RUSAGE_SELF, &u);
      return double(u.ru_utime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec);
    };
    double cpu0 = cpu_seconds();
    double wall0 = omp_get_wtime();
    for (int s = 0; s < steps; ++s) {
      StepResult r = integrator.step(p, 1.0);
      total.interactions += r.interactions;
      total.evaluations += r.evaluations;
      total.seconds_search += r.seconds_search, total.seconds_rates += r.seconds_rates;
      total.seconds_update += r.seconds_update;
      total.dt = r.dt;
    }
    double wall = omp_get_wtime() - wall0;
    double cpu = cpu_seconds() - cpu0;
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    double rss = double(ru.ru_maxrss) * 1024.0;
    std::printf("force_evaluations_per_step\t%.2f\n", double(total.evaluations) / steps);
    std::printf("neighbours_per_particle\t%.1f\n", double(total.interactions) / (double(total.evaluations) * p.size()));
    std::printf("interactions_per_second\t%.4g\n", double(total.interactions) / total.seconds_rates);
    std::printf("seconds_per_step\t%.4f\n", wall / steps);
    // CPU time is what a loaded machine cannot distort much: interactions per
    // CPU-second of all threads, and the CPU seconds a step costs.
    std::printf("interactions_per_cpu_second\t%.4g\n", double(total.interactions) / cpu);
    std::printf("cpu_seconds_per_step\t%.4f\n", cpu / steps);
    std::printf("seconds_search_per_step\t%.4f\n", total.seconds_search / steps);
    std::printf("seconds_forces_per_step\t%.4f\n", total.seconds_rates / steps);
    std::printf("seconds_integration_per_step\t%.4f\n", total.seconds_update / steps);
    std::printf("last_dt\t%.4g\n", total.dt);
    std::printf("peak_rss_bytes\t%.0f\nbytes_per_particle\t%.0f\n", rss, rss / double(p.size()));
    (void)t;
  });
}
