#include "stages.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "error.hpp"
#include "h5.hpp"

namespace dustsph {
namespace {

struct Ownership {
  const char* prefix;  // a key, or a section ending in '.'
  std::string owner, readers;
};

// Exact keys first, then sections: the first match wins.
const std::vector<Ownership>& ownership() {
  static const std::vector<Ownership> table = {
      {"lattice.spacing", "mkgrid", "mkgrid; later stages read the file's"},
      {"lattice.velocity_noise", "mkgrid", "mkgrid"},
      {"projectile.velocity", "mkgrid", "mkgrid, fourpop (its label v0)"},
      {"projectile.gap", "mkgrid", "mkgrid"},
      {"material.phi_i", "mkgrid", "mkgrid, collide (checks)"},
      {"material.rho_s", "mkgrid", "mkgrid, seedclumps, collide, fof"},
      {"material.phi_min", "collide", "seedclumps (clump range), collide"},
      {"material.phi_max", "collide", "seedclumps (clump range), collide"},
      {"clumps.sigma", "seedclumps", "seedclumps, fourpop (its label phi_sigma)"},
      {"clumps.seed", "seedclumps", "mkgrid (lattice.velocity_noise), seedclumps"},
      {"sph.smoothing_length", "collide", "mkgrid (projectile.gap, pistons), collide"},
      {"run.t_end", "collide", "collide; fof, fourpop (intermediate or final)"},
      {"fof.linking_length", "fof", "collide (census), fof"},
      {"scene.", "mkgrid", "mkgrid"},
      {"target.", "mkgrid", "mkgrid"},
      {"projectile.", "mkgrid", "mkgrid"},
      {"box.", "mkgrid", "mkgrid"},
      {"rings.", "mkgrid", "mkgrid"},
      {"clumps.", "seedclumps", "seedclumps"},
      {"material.", "collide", "collide"},
      {"sph.", "collide", "collide"},
      {"integrator.", "collide", "collide"},
      {"run.", "collide", "collide"},
      {"fof.", "fof", "fof"},
  };
  return table;
}

const Ownership& find(const std::string& key) {
  for (const auto& o : ownership()) {
    std::string p = o.prefix;
    if (p.back() == '.' ? key.rfind(p, 0) == 0 : key == p) return o;
  }
  // A key of a section not listed above is a physics or run key: collide's
  // (list it above when it describes the particle file).
  static const Ownership physics{"", "collide", "collide"};
  return physics;
}

std::string g(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

const std::vector<std::string>& stage_names() {
  static const std::vector<std::string> names = {"mkgrid", "seedclumps", "collide", "fof", "fourpop"};
  return names;
}

int stage_index(const std::string& tool) {
  const auto& n = stage_names();
  auto it = std::find(n.begin(), n.end(), tool);
  return it == n.end() ? -1 : int(it - n.begin());
}

const std::string& key_owner(const std::string& key) { return find(key).owner; }
const std::string& key_readers(const std::string& key) { return find(key).readers; }

void check_owned_keys(const Scene& effective, const Scene& stored, const std::string& tool,
                      const std::string& input) {
  const int here = stage_index(tool);
  if (here < 0) return;
  struct Clash {
    std::string key, owner, stored, wanted, at;
  };
  std::vector<Clash> clashes;
  for (const auto& k : Scene::keys()) {
    const std::string name = k.name;
    const std::string& owner = key_owner(name);
    if (stage_index(owner) >= here) continue;
    const Source src = effective.source(name);
    if (src != Source::Config && src != Source::Set) continue;
    if (effective.literal(name) == stored.literal(name)) continue;
    clashes.push_back({name, owner, stored.literal(name), effective.literal(name), effective.location(name)});
  }
  if (clashes.empty()) return;
  const Clash& c = clashes.front();
  std::string what = "key '" + c.key + "' describes the particles of " + input + " and belongs to " + c.owner +
                     ", an earlier stage (" + c.stored + " in the file, " + c.wanted + " asked): " + tool +
                     " reads it from the file and cannot change it";
  if (clashes.size() > 1) {
    what += "; also ";
    for (std::size_t i = 1; i < clashes.size(); ++i)
      what += (i > 1 ? ", " : "") + clashes[i].key + " (" + clashes[i].owner + ": " + clashes[i].stored + " there, " +
              clashes[i].wanted + " at " + clashes[i].at + ")";
  }
  what += clashes.size() > 1 ? "; to change them, make a new file with the stage that owns each (or leave them out)"
                              : "; to change it, make a new file with " + c.owner + " (or leave the key out)";
  throw Error(what, c.at);
}

std::size_t lattice_neighbours(double h, double dx) {
  if (!(h > 0 && dx > 0)) return 0;
  const double r = h / dx;
  if (r > 1000) return std::size_t(-1);  // far more than any check needs
  const long n = long(std::floor(r));
  std::size_t count = 0;
  for (long i = -n; i <= n; ++i)
    for (long j = -n; j <= n; ++j)
      for (long k = -n; k <= n; ++k) {
        const double d2 = double(i * i + j * j + k * k);
        if (d2 > 0 && d2 < r * r) ++count;
      }
  return count;
}

void check_resolution(const Scene& scene, double h, double dx) {
  const std::size_t n = lattice_neighbours(h, dx);
  if (n >= kMinNeighbours) return;
  std::ostringstream s;
  s << "sph.smoothing_length = " << g(h) << " m on a lattice of spacing " << g(dx) << " m (h/dx = " << g(h / dx)
    << ") gives a particle in the bulk " << n << " neighbours; SPH needs about " << kMinNeighbours
    << " or more, which takes h > 2 dx = " << g(2 * dx) << " m";
  throw Error(s.str(), scene.location_of({"lattice.spacing", "sph.smoothing_length"}));
}

void check_filling_factors(const Scene& scene) {
  if (scene.string("material.model") != "porous") return;
  const double lo = scene.real("material.phi_min"), hi = scene.real("material.phi_max");
  const double eps = scene.real("material.epsilon"), phi_i = scene.real("material.phi_i");
  if (!(lo < hi))
    throw Error("material.phi_min = " + g(lo) + " must be below material.phi_max = " + g(hi) +
                    " (Sigma(phi) of the porosity model rises from phi_min to phi_max)",
                scene.location_of({"material.phi_min", "material.phi_max"}));
  if (!(lo + eps < hi))
    throw Error("material.phi_min + material.epsilon = " + g(lo + eps) + " must be below material.phi_max = " + g(hi),
                scene.location_of({"material.phi_min", "material.epsilon", "material.phi_max"}));
  if (!(phi_i > lo + eps && phi_i < hi))
    throw Error("material.phi_i = " + g(phi_i) + " must lie in (phi_min + epsilon, phi_max) = (" + g(lo + eps) +
                    ", " + g(hi) + "), where the porosity model's compressive strength Sigma(phi) is defined",
                scene.location_of({"material.phi_i", "material.phi_min", "material.epsilon", "material.phi_max"}));
}

std::string RunStage::describe() const {
  std::ostringstream s;
  if (state == "final")
    s << "final, t = " << time << " s" << (stop_reason.empty() ? "" : " (" + stop_reason + ")");
  else if (state == "intermediate")
    s << "intermediate, t = " << time << " s of t_end = " << t_end << " s: the run has not ended";
  else
    s << "initial, t = " << time << " s: not collided";
  return s.str();
}

RunStage run_stage(const std::string& path, double time, const std::vector<std::string>& lineage,
                   const Scene& scene) {
  RunStage r;
  r.time = time;
  r.t_end = scene.real("run.t_end");
  h5::Handle f = h5::open_read(path);
  auto final_reason = [](const std::string& why) {
    return why.rfind("reached run.t_end", 0) == 0 || why.rfind("settled", 0) == 0;
  };
  if (h5::exists(f, "/fragments") && h5::has_attr(h5::open_group(f, "/fragments", path), "run_state")) {
    h5::Handle g = h5::open_group(f, "/fragments", path);
    r.state = h5::get_attr_string(g, "run_state", path);
    if (h5::has_attr(g, "stop_reason")) r.stop_reason = h5::get_attr_string(g, "stop_reason", path);
    return r;
  }
  if (h5::exists(f, "/run")) {
    // collide's own files: the final output names why it stopped; a
    // checkpoint or snapshot has no reason yet, a last good state the
    // diagnosis that stopped the run.
    r.stop_reason = h5::get_attr_string(h5::open_group(f, "/run", path), "stop_reason", path);
    r.state = final_reason(r.stop_reason) ? "final" : "intermediate";
    return r;
  }
  const bool collided = std::find(lineage.begin(), lineage.end(), "collide") != lineage.end();
  if (!collided) r.state = "initial";
  else r.state = time >= r.t_end * (1 - 1e-12) ? "final" : "intermediate";
  return r;
}

double machine_memory_bytes() {
  double bytes = double(::sysconf(_SC_PHYS_PAGES)) * double(::sysconf(_SC_PAGE_SIZE));
  // A container's limit (cgroup v2, then v1) when it is the smaller.
  for (const char* path : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream in(path);
    double limit = 0;
    if (in >> limit && limit > 0 && limit < bytes) bytes = limit;
  }
  return bytes;
}

}  // namespace dustsph
