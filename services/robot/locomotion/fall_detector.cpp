#include "services/robot/locomotion/fall_detector.hpp"

#include <algorithm>
#include <cmath>

namespace qs::locomotion {

FallDetector::FallDetector(const FallDetectorParameters& params) : params_(params) {
  params_.validate();
}

void FallDetector::reset() {
  filtered_ = {0.0, 0.0, 9.81};
  initialised_ = false;
  fallen_ = false;
  side_ = FallSide::kNone;
  tilt_ = 0.0;
  beyond_ = 0.0;
}

FallSide FallDetector::classify(const Eigen::Vector3d& up) {
  const Eigen::Vector3d u = up.normalized();
  if (u.z() < -0.7) return FallSide::kUpsideDown;
  // the specific force points up: lying on the left side, the trunk's -y points up
  if (std::abs(u.y()) >= std::abs(u.x())) return u.y() < 0.0 ? FallSide::kLeft : FallSide::kRight;
  return u.x() < 0.0 ? FallSide::kFront : FallSide::kRear;
}

bool FallDetector::update(const Eigen::Vector3d& acceleration, double dt) {
  if (!acceleration.allFinite() || !(dt > 0.0) || !std::isfinite(dt)) return false;
  // first-order low-pass of the whole vector: walking shakes average out, gravity stays
  if (!initialised_) {
    filtered_ = acceleration;
    initialised_ = true;
  } else {
    const double alpha = dt / (params_.filter_time_constant + dt);
    filtered_ += alpha * (acceleration - filtered_);
  }
  const double norm = filtered_.norm();
  if (norm < params_.min_norm) return true;  // free fall or an impact: no direction
  tilt_ = std::acos(std::clamp(filtered_.z() / norm, -1.0, 1.0));

  // the state changes only after the tilt stayed past the other threshold long enough
  const bool toward_other = fallen_ ? tilt_ < params_.upright_tilt : tilt_ > params_.fall_tilt;
  beyond_ = toward_other ? beyond_ + dt : 0.0;
  if (toward_other && beyond_ >= params_.persistence) {
    fallen_ = !fallen_;
    beyond_ = 0.0;
  }
  side_ = fallen_ ? classify(filtered_) : FallSide::kNone;
  return true;
}

}  // namespace qs::locomotion
