#include "integrator.hpp"

#include "material.hpp"
#include "scene.hpp"

#include <omp.h>

#include <cmath>
#include <limits>
#include <sstream>

namespace dustsph {

Integrator::Integrator(std::unique_ptr<Solver> solver, const IntegratorParams& ip)
    : solver_(std::move(solver)), ip_(ip) {}

IntegratorParams IntegratorParams::from(const Scene& scene) {
  IntegratorParams ip;
  ip.courant = scene.real("integrator.courant");
  ip.force_factor = scene.real("integrator.force_factor");
  ip.dt_min = scene.real("integrator.dt_min");
  ip.dt_max = scene.real("integrator.dt_max");
  for (double b : scene.reals("run.kinematic_bodies")) ip.kinematic_bodies.push_back(int(b));
  ip.plastic_each_stage = scene.string("integrator.plastic_update") == "stage";
  ip.leapfrog = scene.string("integrator.scheme") == "leapfrog";
  return ip;
}

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// A step limit and the particle that sets it.
struct StepLimit {
  double dt = kInf;
  std::size_t at = 0;
};
// The smaller limit, on a tie the lower particle: commutative and
// associative, so any order of combining gives the first particle with the
// smallest limit, as one pass in order does (a NaN limit never wins).
StepLimit first_smallest(StepLimit a, StepLimit b) { return b.dt < a.dt || (b.dt == a.dt && b.at < a.at) ? b : a; }
#pragma omp declare reduction(first_min : StepLimit : omp_out = first_smallest(omp_out, omp_in))
}  // namespace

double Integrator::choose_dt(const Particles& p, const Rates& k, double dt_limit) const {
  const double h = solver_->smoothing_length();
  const std::size_t n = p.size();
  // Displacement limit: no particle moves more than C h relative to the
  // centre of mass in one step. Neither the Courant nor the force limit sees
  // a particle approaching or leaving others it does not yet interact with
  // (docs/stability.md: a body at 100 m/s crossed the whole gap in one step).
  double vcm[3] = {0, 0, 0}, mtot = 0;
  for (std::size_t a = 0; a < n; ++a) {
    for (int d = 0; d < 3; ++d) vcm[d] += p.mass[a] * p.vel[d][a];
    mtot += p.mass[a];
  }
  for (double& v : vcm) v /= mtot;
  // The smallest of each limit and the first particle that sets it, by a
  // reduction whose order does not matter (first_smallest), so the result
  // is that of one pass for any number of threads.
  StepLimit courant, force;
#pragma omp parallel for schedule(static) reduction(first_min : courant, force)
  for (std::size_t a = 0; a < n; ++a) {
    const double u = std::sqrt(std::pow(p.vel[0][a] - vcm[0], 2) + std::pow(p.vel[1][a] - vcm[1], 2) +
                               std::pow(p.vel[2][a] - vcm[2], 2));
    courant = first_smallest(courant, {ip_.courant * h / std::max(k.signal[a], u), a});
    const double acc = std::sqrt(k.dvel[0][a] * k.dvel[0][a] + k.dvel[1][a] * k.dvel[1][a] + k.dvel[2][a] * k.dvel[2][a]);
    force = first_smallest(force, {acc > 0 ? ip_.force_factor * std::sqrt(h / acc) : kInf, a});
  }
  const double dt_courant = courant.dt, dt_force = force.dt;
  const std::size_t limit_courant = courant.at, limit_force = force.at;
  double dt = std::min({dt_courant, dt_force, ip_.dt_max});
  if (!(dt >= ip_.dt_min)) {
    bool by_force = dt_force < dt_courant;
    std::size_t a = by_force ? limit_force : limit_courant;
    std::ostringstream s;
    s.precision(4);
    s << "the time step collapsed to " << dt << " s (integrator.dt_min = " << ip_.dt_min << " s), limited by the "
      << (by_force ? "force criterion" : "Courant/displacement criterion") << " at particle id " << p.id[a] << ": |a| = "
      << std::sqrt(k.dvel[0][a] * k.dvel[0][a] + k.dvel[1][a] * k.dvel[1][a] + k.dvel[2][a] * k.dvel[2][a])
      << " m/s^2, signal speed " << k.signal[a] << " m/s, density " << p.density[a] << " kg/m^3";
    throw StepCollapse{s.str()};
  }
  return std::min(dt, dt_limit);
}

