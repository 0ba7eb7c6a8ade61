#include "solver.hpp"

#include "error.hpp"
#include "scene.hpp"
#include "sph_material.hpp"

namespace dustsph {
namespace {

template <class Law, bool Viscosity, bool ArtificialStress, bool Xsph, bool Correct, bool MassContinuity, bool Switch>
class SolverImpl final : public Solver {
 public:
  SolverImpl(Law law, const SphParams& sp, std::string what) : law_(std::move(law)), what_(std::move(what)) {
    params_ = sp;
  }
  void rates(const Particles& p, const CellGrid& grid, Rates& out) override {
    evaluate_rates<Law, Viscosity, ArtificialStress, Xsph, Correct, MassContinuity, Switch>(p, grid, kReach, law_, params_, scratch_, out);
  }
  std::size_t commit(Particles& p, StepLedger* ledger) const override {
    std::size_t yielded = 0;
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static) reduction(+ : yielded)
    for (std::size_t a = 0; a < n; ++a) {
      double S[6];
      for (int c = 0; c < 6; ++c) S[c] = p.stress[c][a];
      CommitOutcome o;
      const double shear_square = ledger ? stress_square(S) : 0.0;
      if (law_.commit_at(p, a, S, &o)) {
        ++yielded;
        for (int c = 0; c < 6; ++c) p.stress[c][a] = S[c];
      }
      if (!ledger) continue;
      // The bulk: the pressure's work over the step less the change of the
      // stored bulk energy is what the step's compaction or tension took,
      // booked to the branch whose reset ended it; on the elastic line it is
      // the time integration's error, left to the ledger's balance. The
      // shear alike: the change of the compliance g at fixed S
      // (sph_material.hpp), W_g = -(g_end - g_start) (S:S_start + S:S_end)/2
      // with S_end before the limiter, is booked for every particle; the
      // deviatoric stress's work less the change of E_s and less W_g is what
      // the von Mises limiter took, booked where it acted in the step (in the
      // rates or at this commit). (Not (1 - f^2) E_s of the limited trial
      // state: the rates already saw the limited S, so the trial's excess
      // over the yield surface was never paid for by the kinetic energy.)
      const double bulk_end = law_.bulk_energy_at(p, a);
      ledger->pressure_work[a] -= bulk_end - ledger->bulk_before[a];
      ledger->regime[a] = std::uint8_t(o.regime);
      const double g = law_.shear_compliance_at(p, a), g0 = ledger->compliance_before[a];
      const double modulus = -(g - g0) * 0.5 * (shear_square + ledger->shear_square_before[a]);
      ledger->modulus[a] = modulus;
      const bool limited = o.shear_factor < 1.0 || ledger->shear_limited[a] > 0;
      const double shear_square_end = stress_square(S);
      const double shear_change = shear_square_end * g - ledger->shear_square_before[a] * g0;
      ledger->shear_work[a] = limited ? ledger->shear_work[a] - shear_change - modulus : 0.0;
      // The end of this step is the start of the next (StepLedger).
      ledger->bulk_before[a] = bulk_end, ledger->shear_square_before[a] = shear_square_end;
      ledger->compliance_before[a] = g;
    }
    return yielded;
  }
  void begin_ledger(const Particles& p, StepLedger& ledger) const override {
    const std::size_t n = p.size();
    ledger.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < n; ++a) {
      ledger.bulk_before[a] = law_.bulk_energy_at(p, a);
      ledger.shear_square_before[a] = stress_square_at(p, a);
      ledger.compliance_before[a] = law_.shear_compliance_at(p, a);
    }
  }
  double elastic_energy(const Particles& p) const override {
    double e = 0;
    for (std::size_t a = 0; a < p.size(); ++a)
      e += law_.bulk_energy_at(p, a) + stress_square_at(p, a) * law_.shear_compliance_at(p, a);
    return e;
  }
  static double stress_square_at(const Particles& p, std::size_t a) {
    double S[6];
    for (int c = 0; c < 6; ++c) S[c] = p.stress[c][a];
    return stress_square(S);
  }
  void prepare(Particles& p) const override { law_.init_history(p); }
  bool xsph() const override { return Xsph; }
  std::string describe() const override {
    return what_ + (Viscosity ? ", artificial viscosity" : "") + (ArtificialStress ? ", artificial stress" : "") +
           (Xsph ? ", XSPH" : "") + (Correct ? (params_.correct_all ? ", every kernel gradient corrected" : ", corrected velocity gradient") : "") +
           (MassContinuity ? ", continuity sum_b m_b v_ab.grad W" : "") + (Switch ? (params_.time_dependent_balsara
                          ? ", time-dependent viscosity coefficient (Morris & Monaghan) times the lagged Balsara switch"
                      : params_.time_dependent_av ? ", time-dependent viscosity coefficient (Morris & Monaghan)"
                                                  : params_.lagged_switch ? ", Balsara switch (lagged by one step)"
                                                                          : ", Balsara switch")
                   : "") +
           (params_.own_strain_weight ? ", strain-rate weight m_b/rho_a" : "") +
           (params_.symmetric_momentum ? ", momentum m_b (sigma_a + sigma_b)/(rho_a rho_b)" : "") +
           (params_.single_pairs ? ", pair loop in single precision" : "");
  }

