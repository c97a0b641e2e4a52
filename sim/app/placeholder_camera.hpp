// Placeholder camera images until the renderer exists (issue 4): a frame of the right
// size, layout and timing whose content is the carpet colour with sensor noise. Named for
// what it is; the frame schedule (CameraSchedule) is the real one.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "common/model/field_model.hpp"

namespace qs::sim {

// Which ticks carry a camera frame at `rate` frames/s with a control period `tick`.
class CameraSchedule {
 public:
  CameraSchedule(double rate, double tick) : period_(1.0 / rate), tick_(tick) {}
  // True if a frame is taken at tick k (the first frame at tick 0).
  bool due(uint32_t k) {
    const double t = k * tick_;
    if (t + 1e-9 < next_) return false;
    next_ += period_;
    return true;
  }

 private:
  double period_;
  double tick_;
  double next_ = 0.0;
};

class PlaceholderCamera {
 public:
  PlaceholderCamera(const model::FieldModel& field, int width, int height, uint64_t seed);
  // Fills `yuyv` (width * height * 2 bytes) with the next frame.
  void capture(std::vector<uint8_t>& yuyv);

 private:
  int width_, height_;
  uint8_t y_, u_, v_;
  double noise_;
  std::mt19937_64 rng_;
};

}  // namespace qs::sim
