// collide: integrates a particle file in time with the solid-body SPH of
// docs/model.md Sects. 1-4 and writes the final state in the same format, with
// the step log (/log), the fragment census (/census) and run facts (/run).
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cell_grid.hpp"
#include "error.hpp"
#include "h5.hpp"
#include "integrator.hpp"
#include "particle_io.hpp"
#include "run.hpp"
#include "scene.hpp"
#include "solver.hpp"
#include "stages.hpp"
#include "tool.hpp"

using namespace dustsph;
namespace fs = std::filesystem;

namespace {

// The model is calibrated for impacts below ~30 m/s (paper Sect. 2).
constexpr double kCalibratedSpeed = 30.0;

// Before any work: filling factors the material model can hold, and no two
// particles at the same place (their kernel gradient vanishes).
void validate_state(const Particles& p, const Scene& scene, double h, const std::string& file) {
  const double rho_s = scene.real("material.rho_s");
  const bool porous = scene.string("material.model") == "porous";
  for (std::size_t a = 0; a < p.size(); ++a) {
    double phi = p.density[a] / rho_s;
    if (porous && !(phi > 0 && phi < 1 && p.phi0[a] > 0 && p.phi0[a] < 1)) {
      std::ostringstream s;
      s << "particle id " << p.id[a] << " has filling factor " << phi << " (reference " << p.phi0[a]
        << "): the porosity model needs 0 < phi < 1";
      throw Error(s.str(), file);
    }
  }
  CellGrid grid;
  grid.build(p.pos, h);
  const double tiny2 = std::pow(1e-6 * h, 2);
  for (std::size_t c = 0; c < grid.cells(); ++c)
    for (std::uint32_t k = grid.begin(c); k < grid.end(c); ++k) {
      std::uint32_t a = grid.order()[k];
      grid.for_each_neighbour_cell(c, 1, [&](std::uint32_t b0, std::uint32_t b1) {
        for (std::uint32_t j = b0; j < b1; ++j) {
          std::uint32_t b = grid.order()[j];
          if (b <= a) continue;
          double r2 = 0;
          for (int d = 0; d < 3; ++d) r2 += std::pow(p.pos[d][a] - p.pos[d][b], 2);
          if (r2 < tiny2)
            throw Error("particles id " + std::to_string(p.id[a]) + " and " + std::to_string(p.id[b]) +
                            " lie on top of each other",
                        file);
        }
      });
    }
}

double max_speed(const Particles& p) {
  double v = 0;
  for (std::size_t a = 0; a < p.size(); ++a)
    v = std::max(v, std::sqrt(p.vel[0][a] * p.vel[0][a] + p.vel[1][a] * p.vel[1][a] + p.vel[2][a] * p.vel[2][a]));
  return v;
}

// The scene as far as it decides the trajectory: a resumed run may change
// only how often it checkpoints and where it stops.
std::string trajectory_parameters(const std::string& toml) {
  std::istringstream in(toml);
  std::string line, out, section;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '[') section = line;
    bool free = section == "[run]" && (line.rfind("max_steps", 0) == 0 || line.rfind("checkpoint_interval", 0) == 0);
    if (!free) out += line + "\n";
  }
  return out;
}

// The keys whose values differ between two parameter texts, as
// "key (checkpoint value, this run's value)"; empty when a text does not
// read as a scene of this build.
std::string differing_keys(const std::string& checkpoint, const std::string& now) {
  Scene a, b;
  try {
    a.merge_text(checkpoint, "checkpoint", Source::Stored);
    b.merge_text(now, "this run", Source::Stored);
  } catch (const Error&) {
    return "";
  }
  std::string out;
  int n = 0;
  for (const auto& k : Scene::keys()) {
    const std::string name = k.name;
    if (name == "run.max_steps" || name == "run.checkpoint_interval") continue;
    if (a.literal(name) == b.literal(name)) continue;
    if (n++ < 8) out += (out.empty() ? "" : ", ") + name + " (" + a.literal(name) + " there, " + b.literal(name) + " now)";
  }
  if (n > 8) out += " and " + std::to_string(n - 8) + " more";
  return out;
}

