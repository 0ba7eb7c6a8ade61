#include "fragments.hpp"

#include <Eigen/Dense>
#include <string>

#include "error.hpp"

namespace dustsph {

void FragmentCatalogue::resize(std::size_t n) {
  n_particles.resize(n);
  mass.resize(n);
  centre_of_mass.resize(n);
  velocity.resize(n);
  mean_filling_factor.resize(n);
  energy_translational.resize(n);
  energy_rotational.resize(n);
  energy_librational.resize(n);
}

double rotational_energy(const std::array<double, 3>& angular_momentum, const std::array<double, 6>& inertia) {
  Eigen::Matrix3d inertia_tensor;
  inertia_tensor << inertia[XX], inertia[XY], inertia[XZ],  //
      inertia[XY], inertia[YY], inertia[YZ],                //
      inertia[XZ], inertia[YZ], inertia[ZZ];
  const Eigen::Vector3d l(angular_momentum[0], angular_momentum[1], angular_momentum[2]);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(inertia_tensor);
  const Eigen::Vector3d& moments = eigen.eigenvalues();  // ascending
  const double largest = moments[2];
  if (!(largest > 0)) return 0.0;  // one particle, or all at one point
  double twice_energy = 0;
  for (int k = 0; k < 3; ++k) {
    if (moments[k] <= kSingularMoment * largest) continue;  // no moment about this axis
    const double lk = eigen.eigenvectors().col(k).dot(l);
    twice_energy += lk * lk / moments[k];
  }
  return 0.5 * twice_energy;
}

FragmentCatalogue build_catalogue(const Particles& p, const std::vector<std::int64_t>& fragment,
                                  std::int64_t n_fragments, double rho_s) {
  const std::size_t n = p.size();
  if (fragment.size() != n) throw Error("internal: the fragment index array does not match the particles");
  if (n_fragments < 0) throw Error("internal: negative fragment count");
  const std::size_t nf = std::size_t(n_fragments);

  // Particles grouped by fragment (a counting sort, index order within each).
  std::vector<std::size_t> start(nf + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (fragment[i] < 0 || fragment[i] >= n_fragments)
      throw Error("fragment index " + std::to_string(fragment[i]) + " of particle " + std::to_string(i) +
                  " is outside 0 .. " + std::to_string(n_fragments - 1));
    ++start[std::size_t(fragment[i]) + 1];
  }
  for (std::size_t f = 0; f < nf; ++f) {
    if (start[f + 1] == 0) throw Error("fragment " + std::to_string(f) + " has no particle");
    start[f + 1] += start[f];
  }
  std::vector<std::size_t> members(n), fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) members[fill[std::size_t(fragment[i])]++] = i;

  FragmentCatalogue cat;
  cat.resize(nf);
#pragma omp parallel for schedule(dynamic, 16)
  for (std::size_t f = 0; f < nf; ++f) {
    const std::size_t b = start[f], e = start[f + 1];
    // Pass 1: M, R, V, mean phi.
    double m_sum = 0, phi_sum = 0, mx[3] = {0, 0, 0}, mv[3] = {0, 0, 0};
    for (std::size_t k = b; k < e; ++k) {
      const std::size_t i = members[k];
      const double m = p.mass[i];
      m_sum += m;
      phi_sum += m * p.density[i] / rho_s;
      for (int d = 0; d < 3; ++d) mx[d] += m * p.pos[d][i], mv[d] += m * p.vel[d][i];
    }
    std::array<double, 3> r, v;
    for (int d = 0; d < 3; ++d) r[d] = mx[d] / m_sum, v[d] = mv[d] / m_sum;

    // Pass 2: about the centre of mass, L = sum m r' x v',
    // I = sum m (|r'|^2 1 - r' r'^T), E_int = sum m |v'|^2 / 2.
    std::array<double, 3> l = {0, 0, 0};
    std::array<double, 6> inertia = {0, 0, 0, 0, 0, 0};
    double internal = 0;
    for (std::size_t k = b; k < e; ++k) {
      const std::size_t i = members[k];
      const double m = p.mass[i];
      const double rx = p.pos[0][i] - r[0], ry = p.pos[1][i] - r[1], rz = p.pos[2][i] - r[2];
      const double vx = p.vel[0][i] - v[0], vy = p.vel[1][i] - v[1], vz = p.vel[2][i] - v[2];
      l[0] += m * (ry * vz - rz * vy);
      l[1] += m * (rz * vx - rx * vz);
      l[2] += m * (rx * vy - ry * vx);
      const double r2 = rx * rx + ry * ry + rz * rz;
      inertia[XX] += m * (r2 - rx * rx);
      inertia[YY] += m * (r2 - ry * ry);
      inertia[ZZ] += m * (r2 - rz * rz);
      inertia[XY] -= m * rx * ry;
      inertia[XZ] -= m * rx * rz;
      inertia[YZ] -= m * ry * rz;
      internal += 0.5 * m * (vx * vx + vy * vy + vz * vz);
    }
    const double rotational = e - b > 1 ? rotational_energy(l, inertia) : 0.0;

    cat.n_particles[f] = std::int64_t(e - b);
    cat.mass[f] = m_sum;
    cat.centre_of_mass[f] = r;
    cat.velocity[f] = v;
    cat.mean_filling_factor[f] = phi_sum / m_sum;
    cat.energy_translational[f] = 0.5 * m_sum * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    cat.energy_rotational[f] = rotational;
    cat.energy_librational[f] = internal - rotational;
  }
  return cat;
}

}  // namespace dustsph
