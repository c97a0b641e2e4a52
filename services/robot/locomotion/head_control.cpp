#include "services/robot/locomotion/head_control.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace qs::locomotion {

HeadControl::HeadControl(const model::RobotModel& model, const HeadParameters& params)
    : pan_limits_(model.head_pan), tilt_limits_(model.head_tilt), params_(params) {
  params_.validate();
}

void HeadControl::reset(double pan, double tilt) {
  pan_ = std::clamp(pan, pan_limits_.lower, pan_limits_.upper);
  tilt_ = std::clamp(tilt, tilt_limits_.lower, tilt_limits_.upper);
}

void HeadControl::step(double dt, double target_pan, double target_tilt) {
  if (!(dt > 0.0) || !std::isfinite(target_pan) || !std::isfinite(target_tilt)) return;
  const auto follow = [&](double now, double target, const model::JointLimits& lim) {
    target = std::clamp(target, lim.lower, lim.upper);
    const double rate =
        std::clamp(params_.gain * (target - now), -params_.max_rate, params_.max_rate);
    const double next = now + rate * dt;
    // no overshoot when dt is long compared with 1 / gain
    return (target - now) * (target - next) < 0.0 ? target : next;
  };
  pan_ = follow(pan_, target_pan, pan_limits_);
  tilt_ = follow(tilt_, target_tilt, tilt_limits_);
}

double turn_radius_toward(double azimuth, double distance) {
  const double s = std::sin(azimuth);
  if (s == 0.0) return std::numeric_limits<double>::infinity();
  return distance / (2.0 * s);
}

MotionRequest approach_request(double azimuth, double distance, double speed,
                               const GaitParameters& params, double straight_azimuth) {
  MotionRequest r;
  r.speed = std::abs(speed);
  r.head_pan = azimuth;
  if (std::abs(azimuth) < straight_azimuth) {
    r.motion = MotionRequest::Motion::kWalk;
    return r;
  }
  const double radius = turn_radius_toward(azimuth, distance);
  if (std::abs(azimuth) < 0.5 * M_PI && std::abs(radius) >= params.min_turn_radius) {
    r.motion = radius > 0 ? MotionRequest::Motion::kTurnLeft : MotionRequest::Motion::kTurnRight;
    r.turn_radius = std::abs(radius);
  } else {
    r.motion = azimuth > 0 ? MotionRequest::Motion::kRotateCcw : MotionRequest::Motion::kRotateCw;
    r.rotation_rate = 0.5 * params.max_rotation_rate;
  }
  return r;
}

}  // namespace qs::locomotion