bool Integrator::kinematic(const Particles& p, std::size_t a) const {
  for (int b : ip_.kinematic_bodies)
    if (p.body[a] == b) return true;
  return false;
}

// A kinematic particle keeps its state; its power_kinetic (set before) takes
// the whole of its semi-discrete balance, the kinetic and stored energy
// that its equations would have gained, so that the sums over all particles
// stay those of the semi-discrete equations, and the kinematic particles'
// share is the work the others did on them (book_step).
void Integrator::freeze_kinematic(const Particles& p, Rates& k) const {
  if (ip_.kinematic_bodies.empty()) return;
  const std::size_t n = p.size();
  const bool art = k.power_art_stress.size() == n;
  for (std::size_t a = 0; a < n; ++a) {
    if (!kinematic(p, a)) continue;
    for (int d = 0; d < 3; ++d) k.dvel[d][a] = 0;
    k.drho[a] = 0;
    for (int c = 0; c < 6; ++c) k.dS[c][a] = 0;
    k.power_kinetic[a] +=
        k.power_pressure[a] + k.power_viscous[a] + k.power_shear[a] + (art ? k.power_art_stress[a] : 0.0);
    k.power_pressure[a] = 0, k.power_viscous[a] = 0, k.power_shear[a] = 0;
    if (art) k.power_art_stress[a] = 0;
  }
}

double Integrator::kinematic_power(const Particles& p, const Rates& k) const {
  if (ip_.kinematic_bodies.empty()) return 0.0;
  double s = 0;  // serial: the same bits for any number of threads
  for (std::size_t a = 0; a < p.size(); ++a)
    if (kinematic(p, a)) s += k.power_kinetic[a];
  return s;
}

