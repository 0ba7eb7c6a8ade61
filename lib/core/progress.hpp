// Progress on stderr (docs/model.md Sect. 10): a bar with simulated time, step, dt
// and the estimated time left on a terminal; a line every few seconds when
// stderr is not a terminal; nothing with --quiet.
#pragma once
#include <cstdint>
#include <string>

namespace dustsph {

class Progress {
 public:
  Progress(std::string name, double t_start, double t_end, bool quiet);
  void update(double t, std::int64_t step, double dt);
  void finish(double t, std::int64_t step);

 private:
  std::string name_;
  double t_start_, t_end_;
  bool quiet_, tty_;
  double wall_start_, wall_last_ = -1e30;
};

std::string format_duration(double seconds);

}  // namespace dustsph
