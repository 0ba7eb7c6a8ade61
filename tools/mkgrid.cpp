// mkgrid: target and projectile as lattice spheres (docs/model.md Sect. 5), or
// the validation geometries (a sphere, a box, two rings).
#include <cmath>
#include <cstdio>
#include <sstream>

#include "error.hpp"
#include "lattice.hpp"
#include "particle_io.hpp"
#include "stages.hpp"
#include "tool.hpp"

using namespace dustsph;

namespace {

// Peak memory of mkgrid a particle: the particle arrays (140 bytes) with
// their growth and the flat copies written to the file. collide needs about
// 640 bytes a particle (docs/performance-log.md, "Peak memory at 290,000 and 2.3 million particles").
constexpr double kMkgridBytes = 400, kCollideBytes = 640;
// Indices of the neighbour search are 32-bit (cell_grid.hpp).
constexpr double kMaxParticles = 4.0e9;

std::string gb(double bytes) {
  std::ostringstream s;
  s.precision(3);
  s << bytes / 1e9 << " GB";
  return s.str();
}

// Before any allocation: the particles the scene asks for against what
// this machine can hold.
void check_size(const Tool& t, const Scene& scene) {
  const double n = estimate_particles(scene);
  const double memory = machine_memory_bytes();
  std::ostringstream what;
  what.precision(3);
  what << "the scene gives about " << n << " particles (lattice.spacing = " << scene.real("lattice.spacing")
       << " m), which need about " << gb(n * kMkgridBytes) << " in mkgrid and " << gb(n * kCollideBytes)
       << " in collide";
  const std::string where = scene.location_of({"lattice.spacing", "target.radius", "projectile.radius", "box.size",
                                               "rings.outer_radius", "rings.thickness", "scene.geometry"});
  if (n > kMaxParticles)
    throw Error(what.str() + "; this machine has " + gb(memory) + ", and at most 4e9 particles are possible", where);
  if (n * kMkgridBytes > memory) throw Error(what.str() + "; this machine has " + gb(memory), where);
  if (n * kCollideBytes > memory) t.warn(what.str() + "; this machine has " + gb(memory) + ", too little for collide");
  else if (n > 1e6) t.info(what.str());
}

}  // namespace

int main(int argc, char** argv) {
  Tool tool("mkgrid", "mkgrid: build the bodies of a scene on a simple cubic lattice", Tool::Input::None);
  return tool.run(argc, argv, [](Tool& t) {
    Scene scene = t.scene();
    t.check_output_path();
    check_filling_factors(scene);
    check_resolution(scene, scene.real("sph.smoothing_length"), scene.real("lattice.spacing"));
    check_size(t, scene);
    ParticleFile pf;
    pf.particles = build_bodies(scene);
    pf.smoothing_length = scene.real("sph.smoothing_length");
    pf.lattice_spacing = scene.real("lattice.spacing");
    pf.parameters = scene.to_toml();
    pf.provenance.push_back(t.provenance());
    std::size_t counts[2] = {0, 0};
    for (auto b : pf.particles.body) ++counts[b ? 1 : 0];
    write_particle_file(t.output(), pf);
    if (!t.quiet())
      std::printf("mkgrid: %zu particles (body 0: %zu, body 1: %zu), particle mass %.5g kg, dx %.4g m, h %.4g m\n",
                  pf.particles.size(), counts[0], counts[1], pf.particles.mass[0], pf.lattice_spacing,
                  pf.smoothing_length);
  });
}
