// A minimal behaviour until the weighted-rule strategy (services/robot/strategy) is wired
// in: look for the ball by rotating, keep it centred with the head, and walk toward it
// with a turning radius set by the head angle (SPEC 2.4: "the head angle sets the next
// turning radius"). Named for what it is; the strategy issue replaces it.
#pragma once

#include "services/robot/locomotion/motion_request.hpp"

namespace qs::robot {

class BallChaser {
 public:
  // One decision. ball_visible with ball_azimuth (rad, camera frame, positive left) and
  // head_pan (rad) at capture; seconds since the ball was last seen.
  locomotion::MotionRequest decide(bool ball_visible, double ball_azimuth, double head_pan, double ball_age_s);
  const char* state() const { return state_; }

 private:
  double pan_target_ = 0.0;
  double search_dir_ = 1.0;
  const char* state_ = "search";
};

}  // namespace qs::robot
