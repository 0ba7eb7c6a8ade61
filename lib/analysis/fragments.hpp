// The fragment catalogue (docs/model.md Sect. 6): per fragment its particle
// count N, mass M, centre of mass R, velocity V, mass-weighted mean filling
// factor phi = rho / rho_s, and its kinetic energy in the lab frame split into
//   translational  E_t = M V^2 / 2,
//   rotational     E_r = L . I^-1 L / 2   (L, I about the centre of mass),
//   librational    E_l = E_int - E_r      (E_int = sum m |v - V|^2 / 2),
// so that E_t + E_r + E_l = sum m v^2 / 2 to round-off.
//
// I is singular for one particle (I = 0) and for two or collinear particles
// (no moment about the line). E_r then uses the pseudo-inverse: directions
// whose principal moment is below 1e-10 of the largest carry no rotation.
// L has no component along such a direction (it is perpendicular to the
// line), so this is exact, not an approximation.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "particles.hpp"

namespace dustsph {

struct FragmentCatalogue {
  std::vector<std::int64_t> n_particles;
  std::vector<double> mass;                          // M [kg]
  std::vector<std::array<double, 3>> centre_of_mass;  // R [m]
  std::vector<std::array<double, 3>> velocity;        // V [m/s]
  std::vector<double> mean_filling_factor;            // sum m phi / M [1]
  std::vector<double> energy_translational;           // [J]
  std::vector<double> energy_rotational;              // [J]
  std::vector<double> energy_librational;             // [J]

  std::size_t size() const { return mass.size(); }
  void resize(std::size_t n);
  double energy(std::size_t f) const {  // the fragment's kinetic energy [J]
    return energy_translational[f] + energy_rotational[f] + energy_librational[f];
  }
};

// Relative threshold below which a principal moment of inertia counts as zero.
inline constexpr double kSingularMoment = 1e-10;

// The catalogue of the fragments numbered 0 .. n_fragments-1 in `fragment`
// (one index per particle, as find_fragments returns). Throws
// dustsph::Error on an index outside that range or a fragment with no
// particle. Parallel over fragments; each sum runs in particle-index order,
// so the result does not depend on the thread count.
FragmentCatalogue build_catalogue(const Particles& p, const std::vector<std::int64_t>& fragment,
                                  std::int64_t n_fragments, double rho_s);

// The rotational energy L . I^+ L / 2 for a symmetric I given by its six
// components (xx, xy, xz, yy, yz, zz), with the pseudo-inverse above.
double rotational_energy(const std::array<double, 3>& angular_momentum, const std::array<double, 6>& inertia);

}  // namespace dustsph
