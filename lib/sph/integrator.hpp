// Second-order time integration (docs/model.md Sect. 4) with an adaptive step,
//   dt = min_a( C h / max(signal_a, |v_a - v_cm|) , F sqrt(h / |a_a|) ),
//   dt <= dt_max,
// chosen from the rates at the start of the step. Two schemes
// (integrator.scheme):
//   leapfrog  kick-drift-kick (velocity Verlet), one force evaluation a step:
//               y_1/2 = y_n + dt/2 k_n,  x_n+1 = x_n + dt v_1/2,
//               k_n+1 = k(x_n+1, y_1/2 + dt/2 k_n),  y_n+1 = y_1/2 + dt/2 k_n+1,
//             for y = (v, rho, S): density and deviatoric stress are kicked
//             like the velocity. The rates depend on v, rho and S, so they
//             are evaluated on the predicted y_n + dt k_n (as in Phantom,
//             Price et al. 2018); k_n+1 is carried into the next step. The
//             rates see S scaled onto the yield surface where the predicted
//             S lies outside it (SphParams::yield_limited_rates): without
//             this the carried rates act with a stress that the end-of-step
//             commit has already limited (measured: docs/accuracy.md).
//   heun      Heun's predictor-corrector, two force evaluations a step.
// The plastic state is committed once per step on the end-of-step state
// (docs/model.md Sect. 2, choice; integrator.plastic_update = "stage" also commits
// the state the rates are evaluated on). The particles are re-sorted by cell
// at every evaluation that starts a step.
#pragma once
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cell_grid.hpp"
#include "solver.hpp"

namespace dustsph {

struct IntegratorParams {
  double courant = 0.3, force_factor = 0.3;
  double dt_min = 1e-9, dt_max = 1e-3;
  std::vector<int> kinematic_bodies;  // move at constant velocity, state frozen
  bool plastic_each_stage = false;    // also commit the plastic state after the predictor
  bool leapfrog = true;               // integrator.scheme: leapfrog (default) or heun
  static IntegratorParams from(const Scene& scene);  // the integrator.* and run.kinematic_bodies keys
};

struct StepResult {
  double dt = 0;
  std::size_t yielded = 0;          // particles that yielded plastically
  std::size_t interactions = 0;     // pair interactions over the step's force evaluations
  std::size_t evaluations = 0;      // force evaluations in the step
  double seconds_search = 0, seconds_rates = 0, seconds_update = 0;
};

// The energy ledger's running totals since t = 0 [J] (docs/collide.md, "The
// energy ledger"): the work of the artificial viscosity and of the three
// plastic mechanisms, each step's share integrated by the scheme's own
// quadrature of its rates (the trapezoidal rule over the step's evaluations).
// work_modulus is the stored shear energy that the state-dependent shear
// modulus and the particle's volume take at fixed S (sph_material.hpp): the
// hypoelastic law dS/dt = 2 mu D' + ... with mu = K(phi)/2 conserves no
// energy of its own, and this term says by how much (0 for constant mu and
// volume).
struct EnergyLedger {
  double work_viscosity = 0;
  double work_compaction = 0, work_tension = 0, work_shear = 0;
  double work_modulus = 0;
  double work_art_stress = 0;  // of the artificial stress (Gray et al. 2001), where a scene has it
  // The energy that the semi-discrete equations create (< 0: destroy), the
  // time integral of sum_a [m_a v_a . dv_a/dt + (the powers of pressure,
  // deviatoric stress, viscosity and artificial stress)] over each
  // evaluation's own state, by the same trapezoidal rule. It is the
  // discretisation's share of energy_residual (docs/collide.md, "The
  // discretisation's share"), not a work: total() leaves it out.
  double energy_discretisation = 0;
  // The work the kinematic bodies (run.kinematic_bodies, a piston) did on
  // the others: minus the semi-discrete energy their frozen equations would
  // have gained (0 in a scene without them). It enters the balance as the
  // energy put in: total() subtracts it.
  double work_kinematic = 0;
  double plastic() const { return work_compaction + work_tension + work_shear; }
  double total() const { return work_viscosity + plastic() + work_modulus + work_art_stress - work_kinematic; }
};

// One array of the rates the leapfrog carries between steps.
template <class V>
struct CarriedArray {
  std::string name, units;
  V* data;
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
  // The energy ledger's totals; a resumed run sets them from its checkpoint.
  const EnergyLedger& ledger() const { return ledger_; }
  void set_ledger(const EnergyLedger& l) { ledger_ = l; }

  // The rates the leapfrog carries from one step into the next, by name, in
  // the particles' current order; empty for Heun and before the first step.
  // A checkpoint stores them, and restore_carried() takes them back, so that
  // a resumed run continues bit for bit.
  std::vector<CarriedArray<const std::vector<double>>> carried() const;
  // Fills the carried rates from `arrays` (the names of carried()); false,
  // and nothing carried, when a name is missing or a size is not n.
  bool restore_carried(const std::vector<std::pair<std::string, std::vector<double>>>& arrays, std::size_t n);

 private:
  StepResult step_heun(Particles& p, double dt_limit);
  StepResult step_leapfrog(Particles& p, double dt_limit);
  double choose_dt(const Particles& p, const Rates& k, double dt_limit) const;
  void freeze_kinematic(const Particles& p, Rates& k) const;
  // Rates::power_kinetic of the evaluation, with the velocities it saw.
  void kinetic_power(const Particles& p, Rates& k) const;
  bool kinematic(const Particles& p, std::size_t a) const;  // of a run.kinematic_bodies body
  // The sum of power_kinetic over the kinematic particles (0 without any).
  double kinematic_power(const Particles& p, const Rates& k) const;
  // Bins the particles (re-sorting them, and the half-step state, when
  // `sort`) and evaluates the rates.
  void stage(Particles& p, Rates& k, bool sort, StepResult& r);
  void permute_half_step(const std::vector<std::uint32_t>& order);
  // The energy the semi-discrete equations created in the step (before the commit).
  double semi_discrete_energy(double viscous_work, double art_stress_work, double kinetic_work) const;
  // Books the step's works, the commit's plastic dissipation and that energy.
  void book_step(double viscous_work, double art_stress_work, double discretisation, double kinematic_work);
  bool art_stress() const { return solver_->params().art_eps > 0; }
  std::unique_ptr<Solver> solver_;
  IntegratorParams ip_;
  CellGrid grid_;
  Rates k1_, k2_;
  // The state at the start of the step: x, v, rho, S.
  std::array<std::vector<double>, 3> x0_, v0_;
  std::vector<double> rho0_;
  std::array<std::vector<double>, 6> S0_;
  // Leapfrog: the half-step state y_1/2; k1_ holds the carried rates.
  std::array<std::vector<double>, 3> vh_;
  std::vector<double> rhoh_;
  std::array<std::vector<double>, 6> Sh_;
  bool carried_ = false;
  StepLedger step_ledger_;
  bool ledger_started_ = false;  // step_ledger_ holds the start of the next step
  EnergyLedger ledger_;
  std::vector<double> scratch_;
  std::vector<std::uint8_t> scratch_bytes_;  // the same for the byte arrays
};

}  // namespace dustsph
