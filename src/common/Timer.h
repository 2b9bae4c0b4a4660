#pragma once

#include <chrono>

namespace hitmap {

// Wall-clock stopwatch for per-stage timings (reported, never asserted in tests).
class Timer {
 public:
  Timer() : start_(Clock::now()) {}
  void reset() { start_ = Clock::now(); }
  double elapsedMs() const { return std::chrono::duration<double, std::milli>(Clock::now() - start_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

}  // namespace hitmap
