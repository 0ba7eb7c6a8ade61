#include "run.hpp"

#include <omp.h>

#include <csignal>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "error.hpp"
#include "fof.hpp"
#include "progress.hpp"
#include "scene.hpp"

namespace fs = std::filesystem;

namespace dustsph {
namespace {

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) { g_signal = sig; }

std::string stem_with(const std::string& output, const std::string& suffix) {
  fs::path p(output);
  return (p.parent_path() / (p.stem().string() + suffix)).string();
}

// The first particle holding a non-finite or impossible value, or -1.
std::int64_t first_bad(const Particles& p, std::string& quantity) {
  const std::size_t n = p.size();
  std::int64_t bad = -1;
  for (std::size_t a = 0; a < n && bad < 0; ++a) {
    bool ok = true;
    for (int d = 0; d < 3; ++d) {
      if (!std::isfinite(p.pos[d][a])) ok = false, quantity = "position";
      else if (!std::isfinite(p.vel[d][a])) ok = false, quantity = "velocity";
    }
    if (ok && !(std::isfinite(p.density[a]) && p.density[a] > 0)) ok = false, quantity = "density";
    for (int c = 0; c < 6 && ok; ++c)
      if (!std::isfinite(p.stress[c][a])) ok = false, quantity = "deviatoric stress";
    if (ok && !(std::isfinite(p.phi0[a]) && p.phi0[a] > 0)) ok = false, quantity = "reference filling factor";
    if (!ok) bad = std::int64_t(a);
  }
  return bad;
}

}  // namespace

RunParams RunParams::from(const Scene& s) {
  RunParams r;
  r.t_end = s.real("run.t_end");
  r.snapshots = s.reals("run.snapshots");
  r.checkpoint_interval = s.real("run.checkpoint_interval");
  r.stop_when_settled = s.boolean("run.stop_when_settled");
  r.census_interval = s.real("run.census_interval");
  r.settle_time = s.real("run.settle_time");
  r.settle_after = s.real("run.settle_after");
  r.log_interval = s.integer("run.log_interval");
  r.max_steps = s.integer("run.max_steps");
  r.linking_length = s.real("fof.linking_length");
  for (std::size_t i = 1; i < r.snapshots.size(); ++i)
    if (!(r.snapshots[i] > r.snapshots[i - 1]))
      throw Error("run.snapshots must be increasing", s.location("run.snapshots"));
  return r;
}

std::string Simulation::checkpoint_path(const std::string& o) { return stem_with(o, ".checkpoint.h5"); }
std::string Simulation::last_good_path(const std::string& o) { return stem_with(o, ".lastgood.h5"); }
std::string Simulation::snapshot_path(const std::string& o, std::int64_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, ".snap%03lld.h5", (long long)k);
  return stem_with(o, buf);
}

Simulation::Simulation(ParticleFile& pf, Integrator& integrator, const RunParams& rp, RunState state,
                       StateWriter writer, std::string output)
    : pf_(pf), integrator_(integrator), rp_(rp), state_(std::move(state)), write_(std::move(writer)),
      output_(std::move(output)) {}

LogRow Simulation::diagnostics(const StepResult& r) const {
  const Particles& p = pf_.particles;
  LogRow row;
  row.step = pf_.step;
  row.time = pf_.time;
  row.dt = r.dt;
  row.yielded = std::int64_t(r.yielded);
  row.density_min = p.density.empty() ? 0 : p.density[0];
  row.density_max = row.density_min;
  // Serial sums: the same bits for any thread count.
  for (std::size_t a = 0; a < p.size(); ++a) {
    double v2 = 0;
    for (int d = 0; d < 3; ++d) {
      row.momentum[d] += p.mass[a] * p.vel[d][a];
      v2 += p.vel[d][a] * p.vel[d][a];
    }
    row.kinetic_energy += 0.5 * p.mass[a] * v2;
    row.density_min = std::min(row.density_min, p.density[a]);
    row.density_max = std::max(row.density_max, p.density[a]);
  }
  row.elastic_energy = integrator_.solver().elastic_energy(p);
  row.work = integrator_.ledger();
  const double e0 = state_.log.empty() ? row.kinetic_energy + row.elastic_energy
                                       : state_.log.front().kinetic_energy + state_.log.front().elastic_energy;
  row.energy_residual = row.kinetic_energy + row.elastic_energy + row.work.total() - e0;
  row.energy_error = e0 > 0 ? row.energy_residual / e0 : 0.0;
  row.energy_error_integration = e0 > 0 ? (row.energy_residual - row.work.energy_discretisation) / e0 : 0.0;
  return row;
}