namespace {
double seconds_since(double t0) { return omp_get_wtime() - t0; }
// A sum in a fixed order, the same bits for any number of threads: eight
// interleaved partial sums (which the compiler keeps in one vector register),
// added in a fixed tree, then the tail.
double serial_sum(const std::vector<double>& v) {
  double s[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  const std::size_t n = v.size(), n8 = n / 8 * 8;
  for (std::size_t i = 0; i < n8; i += 8)
    for (int k = 0; k < 8; ++k) s[k] += v[i + k];
  double total = ((s[0] + s[4]) + (s[2] + s[6])) + ((s[1] + s[5]) + (s[3] + s[7]));
  for (std::size_t i = n8; i < n; ++i) total += v[i];
  return total;
}
// The same sum of the v[i] with regime[i] == r, the others added as 0: the
// same bits as serial_sum of an array that holds 0 there. (A loop of its own:
// serial_sum as a template of both moved which sums the compiler inlines,
// and so which of the ledger's products it fuses with the additions after
// them, and /log/work_viscosity by its last bits.)
double serial_sum_where(const std::vector<double>& v, const std::vector<std::uint8_t>& regime, Regime r) {
  const auto code = std::uint8_t(r);
  double s[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  const std::size_t n = v.size(), n8 = n / 8 * 8;
  for (std::size_t i = 0; i < n8; i += 8)
    for (int k = 0; k < 8; ++k) s[k] += regime[i + k] == code ? v[i + k] : 0.0;
  double total = ((s[0] + s[4]) + (s[2] + s[6])) + ((s[1] + s[5]) + (s[3] + s[7]));
  for (std::size_t i = n8; i < n; ++i) total += regime[i] == code ? v[i] : 0.0;
  return total;
}
}  // namespace

void Integrator::kinetic_power(const Particles& p, Rates& k) const {
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a)
    k.power_kinetic[a] =
        p.mass[a] * (p.vel[0][a] * k.dvel[0][a] + p.vel[1][a] * k.dvel[1][a] + p.vel[2][a] * k.dvel[2][a]);
}

// `kinetic_work` is the step's quadrature of sum_a m_a v_a . dv_a/dt; with
// the pressure's and the deviatoric stress's works (step_ledger_, before the
// commit turns them into what the plastic flow took) and the viscosity's and
// artificial stress's, their sum is the energy the semi-discrete equations
// created in the step (0 for equations that conserve it, docs/collide.md).
double Integrator::semi_discrete_energy(double viscous_work, double art_stress_work, double kinetic_work) const {
  return kinetic_work + viscous_work + art_stress_work + serial_sum(step_ledger_.pressure_work) +
         serial_sum(step_ledger_.shear_work);
}

void Integrator::book_step(double viscous_work, double art_stress_work, double discretisation,
                           double kinematic_work) {
  ledger_.work_kinematic -= kinematic_work;  // what the others did on them, the kinematic bodies did on the others
  ledger_.work_viscosity += viscous_work;
  ledger_.work_art_stress += art_stress_work;
  ledger_.energy_discretisation += discretisation;
  ledger_.work_compaction += serial_sum_where(step_ledger_.pressure_work, step_ledger_.regime, Regime::Compaction);
  ledger_.work_tension += serial_sum_where(step_ledger_.pressure_work, step_ledger_.regime, Regime::Tension);
  ledger_.work_shear += serial_sum(step_ledger_.shear_work);
  ledger_.work_modulus += serial_sum(step_ledger_.modulus);
}

void Integrator::permute_half_step(const std::vector<std::uint32_t>& order) {
  for (auto& c : vh_) permute_array(c, order, scratch_);
  permute_array(rhoh_, order, scratch_);
  for (auto& c : Sh_) permute_array(c, order, scratch_);
  permute_array(step_ledger_.bulk_before, order, scratch_);
  permute_array(step_ledger_.shear_square_before, order, scratch_);
  permute_array(step_ledger_.compliance_before, order, scratch_);
  permute_array(step_ledger_.pressure_work, order, scratch_);
  permute_array(step_ledger_.shear_work, order, scratch_);
  permute_array(step_ledger_.shear_limited, order, scratch_bytes_);
}

void Integrator::stage(Particles& p, Rates& k, bool sort, StepResult& r) {
  double t0 = omp_get_wtime();
  grid_.build(p.pos, solver_->cell_size());
  if (sort) {  // re-sort the arrays by cell once a step, for locality
    p.permute(grid_.order(), scratch_);
    if (ip_.leapfrog) permute_half_step(grid_.order());
    if (k.av_switch.size() == p.size()) permute_array(k.av_switch, grid_.order(), scratch_);
    if (k.av_coefficient.size() == p.size()) permute_array(k.av_coefficient, grid_.order(), scratch_);
    grid_.mark_permuted();
  }
  r.seconds_search += seconds_since(t0);
  t0 = omp_get_wtime();
  solver_->rates(p, grid_, k);
  kinetic_power(p, k);
  freeze_kinematic(p, k);
  r.seconds_rates += seconds_since(t0);
  r.interactions += k.interactions;
  ++r.evaluations;
}

StepResult Integrator::step(Particles& p, double dt_limit) {
  return ip_.leapfrog ? step_leapfrog(p, dt_limit) : step_heun(p, dt_limit);
}

namespace {
// The arrays of a set of rates that the leapfrog carries, with their units.
template <class R, class V>
std::vector<CarriedArray<V>> carried_arrays(R& k, bool xsph, bool lagged_switch, bool art_stress, bool coefficient) {
  std::vector<CarriedArray<V>> out;
  const char* axis[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) out.push_back({std::string("dvel_") + axis[d], "m/s^2", &k.dvel[d]});
  if (xsph)
    for (int d = 0; d < 3; ++d) out.push_back({std::string("dpos_") + axis[d], "m/s", &k.dpos[d]});
  out.push_back({"drho", "kg/m^3/s", &k.drho});
  for (int c = 0; c < 6; ++c) out.push_back({"dS_" + std::to_string(c), "Pa/s", &k.dS[c]});
  out.push_back({"signal", "m/s", &k.signal});
  out.push_back({"power_pressure", "W", &k.power_pressure});
  out.push_back({"power_viscous", "W", &k.power_viscous});
  out.push_back({"power_shear", "W", &k.power_shear});
  out.push_back({"power_kinetic", "W", &k.power_kinetic});
  out.push_back({"stress_scale", "1", &k.stress_scale});
  if (art_stress) out.push_back({"power_art_stress", "W", &k.power_art_stress});
  if (lagged_switch) out.push_back({"av_switch", "1", &k.av_switch});
  if (coefficient) out.push_back({"av_coefficient", "1", &k.av_coefficient});
  return out;
}
}  // namespace

std::vector<CarriedArray<const std::vector<double>>> Integrator::carried() const {
  if (!carried_) return {};
  return carried_arrays<const Rates, const std::vector<double>>(k1_, solver_->xsph(), solver_->params().lagged_switch,
                                                                art_stress(), solver_->params().time_dependent_balsara);
}

bool Integrator::restore_carried(const std::vector<std::pair<std::string, std::vector<double>>>& arrays,
                                 std::size_t n) {
  carried_ = false;
  ledger_started_ = false;
  if (!ip_.leapfrog) return false;
  const bool lagged = solver_->params().lagged_switch;
  k1_.resize(n, solver_->xsph());
  const bool coefficient = solver_->params().time_dependent_balsara;
  if (lagged) k1_.av_switch.resize(n);
  if (coefficient) k1_.av_coefficient.resize(n);
  if (art_stress()) k1_.resize_art_stress(n);
  for (const auto& c :
       carried_arrays<Rates, std::vector<double>>(k1_, solver_->xsph(), lagged, art_stress(), coefficient)) {
    const std::vector<double>* src = nullptr;
    for (const auto& a : arrays)
      if (a.first == c.name) src = &a.second;
    if (!src || src->size() != n) {
      k1_.av_switch.clear();  // the first evaluation then runs the switch's pass
      k1_.av_coefficient.clear();
      return false;
    }
    *c.data = *src;
  }
  carried_ = true;
  return true;
}

StepResult Integrator::step_leapfrog(Particles& p, double dt_limit) {
  StepResult r;
  const std::size_t n = p.size();
  const bool xsph = solver_->xsph();
  // The first step (or one after a change of the particle set) evaluates
  // the rates at the current state.
  if (!carried_ || k1_.drho.size() != n) {
    k1_.av_step = 0.0;
    stage(p, k1_, true, r);
  }

  double t0 = omp_get_wtime();
  const double dt = choose_dt(p, k1_, dt_limit);
  r.dt = dt;
  const double half = 0.5 * dt;
  for (auto& c : vh_) c.resize(n);
  rhoh_.resize(n);
  for (auto& c : Sh_) c.resize(n);
  // The ledger: the bulk energy at the start, the first half of the
  // trapezoidal rule of the pressure's and the viscosity's work.
  // (The previous step's commit left its end values, in the particles'
  // current order, as this step's start.)
  if (!ledger_started_ || step_ledger_.bulk_before.size() != n) solver_->begin_ledger(p, step_ledger_);
  double viscous_power = serial_sum(k1_.power_viscous), art_power = serial_sum(k1_.power_art_stress);
  double kinetic_power = serial_sum(k1_.power_kinetic), kinematic = kinematic_power(p, k1_);
  // Kick to the half step, drift, and predict y_n + dt k_n for the rates.
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    step_ledger_.pressure_work[a] = half * k1_.power_pressure[a];
    step_ledger_.shear_work[a] = half * k1_.power_shear[a];
    step_ledger_.shear_limited[a] = k1_.stress_scale[a] < 1.0;
    for (int d = 0; d < 3; ++d) {
      const double v = p.vel[d][a], vh = v + half * k1_.dvel[d][a];
      vh_[d][a] = vh;
      // XSPH drifts with its smoothed velocity, corrected to the half step.
      p.pos[d][a] += dt * (xsph ? k1_.dpos[d][a] - v + vh : vh);
      p.vel[d][a] = vh + half * k1_.dvel[d][a];
    }
    rhoh_[a] = p.density[a] + half * k1_.drho[a];
    p.density[a] = rhoh_[a] + half * k1_.drho[a];
    for (int c = 0; c < 6; ++c) {
      Sh_[c][a] = p.stress[c][a] + half * k1_.dS[c][a];
      p.stress[c][a] = Sh_[c][a] + half * k1_.dS[c][a];
    }
  }
  if (ip_.plastic_each_stage) solver_->commit(p);
  r.seconds_update += seconds_since(t0);

