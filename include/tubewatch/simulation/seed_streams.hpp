#pragma once
// SplitMix64 seed streams: independent-looking seeds for each random source of a
// simulation from one user seed, so that changing one source (the wind, a
// randomised parameter) does not change another's sequence.
#include <cstdint>

namespace tubewatch {

/// The seed of stream `stream` derived from `seed` (SplitMix64's output function).
inline std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) noexcept {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace tubewatch
