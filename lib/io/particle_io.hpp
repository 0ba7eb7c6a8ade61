// The particle file (docs/model.md Sect. 11; layout in docs/file-format.md):
// reading with validation, atomic writing, the XDMF sidecar.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "h5.hpp"
#include "particles.hpp"

namespace dustsph {

inline constexpr const char* kParticleFormat = "dustsph-particles";
inline constexpr std::int64_t kParticleFormatVersion = 1;

// One stage that touched this lineage.
struct Provenance {
  std::string tool, version, command_line, start_time, end_time;
  std::int64_t seed = -1;  // -1: the stage draws no random numbers
  std::int64_t threads = 1;
};

struct ParticleFile {
  Particles particles;
  double time = 0;               // simulated time [s]
  std::int64_t step = 0;         // integrator step
  double smoothing_length = 0;   // h [m]
  double lattice_spacing = 0;    // dx [m]
  std::string parameters;        // effective scene, TOML text
  std::vector<Provenance> provenance;
};

// Reads and validates: format and version, required datasets and their
// shapes, finite values, positive masses and densities, N > 0, unique ids.
ParticleFile read_particle_file(const std::string& path);

// Extra content a stage adds to its output (a log, a fragment catalogue).
using ExtraWriter = std::function<void(hid_t file)>;

// Writes `path` and its `.xmf` sidecar atomically: both go to temporary
// files beside the targets and are renamed at the end.
void write_particle_file(const std::string& path, const ParticleFile& pf, const ExtraWriter& extra = {});
// The same with `provenance` in place of pf.provenance (a stage's record
// appended without a copy of the particles).
void write_particle_file(const std::string& path, const ParticleFile& pf, const std::vector<Provenance>& provenance,
                         const ExtraWriter& extra = {});

// Before any work: refuses an existing output without --force and an output
// that is one of the inputs; checks that the folder is writable.
void check_output(const std::string& path, bool force, const std::vector<std::string>& inputs);

// Writes `path` atomically with `fill` producing the content at a temporary path.
void write_atomically(const std::string& path, const std::function<void(const std::string& tmp)>& fill);

std::string xdmf_path(const std::string& h5_path);

// The /provenance group: one subgroup a stage, "NNN_tool", in order.
void write_provenance(hid_t file, const std::vector<Provenance>& records);

}  // namespace dustsph
