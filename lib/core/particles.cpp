#include "particles.hpp"

namespace dustsph {

void Particles::resize(std::size_t n) {
  id.resize(n);
  body.resize(n);
  for (auto& c : pos) c.resize(n);
  for (auto& c : vel) c.resize(n);
  mass.resize(n);
  density.resize(n);
  phi0.resize(n);
  for (auto& c : stress) c.resize(n);
  clump.resize(n, -1);
}

void Particles::permute(const std::vector<std::uint32_t>& order) {
  std::vector<double> d;
  permute(order, d);
}

void Particles::permute(const std::vector<std::uint32_t>& order, std::vector<double>& d) {
  std::vector<std::uint64_t> u;
  std::vector<std::int64_t> l;
  std::vector<std::int32_t> b;
  permute_array(id, order, u);
  permute_array(body, order, b);
  for (auto& c : pos) permute_array(c, order, d);
  for (auto& c : vel) permute_array(c, order, d);
  permute_array(mass, order, d);
  permute_array(density, order, d);
  permute_array(phi0, order, d);
  for (auto& c : stress) permute_array(c, order, d);
  permute_array(clump, order, l);
  permute_array(fragment, order, l);
  permute_array(yield_density_plus, order, d);
  permute_array(yield_density_minus, order, d);
  permute_array(yield_modulus, order, d);
}

}  // namespace dustsph
