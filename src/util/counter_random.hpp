// counter_random.hpp - the counter-based random numbers of the sweeps' random axes
// and the optimiser's starting points: splitmix64 of a seed and counters, so that a
// number depends on (seed, counters) only, never on a thread, a shard or the platform.
#pragma once

#include <cstdint>

namespace jibsim {

/// splitmix64: one step of the generator as a hash of x.
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// A uniform number in (0, 1] for (seed, draw, stream): the sweeps' random axes.
inline double uniform_open_closed(std::uint64_t seed, long draw, std::uint64_t stream) {
  const std::uint64_t h =
      splitmix64(splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(draw))) ^ stream);
  return (static_cast<double>(h >> 11) + 1.0) * 0x1.0p-53;
}

/// A uniform number in [0, 1) for (seed, a, b): the optimiser's starting points.
inline double uniform_closed_open(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  const std::uint64_t h = splitmix64(splitmix64(splitmix64(seed) ^ a) ^ (b * 0x632be59bd9b4e019ULL));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

}  // namespace jibsim
