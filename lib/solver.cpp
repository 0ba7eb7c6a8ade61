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
  std::size_t commit(Particles& p) const override {
    std::size_t yielded = 0;
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static) reduction(+ : yielded)
    for (std::size_t a = 0; a < n; ++a) {
      double S[6];
      for (int c = 0; c < 6; ++c) S[c] = p.stress[c][a];
      if (law_.commit(p.density[a], p.phi0[a], S)) {
        ++yielded;
        for (int c = 0; c < 6; ++c) p.stress[c][a] = S[c];
      }
    }
    return yielded;
  }
  bool xsph() const override { return Xsph; }
  std::string describe() const override {
    return what_ + (Viscosity ? ", artificial viscosity" : "") + (ArtificialStress ? ", artificial stress" : "") +
           (Xsph ? ", XSPH" : "") + (Correct ? ", corrected velocity gradient" : "") +
           (MassContinuity ? ", continuity sum_b m_b v_ab.grad W" : "") + (Switch ? ", Balsara switch" : "") +
           (Switch && params_.lagged_switch ? " (lagged by one step)" : "");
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

template <class Law>
std::unique_ptr<Solver> build(Law law, const SphParams& sp, const std::string& what, const Scene& scene) {
  const std::string grad = scene.string("sph.gradient_correction");
  const std::string cont = scene.string("sph.continuity");
  const bool viscosity = sp.alpha > 0 || sp.beta > 0;
  const std::string sw = scene.string("sph.av_switch");
  Flags f{viscosity, sp.art_eps > 0, sp.xsph > 0, grad == "velocity", cont == "mass", viscosity && sw != "none"};
  return dispatch<Law>(std::move(law), sp, what, f);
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
  sp.yield_limited_rates = scene.string("integrator.scheme") == "leapfrog";
  // The lagged switch carries each particle's factor from one step's force
  // evaluation to the next, which only the leapfrog's one evaluation a step
  // defines (Heun's two would each lag the other).
  // Without viscosity there is no switch, and no factor to carry.
  sp.lagged_switch = scene.string("sph.av_switch") == "balsara_lagged" && (sp.alpha > 0 || sp.beta > 0);
  if (sp.lagged_switch && scene.string("integrator.scheme") != "leapfrog")
    throw Error("sph.av_switch = \"balsara_lagged\" (the default) needs integrator.scheme = \"leapfrog\"; with "
                "integrator.scheme = \"" + scene.string("integrator.scheme") +
                    "\" set sph.av_switch = \"balsara\" (the switch's own pass) or \"none\"",
                scene.location_of({"sph.av_switch", "integrator.scheme"}));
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
  std::string what = plastic ? (root ? " (plastic, square-root limiter)" : " (plastic)") : " (elastic branch only)";
  if (law.av_speed == ViscositySpeed::Tangent) what += ", viscosity speed of the plastic path";
  return build(law, sp, "porous dust" + what, scene);
}

}  // namespace dustsph
