// Seeded random streams. There is no global generator: every stochastic component
// owns a RandomStream built from a seed in its options; a run's master seed
// derives the per-component seeds with DeriveSeed.
#pragma once

#include <cstdint>
#include <random>
#include <string_view>

namespace asv {

// A seed for component `name` derived from `master` (stable across platforms:
// FNV-1a of the name mixed with splitmix64).
std::uint64_t DeriveSeed(std::uint64_t master, std::string_view name);

class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [lo, hi).
  double Uniform(double lo = 0.0, double hi = 1.0) {
    return lo + (hi - lo) * ToUnit(engine_());
  }
  // Uniform integer in [lo, hi].
  std::int64_t UniformInt(std::int64_t lo, std::int64_t hi) {
    const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
    return lo + static_cast<std::int64_t>(engine_() % span);
  }
  // Normal(mean, stddev), by Box-Muller (implementation-independent, unlike
  // std::normal_distribution, so results match across standard libraries).
  double Normal(double mean = 0.0, double stddev = 1.0);

  std::mt19937_64& engine() { return engine_; }

 private:
  static double ToUnit(std::uint64_t x) { return static_cast<double>(x >> 11) * 0x1.0p-53; }
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace asv
