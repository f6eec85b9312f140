#pragma once
// Seeded random numbers, passed in explicitly wherever randomness is needed. The generator and the
// distributions are written out here (not std::normal_distribution) so a seed gives the same stream
// with every standard library.

#include <cmath>
#include <cstdint>

#include "nomo/core/angles.h"

namespace nomo {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) { Seed(seed); }

  void Seed(std::uint64_t seed) {
    // splitmix64 expands the seed into xoshiro256** state (never all zero).
    for (auto& s : state_) {
      seed += 0x9e3779b97f4a7c15ULL;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      s = z ^ (z >> 31);
    }
    has_spare_normal_ = false;
  }

  // xoshiro256** (Blackman & Vigna).
  std::uint64_t NextU64() {
    const std::uint64_t result = Rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = Rotl(state_[3], 45);
    return result;
  }

  // Uniform in [0, 1).
  double Uniform01() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }

  // Normal by Box-Muller; the second value of each pair is kept for the next call.
  double Normal(double mean, double sigma) {
    if (has_spare_normal_) {
      has_spare_normal_ = false;
      return mean + sigma * spare_normal_;
    }
    double u1 = Uniform01();
    while (u1 <= 0.0) u1 = Uniform01();
    const double u2 = Uniform01();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_normal_ = r * std::sin(kTwoPi * u2);
    has_spare_normal_ = true;
    return mean + sigma * r * std::cos(kTwoPi * u2);
  }

  // An independent stream derived from this one (e.g. one per robot).
  Rng Fork() { return Rng(NextU64()); }

  // The whole state, for checkpoints: a generator set to a saved state continues the same stream.
  struct State {
    std::uint64_t words[4]{};
    double spare_normal = 0.0;
    bool has_spare_normal = false;
  };
  State state() const {
    State s;
    for (int i = 0; i < 4; ++i) s.words[i] = state_[i];
    s.spare_normal = spare_normal_;
    s.has_spare_normal = has_spare_normal_;
    return s;
  }
  void set_state(const State& s) {
    for (int i = 0; i < 4; ++i) state_[i] = s.words[i];
    spare_normal_ = s.spare_normal;
    has_spare_normal_ = s.has_spare_normal;
  }

 private:
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  std::uint64_t state_[4]{};
  double spare_normal_ = 0.0;
  bool has_spare_normal_ = false;
};

}  // namespace nomo
