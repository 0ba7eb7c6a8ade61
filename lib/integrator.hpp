// Second-order time integration (MODEL.md Sect. 4): Heun's predictor-
// corrector with an adaptive step,
//   dt = min_a( C h / max(signal_a, |v_a - v_cm|) , F sqrt(h / |a_a|) ),
//   dt <= dt_max,
// chosen from the rates at the start of the step. The plastic state is
// committed once per step on the end-of-step state (MODEL.md Sect. 2, choice;
// integrator.plastic_update = "stage" commits after the predictor too).
// The particles are re-sorted by cell at the start of every step.
#pragma once
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "cell_grid.hpp"
#include "solver.hpp"

namespace dustsph {

struct IntegratorParams {
  double courant = 0.3, force_factor = 0.3;
  double dt_min = 1e-9, dt_max = 1e-3;
  std::vector<int> kinematic_bodies;  // move at constant velocity, state frozen
  bool plastic_each_stage = false;    // also commit the plastic state after the predictor
  static IntegratorParams from(const Scene& scene);  // the integrator.* and run.kinematic_bodies keys
};

struct StepResult {
  double dt = 0;
  std::size_t yielded = 0;          // particles that yielded plastically
  std::size_t interactions = 0;     // pair interactions over both stages
  double seconds_search = 0, seconds_rates = 0, seconds_update = 0;
};

// Thrown when the step falls below dt_min: names the limiting particle.
struct StepCollapse {
  std::string diagnosis;
};

class Integrator {
 public:
  Integrator(std::unique_ptr<Solver> solver, const IntegratorParams& ip);
  // One step of at most `dt_limit`; throws StepCollapse.
  StepResult step(Particles& p, double dt_limit);
  const Solver& solver() const { return *solver_; }

 private:
  double choose_dt(const Particles& p, const Rates& k, double dt_limit) const;
  void freeze_kinematic(const Particles& p, Rates& k) const;
  // Bins the particles (re-sorting them when `sort`) and evaluates the rates.
  void stage(Particles& p, Rates& k, bool sort, StepResult& r);
  std::unique_ptr<Solver> solver_;
  IntegratorParams ip_;
  CellGrid grid_;
  Rates k1_, k2_;
  // The state at the start of the step: x, v, rho, S.
  std::array<std::vector<double>, 3> x0_, v0_;
  std::vector<double> rho0_;
  std::array<std::vector<double>, 6> S0_;
};

}  // namespace dustsph
