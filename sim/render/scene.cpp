#include "sim/render/scene.hpp"

#include <cmath>
#include <stdexcept>

namespace qs::render {

const char* label_name(Label l) {
  static const char* const bands[12] = {"beacon-1-top",    "beacon-1-bottom", "beacon-2-top",
                                        "beacon-2-bottom", "beacon-3-top",    "beacon-3-bottom",
                                        "beacon-4-top",    "beacon-4-bottom", "beacon-5-top",
                                        "beacon-5-bottom", "beacon-6-top",    "beacon-6-bottom"};
  if (is_beacon(l)) return bands[static_cast<int>(l) - static_cast<int>(Label::kBeaconFirst)];
  switch (l) {
    case Label::kNone:
      return "none";
    case Label::kCarpet:
      return "carpet";
    case Label::kLine:
      return "line";
    case Label::kWall:
      return "wall";
    case Label::kFloor:
      return "floor";
    case Label::kGoalYellow:
      return "goal-yellow";
    case Label::kGoalBlue:
      return "goal-blue";
    case Label::kBall:
      return "ball";
    case Label::kRobotRed:
      return "robot-red";
    case Label::kRobotBlue:
      return "robot-blue";
    case Label::kRobotLeg:
      return "robot-leg";
    case Label::kBeaconPole:
      return "beacon-pole";
    default:
      return "?";
  }
}

SceneRobot robot_in_pose(const model::RobotModel& m, Team team,
                         const Eigen::Isometry3d& X_FieldTrunk,
                         const std::array<double, kLegJoints>& q, double pan, double tilt) {
  SceneRobot r;
  r.team = team;
  r.X_FieldTrunk = X_FieldTrunk;
  r.X_FieldHead = X_FieldTrunk * m.head_in_trunk(pan, tilt);
  for (int leg = 0; leg < kLegs; ++leg) {
    const Eigen::Vector3d ql(q[3 * leg], q[3 * leg + 1], q[3 * leg + 2]);
    // link frames have their origin at the joint and the link along -z; capsules are centred
    r.X_FieldThigh[leg] = X_FieldTrunk * m.thigh_in_trunk(leg, ql) *
                          Eigen::Translation3d(0, 0, -0.5 * m.thigh_length);
    r.X_FieldShin[leg] =
        X_FieldTrunk * m.shin_in_trunk(leg, ql) * Eigen::Translation3d(0, 0, -0.5 * m.shin_length);
    r.paw[leg] = X_FieldTrunk * m.paw_position(leg, ql);
  }
  return r;
}

Eigen::Isometry3d standing_trunk_pose(const model::RobotModel& m, double x, double y,
                                      double theta) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, m.stand_height());
  X.linear() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

SceneRobot standing_robot(const model::RobotModel& m, Team team, double x, double y, double theta,
                          double pan, double tilt) {
  std::array<double, kLegJoints> q{};
  for (int i = 0; i < kLegJoints; ++i) q[i] = m.stand_pose[i % 3];
  return robot_in_pose(m, team, standing_trunk_pose(m, x, y, theta), q, pan, tilt);
}

Eigen::Isometry3d camera_pose(const model::RobotModel& m, const Eigen::Isometry3d& X_FieldTrunk,
                              double pan, double tilt) {
  return X_FieldTrunk * m.camera_in_trunk(pan, tilt);
}

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d x = target - eye;
  if (!(x.norm() > 1e-9)) throw std::invalid_argument("look_at: eye and target coincide");
  const Eigen::Vector3d fwd = x.normalized();
  Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(fwd);
  if (!(left.norm() > 1e-9)) throw std::invalid_argument("look_at: the view is vertical");
  left.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = fwd;
  X.linear().col(1) = left;
  X.linear().col(2) = fwd.cross(left);
  X.translation() = eye;
  return X;
}

}  // namespace qs::render
