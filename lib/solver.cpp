#include "solver.hpp"

#include "error.hpp"
#include "scene.hpp"
#include "sph_material.hpp"

namespace dustsph {
namespace {

template <class Law, bool Viscosity, bool ArtificialStress, bool Xsph>
class SolverImpl final : public Solver {
 public:
  SolverImpl(Law law, const SphParams& sp, std::string what) : law_(std::move(law)), what_(std::move(what)) {
    params_ = sp;
  }
  void rates(const Particles& p, const CellGrid& grid, Rates& out) override {
    evaluate_rates<Law, Viscosity, ArtificialStress, Xsph>(p, grid, kReach, law_, params_, scratch_, out);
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
           (Xsph ? ", XSPH" : "");
  }

 private:
  Law law_;
  StageScratch scratch_;
  std::string what_;
};

template <class Law, bool V, bool AS>
std::unique_ptr<Solver> with_xsph(Law law, const SphParams& sp, const std::string& what) {
  if (sp.xsph > 0) return std::make_unique<SolverImpl<Law, V, AS, true>>(std::move(law), sp, what);
  return std::make_unique<SolverImpl<Law, V, AS, false>>(std::move(law), sp, what);
}

template <class Law, bool V>
std::unique_ptr<Solver> with_stress(Law law, const SphParams& sp, const std::string& what) {
  if (sp.art_eps > 0) return with_xsph<Law, V, true>(std::move(law), sp, what);
  return with_xsph<Law, V, false>(std::move(law), sp, what);
}

template <class Law>
std::unique_ptr<Solver> with_viscosity(Law law, const SphParams& sp, const std::string& what) {
  if (sp.alpha > 0 || sp.beta > 0) return with_stress<Law, true>(std::move(law), sp, what);
  return with_stress<Law, false>(std::move(law), sp, what);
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
  if (sp.art_eps > 0 && !(dx < sp.h))
    throw Error("artificial stress needs lattice.spacing below sph.smoothing_length", scene.origin("sph.artificial_stress"));
  const std::string model = scene.string("material.model");
  if (model == "elastic") {
    ElasticParams e = ElasticParams::from(scene);
    return with_viscosity(ElasticLaw{e.bulk_modulus, e.shear_modulus, e.rho_s}, sp, "linear elastic");
  }
  PorousParams pp = PorousParams::from(scene);
  bool plastic = scene.boolean("material.plasticity");
  bool root = scene.string("material.yield_limiter") == "sqrt";
  PorousLaw law{PorousMaterial(pp), pp.rho_s, plastic, root ? YieldLimiter::SquareRoot : YieldLimiter::Paper};
  std::string what = plastic ? (root ? " (plastic, square-root limiter)" : " (plastic)") : " (elastic branch only)";
  return with_viscosity(law, sp, "porous dust" + what);
}

}  // namespace dustsph
