// What every program shares (docs/model.md Sect. 10): the command
// line (--config, --set, -o, --force, --quiet, --help, --version), the
// effective scene, error reporting and exit codes, provenance records.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "particle_io.hpp"
#include "scene.hpp"

namespace dustsph {

class Tool {
 public:
  enum class Input { None, One };
  Tool(std::string name, std::string summary, Input input);

  CLI::App& app() { return app_; }
  // Parses the command line and runs `body`; returns the exit code
  // (docs/exit-status.md): 0 done (or a planned stop), 1 failed run, 2 usage
  // error, 128 + the signal for a run interrupted by SIGINT or SIGTERM.
  int run(int argc, char** argv, const std::function<void(Tool&)>& body);

  const std::string& name() const { return name_; }
  const std::string& input() const { return input_; }
  const std::string& output() const { return output_; }
  bool force() const { return force_; }
  bool quiet() const { return quiet_; }
  const std::string& command_line() const { return command_line_; }

  // The effective scene: defaults, then `stored` (the parameters an input
  // file carries), then --config, then --set. A key that an earlier stage
  // owns (stages.hpp) may not be given another value than the stored one.
  Scene scene(const std::string& stored = "") const;
  // The input's parameters alone (defaults, then `stored`).
  Scene stored_scene(const std::string& stored) const;
  // Checks -o before the work starts (see check_output).
  void check_output_path() const;
  // The provenance record of this run, ending now.
  Provenance provenance(std::int64_t seed = -1) const;
  // A message on stderr, unless --quiet.
  void info(const std::string& message) const;
  void warn(const std::string& message) const;  // always shown

 private:
  std::string name_;
  Input input_kind_;
  CLI::App app_;
  std::string input_, output_, config_;
  std::vector<std::string> sets_;
  bool force_ = false, quiet_ = false, list_keys_ = false;
  std::string command_line_, start_time_;
};

std::string utc_now();  // ISO 8601
std::string version();  // git describe of the build

}  // namespace dustsph
