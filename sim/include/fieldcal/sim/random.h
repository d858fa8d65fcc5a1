// Reproducible random numbers: std::mt19937_64 is specified exactly by the standard, but
// std::normal_distribution is not, so the simulator uses its own Box-Muller generator.
#pragma once

#include <cstdint>
#include <random>

namespace fieldcal::sim {

// Standard normal deviates from a 64-bit Mersenne Twister via Box-Muller.
class NormalRng {
 public:
  explicit NormalRng(std::uint64_t seed) : engine_(seed) {}
  double uniform();  // in (0, 1], 53 random bits
  double normal();   // mean 0, sd 1
 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool hasSpare_ = false;
};

// Derives independent stream seeds from one user seed (SplitMix64 finaliser).
std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream);

}  // namespace fieldcal::sim
