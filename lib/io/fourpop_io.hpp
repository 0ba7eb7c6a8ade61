// The four-population result as a file of its own ("dustsph-fourpop",
// version 1) and as text rows of the paper's Tables 2 and 3 (layouts in
// docs/fof-fourpop.md).
#pragma once
#include <string>
#include <vector>

#include "fourpop.hpp"
#include "particle_io.hpp"
#include "power_law_fit.hpp"

namespace dustsph {

inline constexpr const char* kFourpopFormat = "dustsph-fourpop";
inline constexpr std::int64_t kFourpopFormatVersion = 1;

struct FourpopResult {
  std::string source;        // the particle file analysed
  double time = 0;           // its simulated time [s]
  std::int64_t step = 0;
  std::int64_t n_particles = 0, n_fragments = 0;
  double phi_sigma = 0;      // clumps.sigma
  double v0 = 0;             // projectile.velocity [m/s]
  std::string state;         // initial, intermediate or final (stages.hpp)
  double t_end = 0;          // run.t_end of the data [s]
  CollisionMasses masses;
  FourPopulations populations;
  PowerLawFit fit;
  Outcome outcome;
  std::string parameters;    // effective scene, TOML
  std::vector<Provenance> provenance;
};

// Writes `path` atomically.
void write_fourpop_file(const std::string& path, const FourpopResult& r);

// The stdout text: for each table a header line starting "#table2" /
// "#table3" and a data line starting "table2" / "table3", then one line
// "outcome<TAB>class<TAB>reason". Tab-separated, newline-terminated.
std::string format_tables(const FourpopResult& r);

}  // namespace dustsph
