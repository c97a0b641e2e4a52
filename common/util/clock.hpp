// Clocks: wall time for latency stamps, steady time for durations.
#pragma once

#include <chrono>
#include <cstdint>
#include <ctime>

namespace qs {

// ns since the epoch, CLOCK_REALTIME: comparable across processes on one host.
inline uint64_t wall_ns() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<uint64_t>(ts.tv_nsec);
}

// ns of CLOCK_MONOTONIC, for durations within one process.
inline uint64_t steady_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<uint64_t>(ts.tv_nsec);
}

}  // namespace qs
