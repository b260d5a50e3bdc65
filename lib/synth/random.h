#pragma once
// Portable, seed-determined random numbers for the generated gait: the engine is fully
// specified by the C++ standard and the distributions are written out here, so the
// generated data are the same with every standard library.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace tclvm::synth {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // A stream of its own for (seed, stream): subjects and trials draw from separate
  // streams, so adding a trial or a subject leaves the others unchanged.
  Random(std::uint64_t seed, std::uint64_t stream) : engine_((seed << 20) ^ (0x9E3779B97F4A7C15ULL * (stream + 1))) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  double normal() {
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
  }
  double sign() { return uniform() < 0.5 ? -1.0 : 1.0; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace tclvm::synth
