// The table of every scene key: type, default, range, unit and meaning.
// docs/scenes.md is generated from this table (`bin/mkgrid --list-keys`).
// Material defaults are docs/model.md Sect. 1; the paper scene is Sect. 5.
#include <limits>

#include "scene.hpp"

namespace dustsph {
namespace {
constexpr double inf = std::numeric_limits<double>::infinity();
}

const std::vector<KeySpec>& Scene::keys() {
  static const std::vector<KeySpec> table = {
      // name, type, default, default_ref, min, max, min_open, max_open, choices, unit, doc
      {"scene.geometry", KeyType::String, "\"collision\"", "", 0, 0, false, false,
       "collision|sphere|box|rings", "",
       "what mkgrid builds: target and projectile spheres, one sphere, a box, or two rubber rings"},

      {"lattice.spacing", KeyType::Real, "2.6e-3", "", 0, inf, true, true, "", "m",
       "simple cubic lattice spacing dx"},

      {"target.radius", KeyType::Real, "0.10", "", 0, inf, true, true, "", "m", "target radius R_t"},
      {"projectile.radius", KeyType::Real, "0.06", "", 0, inf, true, true, "", "m", "projectile radius R_p"},
      {"projectile.velocity", KeyType::Real, "10.0", "", 0, inf, false, true, "", "m/s",
       "impact speed v0 of the projectile towards the resting target"},
      {"projectile.impact_parameter", KeyType::Real, "0.0", "", 0, inf, false, true, "", "m",
       "offset b of the projectile centre perpendicular to its velocity (0: head-on)"},
      {"projectile.gap", KeyType::Real, "1.1", "", 1, inf, true, true, "", "h",
       "initial distance between the surfaces, in smoothing lengths (> 1: no interaction at t = 0)"},

      {"box.size", KeyType::RealList, "[0.1, 0.02, 0.02]", "", 0, inf, true, true, "", "m",
       "edge lengths of the box geometry (x, y, z)"},
      {"box.velocity", KeyType::RealList, "[0.0, 0.0, 0.0]", "", -inf, inf, true, true, "", "m/s",
       "initial velocity of every particle of the box"},
      {"box.piston_speed", KeyType::Real, "0.0", "", 0, inf, false, true, "", "m/s",
       "> 0: the layers of thickness h at the box's +x and -x faces become pistons, body 2 moving at "
       "-piston_speed along x and body 3 at rest (list them in run.kinematic_bodies)"},
      {"rings.inner_radius", KeyType::Real, "0.03", "", 0, inf, true, true, "", "m", "inner radius of each rubber ring"},
      {"rings.outer_radius", KeyType::Real, "0.04", "", 0, inf, true, true, "", "m", "outer radius of each rubber ring"},
      {"rings.thickness", KeyType::Real, "0.01", "", 0, inf, true, true, "", "m", "thickness of each ring along z"},
      {"rings.velocity", KeyType::Real, "0.059", "", 0, inf, false, true, "", "m/s",
       "speed of each ring towards the other"},

      {"lattice.velocity_noise", KeyType::Real, "0.0", "", 0, inf, false, true, "", "m/s",
       "rms speed of random Gaussian velocities added to every particle (seeded by clumps.seed)"},
      {"material.model", KeyType::String, "\"porous\"", "", 0, 0, false, false, "porous|elastic", "",
       "porous: the porosity model of docs/model.md Sect. 1-3; elastic: linear elastic (validation)"},
      {"material.phi_i", KeyType::Real, "0.35", "", 0, 1, true, true, "", "1",
       "initial filling factor of the homogeneous bodies"},
      {"material.rho_s", KeyType::Real, "2000", "", 0, inf, true, true, "", "kg/m^3", "matrix density rho_s"},
      {"material.K0", KeyType::Real, "4.5e3", "", 0, inf, true, true, "", "Pa", "bulk modulus K0 at phi_RBD"},
      {"material.phi_rbd", KeyType::Real, "0.15", "", 0, 1, true, true, "", "1", "filling factor phi_RBD of K0"},
      {"material.gamma", KeyType::Real, "4", "", 0, inf, true, true, "", "1", "exponent of K(phi)"},
      {"material.shear_ratio", KeyType::Real, "0.5", "", 0, inf, false, true, "", "1", "mu / K (0.5 in the paper)"},
      {"material.p_m", KeyType::Real, "260", "", 0, inf, true, true, "", "Pa", "mean pressure p_m of Sigma(phi)"},
      {"material.delta", KeyType::Real, "0.58", "", 0, inf, true, true, "", "1", "Delta of Sigma(phi)"},
      {"material.phi_min", KeyType::Real, "0.12", "", 0, 1, true, true, "", "1", "phi_min of Sigma(phi)"},
      {"material.phi_max", KeyType::Real, "0.58", "", 0, 1, true, true, "", "1", "phi_max of Sigma(phi)"},
      {"material.epsilon", KeyType::Real, "0.005", "", 0, 1, true, true, "", "1",
       "Sigma is constant below phi_min + epsilon"},
      {"material.tensile_a", KeyType::Real, "2.8", "", -inf, inf, true, true, "", "1",
       "T(phi) = -10^(tensile_a + tensile_b phi) Pa"},
      {"material.tensile_b", KeyType::Real, "1.48", "", -inf, inf, true, true, "", "1", "see tensile_a"},
      {"material.bulk_modulus", KeyType::Real, "1.0e7", "", 0, inf, true, true, "", "Pa",
       "bulk modulus K of the elastic model"},
      {"material.shear_modulus", KeyType::Real, "0.5e7", "", 0, inf, false, true, "", "Pa",
       "shear modulus mu of the elastic model"},
      {"material.plasticity", KeyType::Boolean, "true", "", 0, 0, false, false, "", "",
       "porous model: apply the plastic limits (Sect. 2 and the von Mises limiter of Sect. 3)"},
      {"material.yield_limiter", KeyType::String, "\"paper\"", "", 0, 0, false, false, "paper|sqrt", "",
       "von Mises limiter S <- f S: paper, f = Y^2/(3 J2) (docs/model.md Sect. 3); sqrt, f = Y/sqrt(3 J2) (radial return)"},
      {"material.reset_memory", KeyType::String, "\"none\"", "", 0, 0, false, false, "none|gated", "",
       "phi0 reset: none, whenever the trial leaves [T, Sigma] (docs/model.md Sect. 2); gated, only beyond the "
       "densities of the last yield rho_c+- (miluphcuda's Sirono pressure), else the pressure is only capped"},
      {"material.shear_modulus_from", KeyType::String, "\"current\"", "", 0, 0, false, false, "current|yield", "",
       "K of mu = K/2 and of the sound speed: current, K(phi) now (docs/model.md Sect. 1); yield, K(phi) stored at "
       "the last yield (miluphcuda's Sirono code)"},

      {"clumps.sigma", KeyType::Real, "0.0", "", 0, 1, false, true, "", "1",
       "phi_sigma: width of the Gaussian of clump filling factors (0: homogeneous)"},
      {"clumps.radius", KeyType::Real, "9.75e-3", "", 0, inf, true, true, "", "m", "clump radius R_c"},
      {"clumps.seed", KeyType::Integer, "1", "", 0, 9.2e18, false, false, "", "",
       "random seed of the clump pattern (same seed: same pattern for every sigma)"},
      {"clumps.policy", KeyType::String, "\"error\"", "", 0, 0, false, false, "error|redraw|clip", "",
       "what to do with a drawn phi outside [phi_min, phi_max] of the material: stop, redraw z, or clip"},

      {"sph.smoothing_length", KeyType::Real, "9.75e-3", "", 0, inf, true, true, "", "m",
       "smoothing length h = kernel support radius (docs/model.md Sect. 4)"},
      {"sph.alpha", KeyType::Real, "1.0", "", 0, inf, false, true, "", "1", "artificial viscosity alpha (0: off)"},
      {"sph.beta", KeyType::Real, "2.0", "", 0, inf, false, true, "", "1", "artificial viscosity beta"},
      {"sph.av_switch", KeyType::String, "\"balsara_lagged\"", "", 0, 0, false, false, "none|balsara|balsara_lagged|morris_monaghan|morris_monaghan_balsara", "",
       "artificial viscosity scaled by Balsara's switch |div v|/(|div v| + |curl v|) (docs/outcome.md), from the "
       "previous step's velocity gradient (balsara_lagged, the default: no pass of its own; leapfrog only; "
       "docs/collide.md), from a pass of its own on the current velocities (balsara: also with Heun's scheme), "
       "by a coefficient of each particle that converging flow raises towards sph.alpha and that decays to "
       "sph.av_alpha_min elsewhere (morris_monaghan, Morris & Monaghan 1997; leapfrog only; docs/collide.md), by "
       "that coefficient times the lagged Balsara factor (morris_monaghan_balsara), "
       "or everywhere (none)"},
      {"sph.av_alpha_min", KeyType::Real, "0.1", "", 0, inf, false, true, "", "1",
       "morris_monaghan: the floor of each particle's viscosity coefficient alpha_a (and its start value); "
       "beta_a = sph.beta alpha_a / sph.alpha"},
      {"sph.av_decay_length", KeyType::Real, "0.2", "", 0, inf, true, true, "", "1",
       "morris_monaghan: l of the decay time tau_a = h / (l c_a) of alpha_a towards sph.av_alpha_min"},
      {"sph.av_sound_speed", KeyType::String, "\"bulk\"", "", 0, 0, false, false, "bulk|tangent", "",
       "sound speed of the artificial viscosity: bulk sqrt(K/rho), or on a plastic path of Eq. 9 its own "
       "sqrt(|dSigma/dphi|/rho_s) (or dT/dphi); porous model only"},
      {"sph.artificial_stress", KeyType::Real, "0.0", "", 0, 1, false, false, "", "1",
       "artificial stress epsilon against the tensile instability (Gray et al. 2001; 0: off)"},
      {"sph.artificial_stress_n", KeyType::Real, "4", "", 0, inf, true, true, "", "1",
       "exponent n of the artificial stress factor (W/W(dx))^n"},
      {"sph.gradient_correction", KeyType::String, "\"none\"", "", 0, 0, false, false, "none|velocity|all", "",
       "kernel-gradient correction: none; velocity, the velocity gradient (continuity, strain rate) made exact for "
       "linear fields with M_a^-1 (docs/collide.md); all, every kernel gradient (forces, viscosity, continuity, "
       "strain rate: miluphcuda's tensorial correction)"},
      {"sph.continuity", KeyType::String, "\"volume\"", "", 0, 0, false, false, "volume|mass", "",
       "continuity: volume, d rho_a/dt = rho_a sum_b (m_b/rho_b) v_ab.grad W; mass, sum_b m_b v_ab.grad W"},
      {"sph.strain_rate_weight", KeyType::String, "\"neighbour\"", "", 0, 0, false, false, "neighbour|own", "",
       "weight of neighbour b in the strain rate: neighbour, m_b/rho_b (docs/model.md Sect. 4); own, m_b/rho_a "
       "(miluphcuda's, and the momentum equation's: docs/collide.md, the energy ledger)"},
      {"sph.momentum", KeyType::String, "\"standard\"", "", 0, 0, false, false, "standard|symmetric", "",
       "stress term of the momentum equation: standard, m_b (sigma_a/rho_a^2 + sigma_b/rho_b^2); symmetric, "
       "m_b (sigma_a + sigma_b)/(rho_a rho_b), which conserves energy with the default's weights m_b/rho_b "
       "(docs/collide.md, the energy ledger)"},
      {"sph.pair_precision", KeyType::String, "\"double\"", "", 0, 0, false, false, "double|single", "",
       "arithmetic of the production scene's pair loop (viscosity, with or without the switch, no other optional "
       "term; AVX-512): double; single, the pair terms and each lane's sums in float, the sums after them in double "
       "(docs/performance.md)"},
      {"sph.xsph", KeyType::Real, "0.0", "", 0, 1, false, false, "", "1", "XSPH epsilon (0: off)"},

      {"integrator.courant", KeyType::Real, "0.3", "", 0, 1, true, false, "", "1",
       "Courant factor: dt <= C h / (c_L + signal speed of the viscosity)"},
      {"integrator.force_factor", KeyType::Real, "0.3", "", 0, 1, true, false, "", "1",
       "force factor: dt <= F sqrt(h / |a|)"},
      {"integrator.dt_min", KeyType::Real, "1e-9", "", 0, inf, true, true, "", "s",
       "a step below this stops the run with a diagnosis"},
      {"integrator.dt_max", KeyType::Real, "1e-3", "", 0, inf, true, true, "", "s", "upper bound of the step"},
      {"integrator.scheme", KeyType::String, "\"leapfrog\"", "", 0, 0, false, false, "leapfrog|heun", "",
       "time integration: kick-drift-kick leapfrog, one force evaluation a step, or Heun's predictor-corrector, two"},
      {"integrator.plastic_update", KeyType::String, "\"step\"", "", 0, 0, false, false, "step|stage", "",
       "when phi0 and the limiter are committed: after each accepted step (docs/model.md Sect. 3), or after every stage"},

      {"run.kinematic_bodies", KeyType::RealList, "[]", "", 0, 1e9, false, false, "", "",
       "body indices whose particles move at their initial velocity with frozen state (pistons, walls)"},
      {"run.t_end", KeyType::Real, "0.1", "", 0, inf, true, true, "", "s", "simulated end time"},
      {"run.snapshots", KeyType::RealList, "[]", "", 0, inf, false, true, "", "s",
       "simulated times at which collide writes a snapshot file"},
      {"run.checkpoint_interval", KeyType::Real, "600", "", 0, inf, true, true, "", "s (wall)",
       "wall-clock seconds between checkpoints"},
      {"run.stop_when_settled", KeyType::Boolean, "false", "", 0, 0, false, false, "", "",
       "end the run once the fragment census has not changed for run.settle_time"},
      {"run.census_interval", KeyType::Real, "2e-3", "", 0, inf, true, true, "", "s",
       "simulated time between fragment censuses"},
      {"run.settle_time", KeyType::Real, "0.05", "", 0, inf, true, true, "", "s",
       "how long the census must stay unchanged for the run to stop"},
      {"run.settle_after", KeyType::Real, "0", "", 0, inf, false, true, "", "s",
       "the settle stop ends no run before this simulated time (a slow break-up can follow a quiet spell)"},
      {"run.max_steps", KeyType::Integer, "0", "", 0, 9.2e18, false, false, "", "steps",
       "stop with a checkpoint after this many steps of one invocation (0: no limit); --resume continues"},
      {"run.log_interval", KeyType::Integer, "10", "", 1, 1e9, false, false, "", "steps",
       "steps between two rows of the step log"},

      {"fof.linking_length", KeyType::Real, "", "sph.smoothing_length", 0, inf, true, true, "", "m",
       "friends-of-friends linking length (default: the smoothing length)"},
  };
  return table;
}

}  // namespace dustsph
