// Error types shared by all tools (docs/model.md Sect. 10):
// a failed run prints `tool: error: <what> (<where>)` and exits 1,
// a usage error exits 2, an interrupted run 128 + the signal, a planned
// stop 0 (docs/exit-status.md).
#pragma once
#include <stdexcept>
#include <string>

namespace dustsph {

// A failed run: bad input, an impossible parameter, a numerical breakdown.
class Error : public std::runtime_error {
 public:
  Error(const std::string& what, std::string where = "")
      : std::runtime_error(what), where_(std::move(where)) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

// A malformed command line.
class UsageError : public Error {
 public:
  using Error::Error;
};

// A run stopped by SIGINT or SIGTERM after writing what lets it go on (a
// checkpoint): exit status 128 + the signal (130 for SIGINT).
class Interrupted : public Error {
 public:
  Interrupted(int signal, const std::string& what, std::string where = "")
      : Error(what, std::move(where)), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

// A stop the parameters asked for before the end (run.max_steps), with a
// checkpoint to go on from: not an error, exit status 0.
class PlannedStop : public Error {
 public:
  using Error::Error;
};

}  // namespace dustsph
