// Run control (lib/sph/run.*): snapshots land on their times, a run stopped
// after run.max_steps leaves a checkpoint from which a resumed run ends in
// the same bits as an uninterrupted one, the fragment census stops a
// settled run after run.settle_time (not before run.settle_after), a
// non-finite value stops the run with the last good state, and the run state
// survives its HDF5 round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include <unistd.h>

#include "error.hpp"
#include "h5.hpp"
#include "integrator.hpp"
#include "particle_io.hpp"
#include "run.hpp"
#include "solver.hpp"

using namespace dustsph;

namespace {

// Rates of a test: the particles attract their mean position and are
// damped, a = -omega^2 (x - x_mean) - omega v / 4, when omega2 > 0, and move
// freely otherwise; from `nan_after` evaluations on, particle 0's
// acceleration is NaN. (The rates depend on v: the leapfrog's carried rates,
// evaluated on the predicted velocity, are not those of a fresh evaluation
// at the end-of-step state, so a resume that lost them would not give the
// same bits.)
class TestSolver : public Solver {
 public:
  TestSolver(double h, double omega2) : omega2_(omega2) { params_.h = h; }
  int nan_after = -1;
  void rates(const Particles& p, const CellGrid&, Rates& out) override {
    const std::size_t n = p.size();
    out.resize(n, false);
    double mean[3] = {0, 0, 0};
    for (std::size_t a = 0; a < n; ++a)
      for (int d = 0; d < 3; ++d) mean[d] += p.pos[d][a] / double(n);
    for (std::size_t a = 0; a < n; ++a) {
      for (int d = 0; d < 3; ++d)
        out.dvel[d][a] = -omega2_ * (p.pos[d][a] - mean[d]) - 0.25 * std::sqrt(omega2_) * p.vel[d][a];
      out.drho[a] = 0;
      for (int c = 0; c < 6; ++c) out.dS[c][a] = 0;
      out.signal[a] = 1.0;
    }
    if (nan_after >= 0 && evaluations_++ >= nan_after)
      for (std::size_t a = 0; a < n; ++a)
        if (p.id[a] == 0) out.dvel[0][a] = std::numeric_limits<double>::quiet_NaN();
  }
  std::size_t commit(Particles&, StepLedger*) const override { return 0; }
  bool xsph() const override { return false; }
  std::string describe() const override { return "test rates"; }

 private:
  double omega2_;
  int evaluations_ = 0;
};

// n particles on a line along x, `spacing` apart, with velocities v_x(a).
ParticleFile line(std::size_t n, double spacing, const std::vector<double>& vx) {
  ParticleFile pf;
  Particles& p = pf.particles;
  p.resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    p.id[a] = a, p.body[a] = 0, p.clump[a] = -1, p.mass[a] = 1, p.density[a] = 1, p.phi0[a] = 1;
    for (int d = 0; d < 3; ++d) p.pos[d][a] = p.vel[d][a] = 0;
    p.pos[0][a] = spacing * double(a), p.vel[0][a] = vx[a];
    p.pos[1][a] = 1e-3 * double(a * a % 3);  // not all on one line of the cells
    for (int c = 0; c < 6; ++c) p.stress[c][a] = 0;
  }
  pf.smoothing_length = 0.1;
  return pf;
}

IntegratorParams fixed_step(double dt) {
  IntegratorParams ip;
  ip.courant = ip.force_factor = 1e30, ip.dt_max = dt, ip.dt_min = 0;
  return ip;
}

RunParams quiet_run(double t_end) {
  RunParams rp;
  rp.t_end = t_end, rp.quiet = true, rp.checkpoint_interval = 1e9, rp.log_interval = 1, rp.linking_length = 0.1;
  return rp;
}

// What a run wrote, by path: the particle file, the run state and, for a
// checkpoint, the integrator's carried rates.
struct Written {
  ParticleFile pf;
  RunState state;
  std::vector<std::pair<std::string, std::vector<double>>> carried;
};
struct Recorder {
  std::map<std::string, Written> files;
  std::vector<std::string> order;
  StateWriter writer(const Integrator& integrator) {
    return [this, &integrator](const std::string& path, const ParticleFile& pf, const RunState& s) {
      Written w{pf, s, {}};
      for (const auto& c : integrator.carried()) w.carried.emplace_back(c.name, *c.data);
      files[path] = w;
      order.push_back(path);
    };
  }
};

std::vector<double> velocities() { return {0.3, -0.2, 0.5, -0.6, 0.0, 0.4}; }

}  // namespace

