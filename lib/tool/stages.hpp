// Which stage owns which scene key, and the checks that keep a later stage
// from contradicting the particle file it reads (docs/scenes.md, "Which
// stage owns a key"): a key that describes the particles (the lattice, the
// bodies, the clumps, the material's phi_i and rho_s) belongs to the stage
// that made them; a later stage reads it from the file and refuses a
// different value. Also the consistency checks that involve several keys
// and are made before any work: the neighbours a smoothing length gives on
// the lattice, the filling factors against the porosity model's range.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "scene.hpp"

namespace dustsph {

// The stages in pipeline order; a tool that is none of them is -1.
int stage_index(const std::string& tool);
const std::vector<std::string>& stage_names();

// The stage that owns `key` (mkgrid, seedclumps, collide or fof), and the
// tools that read it, for --list-keys.
const std::string& key_owner(const std::string& key);
const std::string& key_readers(const std::string& key);

// Refuses a value of a key owned by an earlier stage than `tool` that the
// scene file or --set gives and that differs from the value stored in the
// input (`stored`: the input's parameters alone). The error names the key,
// the owning stage, both values and where the new one came from.
void check_owned_keys(const Scene& effective, const Scene& stored, const std::string& tool,
                      const std::string& input);

// The number of other sites of a simple cubic lattice of spacing dx closer
// than h to a site: the neighbours of a particle in the bulk.
std::size_t lattice_neighbours(double h, double dx);
inline constexpr std::size_t kMinNeighbours = 30;
// Refuses a smoothing length that gives fewer than kMinNeighbours.
void check_resolution(const Scene& scene, double h, double dx);
// Porous model: phi_min + epsilon < phi_max and phi_i inside
// (phi_min + epsilon, phi_max), where Sigma(phi) is defined.
void check_filling_factors(const Scene& scene);

// How far the run of a particle file got: "initial" (no collide in its
// lineage), "intermediate" (a checkpoint, a snapshot, a last good state,
// or a fof output of one) or "final" (collide reached run.t_end or the
// settle stop). fof stores it in /fragments (attribute run_state).
struct RunStage {
  std::string state;
  double time = 0, t_end = 0;
  std::string stop_reason;
  // "intermediate, t = 0.004 s of t_end = 0.1 s: the run has not ended"
  std::string describe() const;
};
RunStage run_stage(const std::string& path, double time, const std::vector<std::string>& lineage,
                   const Scene& scene);

// The memory this machine offers a process (physical memory, or a smaller
// cgroup limit), in bytes.
double machine_memory_bytes();

}  // namespace dustsph