  k1_.av_step = dt;  // a time-dependent viscosity coefficient advances over this step
  stage(p, k1_, true, r);

  t0 = omp_get_wtime();
  // Kick to the end of the step with the new rates.
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    for (int d = 0; d < 3; ++d) p.vel[d][a] = vh_[d][a] + half * k1_.dvel[d][a];
    p.density[a] = rhoh_[a] + half * k1_.drho[a];
    for (int c = 0; c < 6; ++c) p.stress[c][a] = Sh_[c][a] + half * k1_.dS[c][a];
    step_ledger_.pressure_work[a] += half * k1_.power_pressure[a];
    step_ledger_.shear_work[a] += half * k1_.power_shear[a];
    if (k1_.stress_scale[a] < 1.0) step_ledger_.shear_limited[a] = 1;
  }
  viscous_power += serial_sum(k1_.power_viscous);
  art_power += serial_sum(k1_.power_art_stress);
  kinetic_power += serial_sum(k1_.power_kinetic);
  kinematic += kinematic_power(p, k1_);
  const double discretisation = semi_discrete_energy(half * viscous_power, half * art_power, half * kinetic_power);
  r.yielded = solver_->commit(p, &step_ledger_);
  ledger_started_ = true;
  book_step(half * viscous_power, half * art_power, discretisation, half * kinematic);
  carried_ = true;
  r.seconds_update += seconds_since(t0);
  return r;
}

