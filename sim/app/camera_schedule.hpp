// Which simulator ticks carry a camera frame: frames at `rate` per second of simulated
// time on a control tick of `tick` seconds, the first at tick 0 (every robot's camera is
// due at the same ticks).
#pragma once

#include <cstdint>

namespace qs::sim {

class CameraSchedule {
 public:
  CameraSchedule(double rate, double tick) : period_(1.0 / rate), tick_(tick) {}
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
  double next_ = 0.0;
};

}  // namespace qs::sim
