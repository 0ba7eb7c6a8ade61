#include "fourpop.hpp"

#include <algorithm>
#include <cstdio>

#include "error.hpp"

namespace dustsph {

FourPopulations split_populations(const FragmentCatalogue& cat) {
  const std::size_t nf = cat.size();
  if (nf == 0) throw Error("the catalogue holds no fragment");
  for (std::size_t f = 1; f < nf; ++f)
    if (cat.mass[f] > cat.mass[f - 1])
      throw Error("the catalogue is not ordered by decreasing mass (fragment " + std::to_string(f) +
                  " is heavier than fragment " + std::to_string(f - 1) + ")");
  FourPopulations pops;
  auto add = [&](Population& pop, std::size_t f) {
    pop.mass += cat.mass[f];
    pop.energy += cat.energy(f);
    pop.count += 1;
  };
  add(pops.first, 0);
  if (nf > 1) add(pops.second, 1);
  for (std::size_t f = 2; f < nf; ++f) {
    if (cat.n_particles[f] == 1) {
      add(pops.sub_resolution, f);
    } else {
      add(pops.power_law, f);
      pops.power_law_masses.push_back(cat.mass[f]);
    }
  }
  std::sort(pops.power_law_masses.begin(), pops.power_law_masses.end());
  pops.energy_total = pops.first.energy + pops.second.energy + pops.power_law.energy + pops.sub_resolution.energy;
  return pops;
}

namespace {
std::string fraction(const char* what, double value, const char* of, double total) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%s = %.4g %s", what, total > 0 ? value / total : 0.0, of);
  return buf;
}
}  // namespace

Outcome classify_outcome(const FourPopulations& pops, const CollisionMasses& c) {
  const double tol = kOutcomeTolerance, keep = 1 - tol;
  const double m1 = pops.first.mass, m_t = c.target, m_p = c.projectile, m_all = m_t + m_p;
  if (!(m_t > 0)) throw Error("the file holds no target particles (body 0)");
  if (!(m_p > 0)) {
    if (m1 >= keep * m_t) return {"intact", fraction("m1", m1, "m_t", m_t) + " >= 1 - tol (no projectile)"};
    return {"fragmentation", fraction("m1", m1, "m_t", m_t) + " < 1 - tol (no projectile)"};
  }
  if (m1 >= keep * m_all) return {"sticking", fraction("m1", m1, "(m_t + m_p)", m_all) + " >= 1 - tol"};

  // Bouncing: the two largest fragments are the two bodies, each nearly whole.
  if (pops.second.count > 0) {
    const bool first_is_target = c.first[0] >= c.first[1];
    const bool second_is_target = c.second[0] >= c.second[1];
    if (first_is_target != second_is_target) {
      const double target_kept = first_is_target ? c.first[0] : c.second[0];
      const double projectile_kept = first_is_target ? c.second[1] : c.first[1];
      if (target_kept >= keep * m_t && projectile_kept >= keep * m_p)
        return {"bouncing", "fragments 1 and 2 are the two bodies: " +
                                fraction("target kept", target_kept, "m_t", m_t) + ", " +
                                fraction("projectile kept", projectile_kept, "m_p", m_p) + ", both >= 1 - tol"};
    }
  }
  if (m1 < keep * m_t) return {"fragmentation", fraction("m1", m1, "m_t", m_t) + " < 1 - tol"};
  if (m1 > m_t) return {"mass_transfer", fraction("m1", m1, "m_t", m_t) + " > 1 (the target gained mass)"};
  return {"erosion", fraction("m1", m1, "m_t", m_t) + " in [1 - tol, 1] (the target lost mass)"};
}

}  // namespace dustsph
