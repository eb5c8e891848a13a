// stopwatch.h - wall-clock milliseconds for the stage timings of reports.
// Timings are for people and benchmarks only: no result ever depends on them
// (the optimiser measures work in region visits). steady_clock, natively and
// in wasm.
#pragma once

#include <chrono>
#include <ctime>

namespace wt {

class Stopwatch {
 public:
  Stopwatch() : start_(Clock::now()) {}
  // Milliseconds since construction or the last restart()/lap().
  double ms() const {
    return std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
  }
  void restart() { start_ = Clock::now(); }
  // ms(), then restart(): consecutive laps time consecutive stages.
  double lap() {
    const double t = ms();
    restart();
    return t;
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

// Process CPU milliseconds (std::clock), the same laps: stage timings that
// stay meaningful when other jobs share the machine (the CLI's reports).
class CpuStopwatch {
 public:
  CpuStopwatch() : start_(std::clock()) {}
  double ms() const { return 1000.0 * double(std::clock() - start_) / CLOCKS_PER_SEC; }
  void restart() { start_ = std::clock(); }
  double lap() {
    const double t = ms();
    restart();
    return t;
  }

 private:
  std::clock_t start_;
};

}  // namespace wt
