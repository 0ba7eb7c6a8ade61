// Gaussian filling-factor inhomogeneity in clumps (paper Sect. 3.3,
// docs/model.md Sect. 5). Starting from a homogeneous body: take the particles
// in a random order; each one not yet in a clump seeds a new clump k with
// phi~ = phi + phi_sigma z_k, z_k standard normal, which every particle of the
// same body within R_c that is not yet in a clump takes. Masses stay;
// density and phi0 become phi~ rho_s.
//
// The order comes from one random stream and z_k from a stream of its own per
// clump, so one seed gives the same pattern and the same z_k for every
// phi_sigma: runs differ in the contrast alone, as in the paper.
#pragma once
#include <cstdint>
#include <string>

#include "particles.hpp"

namespace dustsph {

struct ClumpParams {
  double sigma = 0;        // phi_sigma
  double radius = 0;       // R_c [m]
  std::uint64_t seed = 1;
  std::string policy = "error";   // for phi~ outside [phi_lo, phi_hi]: error | redraw | clip
  double phi_lo = 0.12, phi_hi = 0.58;  // the material model's range
  double rho_s = 2000;
};

struct ClumpReport {
  std::size_t clumps = 0;
  std::size_t outside = 0;   // clumps whose first draw fell outside the range
  std::size_t redraws = 0;   // extra draws made by the redraw policy
  double phi_lowest = 0, phi_highest = 0;  // of the clumps, after the policy
};

// Throws dustsph::Error when the policy is "error" and a draw falls outside.
ClumpReport seed_clumps(Particles& p, const ClumpParams& params);

// Width of a filling-factor distribution, volume-weighted (weight m/rho).
struct Spread {
  double mean = 0, sigma_std = 0, sigma_fwhm = 0;
};
// sigma_fwhm = FWHM / (2 sqrt(2 ln 2)) of a histogram of `bins` bins over
// mean +- 4 sigma_std, the half-maximum crossings linearly interpolated.
Spread measure_spread(const std::vector<double>& phi, const std::vector<double>& weight, int bins = 50);
// The filling factor as an SPH interpolant, sum_b V_b phi_b W_ab / sum_b V_b W_ab,
// with the kernel of support h: what a smoothed view of the body shows.
std::vector<double> smoothed_filling_factor(const Particles& p, double rho_s, double h);

}  // namespace dustsph
