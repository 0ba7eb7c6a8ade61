// The time integration (lib/sph/integrator.*, docs/model.md Sect. 4 "Time
// integration"): the leapfrog and Heun's scheme are second order on a
// harmonic oscillator, the leapfrog keeps its energy bounded, and the
// adaptive step dt = min(C h / max(signal, |v - v_cm|), F sqrt(h/|a|), dt_max)
// takes each of its bounds, the caller's limit, and stops below dt_min
// with a diagnosis naming the particle.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "integrator.hpp"
#include "solver.hpp"

using namespace dustsph;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Rates of a test: a = -omega^2 (x - x_rest) (a harmonic oscillator, omega2
// > 0) plus a fixed acceleration, and a fixed signal speed; rho and S
// do not change. Counts its evaluations.
class TestSolver : public Solver {
 public:
  TestSolver(double h, double omega2, double signal) : omega2_(omega2), signal_(signal) { params_.h = h; }
  std::vector<std::array<double, 3>> fixed_acc;  // per particle id (empty: none)
  int* evaluations = nullptr;
  void rates(const Particles& p, const CellGrid&, Rates& out) override {
    const std::size_t n = p.size();
    out.resize(n, false);
    for (std::size_t a = 0; a < n; ++a) {
      for (int d = 0; d < 3; ++d) {
        out.dvel[d][a] = -omega2_ * p.pos[d][a];
        if (!fixed_acc.empty()) out.dvel[d][a] += fixed_acc[p.id[a]][d];
      }
      out.drho[a] = 0;
      for (int c = 0; c < 6; ++c) out.dS[c][a] = 0;
      out.signal[a] = signal_;
    }
    out.interactions = 0;
    if (evaluations) ++*evaluations;
  }
  std::size_t commit(Particles&, StepLedger*) const override { return 0; }
  bool xsph() const override { return false; }
  std::string describe() const override { return "test rates"; }

 private:
  double omega2_, signal_;
};

Particles particles(std::size_t n) {
  Particles p;
  p.resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    p.id[a] = a, p.body[a] = 0, p.clump[a] = -1, p.mass[a] = 1, p.density[a] = 1, p.phi0[a] = 1;
    for (int d = 0; d < 3; ++d) p.pos[d][a] = p.vel[d][a] = 0;
    for (int c = 0; c < 6; ++c) p.stress[c][a] = 0;
  }
  return p;
}

// The oscillator x'' = -omega^2 x from x = 1, v = 0 for one period T with a
// fixed step T/steps (dt_max; the other limits far away): returns the error
// of the position and of the velocity at T (exact: x = 1, v = 0), and the
// largest relative energy error on the way.
struct OscillatorError {
  double x, v, energy;
};
OscillatorError oscillate(bool leapfrog, int steps, int periods = 1) {
  const double omega = 2 * M_PI, period = 1;
  auto solver = std::make_unique<TestSolver>(1.0, omega * omega, 1e-30);
  IntegratorParams ip;
  ip.leapfrog = leapfrog;
  ip.courant = ip.force_factor = 1e30;
  ip.dt_max = period / steps, ip.dt_min = 0;
  Integrator integrator(std::move(solver), ip);
  Particles p = particles(1);
  p.pos[0][0] = 1;
  const double e0 = 0.5 * omega * omega;
  double energy = 0;
  for (int i = 0; i < steps * periods; ++i) {
    StepResult r = integrator.step(p, kInf);
    EXPECT_EQ(r.dt, period / steps);
    EXPECT_EQ(r.evaluations, leapfrog ? (i == 0 ? 2u : 1u) : 2u);
    const double e = 0.5 * p.vel[0][0] * p.vel[0][0] + 0.5 * omega * omega * p.pos[0][0] * p.pos[0][0];
    energy = std::max(energy, std::abs(e / e0 - 1));
  }
  return {std::abs(p.pos[0][0] - 1), std::abs(p.vel[0][0]) / omega, energy};
}

}  // namespace