StepResult Integrator::step_heun(Particles& p, double dt_limit) {
  StepResult r;
  const std::size_t n = p.size();
  const bool xsph = solver_->xsph();

  stage(p, k1_, true, r);

  double t0 = omp_get_wtime();
  const double dt = choose_dt(p, k1_, dt_limit);
  r.dt = dt;
  for (int d = 0; d < 3; ++d) x0_[d] = p.pos[d], v0_[d] = p.vel[d];
  rho0_ = p.density;
  for (int c = 0; c < 6; ++c) S0_[c] = p.stress[c];
  solver_->begin_ledger(p, step_ledger_);
  // Predictor: y1 = y0 + dt k1.
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    for (int d = 0; d < 3; ++d) {
      p.pos[d][a] += dt * (xsph ? k1_.dpos[d][a] : v0_[d][a]);
      p.vel[d][a] += dt * k1_.dvel[d][a];
    }
    p.density[a] += dt * k1_.drho[a];
    for (int c = 0; c < 6; ++c) p.stress[c][a] += dt * k1_.dS[c][a];
  }
  // The per-stage alternative limits the predicted state as well; phi0 then
  // holds the predictor's compaction, which the corrector cannot undo.
  if (ip_.plastic_each_stage) solver_->commit(p);
  r.seconds_update += seconds_since(t0);

  stage(p, k2_, false, r);

  t0 = omp_get_wtime();
  // Corrector: y = y0 + dt/2 (k1 + k2).
  const double half = 0.5 * dt;
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    for (int d = 0; d < 3; ++d) {
      double w1 = xsph ? k1_.dpos[d][a] : v0_[d][a];
      double w2 = xsph ? k2_.dpos[d][a] : p.vel[d][a];
      p.pos[d][a] = x0_[d][a] + half * (w1 + w2);
      p.vel[d][a] = v0_[d][a] + half * (k1_.dvel[d][a] + k2_.dvel[d][a]);
    }
    p.density[a] = rho0_[a] + half * (k1_.drho[a] + k2_.drho[a]);
    for (int c = 0; c < 6; ++c) p.stress[c][a] = S0_[c][a] + half * (k1_.dS[c][a] + k2_.dS[c][a]);
    step_ledger_.pressure_work[a] = half * (k1_.power_pressure[a] + k2_.power_pressure[a]);
    step_ledger_.shear_work[a] = half * (k1_.power_shear[a] + k2_.power_shear[a]);
    step_ledger_.shear_limited[a] = k1_.stress_scale[a] < 1.0 || k2_.stress_scale[a] < 1.0;
  }
  const double viscous_work = half * (serial_sum(k1_.power_viscous) + serial_sum(k2_.power_viscous));
  const double art_work = half * (serial_sum(k1_.power_art_stress) + serial_sum(k2_.power_art_stress));
  const double discretisation = semi_discrete_energy(
      viscous_work, art_work, half * (serial_sum(k1_.power_kinetic) + serial_sum(k2_.power_kinetic)));
  r.yielded = solver_->commit(p, &step_ledger_);
  book_step(viscous_work, art_work, discretisation, half * (kinematic_power(p, k1_) + kinematic_power(p, k2_)));
  r.seconds_update += seconds_since(t0);
  return r;
}

}  // namespace dustsph