// The simulated time and step of a checkpoint, from its root attributes.
std::string checkpoint_when(const std::string& path) {
  try {
    h5::Handle f = h5::open_read(path);
    std::ostringstream s;
    s << "t = " << h5::get_attr_double(f, "time", path) << " s, step " << h5::get_attr_int(f, "step", path);
    return s.str();
  } catch (const Error&) {
    return "unreadable";
  }
}

// The leapfrog's carried rates in a checkpoint (/integrator), if any.
std::vector<std::pair<std::string, std::vector<double>>> read_carried_rates(const std::string& path) {
  std::vector<std::pair<std::string, std::vector<double>>> out;
  h5::Handle f = h5::open_read(path);
  if (!h5::exists(f, "/integrator")) return out;
  h5::Handle g = h5::open_group(f, "/integrator", path);
  for (const auto& name : h5::members(g)) {
    out.push_back({name, {}});
    h5::read(g, name, out.back().second, path);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Tool tool("collide", "collide: solid-body SPH with the porosity model, integrated in time", Tool::Input::One);
  bool resume = false;
  tool.app().add_flag("--resume", resume,
                      "continue from OUTPUT's checkpoint when there is one (without --resume an existing checkpoint "
                      "is refused; --force removes it and starts again)");
  return tool.run(argc, argv, [&](Tool& t) {
    ParticleFile pf = read_particle_file(t.input());
    Scene scene = t.scene(pf.parameters);
    t.check_output_path();
    // The lattice is the file's (its root attribute, also where no
    // parameters are stored); the checks that involve several keys come
    // before any work.
    if (scene.source("lattice.spacing") >= Source::Config && scene.real("lattice.spacing") != pf.lattice_spacing)
      throw Error("key 'lattice.spacing' describes the particles of " + t.input() +
                      " and belongs to mkgrid, an earlier stage (the file's lattice_spacing is " +
                      std::to_string(pf.lattice_spacing) + " m, " + scene.literal("lattice.spacing") +
                      " asked): collide reads it from the file and cannot change it",
                  scene.location("lattice.spacing"));
    const double h = scene.real("sph.smoothing_length");
    check_filling_factors(scene);
    check_resolution(scene, h, pf.lattice_spacing);
    validate_state(pf.particles, scene, h, t.input());
    RunParams rp = RunParams::from(scene);
    rp.quiet = t.quiet();
    if (pf.time >= rp.t_end)
      throw Error("the input is already at t = " + std::to_string(pf.time) + " s >= run.t_end", t.input());
    {
      // Snapshot times beyond the end are never reached: say so.
      std::ostringstream beyond;
      int n = 0;
      for (double ts : rp.snapshots)
        if (ts > rp.t_end) beyond << (n++ ? ", " : "") << ts;
      if (n > 0) {
        std::ostringstream o;
        o << "run.snapshots " << beyond.str() << " s " << (n > 1 ? "lie" : "lies") << " beyond run.t_end = "
          << rp.t_end << " s: no snapshot is written there ("
          << scene.location_of({"run.snapshots", "run.t_end"}) << ")";
        t.warn(o.str());
      }
    }

    const std::string parameters = scene.to_toml();
    RunState state;
    state.next_census = pf.time;
    std::vector<std::pair<std::string, std::vector<double>>> carried;
    const std::string ckpt = Simulation::checkpoint_path(t.output());
    if (!resume && fs::exists(ckpt)) {
      // A rerun without --resume would start from t = 0 and, at its end,
      // remove the checkpoint of the interrupted run.
      if (!t.force())
        throw Error("a checkpoint of this output exists (" + checkpoint_when(ckpt) +
                        "): rerun with --resume to go on from it, or with --force to start again from the input",
                    ckpt);
      t.warn("--force without --resume: removing the checkpoint " + ckpt + " (" + checkpoint_when(ckpt) +
             ") and starting again from the input");
      std::error_code ec;
      fs::remove(ckpt, ec);
      fs::remove(xdmf_path(ckpt), ec);
    }
    if (resume && fs::exists(ckpt)) {
      ParticleFile c = read_particle_file(ckpt);
      if (trajectory_parameters(c.parameters) != trajectory_parameters(parameters)) {
        const std::string keys = differing_keys(c.parameters, parameters);
        throw Error("the checkpoint was made with other parameters" + (keys.empty() ? "" : ": " + keys) +
                        "; rerun with the checkpoint's values, or with --force and without --resume to start again",
                    ckpt);
      }
      if (c.particles.size() != pf.particles.size())
        throw Error("the checkpoint holds another number of particles than the input", ckpt);
      state = read_run_state(ckpt);
      carried = read_carried_rates(ckpt);
      pf.particles = std::move(c.particles);
      pf.time = c.time, pf.step = c.step;
      t.info("resuming from " + ckpt + " at t = " + std::to_string(pf.time) + " s, step " + std::to_string(pf.step));
    } else if (resume) {
      t.info("no checkpoint at " + ckpt + "; starting from the input");
    }

    if (max_speed(pf.particles) > kCalibratedSpeed)
      t.warn("particle speeds above 30 m/s: the porosity model is calibrated for collisions below ~30 m/s "
             "(paper Sect. 2); results are outside its range");

    IntegratorParams ip = IntegratorParams::from(scene);
    Integrator integrator(make_solver(scene, pf.lattice_spacing), ip);
    if (!carried.empty() && !integrator.restore_carried(carried, pf.particles.size()))
      throw Error("the checkpoint's /integrator rates do not fit this scene; remove it to start over", ckpt);
    integrator.set_ledger(state.ledger);
    integrator.solver().prepare(pf.particles);
    const std::string physics = integrator.solver().describe();
    t.info("physics: " + physics + "; " + std::to_string(pf.particles.size()) + " particles, h = " +
           std::to_string(h) + " m, t_end = " + std::to_string(rp.t_end) + " s");
    pf.smoothing_length = h;
    pf.parameters = parameters;
    const std::vector<Provenance> history = pf.provenance;

    StateWriter writer = [&](const std::string& path, const ParticleFile& f, const RunState& s) {
      std::vector<Provenance> provenance = history;
      provenance.push_back(t.provenance());
      write_particle_file(path, f, provenance, [&](hid_t file) {
        write_run_state(file, s, physics);
        // A checkpoint also carries the leapfrog's rates (integrator.hpp).
        if (path == ckpt && !integrator.carried().empty()) {
          h5::Handle g = h5::create_group(file, "integrator");
          for (const auto& c : integrator.carried()) h5::write(g, c.name, *c.data, c.units);
        }
      });
    };
    Simulation sim(pf, integrator, rp, state, writer, t.output());
    RunState final_state = sim.run();
    // Nothing in the porosity model stops the elastic branch above phi_max:
    // say when a particle got denser than the matrix itself.
    if (scene.string("material.model") == "porous") {
      double rho_max = 0;
      for (const LogRow& row : final_state.log) rho_max = std::max(rho_max, row.density_max);
      for (double rho : pf.particles.density) rho_max = std::max(rho_max, rho);
      const double rho_s = scene.real("material.rho_s");
      if (rho_max >= rho_s) {
        std::ostringstream s;
        s << "the filling factor reached " << rho_max / rho_s << " (density " << rho_max
          << " kg/m^3 >= material.rho_s): denser than the matrix, outside the porosity model";
        t.warn(s.str());
      }
    }
    writer(t.output(), pf, final_state);
    std::error_code ec;
    fs::remove(ckpt, ec);
    fs::remove(xdmf_path(ckpt), ec);
    if (!t.quiet()) {
      std::printf("collide: t = %.6g s after %lld steps, %s; wall %.1f s, %.3g interactions/s\n", pf.time,
                  (long long)pf.step, final_state.stop_reason.c_str(), final_state.wall_seconds,
                  final_state.interactions / std::max(final_state.seconds_rates, 1e-9));
    }
  });
}
