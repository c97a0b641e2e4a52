// Fall detection from the 3-axis accelerometer (the paper's monitoring and recovery).
//
// Reads: the accelerometer (m/s^2, trunk frame, gravity included: standing reads about
// +9.81 on z) and dt (s) every tick.
// Provides: the low-pass-filtered specific force, its tilt from the trunk's +z axis (rad),
// a fallen flag that needs the tilt beyond fall_tilt for `persistence` seconds (and below
// upright_tilt as long to clear), and the side the robot lies on. Non-finite samples are
// ignored (the caller counts them).
#pragma once

#include <Eigen/Core>

#include "services/robot/locomotion/gait_parameters.hpp"
#include "services/robot/locomotion/motion_request.hpp"

namespace qs::locomotion {

class FallDetector {
 public:
  explicit FallDetector(const FallDetectorParameters& params = {});
  // Returns false for a non-finite sample or dt, which leaves the state unchanged.
  bool update(const Eigen::Vector3d& acceleration, double dt);
  void reset();

  bool fallen() const { return fallen_; }
  FallSide side() const { return side_; }
  double tilt() const { return tilt_; }  // rad, 0 upright, pi upside down
  const Eigen::Vector3d& filtered() const { return filtered_; }

  // Which way a body lies whose up direction reads `up` in the trunk frame.
  static FallSide classify(const Eigen::Vector3d& up);

 private:
  FallDetectorParameters params_;
  Eigen::Vector3d filtered_ = Eigen::Vector3d(0.0, 0.0, 9.81);
  bool initialised_ = false;
  bool fallen_ = false;
  FallSide side_ = FallSide::kNone;
  double tilt_ = 0.0;
  double beyond_ = 0.0;  // s, time with the tilt past the threshold for the state change
};

}  // namespace qs::locomotion
