// The four-population model (Geretshauser et al. 2011, A&A 531, A166;
// paper Sect. 4; docs/model.md Sect. 6): population 1 = the most massive
// fragment, 2 = the second most massive, pw = every other fragment of two
// or more particles, sr = every other single-particle fragment. Each is
// described by its mass, kinetic energy (lab frame: translational +
// rotational + librational) and count; and the collision outcome class
// derived from them (criteria in docs/fof-fourpop.md).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fragments.hpp"

namespace dustsph {

struct Population {
  double mass = 0;         // [kg]
  double energy = 0;       // [J]
  std::int64_t count = 0;  // fragments
};

struct FourPopulations {
  Population first, second, power_law, sub_resolution;
  double energy_total = 0;                // E_tot = E1 + E2 + E_pw + E_sr [J]
  std::vector<double> power_law_masses;  // the pw fragments' masses, ascending [kg]
};

// Splits a catalogue whose fragments are ordered by decreasing mass (as fof
// numbers them; throws dustsph::Error otherwise). With one fragment,
// population 2 is empty (count 0). Populations 1 and 2 are the two most
// massive fragments even when they are single particles; sr and pw hold the
// rest.
FourPopulations split_populations(const FragmentCatalogue& cat);

// Where the mass of fragments 1 and 2 came from: body 0 is the target,
// every other body the projectile.
struct CollisionMasses {
  double target = 0, projectile = 0;       // initial body masses [kg]
  std::array<double, 2> first = {0, 0};   // fragment 1: from target, from projectile [kg]
  std::array<double, 2> second = {0, 0};  // fragment 2: likewise (0, 0 when absent)
};

// Fraction of a mass that may go astray before a class changes: sticking
// needs m1 >= (1 - tol) M, bouncing needs both bodies >= (1 - tol) intact,
// a target below (1 - tol) of its mass is fragmented.
inline constexpr double kOutcomeTolerance = 0.1;

struct Outcome {
  std::string name;    // sticking, bouncing, fragmentation, mass_transfer, erosion, intact
  std::string reason;  // the criterion that decided, with the numbers
};

// The outcome class (docs/fof-fourpop.md "Outcome classes"), tested in order:
//   sticking       m1 >= (1 - tol) M                          (M = m_t + m_p)
//   bouncing       fragments 1 and 2 each mostly of a different body, and
//                  each holds >= (1 - tol) of that body's mass
//   fragmentation  m1 < (1 - tol) m_t    (the target lost more than tol)
//   mass_transfer  m1 > m_t              (the target gained projectile mass)
//   erosion        (1 - tol) m_t <= m1 <= m_t
// A file with no projectile (m_p = 0) is `intact` if m1 >= (1 - tol) m_t,
// else `fragmentation`.
Outcome classify_outcome(const FourPopulations& pops, const CollisionMasses& masses);

}  // namespace dustsph
