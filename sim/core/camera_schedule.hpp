// Which simulator ticks carry a robot's camera frame: frames at `rate` per second of
// simulated time on a control tick of `tick` seconds, the first at the first tick at or
// after `phase` seconds. The simulator gives robot i of n the phase i / (n rate), so that
// the cameras take turns (6 cameras at 15 frames/s on a 100 Hz tick: at most one frame
// rendered per tick, instead of six on one tick and none on the next five).
#pragma once

#include <cstdint>

namespace qs::sim {

class CameraSchedule {
 public:
  CameraSchedule(double rate, double tick, double phase = 0)
      : period_(1.0 / rate), tick_(tick), next_(phase) {}
  // The phase of camera `index` of `count` so that their frames spread over the period.
  static double staggered_phase(double rate, int index, int count) {
    return count > 0 ? static_cast<double>(index) / (count * rate) : 0.0;
  }
  // True if a frame is taken at tick k; call once per tick, in order.
  bool due(uint32_t k) {
    const double t = k * tick_;
    if (t + 1e-9 < next_) return false;
    next_ += period_;
    return true;
  }

 private:
  double period_;  // s
  double tick_;    // s
  double next_;    // s, time of the next frame
};

}  // namespace qs::sim
