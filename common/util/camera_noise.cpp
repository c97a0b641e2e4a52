#include "common/util/camera_noise.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace qs::camera_noise {

namespace {

constexpr uint64_t kGolden = 0x9e3779b97f4a7c15ull;

uint64_t mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// The standard normal quantile of (i + 0.5) / 4096 by bisection of erfc.
double quantile(int i) {
  const double p = (i + 0.5) / 4096;
  double lo = -8, hi = 8;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::numbers::sqrt2) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

template <class Op>
void for_each_level(uint64_t key, const Levels& levels, size_t n, Op op) {
  size_t i = 0;
  for (uint64_t w = 1; i < n; ++w) {
    uint64_t bits = mix(key + w * kGolden);
    for (int g = 0; g < 5 && i < n; ++g, ++i, bits >>= 12) op(i, levels[bits & 4095]);
  }
}

}  // namespace

uint64_t frame_key(uint64_t camera_seed, uint32_t frame) {
  const uint64_t k = mix(mix(camera_seed + kGolden) ^ (uint64_t{frame} * kGolden));
  return k == 0 ? 1 : k;
}

Levels noise_levels(float sigma) {
  // a match has one sigma: its table (4,096 quantiles, about 5 ms) is made once per thread
  // (the recorder asks for it with every block of frames)
  thread_local bool have_last = false;
  thread_local float last_sigma = 0;
  thread_local Levels last{};
  if (have_last && sigma == last_sigma) return last;
  Levels t{};
  const double s = std::clamp(static_cast<double>(sigma), 0.0, 60.0);
  for (int i = 0; i < 4096; ++i)
    t[static_cast<size_t>(i)] = static_cast<int16_t>(std::lround(s * quantile(i)));
  have_last = true;
  last_sigma = sigma;
  last = t;
  return t;
}

void fill(uint64_t key, const Levels& levels, int16_t* out, size_t n) {
  for_each_level(key, levels, n, [out](size_t i, int16_t v) { out[i] = v; });
}

void apply_mod256(uint64_t key, const Levels& levels, int sign, uint8_t* bytes, size_t n) {
  if (sign >= 0)
    for_each_level(key, levels, n,
                   [bytes](size_t i, int16_t v) { bytes[i] = static_cast<uint8_t>(bytes[i] + v); });
  else
    for_each_level(key, levels, n,
                   [bytes](size_t i, int16_t v) { bytes[i] = static_cast<uint8_t>(bytes[i] - v); });
}

}  // namespace qs::camera_noise
