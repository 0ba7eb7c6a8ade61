#include "fragment_io.hpp"

#include <cmath>

#include "error.hpp"
#include "h5.hpp"

namespace dustsph {
namespace {

constexpr const char* kGroup = "/fragments";

std::vector<double> flatten(const std::vector<std::array<double, 3>>& v) {
  std::vector<double> flat(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int d = 0; d < 3; ++d) flat[3 * i + d] = v[i][d];
  return flat;
}

void require_rows(hid_t f, const std::string& name, hsize_t rows, hsize_t cols, const std::string& path) {
  auto dims = h5::shape(f, name);
  if (dims.empty()) throw Error("missing dataset " + name, path);
  bool ok = cols == 1 ? dims.size() == 1 && dims[0] == rows : dims.size() == 2 && dims[0] == rows && dims[1] == cols;
  if (!ok)
    throw Error("dataset " + name + " must have " + std::to_string(rows) + (cols == 1 ? "" : " x 3") +
                    " elements, like " + kGroup + "/mass",
                path);
}

// Names the fragment (the row) and, for an F x 3 dataset, the component.
void require_finite(const std::vector<double>& v, const std::string& name, hsize_t cols, const std::string& path) {
  static const char* xyz[] = {"x", "y", "z"};
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw Error("dataset " + name + " holds a non-finite value for fragment " + std::to_string(i / cols) +
                      (cols == 3 ? std::string(", component ") + xyz[i % 3] : std::string()),
                  path);
}

std::vector<double> read_real(hid_t f, const std::string& name, hsize_t rows, hsize_t cols, const std::string& path) {
  require_rows(f, name, rows, cols, path);
  std::vector<double> v;
  h5::read(f, name, v, path);
  require_finite(v, name, cols, path);
  return v;
}

}  // namespace

void write_catalogue(hid_t file, const FragmentCatalogue& cat, const CatalogueInfo& info) {
  h5::Handle g = h5::create_group(file, "fragments");
  const hsize_t n = cat.size();
  h5::set_attr(g, "n_fragments", std::int64_t(n));
  h5::set_attr(g, "linking_length", info.linking_length);
  h5::set_attr(g, "link_rule", std::string("distance < linking_length"));
  h5::set_attr(g, "rho_s", info.rho_s);
  h5::write(g, "n_particles", cat.n_particles, "1");
  h5::write(g, "mass", cat.mass, "kg");
  h5::write(g, "centre_of_mass", flatten(cat.centre_of_mass).data(), {n, 3}, "m");
  h5::write(g, "velocity", flatten(cat.velocity).data(), {n, 3}, "m/s");
  h5::write(g, "mean_filling_factor", cat.mean_filling_factor, "1");
  h5::write(g, "energy_translational", cat.energy_translational, "J");
  h5::write(g, "energy_rotational", cat.energy_rotational, "J");
  h5::write(g, "energy_librational", cat.energy_librational, "J");
}

FragmentCatalogue read_catalogue(hid_t file, const std::string& path) {
  if (!h5::exists(file, kGroup))
    throw Error(std::string("missing group ") + kGroup + " (the fragment catalogue; run fof first)", path);
  const std::string g = std::string(kGroup) + "/";
  auto dims = h5::shape(file, g + "mass");
  if (dims.empty()) throw Error("missing dataset " + g + "mass", path);
  if (dims.size() != 1) throw Error("dataset " + g + "mass must be one-dimensional", path);
  const hsize_t n = dims[0];
  if (n == 0) throw Error("the catalogue holds no fragment", path);

  FragmentCatalogue cat;
  cat.resize(n);
  require_rows(file, g + "n_particles", n, 1, path);
  h5::read(file, g + "n_particles", cat.n_particles, path);
  for (std::size_t i = 0; i < n; ++i)
    if (cat.n_particles[i] <= 0)
      throw Error("dataset " + g + "n_particles holds a non-positive count for fragment " + std::to_string(i), path);
  cat.mass = read_real(file, g + "mass", n, 1, path);
  for (std::size_t i = 0; i < n; ++i)
    if (!(cat.mass[i] > 0))
      throw Error("dataset " + g + "mass holds a non-positive mass for fragment " + std::to_string(i), path);
  auto r = read_real(file, g + "centre_of_mass", n, 3, path);
  auto v = read_real(file, g + "velocity", n, 3, path);
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) cat.centre_of_mass[i][d] = r[3 * i + d], cat.velocity[i][d] = v[3 * i + d];
  cat.mean_filling_factor = read_real(file, g + "mean_filling_factor", n, 1, path);
  cat.energy_translational = read_real(file, g + "energy_translational", n, 1, path);
  cat.energy_rotational = read_real(file, g + "energy_rotational", n, 1, path);
  cat.energy_librational = read_real(file, g + "energy_librational", n, 1, path);
  return cat;
}

}  // namespace dustsph
