// The particle set, structure-of-arrays (docs/model.md Sect. 11).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dustsph {

// Components of the symmetric deviatoric stress S, in file order.
enum StressComponent { XX = 0, XY = 1, XZ = 2, YY = 3, YZ = 4, ZZ = 5 };

struct Particles {
  std::vector<std::uint64_t> id;     // stable through all stages
  std::vector<std::int32_t> body;    // 0 target, 1 projectile
  std::array<std::vector<double>, 3> pos;  // x [m]
  std::array<std::vector<double>, 3> vel;  // v [m/s]
  std::vector<double> mass;          // m [kg]
  std::vector<double> density;       // rho [kg/m^3]
  std::vector<double> phi0;          // reference filling factor (docs/model.md Sect. 2)
  std::array<std::vector<double>, 6> stress;  // deviatoric S [Pa]
  std::vector<std::int64_t> clump;   // seedclumps' clump index, -1: none
  std::vector<std::int64_t> fragment;  // fof's fragment index (empty before fof)
  // The plastic history that some formulations keep (empty otherwise;
  // sph_material.hpp, PorousLaw): the densities of the last yield in
  // compaction and in tension, rho_c+ and rho_c- [kg/m^3] (the memory-gated
  // pressure), and the bulk modulus at the last yield [Pa] (the stored
  // modulus of the shear modulus and the sound speed).
  std::vector<double> yield_density_plus, yield_density_minus, yield_modulus;

  std::size_t size() const { return id.size(); }
  void resize(std::size_t n);  // fragment is left as it is
  // Reorders every array by `order` (new index i takes old index order[i]);
  // `scratch` (of any size) is reused for the double arrays, so that a
  // caller that permutes every step does not allocate every step.
  void permute(const std::vector<std::uint32_t>& order);
  void permute(const std::vector<std::uint32_t>& order, std::vector<double>& scratch);
};

// v <- v[order] through `scratch` (which keeps the old buffer); an empty v is
// left as it is.
template <class T>
void permute_array(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
  if (v.empty()) return;
  scratch.resize(v.size());
  const std::size_t n = order.size();
  // A gather: each element written once, so threads change nothing but the time.
#pragma omp parallel for schedule(static) if (n > 65536)
  for (std::size_t i = 0; i < n; ++i) scratch[i] = v[order[i]];
  v.swap(scratch);
}

}  // namespace dustsph
