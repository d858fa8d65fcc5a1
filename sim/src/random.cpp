#include "fieldcal/sim/random.h"

#include <cmath>

namespace fieldcal::sim {

double NormalRng::uniform() {
  // 53 high bits -> [0, 1), then 1 - x -> (0, 1] so that log() below is finite.
  const std::uint64_t bits = engine_() >> 11;
  return 1.0 - static_cast<double>(bits) * 0x1.0p-53;
}

double NormalRng::normal() {
  if (hasSpare_) {
    hasSpare_ = false;
    return spare_;
  }
  constexpr double kTwoPi = 6.28318530717958647692;
  const double radius = std::sqrt(-2.0 * std::log(uniform()));
  const double angle = kTwoPi * uniform();
  spare_ = radius * std::sin(angle);
  hasSpare_ = true;
  return radius * std::cos(angle);
}

std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace fieldcal::sim
