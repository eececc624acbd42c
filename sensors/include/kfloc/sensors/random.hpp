#pragma once
// Reproducible random numbers. Every noise element of every sensor draws from its own
// std::mt19937_64 whose seed is derived from the scenario seed and a name such as
// "range1/gaussian": runs are reproducible, sensors are independent of each other, and
// switching one element off (say outliers) leaves the draws of all the others unchanged.
//
// The transforms below are written out instead of using std::normal_distribution & co,
// whose algorithms are implementation-defined: a log must not change with the compiler.

#include <cstdint>
#include <random>
#include <string_view>

namespace kfloc::sensors {

using Rng = std::mt19937_64;

// splitmix64(scenario_seed XOR fnv1a64(name)).
std::uint64_t derive_seed(std::uint64_t scenario_seed, std::string_view name);
inline Rng make_rng(std::uint64_t scenario_seed, std::string_view name) {
  return Rng(derive_seed(scenario_seed, name));
}

// U(0, 1), open at both ends (53 random bits).
double uniform01(Rng& rng);
// N(0, 1) by Box-Muller; exactly two engine draws per call, no cached state.
double standard_normal(Rng& rng);
// Laplace(0, b): density exp(-|x|/b) / (2b), variance 2 b^2.
double laplace(Rng& rng, double b);
// Exponential with the given mean.
double exponential(Rng& rng, double mean);
// Poisson with the given mean (Knuth's product of uniforms: mean + 1 draws on average,
// meant for small means such as false detections per scan).
int poisson(Rng& rng, double mean);

}  // namespace kfloc::sensors
