// The block of the SPH unit tests: an n_side^3 cube of the paper's dust
// (phi = 0.35, rho_s = 2000 kg/m^3) on a 1 mm lattice centred on the origin,
// with h = 3.75 dx as in the paper scene (docs/model.md Sects. 1 and 4).
#pragma once
#include "lattice.hpp"
#include "particles.hpp"

namespace test_block {

constexpr double kDx = 1e-3, kH = 3.75e-3, kRhoS = 2000, kPhi = 0.35;

inline dustsph::Particles lattice_block(int n_side) {
  dustsph::Particles p;
  dustsph::BodyState s;
  s.mass = kPhi * kRhoS * kDx * kDx * kDx;
  s.density = kPhi * kRhoS;
  s.phi0 = kPhi;
  dustsph::add_box(p, {0, 0, 0}, {n_side * kDx, n_side * kDx, n_side * kDx}, kDx, s);
  return p;
}

}  // namespace test_block