TEST(Run, SnapshotsLandOnTheirTimes) {
  ParticleFile pf = line(6, 0.05, velocities());
  Integrator integrator(std::make_unique<TestSolver>(0.1, 4.0), fixed_step(0.03));
  RunParams rp = quiet_run(1.0);
  rp.snapshots = {0.1, 0.5, 0.505};
  Recorder rec;
  Simulation sim(pf, integrator, rp, RunState{}, rec.writer(integrator), "out.h5");
  RunState s = sim.run();
  ASSERT_EQ(rec.order.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const std::string path = Simulation::snapshot_path("out.h5", k);
    ASSERT_EQ(rec.order[k], path);
    EXPECT_EQ(rec.files[path].pf.time, rp.snapshots[k]) << path;  // exactly, not within a step
  }
  EXPECT_EQ(Simulation::snapshot_path("dir/out.h5", 2), "dir/out.snap002.h5");
  EXPECT_EQ(pf.time, 1.0);
  EXPECT_EQ(s.stop_reason, "reached run.t_end");
  EXPECT_EQ(s.next_snapshot, 3);
  // 1 s at 0.03 s a step, the steps before the snapshots and t_end cut
  // short: 0.1 = 3 x 0.03 + 0.01, 0.5 = 0.1 + 13 x 0.03 + 0.01, 0.505 (one
  // step of 0.005), 1 = 0.505 + 16 x 0.03 + 0.015
  EXPECT_EQ(pf.step, 4 + 14 + 1 + 17);
  // the log: the initial row and one a step (log_interval 1)
  EXPECT_EQ(std::int64_t(s.log.size()), pf.step + 1);
  EXPECT_EQ(s.log.front().step, 0);
  EXPECT_EQ(s.log.back().time, 1.0);
}

TEST(Run, ResumeFromACheckpointEndsInTheSameBits) {
  const std::vector<double> v = velocities();
  // The uninterrupted run.
  ParticleFile whole = line(6, 0.05, v);
  Integrator i_whole(std::make_unique<TestSolver>(0.1, 4.0), fixed_step(0.013));
  Recorder r_whole;
  RunState s_whole = Simulation(whole, i_whole, quiet_run(0.5), RunState{}, r_whole.writer(i_whole), "w.h5").run();

  // Stopped after 7 steps: an error, and a checkpoint at step 7.
  ParticleFile part = line(6, 0.05, v);
  Integrator i_part(std::make_unique<TestSolver>(0.1, 4.0), fixed_step(0.013));
  RunParams rp = quiet_run(0.5);
  rp.max_steps = 7;
  Recorder r_part;
  try {
    Simulation(part, i_part, rp, RunState{}, r_part.writer(i_part), "p.h5").run();
    FAIL() << "no stop after run.max_steps";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("run.max_steps = 7"), std::string::npos) << e.what();
    EXPECT_EQ(e.where(), Simulation::checkpoint_path("p.h5"));
  }
  const std::string ckpt = Simulation::checkpoint_path("p.h5");
  EXPECT_EQ(ckpt, "p.checkpoint.h5");
  ASSERT_EQ(r_part.files.count(ckpt), 1u);
  Written w = r_part.files[ckpt];
  EXPECT_EQ(w.pf.step, 7);
  EXPECT_NEAR(w.pf.time, 7 * 0.013, 1e-15);
  EXPECT_EQ(w.state.log.size(), 8u);
  ASSERT_FALSE(w.carried.empty());  // the leapfrog's rates go with it

  // Resumed in a fresh integrator from what the checkpoint holds.
  Integrator i_resumed(std::make_unique<TestSolver>(0.1, 4.0), fixed_step(0.013));
  ASSERT_TRUE(i_resumed.restore_carried(w.carried, w.pf.particles.size()));
  ParticleFile resumed = w.pf;
  Recorder r_resumed;
  RunState s_resumed = Simulation(resumed, i_resumed, quiet_run(0.5), w.state, r_resumed.writer(i_resumed), "p.h5").run();
  EXPECT_EQ(resumed.step, whole.step);
  EXPECT_EQ(resumed.time, whole.time);
  for (std::size_t a = 0; a < 6; ++a)
    for (int d = 0; d < 3; ++d) {
      ASSERT_EQ(resumed.particles.pos[d][a], whole.particles.pos[d][a]);
      ASSERT_EQ(resumed.particles.vel[d][a], whole.particles.vel[d][a]);
    }
  ASSERT_EQ(s_resumed.log.size(), s_whole.log.size());
  for (std::size_t i = 0; i < s_whole.log.size(); ++i) {
    ASSERT_EQ(s_resumed.log[i].step, s_whole.log[i].step);
    ASSERT_EQ(s_resumed.log[i].kinetic_energy, s_whole.log[i].kinetic_energy);
  }
  // The particles moved: the comparison is not of a state at rest.
  double moved = 0;
  for (std::size_t a = 0; a < 6; ++a)
    moved = std::max(moved, std::abs(whole.particles.pos[0][a] - 0.05 * double(whole.particles.id[a])));
  EXPECT_GT(moved, 0.05);
}

