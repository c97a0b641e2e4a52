// 64-bit FNV-1a hashing: the simulator's world-hash trail digest and the recording diff's
// sample fingerprints use the same mixing, so a digest computed from a recording equals
// the one the simulator prints.
#pragma once

#include <cstddef>
#include <cstdint>

namespace qs {

inline constexpr uint64_t kFnvOffsetBasis = 1469598103934665603ull;
inline constexpr uint64_t kFnvPrime = 1099511628211ull;

// Mixes the 8 bytes of `v`, lowest first, into `h`.
inline uint64_t fnv_mix(uint64_t h, uint64_t v) {
  for (int i = 0; i < 8; ++i) {
    h ^= (v >> (8 * i)) & 0xff;
    h *= kFnvPrime;
  }
  return h;
}

// Mixes `n` bytes into `h`.
inline uint64_t fnv_bytes(const uint8_t* p, size_t n, uint64_t h = kFnvOffsetBasis) {
  for (size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= kFnvPrime;
  }
  return h;
}

}  // namespace qs