 private:
  Law law_;
  StageScratch scratch_;
  std::string what_;
};

// The flags of the pair loop (sph_rates.hpp), each turned from a run-time
// choice into a template argument once, here.
struct Flags {
  bool viscosity, stress, xsph, correct, mass_continuity, av_switch;
};

template <class Law, bool... B>
std::unique_ptr<Solver> dispatch(Law law, const SphParams& sp, const std::string& what, const Flags& f) {
  constexpr std::size_t k = sizeof...(B);
  if constexpr (k == 6) {
    return std::make_unique<SolverImpl<Law, B...>>(std::move(law), sp, what);
  } else {
    const bool next[6] = {f.viscosity, f.stress, f.xsph, f.correct, f.mass_continuity, f.av_switch};
    if (next[k]) return dispatch<Law, B..., true>(std::move(law), sp, what, f);
    return dispatch<Law, B..., false>(std::move(law), sp, what, f);
  }
}

Flags flags_of(const SphParams& sp, const Scene& scene) {
  const bool viscosity = sp.alpha > 0 || sp.beta > 0;
  return {viscosity,
          sp.art_eps > 0,
          sp.xsph > 0,
          scene.string("sph.gradient_correction") != "none",
          scene.string("sph.continuity") == "mass",
          viscosity && scene.string("sph.av_switch") != "none"};
}

template <class Law>
std::unique_ptr<Solver> build(Law law, const SphParams& sp, const std::string& what, const Scene& scene) {
  return dispatch<Law>(std::move(law), sp, what, flags_of(sp, scene));
}

// sph.pair_precision = "single" has only the vector pair loop's terms
// (vector_pairs, and the strain weight evaluate_rates checks): a scene that
// needs the generic loop says which key keeps it there, rather than
// running in double.
void check_single_pairs(const Scene& scene, const SphParams& sp) {
  const Flags f = flags_of(sp, scene);
  if (vector_pairs(f.viscosity, f.stress, f.xsph, f.correct, f.mass_continuity) && !sp.own_strain_weight &&
      !sp.symmetric_momentum)
    return;
  const std::string why = !vector_pairs(true, false, false, false, false) ? "this build has no AVX-512 (__AVX512F__)"
                          : !f.viscosity      ? "the scene has no artificial viscosity"
                          : f.stress          ? "sph.artificial_stress is on"
                          : f.xsph            ? "sph.xsph is on"
                          : f.correct         ? "sph.gradient_correction is on"
                          : f.mass_continuity ? "sph.continuity is \"mass\""
                          : sp.own_strain_weight ? "sph.strain_rate_weight is \"own\""
                                              : "sph.momentum is \"symmetric\"";
  throw Error("sph.pair_precision = \"single\" covers only the vector pair loop (artificial viscosity, with or "
              "without the switch, and no other optional term), but " + why,
              scene.location_of({"sph.pair_precision"}));
}

}  // namespace