TEST(Run, SettledCensusStopsTheRun) {
  // Six particles 0.05 m apart (linking length 0.1): one fragment, at rest,
  // so the census never changes. Steps of 0.01 s; a census after the first
  // step (t = 0.01 s) and then every census_interval = 0.02 s (t = 0.02,
  // 0.04, ...); the second agrees with the first, so the run is settled
  // since 0.01 s and stops at the first census at least settle_time = 0.1 s
  // later, t = 0.12 s (0.10 - 0.01 is short of it).
  {
    ParticleFile pf = line(6, 0.05, std::vector<double>(6, 0.0));
    Integrator integrator(std::make_unique<TestSolver>(0.1, 0.0), fixed_step(0.01));
    RunParams rp = quiet_run(1.0);
    rp.stop_when_settled = true, rp.census_interval = 0.02, rp.settle_time = 0.1;
    Recorder rec;
    RunState s = Simulation(pf, integrator, rp, RunState{}, rec.writer(integrator), "s.h5").run();
    EXPECT_EQ(s.stop_reason, "settled: the fragment census did not change for run.settle_time");
    EXPECT_NEAR(pf.time, 0.12, 1e-12);
    EXPECT_NEAR(s.settled_since, 0.01, 1e-12);
    ASSERT_EQ(s.census.size(), 7u);
    for (const CensusRow& c : s.census) {
      EXPECT_EQ(c.n_fragments, 1);
      EXPECT_EQ(c.n_largest, 6);
      EXPECT_EQ(c.m_largest, 6.0);
    }
  }
  // ... not before run.settle_after (0.3 s): the census at 0.3 s stops it.
  {
    ParticleFile pf = line(6, 0.05, std::vector<double>(6, 0.0));
    Integrator integrator(std::make_unique<TestSolver>(0.1, 0.0), fixed_step(0.01));
    RunParams rp = quiet_run(1.0);
    rp.stop_when_settled = true, rp.census_interval = 0.02, rp.settle_time = 0.1, rp.settle_after = 0.3;
    Recorder rec;
    RunState s = Simulation(pf, integrator, rp, RunState{}, rec.writer(integrator), "s.h5").run();
    EXPECT_NEAR(pf.time, 0.3, 1e-12);
  }
  // Two pieces drifting apart: the census changes when the gap passes the
  // linking length, and the settled clock starts again there. Particles 0-2
  // at rest, 3-5 leave at 1 m/s: the gap between particles 2 and 3,
  // sqrt((0.05 m + t 1 m/s)^2 + (1 mm)^2), passes 0.1 m just before
  // t = 0.05 s, which the census at 0.06 s sees (0.04 s: still one piece);
  // settled since 0.06 s, the run stops at the census of 0.16 s.
  {
    ParticleFile pf = line(6, 0.05, {0, 0, 0, 1, 1, 1});
    Integrator integrator(std::make_unique<TestSolver>(0.1, 0.0), fixed_step(0.01));
    RunParams rp = quiet_run(1.0);
    rp.stop_when_settled = true, rp.census_interval = 0.02, rp.settle_time = 0.1;
    Recorder rec;
    RunState s = Simulation(pf, integrator, rp, RunState{}, rec.writer(integrator), "s.h5").run();
    ASSERT_GE(s.census.size(), 4u);
    EXPECT_EQ(s.census.front().n_fragments, 1);
    EXPECT_EQ(s.census.back().n_fragments, 2);
    EXPECT_EQ(s.census.back().n_largest, 3);
    EXPECT_EQ(s.census.back().n_second, 3);
    std::size_t first_two = 0;
    while (s.census[first_two].n_fragments == 1) ++first_two;
    EXPECT_NEAR(s.census[first_two].time, 0.06, 1e-12);
    EXPECT_NEAR(s.settled_since, s.census[first_two].time, 1e-12);
    EXPECT_NEAR(pf.time, s.census[first_two].time + 0.1, 1e-12);
    EXPECT_EQ(s.stop_reason, "settled: the fragment census did not change for run.settle_time");
  }
  // Without run.stop_when_settled: to t_end, no census.
  {
    ParticleFile pf = line(6, 0.05, std::vector<double>(6, 0.0));
    Integrator integrator(std::make_unique<TestSolver>(0.1, 0.0), fixed_step(0.01));
    Recorder rec;
    RunState s = Simulation(pf, integrator, quiet_run(0.4), RunState{}, rec.writer(integrator), "s.h5").run();
    EXPECT_EQ(pf.time, 0.4);
    EXPECT_TRUE(s.census.empty());
    EXPECT_EQ(s.stop_reason, "reached run.t_end");
  }
}