bool Simulation::census_settled() {
  const Particles& p = pf_.particles;
  std::vector<std::int64_t> frag = find_fragments(p.pos, p.mass, rp_.linking_length);
  CensusRow c;
  c.time = pf_.time;
  std::vector<std::int64_t> count;
  std::vector<double> mass;
  for (std::size_t a = 0; a < p.size(); ++a) {
    std::size_t f = std::size_t(frag[a]);
    if (f >= count.size()) count.resize(f + 1, 0), mass.resize(f + 1, 0.0);
    ++count[f];
    mass[f] += p.mass[a];
  }
  c.n_fragments = std::int64_t(count.size());
  c.n_largest = count.empty() ? 0 : count[0];
  c.n_second = count.size() > 1 ? count[1] : 0;
  c.m_largest = mass.empty() ? 0 : mass[0];
  for (auto k : count) c.n_single += (k == 1);
  bool same = !state_.census.empty() && state_.census.back().n_fragments == c.n_fragments &&
              state_.census.back().n_largest == c.n_largest && state_.census.back().n_second == c.n_second;
  if (!same) state_.settled_since = -1;
  else if (state_.settled_since < 0) state_.settled_since = state_.census.back().time;
  state_.census.push_back(c);
  // The census is taken from the start (its history is in /census), but the
  // stop waits for run.settle_after: pieces of a merged body can separate
  // after a long quiet spell (docs/outcome/threshold.md).
  return state_.settled_since >= 0 && pf_.time - state_.settled_since >= rp_.settle_time * (1 - 1e-12) &&
         pf_.time >= rp_.settle_after * (1 - 1e-12);
}

void Simulation::checkpoint() {
  state_.ledger = integrator_.ledger();
  write_(checkpoint_path(output_), pf_, state_);
}

