// Head pan/tilt control and the head-to-turn coupling of the paper ("the head pans to keep
// the ball centred while the body turns toward it, and the head angle sets the next turning
// radius").
//
// Reads: target pan (body-frame azimuth, rad, positive left) and tilt (rad, positive up)
// every tick; dt (s).
// Provides: commanded pan and tilt (rad): P control toward the target, rate-limited,
// within the model's head joint limits.
#pragma once

#include "common/model/robot_model.hpp"
#include "services/robot/locomotion/gait_parameters.hpp"
#include "services/robot/locomotion/motion_request.hpp"

namespace qs::locomotion {

class HeadControl {
 public:
  HeadControl(const model::RobotModel& model, const HeadParameters& params);
  void step(double dt, double target_pan, double target_tilt);
  void reset(double pan = 0.0, double tilt = 0.0);
  double pan() const { return pan_; }
  double tilt() const { return tilt_; }

 private:
  model::JointLimits pan_limits_, tilt_limits_;
  HeadParameters params_;
  double pan_ = 0.0;
  double tilt_ = 0.0;
};

// Radius (m, signed: > 0 centre on the left) of the circle tangent to the current heading
// through a target at `azimuth` (rad, body frame, positive left) and `distance` (m):
// distance / (2 sin azimuth). Infinite for azimuth 0.
double turn_radius_toward(double azimuth, double distance);

// A request that heads for a target seen at `azimuth` and `distance`: straight ahead when
// nearly in front (|azimuth| < straight_azimuth), the tangent circle when its radius is at
// least the minimum turning radius, otherwise rotation in place toward it.
MotionRequest approach_request(double azimuth, double distance, double speed,
                               const GaitParameters& params, double straight_azimuth = 0.05);

}  // namespace qs::locomotion
