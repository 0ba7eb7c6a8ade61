#include "lattice.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "error.hpp"
#include "rng.hpp"
#include "scene.hpp"

namespace dustsph {
namespace {

void push(Particles& p, double x, double y, double z, const BodyState& s) {
  p.id.push_back(p.id.size());
  p.body.push_back(s.body);
  p.pos[0].push_back(x);
  p.pos[1].push_back(y);
  p.pos[2].push_back(z);
  for (int d = 0; d < 3; ++d) p.vel[d].push_back(s.velocity[d]);
  p.mass.push_back(s.mass);
  p.density.push_back(s.density);
  p.phi0.push_back(s.phi0);
  for (auto& c : p.stress) c.push_back(0.0);
  p.clump.push_back(-1);
}

}  // namespace

std::size_t add_sphere(Particles& p, const std::array<double, 3>& c, double radius, double dx, const BodyState& s) {
  long n = long(std::floor(radius / dx));
  double r2 = (radius / dx) * (radius / dx) * (1 + 1e-12);  // points on the surface belong to it
  std::size_t before = p.size();
  for (long i = -n; i <= n; ++i)
    for (long j = -n; j <= n; ++j)
      for (long k = -n; k <= n; ++k)
        if (double(i * i + j * j + k * k) <= r2) push(p, c[0] + i * dx, c[1] + j * dx, c[2] + k * dx, s);
  return p.size() - before;
}

std::size_t add_box(Particles& p, const std::array<double, 3>& c, const std::array<double, 3>& size, double dx,
                    const BodyState& s) {
  long n[3];
  for (int d = 0; d < 3; ++d) n[d] = std::max(1L, std::lround(size[d] / dx));
  std::size_t before = p.size();
  for (long i = 0; i < n[0]; ++i)
    for (long j = 0; j < n[1]; ++j)
      for (long k = 0; k < n[2]; ++k)
        push(p, c[0] + (i - 0.5 * (n[0] - 1)) * dx, c[1] + (j - 0.5 * (n[1] - 1)) * dx,
             c[2] + (k - 0.5 * (n[2] - 1)) * dx, s);
  return p.size() - before;
}

std::size_t add_ring(Particles& p, const std::array<double, 3>& c, double r_in, double r_out, double thickness,
                     double dx, const BodyState& s) {
  long n = long(std::floor(r_out / dx));
  long nz = std::max(1L, std::lround(thickness / dx));
  std::size_t before = p.size();
  for (long i = -n; i <= n; ++i)
    for (long j = -n; j <= n; ++j) {
      double r = std::hypot(double(i), double(j)) * dx;
      if (r < r_in * (1 - 1e-12) || r > r_out * (1 + 1e-12)) continue;
      for (long k = 0; k < nz; ++k) push(p, c[0] + i * dx, c[1] + j * dx, c[2] + (k - 0.5 * (nz - 1)) * dx, s);
    }
  return p.size() - before;
}

Particles build_bodies(const Scene& scene) {
  const std::string geometry = scene.string("scene.geometry");
  const double dx = scene.real("lattice.spacing");
  const double h = scene.real("sph.smoothing_length");
  const double phi_i = scene.real("material.phi_i");
  const double rho_s = scene.real("material.rho_s");
  BodyState s;
  s.mass = phi_i * rho_s * dx * dx * dx;  // m = phi_i rho_s dx^3 (docs/model.md Sect. 5)
  s.density = phi_i * rho_s;
  s.phi0 = phi_i;

  auto smaller_than_spacing = [&](const std::string& key, double size) {
    if (size < dx)
      throw Error("key '" + key + "' (" + std::to_string(size) + " m) is smaller than lattice.spacing (" +
                      std::to_string(dx) + " m)",
                  scene.location_of({key, "lattice.spacing"}));
  };

  Particles p;
  if (geometry == "collision" || geometry == "sphere") {
    const double rt = scene.real("target.radius");
    smaller_than_spacing("target.radius", rt);
    add_sphere(p, {0, 0, 0}, rt, dx, s);
    if (geometry == "collision") {
      const double rp = scene.real("projectile.radius");
      const double b = scene.real("projectile.impact_parameter");
      smaller_than_spacing("projectile.radius", rp);
      if (b >= rt + rp)
        throw Error("projectile.impact_parameter must be below target.radius + projectile.radius (a miss)",
                    scene.location_of({"projectile.impact_parameter", "target.radius", "projectile.radius"}));
      // Surfaces start gap*h apart along x at the closest approach line;
      // with an offset b the centres are placed so the bodies still clear.
      const double gap = scene.real("projectile.gap") * h;
      const double x = -std::sqrt(std::pow(rt + rp + gap, 2) - b * b);
      BodyState sp = s;
      sp.body = 1;
      sp.velocity = {scene.real("projectile.velocity"), 0, 0};
      add_sphere(p, {x, b, 0}, rp, dx, sp);
    }
  } else if (geometry == "box") {
    const auto& size = scene.reals("box.size");
    const auto& v = scene.reals("box.velocity");
    if (size.size() != 3) throw Error("key 'box.size' must have 3 elements", scene.location("box.size"));
    if (v.size() != 3) throw Error("key 'box.velocity' must have 3 elements", scene.location("box.velocity"));
    for (double L : size) smaller_than_spacing("box.size", L);
    s.velocity = {v[0], v[1], v[2]};
    add_box(p, {0, 0, 0}, {size[0], size[1], size[2]}, dx, s);
    const double piston = scene.real("box.piston_speed");
    if (piston > 0) {
      // Layers one smoothing length thick at either end in x become pistons.
      if (!(size[0] > 2 * h)) throw Error("box.size[0] must exceed two smoothing lengths for pistons",
                                   scene.location_of({"box.size", "sph.smoothing_length", "box.piston_speed"}));
      for (std::size_t a = 0; a < p.size(); ++a) {
        if (p.pos[0][a] > 0.5 * size[0] - h) p.body[a] = 2, p.vel[0][a] = -piston, p.vel[1][a] = p.vel[2][a] = 0;
        else if (p.pos[0][a] < -0.5 * size[0] + h) p.body[a] = 3, p.vel[0][a] = p.vel[1][a] = p.vel[2][a] = 0;
      }
    }
  } else if (geometry == "rings") {
    const double ri = scene.real("rings.inner_radius"), ro = scene.real("rings.outer_radius");
    const double t = scene.real("rings.thickness"), v = scene.real("rings.velocity");
    if (!(ri < ro)) throw Error("rings.inner_radius must be below rings.outer_radius",
                             scene.location_of({"rings.inner_radius", "rings.outer_radius"}));
    smaller_than_spacing("rings.thickness", t);
    smaller_than_spacing("rings.outer_radius", ro - ri);
    const double x = ro + 0.5 * scene.real("projectile.gap") * h;
    BodyState a = s, b = s;
    a.velocity = {+v, 0, 0};
    b.body = 1;
    b.velocity = {-v, 0, 0};
    add_ring(p, {-x, 0, 0}, ri, ro, t, dx, a);
    add_ring(p, {+x, 0, 0}, ri, ro, t, dx, b);
  }
  const double noise = scene.real("lattice.velocity_noise");
  if (noise > 0) {
    // Each component N(0, noise^2/3): the rms speed is `noise`.
    Rng rng(std::uint64_t(scene.integer("clumps.seed")), 0x766e6f6973ull);
    for (std::size_t a = 0; a < p.size(); ++a)
      for (int d = 0; d < 3; ++d) p.vel[d][a] += noise / std::sqrt(3.0) * rng.normal();
  }
  return p;
}

double estimate_particles(const Scene& scene) {
  const std::string geometry = scene.string("scene.geometry");
  const double dx = scene.real("lattice.spacing");
  const double pi = 3.14159265358979323846;
  auto ball = [&](double r) { return 4.0 / 3.0 * pi * std::pow(r / dx + 0.5, 3); };
  if (geometry == "collision") return ball(scene.real("target.radius")) + ball(scene.real("projectile.radius"));
  if (geometry == "sphere") return ball(scene.real("target.radius"));
  if (geometry == "box") {
    double n = 1;
    for (double L : scene.reals("box.size")) n *= std::round(L / dx) + 1;
    return n;
  }
  if (geometry == "rings") {
    const double ri = scene.real("rings.inner_radius"), ro = scene.real("rings.outer_radius");
    return 2 * pi * (std::pow(ro / dx + 0.5, 2) - std::pow(std::max(ri / dx - 0.5, 0.0), 2)) *
           (scene.real("rings.thickness") / dx + 1);
  }
  return 0;
}

}  // namespace dustsph