TEST(Integrator, LeapfrogIsSecondOrderOnAnOscillator) {
  // Halving the step quarters the error after one period (velocity Verlet:
  // a phase error of (omega dt)^2 / 24 per unit phase).
  for (int steps : {40, 80, 160}) {
    SCOPED_TRACE(steps);
    const OscillatorError e1 = oscillate(true, steps), e2 = oscillate(true, 2 * steps);
    const double err1 = std::hypot(e1.x, e1.v), err2 = std::hypot(e2.x, e2.v);
    EXPECT_GT(err1 / err2, 3.8);
    EXPECT_LT(err1 / err2, 4.2);
    // and its size: the phase lags by 2 pi (omega dt)^2 / 24 after one period
    const double dt = 1.0 / steps, lag = 2 * M_PI * std::pow(2 * M_PI * dt, 2) / 24;
    EXPECT_NEAR(err1, lag, 0.1 * lag);
  }
}

TEST(Integrator, HeunIsSecondOrderOnAnOscillator) {
  for (int steps : {40, 80, 160}) {
    SCOPED_TRACE(steps);
    const OscillatorError e1 = oscillate(false, steps), e2 = oscillate(false, 2 * steps);
    const double ratio = std::hypot(e1.x, e1.v) / std::hypot(e2.x, e2.v);
    EXPECT_GT(ratio, 3.6);
    EXPECT_LT(ratio, 4.4);
  }
}

TEST(Integrator, LeapfrogEnergyStaysBoundedOverManyPeriods) {
  // Symplectic: over 50 periods the energy error stays at its one-period
  // size, (omega dt)^2 / 4 at most (velocity Verlet on the oscillator:
  // x_n = cos(w n dt) with sin(w dt/2) = omega dt/2, so that
  // E_n/E_0 - 1 = -sin^2(w t_n) (omega dt)^2/4); Heun's grows period by period.
  const int steps = 40;
  const double bound = std::pow(2 * M_PI / steps, 2) / 4;
  const OscillatorError lf1 = oscillate(true, steps, 1), lf50 = oscillate(true, steps, 50);
  EXPECT_LT(lf1.energy, 1.01 * bound);
  EXPECT_LT(lf50.energy, 1.01 * bound);
  const OscillatorError h1 = oscillate(false, steps, 1), h50 = oscillate(false, steps, 50);
  EXPECT_GT(h50.energy, 10 * h1.energy);
}

namespace {

// One step of the integrator on `p` with the given rates; returns its dt.
double first_dt(Particles p, const IntegratorParams& ip, double h, double signal,
                std::vector<std::array<double, 3>> acc = {}, double dt_limit = kInf, bool leapfrog = true) {
  auto solver = std::make_unique<TestSolver>(h, 0.0, signal);
  solver->fixed_acc = std::move(acc);
  IntegratorParams q = ip;
  q.leapfrog = leapfrog;
  Integrator integrator(std::move(solver), q);
  return integrator.step(p, dt_limit).dt;
}

}  // namespace

TEST(Integrator, AdaptiveStepTakesEachOfItsBounds) {
  IntegratorParams ip;
  ip.courant = 0.3, ip.force_factor = 0.25, ip.dt_min = 1e-9, ip.dt_max = 1e-3;
  const double h = 0.01;
  for (bool leapfrog : {true, false}) {
    SCOPED_TRACE(leapfrog ? "leapfrog" : "heun");
    // At rest: the Courant limit C h / signal.
    Particles p = particles(3);
    for (std::size_t a = 0; a < 3; ++a) p.pos[0][a] = 0.003 * double(a);
    EXPECT_DOUBLE_EQ(first_dt(p, ip, h, 100.0, {}, kInf, leapfrog), 0.3 * h / 100.0);
    // A particle faster than the signal, relative to the centre of mass: the
    // displacement limit C h / |v_a - v_cm|. (v_cm = (30, 0, 0) m/s: the
    // uniform motion itself does not count.)
    for (std::size_t a = 0; a < 3; ++a) p.vel[0][a] = 30;
    p.vel[1][2] = 300, p.vel[1][0] = p.vel[1][1] = -150;
    EXPECT_DOUBLE_EQ(first_dt(p, ip, h, 100.0, {}, kInf, leapfrog), 0.3 * h / 300.0);
    for (std::size_t a = 0; a < 3; ++a) p.vel[1][a] = 0;
    EXPECT_DOUBLE_EQ(first_dt(p, ip, h, 100.0, {}, kInf, leapfrog), 0.3 * h / 100.0);
    // A large acceleration: the force limit F sqrt(h / |a|), |a| = 5e6 m/s^2
    // (1.1e-5 s, below the Courant limit's 3e-5 s).
    std::vector<std::array<double, 3>> acc(3, {0, 0, 0});
    acc[1] = {3e6, 0, -4e6};
    EXPECT_DOUBLE_EQ(first_dt(p, ip, h, 100.0, acc, kInf, leapfrog), 0.25 * std::sqrt(h / 5e6));
    // Slow everything: dt_max.
    EXPECT_DOUBLE_EQ(first_dt(particles(3), ip, h, 0.1, {}, kInf, leapfrog), 1e-3);
    // The caller's limit (the next snapshot or t_end) below all of them.
    EXPECT_DOUBLE_EQ(first_dt(p, ip, h, 100.0, {}, 1e-6, leapfrog), 1e-6);
  }
}

