#include "services/robot/vision/simd.hpp"

#include <atomic>

namespace qs::vision {

namespace {

bool cpu_has_avx2() {
#if QS_VISION_X86
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

std::atomic<bool>& enabled() {
  static std::atomic<bool> on{cpu_has_avx2()};
  return on;
}

}  // namespace

bool avx2_enabled() { return enabled().load(std::memory_order_relaxed); }

bool set_avx2_enabled(bool on) { return enabled().exchange(on && cpu_has_avx2()); }

}  // namespace qs::vision
