// Key ownership, the checks before work, the nearest key (lib/tool/stages.hpp,
// docs/scenes.md "Which stage owns a key", "Checks before work").
#include <gtest/gtest.h>

#include "error.hpp"
#include "stages.hpp"

using namespace dustsph;

namespace {

std::string message(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return std::string(e.what()) + " @ " + e.where();
  }
  return "";
}

}  // namespace

TEST(Stages, LatticeNeighboursCountTheShellsOfASimpleCubicLattice) {
  // Shells at r^2 = 1, 2, 3, 4, 5, 6 dx^2 hold 6, 12, 8, 6, 24, 24 sites.
  EXPECT_EQ(lattice_neighbours(0.96, 1.0), 0u);
  EXPECT_EQ(lattice_neighbours(1.5, 1.0), 18u);
  EXPECT_EQ(lattice_neighbours(1.95, 1.0), 26u);
  EXPECT_EQ(lattice_neighbours(2.0, 1.0), 26u);  // W(h) = 0: the shell at 2 dx does not count
  EXPECT_EQ(lattice_neighbours(2.1, 1.0), 32u);
  EXPECT_EQ(lattice_neighbours(2.5, 1.0), 80u);
  EXPECT_EQ(lattice_neighbours(19.5e-3, 5.2e-3), lattice_neighbours(3.75, 1.0));
}

TEST(Stages, ResolutionBelowThirtyNeighboursIsRefusedWithTheLocation) {
  Scene s;
  s.set("sph.smoothing_length=0.005");
  std::string m = message([&] { check_resolution(s, 0.005, 0.0052); });
  EXPECT_NE(m.find("0 neighbours"), std::string::npos) << m;
  EXPECT_NE(m.find("@ --set"), std::string::npos) << m;
  EXPECT_EQ(message([&] { check_resolution(s, 0.0195, 0.0052); }), "");
}

TEST(Stages, FillingFactorsInsideThePorousRange) {
  Scene s;
  EXPECT_EQ(message([&] { check_filling_factors(s); }), "");
  s.set("material.phi_i=0.9");
  EXPECT_NE(message([&] { check_filling_factors(s); }).find("material.phi_i = 0.9 must lie in"), std::string::npos);
  Scene t;
  t.set("material.phi_min=0.6");
  EXPECT_NE(message([&] { check_filling_factors(t); }).find("must be below material.phi_max"), std::string::npos);
  Scene e;  // the elastic model has no such range
  e.set("material.model=elastic");
  e.set("material.phi_i=0.9");
  EXPECT_EQ(message([&] { check_filling_factors(e); }), "");
}

TEST(Stages, OwnersAndTheRefusalOfAnEarlierStagesKey) {
  EXPECT_EQ(key_owner("lattice.spacing"), "mkgrid");
  EXPECT_EQ(key_owner("material.phi_i"), "mkgrid");
  EXPECT_EQ(key_owner("clumps.sigma"), "seedclumps");
  EXPECT_EQ(key_owner("sph.smoothing_length"), "collide");
  EXPECT_EQ(key_owner("fof.linking_length"), "fof");
  for (const auto& k : Scene::keys()) EXPECT_FALSE(key_owner(k.name).empty()) << k.name;

  Scene stored;
  stored.merge_text("[lattice]\nspacing = 0.0052\n", "in.h5:/parameters", Source::Stored);
  Scene same = stored, other = stored, numerics = stored;
  same.set("lattice.spacing=5.2e-3");
  other.set("lattice.spacing=1e-3");
  numerics.set("sph.alpha=0.5");
  EXPECT_EQ(message([&] { check_owned_keys(same, stored, "collide", "in.h5"); }), "");
  EXPECT_EQ(message([&] { check_owned_keys(numerics, stored, "collide", "in.h5"); }), "");
  EXPECT_EQ(message([&] { check_owned_keys(other, stored, "mkgrid", "in.h5"); }), "");
  std::string m = message([&] { check_owned_keys(other, stored, "collide", "in.h5"); });
  EXPECT_NE(m.find("key 'lattice.spacing' describes the particles of in.h5 and belongs to mkgrid"), std::string::npos)
      << m;
  EXPECT_NE(m.find("@ --set"), std::string::npos) << m;
  EXPECT_NE(message([&] { check_owned_keys(numerics, stored, "fof", "in.h5"); }).find("belongs to collide"),
            std::string::npos);
}

TEST(Stages, NearestKeyOfASlip) {
  EXPECT_EQ(nearest_key("lattice.spacin"), "lattice.spacing");
  EXPECT_EQ(nearest_key("latice"), "lattice");
  EXPECT_EQ(nearest_key("sph.smothing_length"), "sph.smoothing_length");
  EXPECT_EQ(nearest_key("lattice.radius"), "target.radius");  // the same name in another section
  EXPECT_EQ(nearest_key("completely.different"), "");
}