TEST(Integrator, StepBelowDtMinStopsWithTheLimitingParticle) {
  IntegratorParams ip;
  ip.courant = 0.3, ip.force_factor = 0.3, ip.dt_min = 1e-6, ip.dt_max = 1e-3;
  const double h = 0.01;
  Particles p = particles(4);
  for (std::size_t a = 0; a < 4; ++a) p.id[a] = 10 + a, p.pos[0][a] = 0.003 * double(a);
  // the force limit 0.3 sqrt(0.01 / 1e12) = 3e-8 s at particle id 12
  std::vector<std::array<double, 3>> acc(14, {0, 0, 0});
  acc[12] = {0, 1e12, 0};
  try {
    first_dt(p, ip, h, 100.0, acc);
    FAIL() << "no StepCollapse";
  } catch (const StepCollapse& c) {
    EXPECT_NE(c.diagnosis.find("force criterion at particle id 12"), std::string::npos) << c.diagnosis;
    EXPECT_NE(c.diagnosis.find("integrator.dt_min"), std::string::npos) << c.diagnosis;
  }
  // the Courant limit 0.3 * 0.01 / 1e4 = 3e-7 s (every particle alike: the first)
  try {
    first_dt(p, ip, h, 1e4);
    FAIL() << "no StepCollapse";
  } catch (const StepCollapse& c) {
    EXPECT_NE(c.diagnosis.find("Courant/displacement criterion at particle id 10"), std::string::npos)
        << c.diagnosis;
  }
  // just above dt_min: a step
  ip.dt_min = 2.9e-7;
  EXPECT_DOUBLE_EQ(first_dt(p, ip, h, 1e4), 3e-7);
}

TEST(Integrator, LeapfrogCarriesItsRatesOneEvaluationAStep) {
  // The leapfrog evaluates the rates once a step after the first (two), and
  // its carried rates restore into a fresh integrator that then continues
  // bit for bit.
  const double omega = 2 * M_PI;
  IntegratorParams ip;
  ip.courant = ip.force_factor = 1e30, ip.dt_max = 0.01, ip.dt_min = 0;
  int evals = 0;
  auto make = [&]() {
    auto s = std::make_unique<TestSolver>(1.0, omega * omega, 1e-30);
    s->evaluations = &evals;
    return std::make_unique<Integrator>(std::move(s), ip);
  };
  auto one = make();
  Particles p = particles(1);
  p.pos[0][0] = 1;
  for (int i = 0; i < 5; ++i) one->step(p, kInf);
  EXPECT_EQ(evals, 6);
  std::vector<std::pair<std::string, std::vector<double>>> saved;
  for (const auto& c : one->carried()) saved.emplace_back(c.name, *c.data);
  ASSERT_FALSE(saved.empty());
  Particles q = p;
  auto two = make();
  ASSERT_TRUE(two->restore_carried(saved, 1));
  evals = 0;
  for (int i = 0; i < 5; ++i) one->step(p, kInf), two->step(q, kInf);
  EXPECT_EQ(evals, 10);  // one each a step: the restored one does not start over
  EXPECT_EQ(p.pos[0][0], q.pos[0][0]);
  EXPECT_EQ(p.vel[0][0], q.vel[0][0]);
  // a missing array: nothing restored
  saved.pop_back();
  auto three = make();
  EXPECT_FALSE(three->restore_carried(saved, 1));
}
