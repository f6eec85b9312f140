#pragma once
// Simulated time as a whole number of 20 ms cycles, so it never accumulates rounding error.
// The pipeline takes time from the perception or from this clock, never from the wall clock.

#include <cmath>
#include <cstdint>

namespace nomo {

inline constexpr double kCycleSeconds = 0.02;

class SimClock {
 public:
  SimClock() = default;
  explicit SimClock(std::int64_t cycle) : cycle_(cycle) {}

  // The cycle nearest to a server time stamp such as `(time (now 12.34))`.
  static SimClock FromSeconds(double t_s) { return SimClock(std::llround(t_s / kCycleSeconds)); }

  std::int64_t cycle() const { return cycle_; }
  double seconds() const { return static_cast<double>(cycle_) * kCycleSeconds; }
  void Advance(std::int64_t cycles = 1) { cycle_ += cycles; }
  double SecondsSince(const SimClock& earlier) const {
    return static_cast<double>(cycle_ - earlier.cycle_) * kCycleSeconds;
  }

  friend bool operator==(const SimClock&, const SimClock&) = default;
  friend auto operator<=>(const SimClock&, const SimClock&) = default;

 private:
  std::int64_t cycle_ = 0;
};

}  // namespace nomo
