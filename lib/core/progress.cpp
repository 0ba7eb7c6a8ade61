#include "progress.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace dustsph {

std::string format_duration(double s) {
  if (!(s >= 0) || s > 1e8) return "--:--:--";
  long t = long(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

Progress::Progress(std::string name, double t_start, double t_end, bool quiet)
    : name_(std::move(name)), t_start_(t_start), t_end_(t_end), quiet_(quiet), tty_(isatty(2)),
      wall_start_(omp_get_wtime()) {}

void Progress::update(double t, std::int64_t step, double dt) {
  if (quiet_) return;
  double now = omp_get_wtime();
  if (now - wall_last_ < (tty_ ? 0.2 : 5.0)) return;
  wall_last_ = now;
  double frac = std::clamp((t - t_start_) / (t_end_ - t_start_), 0.0, 1.0);
  double elapsed = now - wall_start_;
  double left = frac > 0 ? elapsed * (1 - frac) / frac : -1;
  if (tty_) {
    const int width = 30;
    int fill = int(frac * width);
    std::string bar(fill, '#');
    bar += std::string(width - fill, '.');
    std::fprintf(stderr, "\r%s [%s] t %.4f/%.4f s  step %lld  dt %.2e s  left %s ", name_.c_str(), bar.c_str(), t,
                 t_end_, (long long)step, dt, format_duration(left).c_str());
  } else {
    std::fprintf(stderr, "%s: t %.5f/%.5f s  step %lld  dt %.3e s  elapsed %s  left %s\n", name_.c_str(), t, t_end_,
                 (long long)step, dt, format_duration(elapsed).c_str(), format_duration(left).c_str());
  }
  std::fflush(stderr);
}

void Progress::finish(double t, std::int64_t step) {
  if (quiet_) return;
  if (tty_) std::fprintf(stderr, "\n");
  std::fprintf(stderr, "%s: reached t %.5f s after %lld steps in %s\n", name_.c_str(), t, (long long)step,
               format_duration(omp_get_wtime() - wall_start_).c_str());
}

}  // namespace dustsph
