#include "services/robot/app/ball_chaser.hpp"

#include <algorithm>
#include <cmath>

namespace qs::robot {

using locomotion::MotionRequest;

MotionRequest BallChaser::decide(bool ball_visible, double ball_azimuth, double head_pan, double ball_age_s) {
  MotionRequest r;
  if (ball_visible) {
    // keep the ball centred: the head pans to where the ball is
    pan_target_ = std::clamp(head_pan + ball_azimuth, -1.4, 1.4);
    search_dir_ = pan_target_ >= 0 ? 1.0 : -1.0;
  }
  r.head_pan = pan_target_;
  r.head_tilt = -0.35;
  if (ball_age_s < 1.0) {
    const double a = std::abs(pan_target_);
    if (a < 0.12) {
      r.motion = MotionRequest::Motion::kWalk;
      r.speed = 0.07;
      state_ = "approach";
    } else if (a > 1.0) {
      r.motion = pan_target_ > 0 ? MotionRequest::Motion::kRotateCcw : MotionRequest::Motion::kRotateCw;
      r.rotation_rate = 0.5;
      state_ = "rotate to ball";
    } else {
      // the larger the head angle, the sharper the turn
      r.motion = pan_target_ > 0 ? MotionRequest::Motion::kTurnLeft : MotionRequest::Motion::kTurnRight;
      r.turn_radius = std::clamp(0.12 / a, 0.15, 1.0);
      r.speed = 0.06;
      state_ = "turn to ball";
    }
    return r;
  }
  // search: rotate in place with the head forward
  pan_target_ = 0.0;
  r.head_pan = 0.0;
  r.motion = search_dir_ > 0 ? MotionRequest::Motion::kRotateCcw : MotionRequest::Motion::kRotateCw;
  r.rotation_rate = 0.6;
  state_ = "search";
  return r;
}

}  // namespace qs::robot
