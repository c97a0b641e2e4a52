#include "sim/app/placeholder_camera.hpp"

#include <algorithm>
#include <cmath>

namespace qs::sim {

namespace {
uint8_t to_byte(double v) { return static_cast<uint8_t>(std::clamp(std::lround(v), 0l, 255l)); }
}  // namespace

PlaceholderCamera::PlaceholderCamera(const model::FieldModel& field, int width, int height, uint64_t seed)
    : width_(width), height_(height), noise_(field.lighting.noise_sigma), rng_(seed) {
  const model::Rgb c = field.colour("carpet");
  // BT.601 full-range RGB -> YUV
  y_ = to_byte(0.299 * c.r + 0.587 * c.g + 0.114 * c.b);
  u_ = to_byte(128 - 0.168736 * c.r - 0.331264 * c.g + 0.5 * c.b);
  v_ = to_byte(128 + 0.5 * c.r - 0.418688 * c.g - 0.081312 * c.b);
}

void PlaceholderCamera::capture(std::vector<uint8_t>& yuyv) {
  yuyv.resize(static_cast<size_t>(width_) * height_ * 2);
  std::normal_distribution<double> n(0.0, noise_);
  for (size_t i = 0; i < yuyv.size(); i += 4) {
    yuyv[i] = to_byte(y_ + n(rng_));
    yuyv[i + 1] = u_;
    yuyv[i + 2] = to_byte(y_ + n(rng_));
    yuyv[i + 3] = v_;
  }
}

}  // namespace qs::sim
