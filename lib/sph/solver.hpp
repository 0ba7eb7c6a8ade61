// The physics of a scene, chosen once at start-up (docs/model.md Sect. 4): the
// material law, artificial viscosity, artificial stress and XSPH are template
// parameters of one implementation, so a scene pays only for what it uses.
#pragma once
#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cell_grid.hpp"
#include "sph_rates.hpp"

namespace dustsph {

class Scene;

// The per-particle energy ledger of one step (docs/collide.md, "The energy
// ledger"): filled by the integrator (the bulk elastic energy at the start of
// the step and the pressure's work over it, both [J]) and by the commit (what
// the step's plastic flow dissipated on each branch, [J]).
// With the shear energy E_s = S:S g (sph_material.hpp), the start of the step
// also keeps S:S and g, so that the commit can book the change of g at fixed
// S, by the trapezoidal rule in S:S. The commit writes the end-of-step values
// into the start arrays, ready for the next step.
struct StepLedger {
  std::vector<double> bulk_before, shear_square_before, compliance_before;  // at the start
  // Over the step: the pressure's and the deviatoric stress's work [J]. The
  // commit replaces them with what the step's plastic flow took [J]: the
  // bulk's, booked to the branch in `regime`, and the von Mises limiter's (0
  // where it did not act), so that no array of its own holds them.
  std::vector<double> pressure_work, shear_work;
  std::vector<double> modulus;  // the commit's W_g [J]
  // 1 where the rates saw S limited (Rates::stress_scale < 1), else 0.
  std::vector<std::uint8_t> shear_limited;
  std::vector<std::uint8_t> regime;  // the commit's Regime (material.hpp)
  void resize(std::size_t n) {
    for (auto* v : {&bulk_before, &shear_square_before, &compliance_before, &pressure_work, &shear_work, &modulus})
      v->resize(n);
    shear_limited.resize(n), regime.resize(n);
  }
};

class Solver {
 public:
  virtual ~Solver() = default;
  // The rates at the current state; `grid` bins the current positions.
  virtual void rates(const Particles& p, const CellGrid& grid, Rates& out) = 0;
  // End-of-step plastic update (docs/model.md Sects. 2-3, choice); returns the
  // number of particles that yielded. With `ledger`, also what each
  // particle's plastic flow dissipated in the step.
  virtual std::size_t commit(Particles& p, StepLedger* ledger = nullptr) const = 0;
  // The start of a step's ledger: each particle's bulk elastic energy [J],
  // S:S [Pa^2] and shear compliance g [J/Pa^2] (sph_material.hpp).
  // The defaults, for solvers without a material (tests): no stored energy.
  virtual void begin_ledger(const Particles& p, StepLedger& ledger) const {
    ledger.resize(p.size());
    for (auto* v : {&ledger.bulk_before, &ledger.shear_square_before, &ledger.compliance_before})
      std::fill(v->begin(), v->end(), 0.0);
  }
  // The elastic energy of all particles, bulk and shear [J]; a serial sum,
  // the same bits for any number of threads.
  virtual double elastic_energy(const Particles&) const { return 0.0; }
  // Gives the particles the plastic history that the law keeps, where the
  // file has none (Particles::yield_*); a no-op for every other law.
  virtual void prepare(Particles&) const {}
  virtual bool xsph() const = 0;
  virtual std::string describe() const = 0;  // which physics runs
  double smoothing_length() const { return params_.h; }
  const SphParams& params() const { return params_; }
  // Neighbour cells: edge h / reach; the (2 reach + 1)^3 block covers h.
  static constexpr int kReach = 2;
  double cell_size() const { return params_.h / kReach; }

 protected:
  SphParams params_;
};

// Builds the solver for the scene; `dx` is the initial lattice spacing.
std::unique_ptr<Solver> make_solver(const Scene& scene, double dx);

}  // namespace dustsph