std::unique_ptr<Solver> make_solver(const Scene& scene, double dx) {
  SphParams sp;
  sp.h = scene.real("sph.smoothing_length");
  sp.alpha = scene.real("sph.alpha");
  sp.beta = scene.real("sph.beta");
  sp.art_eps = scene.real("sph.artificial_stress");
  sp.art_n = scene.real("sph.artificial_stress_n");
  sp.xsph = scene.real("sph.xsph");
  sp.dx = dx;
  sp.own_strain_weight = scene.string("sph.strain_rate_weight") == "own";
  sp.symmetric_momentum = scene.string("sph.momentum") == "symmetric";
  sp.correct_all = scene.string("sph.gradient_correction") == "all";
  if (sp.symmetric_momentum && (sp.correct_all || sp.art_eps > 0))
    throw Error("sph.momentum = \"symmetric\" is built for the uncorrected kernel gradient without artificial "
                "stress; set sph.gradient_correction to \"none\" or \"velocity\" and sph.artificial_stress = 0",
                scene.location_of({"sph.momentum", "sph.gradient_correction", "sph.artificial_stress"}));
  sp.yield_limited_rates = scene.string("integrator.scheme") == "leapfrog";
  // The lagged switch carries each particle's factor from one step's force
  // evaluation to the next, which only the leapfrog's one evaluation a step
  // defines (Heun's two would each lag the other).
  // Without viscosity there is no switch, and no factor to carry.
  // The time-dependent coefficient is carried the same way, and advanced
  // over each leapfrog step.
  const std::string sw = scene.string("sph.av_switch");
  sp.time_dependent_av = (sw == "morris_monaghan" || sw == "morris_monaghan_balsara") && (sp.alpha > 0 || sp.beta > 0);
  sp.time_dependent_balsara = sp.time_dependent_av && sw == "morris_monaghan_balsara";
  sp.lagged_switch = (sw == "balsara_lagged" || sp.time_dependent_av) && (sp.alpha > 0 || sp.beta > 0);
  if (sp.lagged_switch && scene.string("integrator.scheme") != "leapfrog")
    throw Error("sph.av_switch = \"" + sw + "\"" + (sw == "balsara_lagged" ? " (the default)" : "") +
                    " needs integrator.scheme = \"leapfrog\"; with integrator.scheme = \"" +
                    scene.string("integrator.scheme") +
                    "\" set sph.av_switch = \"balsara\" (the switch's own pass) or \"none\"",
                scene.location_of({"sph.av_switch", "integrator.scheme"}));
  if (sp.time_dependent_av) {
    sp.av_factor_min = scene.real("sph.av_alpha_min") / sp.alpha;
    sp.av_decay_length = scene.real("sph.av_decay_length");
    if (!(sp.alpha > 0) || sp.av_factor_min > 1.0)
      throw Error("sph.av_switch = \"" + sw + "\" needs 0 <= sph.av_alpha_min <= sph.alpha (the floor and the "
                  "top of each particle's coefficient)",
                  scene.location_of({"sph.av_alpha_min", "sph.alpha"}));
  }
  sp.single_pairs = scene.string("sph.pair_precision") == "single";
  if (sp.single_pairs) check_single_pairs(scene, sp);
  if (sp.art_eps > 0 && !(dx < sp.h))
    throw Error("artificial stress needs lattice.spacing below sph.smoothing_length", scene.location_of({"sph.artificial_stress", "sph.smoothing_length"}));
  const std::string model = scene.string("material.model");
  if (model == "elastic") {
    ElasticParams e = ElasticParams::from(scene);
    return build(ElasticLaw{e.bulk_modulus, e.shear_modulus, e.rho_s}, sp, "linear elastic", scene);
  }
  PorousParams pp = PorousParams::from(scene);
  bool plastic = scene.boolean("material.plasticity");
  bool root = scene.string("material.yield_limiter") == "sqrt";
  PorousLaw law{PorousMaterial(pp), pp.rho_s, plastic, root ? YieldLimiter::SquareRoot : YieldLimiter::Paper,
                scene.string("sph.av_sound_speed") == "tangent" ? ViscositySpeed::Tangent : ViscositySpeed::Bulk};
  law.memory_gate = scene.string("material.reset_memory") == "gated";
  law.stored_modulus = scene.string("material.shear_modulus_from") == "yield";
  std::string what = plastic ? (root ? " (plastic, square-root limiter)" : " (plastic)") : " (elastic branch only)";
  if (law.memory_gate) what += ", memory-gated phi0 reset";
  if (law.stored_modulus) what += ", shear modulus and sound speed from the K of the last yield";
  if (law.av_speed == ViscositySpeed::Tangent) what += ", viscosity speed of the plastic path";
  return build(law, sp, "porous dust" + what, scene);
}

}  // namespace dustsph