TEST(Run, NonFiniteValueStopsWithTheLastGoodState) {
  ParticleFile pf = line(6, 0.05, velocities());
  auto solver = std::make_unique<TestSolver>(0.1, 4.0);
  solver->nan_after = 4;  // evaluations 0 (start), 1, 2, 3 fine: steps 1-3; step 4 goes bad
  Integrator integrator(std::move(solver), fixed_step(0.01));
  Recorder rec;
  try {
    Simulation(pf, integrator, quiet_run(1.0), RunState{}, rec.writer(integrator), "n.h5").run();
    FAIL() << "no stop on a NaN";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite velocity at particle id 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(step 4)"), std::string::npos) << e.what();
  }
  const std::string good = Simulation::last_good_path("n.h5");
  ASSERT_EQ(rec.files.count(good), 1u);
  const Written& w = rec.files[good];
  EXPECT_EQ(w.pf.step, 3);
  EXPECT_NEAR(w.pf.time, 0.03, 1e-15);
  for (std::size_t a = 0; a < 6; ++a)
    for (int d = 0; d < 3; ++d) EXPECT_TRUE(std::isfinite(w.pf.particles.vel[d][a]));
  EXPECT_NE(w.state.stop_reason.find("non-finite velocity"), std::string::npos);
}

TEST(Run, RunStateSurvivesTheFile) {
  RunState s;
  for (int i = 0; i < 3; ++i) {
    LogRow r;
    r.step = 10 * i, r.time = 0.1 * i + 1e-17, r.dt = 1e-5 / (i + 1), r.kinetic_energy = 2.5 + i;
    r.momentum[0] = -1.0 / 3, r.momentum[1] = i, r.momentum[2] = 1e-300;
    r.density_min = 690 + i, r.density_max = 1000.0 / 3, r.yielded = 7 * i;
    s.log.push_back(r);
    s.census.push_back({0.02 * i, 1 + i, 100 - i, i, 2 * i, 3.5 - i});
  }
  s.next_snapshot = 2, s.next_census = 0.06, s.settled_since = 0.04, s.wall_seconds = 12.5;
  s.seconds_search = 1.25, s.seconds_rates = 8.5, s.seconds_update = 0.75, s.interactions = 1.5e9;
  s.stop_reason = "reached run.t_end";
  const std::string path =
      (std::filesystem::temp_directory_path() / ("dustsph_test_run_state_" + std::to_string(::getpid()) + ".h5")).string();
  ParticleFile pf = line(2, 0.05, {0, 0});
  pf.lattice_spacing = 0.05;
  write_particle_file(path, pf, [&](hid_t f) { write_run_state(f, s, "test rates"); });
  const RunState t = read_run_state(path);
  std::filesystem::remove(path);
  std::filesystem::remove(std::filesystem::path(path).replace_extension(".xmf"));
  ASSERT_EQ(t.log.size(), 3u);
  ASSERT_EQ(t.census.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const LogRow &a = s.log[i], &b = t.log[i];
    EXPECT_EQ(a.step, b.step); EXPECT_EQ(a.time, b.time); EXPECT_EQ(a.dt, b.dt);
    EXPECT_EQ(a.kinetic_energy, b.kinetic_energy); EXPECT_EQ(a.yielded, b.yielded);
    for (int d = 0; d < 3; ++d) EXPECT_EQ(a.momentum[d], b.momentum[d]);
    EXPECT_EQ(a.density_min, b.density_min); EXPECT_EQ(a.density_max, b.density_max);
    const CensusRow &c = s.census[i], &e = t.census[i];
    EXPECT_EQ(c.time, e.time); EXPECT_EQ(c.n_fragments, e.n_fragments); EXPECT_EQ(c.n_largest, e.n_largest);
    EXPECT_EQ(c.n_second, e.n_second); EXPECT_EQ(c.n_single, e.n_single); EXPECT_EQ(c.m_largest, e.m_largest);
  }
  EXPECT_EQ(t.next_snapshot, 2); EXPECT_EQ(t.next_census, 0.06); EXPECT_EQ(t.settled_since, 0.04);
  EXPECT_EQ(t.wall_seconds, 12.5); EXPECT_EQ(t.seconds_search, 1.25); EXPECT_EQ(t.seconds_rates, 8.5);
  EXPECT_EQ(t.seconds_update, 0.75); EXPECT_EQ(t.interactions, 1.5e9);
  EXPECT_EQ(t.stop_reason, "reached run.t_end");
}
