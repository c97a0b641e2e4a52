// The articulated robot: joint conventions against the model's kinematics, standing,
// servo response, accelerometer, limp, collisions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/physics/test/test_world.hpp"

namespace qs::physics {
namespace {

using namespace testing;

TEST(PhysicsRobot, JointAnglesAndPawsFollowTheModelKinematics) {
  PhysicsOptions o;
  o.gravity = 0;
  PhysicsWorld w(test_field(), test_robot(), o);
  const int r = w.add_robot(red(1), {0, 0, 0});
  const model::RobotModel& m = w.robot_model();
  const std::array<std::array<double, 3>, 4> poses{{{0.3, 0.2, -0.5}, {-0.8, 0.9, -1.8}, {1.5, -0.3, 0.6}, {-1.9, 1.4, -2.2}}};
  for (const auto& p : poses) {
    std::array<double, kLegJoints> q{};
    for (int leg = 0; leg < kLegs; ++leg)
      for (int j = 0; j < 3; ++j) q[3 * leg + j] = p[j] * (leg % 2 ? 0.9 : 1.0);
    Pose3 X;
    X.position = {0.2, -0.1, 0.5};
    X.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 0.3, 1).normalized()));
    w.place_robot(r, X, q);
    const RobotSensorData s = w.robot_sensors(r);
    const RobotLinkPoses links = w.link_poses(r);
    for (int i = 0; i < kLegJoints; ++i) EXPECT_NEAR(s.joint_angle[i], q[i], 1e-9) << "joint " << i;
    for (int leg = 0; leg < kLegs; ++leg) {
      const Eigen::Vector3d expected = X.isometry() * m.paw_position(leg, {q[3 * leg], q[3 * leg + 1], q[3 * leg + 2]});
      EXPECT_LT((links.paw[leg] - expected).norm(), 1e-9) << "leg " << leg;
    }
    EXPECT_LT((w.trunk_state(r).X_FieldTrunk.position - X.position).norm(), 1e-12);
  }
}

TEST(PhysicsRobot, AddedRobotStandsOnTheCarpetInItsStandPose) {
  PhysicsWorld w(test_field(), test_robot());
  const int r = w.add_robot(red(2), {0.5, -0.3, 1.0});
  const model::RobotModel& m = w.robot_model();
  EXPECT_EQ(w.find_robot(red(2)), r);
  EXPECT_EQ(w.find_robot(blue(2)), -1);
  EXPECT_THROW(w.add_robot(red(2), {0, 0, 0}), std::invalid_argument);
  const RobotSensorData s = w.robot_sensors(r);
  for (int i = 0; i < kLegJoints; ++i) EXPECT_NEAR(s.joint_angle[i], m.stand_pose[i % 3], 1e-9);
  for (const Eigen::Vector3d& paw : w.link_poses(r).paw) EXPECT_NEAR(paw.z(), m.paw_radius, 1e-9);
  const TrunkState t = w.trunk_state(r);
  EXPECT_NEAR(t.X_FieldTrunk.position.z(), m.stand_height(), 1e-12);
  const Eigen::Vector3d fwd = t.X_FieldTrunk.orientation * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(fwd.y(), fwd.x()), 1.0, 1e-12);
  w.step();
  for (bool c : w.robot_sensors(r).paw_contact) EXPECT_TRUE(c);
}

TEST(PhysicsRobot, HoldsItsStandPoseUprightForSixtySeconds) {
  PhysicsWorld w(test_field(), test_robot());
  const int r = w.add_robot(red(1), {0, 0, 0.3});
  const double h0 = w.robot_model().stand_height();
  double min_h = 1, max_h = 0, max_tilt = 0, max_drift = 0;
  for (int i = 0; i < 600; ++i) {
    run(w, 0.1);
    const TrunkState t = w.trunk_state(r);
    min_h = std::min(min_h, t.X_FieldTrunk.position.z());
    max_h = std::max(max_h, t.X_FieldTrunk.position.z());
    max_tilt = std::max(max_tilt, tilt(t));
    max_drift = std::max(max_drift, t.X_FieldTrunk.position.head<2>().norm());
    ASSERT_FALSE(w.is_fallen(r)) << "at " << w.time() << " s";
  }
  // sinks only into the contact layer, stays level, does not creep
  EXPECT_GT(min_h, h0 - 0.005);
  EXPECT_LT(max_h, h0 + 0.001);
  EXPECT_LT(max_tilt, 0.03);
  EXPECT_LT(max_drift, 0.005);
  for (bool c : w.robot_sensors(r).paw_contact) EXPECT_TRUE(c);
}
}  // namespace
}  // namespace qs::physics
