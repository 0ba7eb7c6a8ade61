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

namespace {
template <class T>
void apply(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
  if (v.empty()) return;
  scratch.resize(v.size());
  for (std::size_t i = 0; i < order.size(); ++i) scratch[i] = v[order[i]];
  v.swap(scratch);
}
}  // namespace

void Particles::permute(const std::vector<std::uint32_t>& order) {
  std::vector<double> d;
  permute(order, d);
}

void Particles::permute(const std::vector<std::uint32_t>& order, std::vector<double>& d) {
  std::vector<std::uint64_t> u;
  std::vector<std::int64_t> l;
  std::vector<std::int32_t> b;
  apply(id, order, u);
  apply(body, order, b);
  for (auto& c : pos) apply(c, order, d);
  for (auto& c : vel) apply(c, order, d);
  apply(mass, order, d);
  apply(density, order, d);
  apply(phi0, order, d);
  for (auto& c : stress) apply(c, order, d);
  apply(clump, order, l);
  apply(fragment, order, l);
}

}  // namespace dustsph
