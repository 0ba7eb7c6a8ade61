// Bodies on a simple cubic lattice (docs/model.md Sect. 5, paper Sect. 4).
#pragma once
#include <array>
#include <cstddef>

#include "particles.hpp"

namespace dustsph {

class Scene;

// What every particle of a new body starts with.
struct BodyState {
  std::int32_t body = 0;
  std::array<double, 3> velocity{0, 0, 0};  // [m/s]
  double mass = 0, density = 0, phi0 = 0;   // [kg], [kg/m^3], [1]
};

// Lattice points of spacing dx, with a point at `centre`, within radius R.
std::size_t add_sphere(Particles& p, const std::array<double, 3>& centre, double radius, double dx,
                       const BodyState& s);
// An n_x x n_y x n_z block, n_k = round(size_k / dx), centred on `centre`.
std::size_t add_box(Particles& p, const std::array<double, 3>& centre, const std::array<double, 3>& size,
                    double dx, const BodyState& s);
// An annulus r_in <= r <= r_out in the x-y plane, |z| <= thickness/2.
std::size_t add_ring(Particles& p, const std::array<double, 3>& centre, double r_in, double r_out,
                     double thickness, double dx, const BodyState& s);

// The initial particles of a scene (scene.geometry): validates the geometry
// keys against each other, numbers the ids from 0.
Particles build_bodies(const Scene& scene);

// The number of particles build_bodies would make, from the bodies' volumes
// (a few per cent; no allocation), for the size check before the work.
double estimate_particles(const Scene& scene);

}  // namespace dustsph