RunState Simulation::run() {
  g_signal = 0;
  auto old_int = std::signal(SIGINT, on_signal);
  auto old_term = std::signal(SIGTERM, on_signal);
  struct Restore {
    decltype(old_int) i, t;
    ~Restore() { std::signal(SIGINT, i), std::signal(SIGTERM, t); }
  } restore{old_int, old_term};

  Particles last_good;
  double t_last_good = pf_.time;
  std::int64_t step_last_good = pf_.step;
  Progress progress("collide", pf_.time, rp_.t_end, rp_.quiet);
  const double wall0 = omp_get_wtime() - state_.wall_seconds;
  double wall_checkpoint = omp_get_wtime();
  const double t_eps = 1e-12 * rp_.t_end;
  if (state_.log.empty()) state_.log.push_back(diagnostics(StepResult{}));

  // The last good state is written with pf_'s header: its particles, time
  // and step are swapped in for the write, not copied, and swapped back.
  auto keep_last_good = [&](const std::string& what) {
    state_.ledger = integrator_.ledger();
    RunState s = state_;
    s.stop_reason = what;
    struct SwapIn {
      ParticleFile& pf;
      Particles& particles;
      double time;
      std::int64_t step;
      void swap() { std::swap(pf.particles, particles), std::swap(pf.time, time), std::swap(pf.step, step); }
      ~SwapIn() { swap(); }
    } in{pf_, last_good, t_last_good, step_last_good};
    in.swap();
    write_(last_good_path(output_), pf_, s);
  };

  StepResult r;
  std::int64_t steps_here = 0;
  while (pf_.time < rp_.t_end - t_eps) {
    if (rp_.max_steps > 0 && steps_here++ == rp_.max_steps) {
      state_.wall_seconds = omp_get_wtime() - wall0;
      checkpoint();
      throw PlannedStop("run.max_steps = " + std::to_string(rp_.max_steps) + " steps done, at t = " +
                            std::to_string(pf_.time) + " s of run.t_end = " + std::to_string(rp_.t_end) +
                            " s (step " + std::to_string(pf_.step) +
                            "); checkpoint written, rerun with --resume to continue",
                        checkpoint_path(output_));
    }
    if (g_signal) {
      state_.wall_seconds = omp_get_wtime() - wall0;
      checkpoint();
      const int sig = int(g_signal);
      throw Interrupted(sig,
                        std::string(sig == SIGINT ? "SIGINT" : "SIGTERM") + " at t = " + std::to_string(pf_.time) +
                            " s of run.t_end = " + std::to_string(rp_.t_end) + " s (step " +
                            std::to_string(pf_.step) + "); checkpoint written, rerun with --resume to continue",
                        checkpoint_path(output_));
    }
    double target = rp_.t_end;
    bool to_snapshot = false;
    if (state_.next_snapshot < std::int64_t(rp_.snapshots.size()) && rp_.snapshots[state_.next_snapshot] < target)
      target = rp_.snapshots[state_.next_snapshot], to_snapshot = true;
    last_good = pf_.particles;
    t_last_good = pf_.time, step_last_good = pf_.step;
    try {
      r = integrator_.step(pf_.particles, target - pf_.time);
    } catch (const StepCollapse& c) {
      keep_last_good(c.diagnosis);
      std::ostringstream at;
      at << "t = " << pf_.time << " s, step " << pf_.step << "; last good state in " << last_good_path(output_);
      throw Error(c.diagnosis, at.str());
    }
    // Land exactly on the target time when the step was cut to reach it.
    pf_.time = (r.dt == target - t_last_good) ? target : pf_.time + r.dt;
    ++pf_.step;
    state_.interactions += double(r.interactions);
    state_.seconds_search += r.seconds_search, state_.seconds_rates += r.seconds_rates;
    state_.seconds_update += r.seconds_update;

    std::string quantity;
    std::int64_t bad = first_bad(pf_.particles, quantity);
    if (bad >= 0) {
      std::ostringstream s;
      s << "non-finite " << quantity << " at particle id " << pf_.particles.id[bad] << " at t = " << pf_.time
        << " s (step " << pf_.step << ")";
      keep_last_good(s.str());
      throw Error(s.str(), "last good state in " + last_good_path(output_));
    }
    if (pf_.step % rp_.log_interval == 0) state_.log.push_back(diagnostics(r));
    if (to_snapshot && pf_.time == target) {
      state_.ledger = integrator_.ledger();
      write_(snapshot_path(output_, state_.next_snapshot), pf_, state_);
      ++state_.next_snapshot;
    }
    if (rp_.stop_when_settled && pf_.time >= state_.next_census - t_eps) {
      state_.next_census += rp_.census_interval;
      if (census_settled()) {
        state_.stop_reason = "settled: the fragment census did not change for run.settle_time";
        break;
      }
    }
    if (omp_get_wtime() - wall_checkpoint > rp_.checkpoint_interval) {
      state_.wall_seconds = omp_get_wtime() - wall0;
      checkpoint();
      wall_checkpoint = omp_get_wtime();
    }
    progress.update(pf_.time, pf_.step, r.dt);
  }
  if (state_.stop_reason.empty()) state_.stop_reason = "reached run.t_end";
  if (state_.log.back().step != pf_.step) state_.log.push_back(diagnostics(r));
  state_.ledger = integrator_.ledger();
  state_.wall_seconds = omp_get_wtime() - wall0;
  progress.finish(pf_.time, pf_.step);
  return state_;
}

