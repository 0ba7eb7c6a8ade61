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

  auto keep_last_good = [&](const std::string& what) {
    state_.ledger = integrator_.ledger();
    ParticleFile good = pf_;
    good.particles = last_good;
    good.time = t_last_good;
    good.step = step_last_good;
    RunState s = state_;
    s.stop_reason = what;
    write_(last_good_path(output_), good, s);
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
// The energy ledger's columns of the step log and their totals in /run
// (docs/collide.md, "The energy ledger"): one table for the writer and the
// reader. `total` names the EnergyLedger field (null: a log column only).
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
};
}  // namespace

void write_run_state(hid_t file, const RunState& s, const std::string& physics) {
  h5::Handle g = h5::create_group(file, "log");
  const std::size_t n = s.log.size();
  std::vector<std::int64_t> step(n), yielded(n);
  std::vector<double> time(n), dt(n), ke(n), mom(3 * n), rmin(n), rmax(n);
  for (std::size_t i = 0; i < n; ++i) {
    const LogRow& r = s.log[i];
    step[i] = r.step, yielded[i] = r.yielded, time[i] = r.time, dt[i] = r.dt, ke[i] = r.kinetic_energy;
    for (int d = 0; d < 3; ++d) mom[3 * i + d] = r.momentum[d];
    rmin[i] = r.density_min, rmax[i] = r.density_max;
  }
  h5::write(g, "step", step, "1");
  h5::write(g, "time", time, "s");
  h5::write(g, "dt", dt, "s");
  h5::write(g, "kinetic_energy", ke, "J");
  h5::write(g, "momentum", mom.data(), {n, 3}, "kg m/s");
  h5::write(g, "density_min", rmin, "kg/m^3");
  h5::write(g, "density_max", rmax, "kg/m^3");
  h5::write(g, "n_yielded", yielded, "1");
  std::vector<double> column(n);
  for (const LedgerColumn& c : kLedgerColumns) {
    for (std::size_t i = 0; i < n; ++i) column[i] = field(s.log[i], c);
    h5::write(g, c.name, column, c.units);
  }

  h5::Handle c = h5::create_group(file, "census");
  const std::size_t m = s.census.size();
  std::vector<double> ct(m), ml(m);
  std::vector<std::int64_t> nf(m), nl(m), ns(m), n1(m);
  for (std::size_t i = 0; i < m; ++i) {
    const CensusRow& r = s.census[i];
    ct[i] = r.time, ml[i] = r.m_largest, nf[i] = r.n_fragments, nl[i] = r.n_largest, ns[i] = r.n_second;
    n1[i] = r.n_single;
  }
  h5::write(c, "time", ct, "s");
  h5::write(c, "n_fragments", nf, "1");
  h5::write(c, "n_largest", nl, "1");
  h5::write(c, "n_second", ns, "1");
  h5::write(c, "n_single", n1, "1");
  h5::write(c, "m_largest", ml, "kg");

  h5::Handle run = h5::create_group(file, "run");
  h5::set_attr(run, "physics", physics);
  h5::set_attr(run, "stop_reason", s.stop_reason);
  h5::set_attr(run, "next_snapshot", s.next_snapshot);
  h5::set_attr(run, "next_census", s.next_census);
  h5::set_attr(run, "settled_since", s.settled_since);
  h5::set_attr(run, "wall_seconds", s.wall_seconds);
  h5::set_attr(run, "seconds_search", s.seconds_search);
  h5::set_attr(run, "seconds_rates", s.seconds_rates);
  h5::set_attr(run, "seconds_update", s.seconds_update);
  h5::set_attr(run, "interactions", s.interactions);
  for (const LedgerColumn& col : kLedgerColumns)
    if (col.total) h5::set_attr(run, col.name, s.ledger.*col.total);
}

RunState read_run_state(const std::string& path) {
  h5::Handle f = h5::open_read(path);
  RunState s;
  std::vector<std::int64_t> step, yielded;
  std::vector<double> time, dt, ke, mom, rmin, rmax;
  h5::read(f, "/log/step", step, path);
  h5::read(f, "/log/n_yielded", yielded, path);
  h5::read(f, "/log/time", time, path);
  h5::read(f, "/log/dt", dt, path);
  h5::read(f, "/log/kinetic_energy", ke, path);
  h5::read(f, "/log/momentum", mom, path);
  h5::read(f, "/log/density_min", rmin, path);
  h5::read(f, "/log/density_max", rmax, path);
  for (std::size_t i = 0; i < step.size(); ++i) {
    LogRow r;
    r.step = step[i], r.yielded = yielded[i], r.time = time[i], r.dt = dt[i], r.kinetic_energy = ke[i];
    for (int d = 0; d < 3; ++d) r.momentum[d] = mom[3 * i + d];
    r.density_min = rmin[i], r.density_max = rmax[i];
    s.log.push_back(r);
  }
  std::vector<double> column;
  for (const LedgerColumn& c : kLedgerColumns) {
    h5::read(f, std::string("/log/") + c.name, column, path);
    if (column.size() != s.log.size()) throw Error(std::string("/log/") + c.name + " has another length than /log/step", path);
    for (std::size_t i = 0; i < column.size(); ++i) field(s.log[i], c) = column[i];
  }
  std::vector<double> ct, ml;
  std::vector<std::int64_t> nf, nl, ns, n1;
  h5::read(f, "/census/time", ct, path);
  h5::read(f, "/census/m_largest", ml, path);
  h5::read(f, "/census/n_fragments", nf, path);
  h5::read(f, "/census/n_largest", nl, path);
  h5::read(f, "/census/n_second", ns, path);
  h5::read(f, "/census/n_single", n1, path);
  for (std::size_t i = 0; i < ct.size(); ++i) s.census.push_back({ct[i], nf[i], nl[i], ns[i], n1[i], ml[i]});
  h5::Handle run = h5::open_group(f, "/run", path);
  s.stop_reason = h5::get_attr_string(run, "stop_reason", path);
  s.next_snapshot = h5::get_attr_int(run, "next_snapshot", path);
  s.next_census = h5::get_attr_double(run, "next_census", path);
  s.settled_since = h5::get_attr_double(run, "settled_since", path);
  s.wall_seconds = h5::get_attr_double(run, "wall_seconds", path);
  s.seconds_search = h5::get_attr_double(run, "seconds_search", path);
  s.seconds_rates = h5::get_attr_double(run, "seconds_rates", path);
  s.seconds_update = h5::get_attr_double(run, "seconds_update", path);
  s.interactions = h5::get_attr_double(run, "interactions", path);
  for (const LedgerColumn& c : kLedgerColumns)
    if (c.total) s.ledger.*c.total = h5::get_attr_double(run, c.name, path);
  return s;
}

}  // namespace dustsph
