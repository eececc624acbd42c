#include "kfloc/sensors/random.hpp"

#include <cmath>

namespace kfloc::sensors {

std::uint64_t derive_seed(std::uint64_t scenario_seed, std::string_view name) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a offset basis
  for (const char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  std::uint64_t z = scenario_seed ^ h;  // splitmix64 finaliser: a well-mixed engine seed
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double uniform01(Rng& rng) {
  return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
}

double standard_normal(Rng& rng) {
  const double u1 = uniform01(rng);
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

double laplace(Rng& rng, double b) {
  const double u = uniform01(rng) - 0.5;
  return -b * std::copysign(1.0, u) * std::log(1.0 - 2.0 * std::fabs(u));
}

double exponential(Rng& rng, double mean) { return -mean * std::log(uniform01(rng)); }

int poisson(Rng& rng, double mean) {
  const double limit = std::exp(-mean);
  int k = 0;
  for (double product = uniform01(rng); product > limit; product *= uniform01(rng)) ++k;
  return k;
}

}  // namespace kfloc::sensors