namespace {
// The step log's, the census's and /run's contents as tables of members, one
// for the writer and the reader, so that the two cannot disagree.
template <class Row, class T>
struct Column {
  const char* name;
  const char* units;
  T Row::*member;
};
const Column<LogRow, std::int64_t> kLogInts[] = {{"step", "1", &LogRow::step}, {"n_yielded", "1", &LogRow::yielded}};
const Column<LogRow, double> kLogReals[] = {{"time", "s", &LogRow::time},
                                            {"dt", "s", &LogRow::dt},
                                            {"kinetic_energy", "J", &LogRow::kinetic_energy},
                                            {"density_min", "kg/m^3", &LogRow::density_min},
                                            {"density_max", "kg/m^3", &LogRow::density_max}};
const Column<CensusRow, double> kCensusReals[] = {{"time", "s", &CensusRow::time},
                                                  {"m_largest", "kg", &CensusRow::m_largest}};
const Column<CensusRow, std::int64_t> kCensusInts[] = {{"n_fragments", "1", &CensusRow::n_fragments},
                                                       {"n_largest", "1", &CensusRow::n_largest},
                                                       {"n_second", "1", &CensusRow::n_second},
                                                       {"n_single", "1", &CensusRow::n_single}};
// /run's numbers (stop_reason and next_snapshot beside them).
const Column<RunState, double> kRunReals[] = {
    {"next_census", "s", &RunState::next_census},       {"settled_since", "s", &RunState::settled_since},
    {"wall_seconds", "s", &RunState::wall_seconds},     {"seconds_search", "s", &RunState::seconds_search},
    {"seconds_rates", "s", &RunState::seconds_rates},   {"seconds_update", "s", &RunState::seconds_update},
    {"interactions", "1", &RunState::interactions}};

// The energy ledger's columns of the step log and their totals in /run
// (docs/collide.md, "The energy ledger"). `total` names the EnergyLedger
// field (null: a log column only).
struct LedgerColumn {
  const char* name;
  const char* units;
  double LogRow::*row;
  double EnergyLedger::*total;
};
double& field(LogRow& r, const LedgerColumn& c) { return c.total ? r.work.*c.total : r.*c.row; }
double field(const LogRow& r, const LedgerColumn& c) { return c.total ? r.work.*c.total : r.*c.row; }
const LedgerColumn kLedgerColumns[] = {
    {"elastic_energy", "J", &LogRow::elastic_energy, nullptr},
    {"work_viscosity", "J", nullptr, &EnergyLedger::work_viscosity},
    {"work_plastic_compaction", "J", nullptr, &EnergyLedger::work_compaction},
    {"work_plastic_tension", "J", nullptr, &EnergyLedger::work_tension},
    {"work_plastic_shear", "J", nullptr, &EnergyLedger::work_shear},
    {"work_shear_modulus", "J", nullptr, &EnergyLedger::work_modulus},
    {"work_artificial_stress", "J", nullptr, &EnergyLedger::work_art_stress},
    {"energy_residual", "J", &LogRow::energy_residual, nullptr},
    {"energy_error", "1", &LogRow::energy_error, nullptr},
    {"work_kinematic_bodies", "J", nullptr, &EnergyLedger::work_kinematic},
    {"energy_discretisation", "J", nullptr, &EnergyLedger::energy_discretisation},
    {"energy_error_integration", "1", &LogRow::energy_error_integration, nullptr},
};

template <class Row, class T, std::size_t N>
void write_columns(hid_t g, const std::vector<Row>& rows, const Column<Row, T> (&table)[N]) {
  std::vector<T> column(rows.size());
  for (const auto& c : table) {
    for (std::size_t i = 0; i < rows.size(); ++i) column[i] = rows[i].*c.member;
    h5::write(g, c.name, column, c.units);
  }
}
// Reads the table's datasets of `group` into rows, which must have their length.
template <class Row, class T, std::size_t N>
void read_columns(hid_t f, const std::string& group, std::vector<Row>& rows, const Column<Row, T> (&table)[N],
                  const std::string& path) {
  std::vector<T> column;
  for (const auto& c : table) {
    const std::string name = group + "/" + c.name;
    h5::read(f, name, column, path);
    if (column.size() != rows.size()) throw Error(name + " has another length than " + group + "/" + table[0].name, path);
    for (std::size_t i = 0; i < rows.size(); ++i) rows[i].*c.member = column[i];
  }
}
// The rows a group holds: the length of its dataset `name` (0 where it is
// missing; read_columns then reports the missing dataset).
std::size_t rows_of(hid_t f, const std::string& name) {
  const std::vector<hsize_t> dims = h5::shape(f, name);
  return dims.empty() ? 0 : dims[0];
}
}  // namespace

