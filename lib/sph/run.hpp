// Run control for collide: the time loop with its step log, snapshots,
// checkpoints (at wall-clock intervals and on SIGINT/SIGTERM), exact resume,
// the fragment census and its stop criterion, and the guards that stop a
// run with a diagnosis (non-finite values, a collapsing step) while keeping
// the last good state.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "integrator.hpp"
#include "particle_io.hpp"

namespace dustsph {

class Scene;

struct RunParams {
  double t_end = 0;
  std::vector<double> snapshots;
  double checkpoint_interval = 600;  // wall seconds
  bool stop_when_settled = false;
  double census_interval = 2e-3, settle_time = 0.05;
  double settle_after = 0;  // s: no settle stop before this time
  std::int64_t log_interval = 10;
  std::int64_t max_steps = 0;  // per invocation; 0: no limit
  double linking_length = 0;
  bool quiet = false;
  static RunParams from(const Scene& s);
};

// One row of the step log.
struct LogRow {
  std::int64_t step = 0;
  double time = 0, dt = 0, kinetic_energy = 0;
  double momentum[3] = {0, 0, 0};
  double density_min = 0, density_max = 0;
  std::int64_t yielded = 0;
  // The energy ledger (docs/collide.md): the elastic energy of the state, the
  // works since t = 0, and what they leave unaccounted,
  //   residual = E_kin + E_el + W_visc + W_compaction + W_tension + W_shear
  //              + W_modulus + W_art_stress - W_kinematic - (E_kin + E_el)(t = 0)   [J],
  // and as a fraction of the initial (E_kin + E_el) (0 when that is 0);
  // energy_error_integration is the same fraction of the residual less the
  // energy the semi-discrete equations created (work.energy_discretisation):
  // the time integration's share.
  double elastic_energy = 0;
  EnergyLedger work;
  double energy_residual = 0, energy_error = 0, energy_error_integration = 0;
};

// One fragment census (fof with the linking length on the current state).
struct CensusRow {
  double time = 0;
  std::int64_t n_fragments = 0, n_largest = 0, n_second = 0, n_single = 0;
  double m_largest = 0;
};

// Everything beyond the particles that a checkpoint must carry.
struct RunState {
  std::vector<LogRow> log;
  std::vector<CensusRow> census;
  std::int64_t next_snapshot = 0;
  double next_census = 0, settled_since = -1;
  double wall_seconds = 0, seconds_search = 0, seconds_rates = 0, seconds_update = 0;
  double interactions = 0;
  EnergyLedger ledger;  // the integrator's totals at this state
  std::string stop_reason;
};

void write_run_state(hid_t file, const RunState& s, const std::string& physics);
RunState read_run_state(const std::string& path);

// Writes a particle file with the run state (final output, snapshot, checkpoint).
using StateWriter = std::function<void(const std::string& path, const ParticleFile& pf, const RunState& s)>;

class Simulation {
 public:
  Simulation(ParticleFile& pf, Integrator& integrator, const RunParams& rp, RunState state, StateWriter writer,
             std::string output);
  // Runs to t_end (or until settled); returns the final run state.
  RunState run();

  static std::string checkpoint_path(const std::string& output);
  static std::string last_good_path(const std::string& output);
  static std::string snapshot_path(const std::string& output, std::int64_t index);

 private:
  LogRow diagnostics(const StepResult& r) const;
  bool census_settled();
  void checkpoint();
  ParticleFile& pf_;
  Integrator& integrator_;
  RunParams rp_;
  RunState state_;
  StateWriter write_;
  std::string output_;
};

}  // namespace dustsph
