// How the referee compares simulated durations: a limit counts as reached when the elapsed
// time is within 1 ns of it, so that a tick landing on the limit (0.01 s x 1500 = 15 s
// in floating point) fires on that tick and not on the next.
#pragma once

namespace qs::referee {

constexpr double kTimeTolerance = 1e-9;  // s

inline bool reached(double elapsed_s, double limit_s) {
  return elapsed_s >= limit_s - kTimeTolerance;
}

}  // namespace qs::referee
