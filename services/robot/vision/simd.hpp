// Run-time choice of the vision's x86 AVX2 code paths. Every stage has a portable scalar /
// SSE2 path and, where it pays, an AVX2 path selected when the CPU supports it; both give
// bit-identical results (tested). The switch exists for tests and the benchmark.
#pragma once

namespace qs::vision {

// True if the AVX2 paths run: the CPU has AVX2 and they were not switched off.
bool avx2_enabled();
// Switches the AVX2 paths off (false) or back on where supported; returns the old setting.
bool set_avx2_enabled(bool on);

}  // namespace qs::vision

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define QS_VISION_X86 1
#define QS_TARGET_AVX2 __attribute__((target("avx2")))
#else
#define QS_VISION_X86 0
#endif
