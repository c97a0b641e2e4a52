// Inverse kinematics of the three-joint legs and the whole-body centre of mass.
//
// Reads: the RobotModel (geometry, masses, joint limits) and its joint convention
// (common/model/robot_model.hpp: rotator pitch, elevator roll, knee pitch; paw_position()).
// Provides: joint angles (rad) for a paw-centre target in the trunk frame (m), closed form,
// on the knee-forward branch of the stand pose (knee angle <= 0); the centre of mass (m,
// trunk frame) for given joint angles, with each link's mass at its midpoint.
#pragma once

#include <Eigen/Core>
#include <array>

#include "common/model/robot_model.hpp"

namespace qs::locomotion {

using LegJoints = std::array<double, model::kLegJoints>;  // rad, index 3 * leg + joint

struct LegSolution {
  Eigen::Vector3d q = Eigen::Vector3d::Zero();  // rad: rotator, elevator, knee
  bool reachable = true;  // false: out of reach or beyond a joint limit; q is clamped
  double error = 0.0;     // m, |paw_position(q) - target|
};

class LegKinematics {
 public:
  explicit LegKinematics(const model::RobotModel& model);

  // Joint angles putting the paw centre of `leg` at `paw` (trunk frame).
  LegSolution solve(int leg, const Eigen::Vector3d& paw) const;
  // The same angles (and reachability) without the forward-kinematics check of the error:
  // for callers that sample whole cycles (the joint-speed limits).
  LegSolution angles(int leg, const Eigen::Vector3d& paw) const;

  // Centre of mass in the trunk frame for the leg joints and head angles.
  Eigen::Vector3d centre_of_mass(const LegJoints& q, double head_pan = 0.0,
                                 double head_tilt = 0.0) const;

  const model::RobotModel& model() const { return model_; }

 private:
  model::RobotModel model_;
};

}  // namespace qs::locomotion