void write_run_state(hid_t file, const RunState& s, const std::string& physics) {
  h5::Handle g = h5::create_group(file, "log");
  const std::size_t n = s.log.size();
  std::vector<double> mom(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) mom[3 * i + d] = s.log[i].momentum[d];
  write_columns(g, s.log, kLogInts);
  write_columns(g, s.log, kLogReals);
  h5::write(g, "momentum", mom.data(), {n, 3}, "kg m/s");
  std::vector<double> column(n);
  for (const LedgerColumn& c : kLedgerColumns) {
    for (std::size_t i = 0; i < n; ++i) column[i] = field(s.log[i], c);
    h5::write(g, c.name, column, c.units);
  }

  h5::Handle c = h5::create_group(file, "census");
  write_columns(c, s.census, kCensusReals);
  write_columns(c, s.census, kCensusInts);

  h5::Handle run = h5::create_group(file, "run");
  h5::set_attr(run, "physics", physics);
  h5::set_attr(run, "stop_reason", s.stop_reason);
  h5::set_attr(run, "next_snapshot", s.next_snapshot);
  for (const auto& a : kRunReals) h5::set_attr(run, a.name, s.*a.member);
  for (const LedgerColumn& col : kLedgerColumns)
    if (col.total) h5::set_attr(run, col.name, s.ledger.*col.total);
}

RunState read_run_state(const std::string& path) {
  h5::Handle f = h5::open_read(path);
  RunState s;
  s.log.resize(rows_of(f, "/log/time"));
  read_columns(f, "/log", s.log, kLogReals, path);
  read_columns(f, "/log", s.log, kLogInts, path);
  std::vector<double> mom;
  h5::read(f, "/log/momentum", mom, path);
  if (mom.size() != 3 * s.log.size()) throw Error("/log/momentum has another length than /log/time", path);
  for (std::size_t i = 0; i < s.log.size(); ++i)
    for (int d = 0; d < 3; ++d) s.log[i].momentum[d] = mom[3 * i + d];
  std::vector<double> column;
  for (const LedgerColumn& c : kLedgerColumns) {
    h5::read(f, std::string("/log/") + c.name, column, path);
    if (column.size() != s.log.size()) throw Error(std::string("/log/") + c.name + " has another length than /log/time", path);
    for (std::size_t i = 0; i < column.size(); ++i) field(s.log[i], c) = column[i];
  }
  s.census.resize(rows_of(f, "/census/time"));
  read_columns(f, "/census", s.census, kCensusReals, path);
  read_columns(f, "/census", s.census, kCensusInts, path);
  h5::Handle run = h5::open_group(f, "/run", path);
  s.stop_reason = h5::get_attr_string(run, "stop_reason", path);
  s.next_snapshot = h5::get_attr_int(run, "next_snapshot", path);
  for (const auto& a : kRunReals) s.*a.member = h5::get_attr_double(run, a.name, path);
  for (const LedgerColumn& c : kLedgerColumns)
    if (c.total) s.ledger.*c.total = h5::get_attr_double(run, c.name, path);
  return s;
}

}  // namespace dustsph
