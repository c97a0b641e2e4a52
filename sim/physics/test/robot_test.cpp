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
  const std::array<std::array<double, 3>, 4> poses{
      {{0.3, 0.2, -0.5}, {-0.8, 0.9, -1.8}, {1.5, -0.3, 0.6}, {-1.9, 1.4, -2.2}}};
  for (const auto& p : poses) {
    std::array<double, kLegJoints> q{};
    for (int leg = 0; leg < kLegs; ++leg)
      for (int j = 0; j < 3; ++j) q[3 * leg + j] = p[j] * (leg % 2 ? 0.9 : 1.0);
    Pose3 X;
    X.position = {0.2, -0.1, 0.5};
    X.orientation =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 0.3, 1).normalized()));
    w.place_robot(r, X, q);
    const RobotSensorData s = w.robot_sensors(r);
    const RobotLinkPoses links = w.link_poses(r);
    for (int i = 0; i < kLegJoints; ++i) EXPECT_NEAR(s.joint_angle[i], q[i], 1e-9) << "joint " << i;
    for (int leg = 0; leg < kLegs; ++leg) {
      const Eigen::Vector3d expected =
          X.isometry() * m.paw_position(leg, {q[3 * leg], q[3 * leg + 1], q[3 * leg + 2]});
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
// Every joint of a standing robot steps to a crouch (+0.3 rad rotator, -0.5 rad knee) and
// the head pans by 0.5 rad. The servo law runs at max_speed (6 rad/s) while the error
// exceeds max_speed / gain = 0.1 rad, then decays with 1 / gain = 16.7 ms:
// t = (step - 0.1) / 6 + ln(10) / 60 = 0.105 s for the 0.5 rad steps to come within 0.01 rad.
TEST(PhysicsRobot, ServoStepResponseReachesTheTargetInTimeWithoutOvershoot) {
  PhysicsWorld w(test_field(), test_robot());
  const int r = w.add_robot(red(1), {0, 0, 0});
  run(w, 0.2);
  auto q = stand_targets(w.robot_model());
  for (int leg = 0; leg < kLegs; ++leg) {
    q[3 * leg] += 0.3;
    q[3 * leg + 2] -= 0.5;
  }
  w.set_joint_targets(r, q, 0.5, 0.0);
  const double settle = 0.12;  // s, the 0.105 s above with a margin
  const double dt = w.options().step;
  const int steps = static_cast<int>(std::lround(0.3 / dt));
  const int half = static_cast<int>(std::lround(0.05 / dt));
  double max_overshoot = 0, max_error_after = 0, max_knee_error_at_half = 0;
  for (int i = 1; i <= steps; ++i) {
    w.step();
    const RobotSensorData s = w.robot_sensors(r);
    for (int leg = 0; leg < kLegs; ++leg) {
      // overshoot: beyond the target in the direction of the step
      max_overshoot = std::max(max_overshoot, s.joint_angle[3 * leg] - q[3 * leg]);
      max_overshoot = std::max(max_overshoot, q[3 * leg + 2] - s.joint_angle[3 * leg + 2]);
      if (i * dt >= settle)
        for (int j = 0; j < 3; ++j)
          max_error_after =
              std::max(max_error_after, std::abs(s.joint_angle[3 * leg + j] - q[3 * leg + j]));
      if (i == half)
        max_knee_error_at_half =
            std::max(max_knee_error_at_half, std::abs(s.joint_angle[3 * leg + 2] - q[3 * leg + 2]));
    }
    max_overshoot = std::max(max_overshoot, s.head_pan - 0.5);
    if (i * dt >= settle) max_error_after = std::max(max_error_after, std::abs(s.head_pan - 0.5));
  }
  EXPECT_LT(max_error_after, 0.01);
  EXPECT_LT(max_overshoot, 0.005);
  // rate-limited: after 50 ms the knee has covered at most 6 rad/s * 0.05 s = 0.3 rad
  EXPECT_GT(max_knee_error_at_half, 0.5 - 0.3 - 0.01);
  EXPECT_FALSE(w.is_fallen(r));
}

TEST(PhysicsRobot, ElevatorStepResponseInZeroGravity) {
  PhysicsOptions o;
  o.gravity = 0;
  PhysicsWorld w(test_field(), test_robot(), o);
  const int r = w.add_robot(red(1), {0, 0, 0});
  Pose3 air;
  air.position = {0, 0, 0.5};
  auto q = stand_targets(w.robot_model());
  w.place_robot(r, air, q);
  for (int leg = 0; leg < kLegs; ++leg) q[3 * leg + 1] = 0.3;
  w.set_joint_targets(r, q, 0, 0);
  // (0.3 - 0.1) / 6 + ln(10) / 60 = 0.072 s
  run(w, 0.08);
  for (int leg = 0; leg < kLegs; ++leg)
    EXPECT_NEAR(w.robot_sensors(r).joint_angle[3 * leg + 1], 0.3, 0.01);
  run(w, 0.2);
  for (int leg = 0; leg < kLegs; ++leg)
    EXPECT_NEAR(w.robot_sensors(r).joint_angle[3 * leg + 1], 0.3, 1e-3);
}

TEST(PhysicsRobot, TargetsAreClampedToTheJointLimits) {
  PhysicsWorld w(test_field(), test_robot());
  const int r = w.add_robot(red(1), {0, 0, 0});
  Pose3 air;
  air.position = {0, 0, 0.5};
  w.place_robot(r, air, stand_targets(w.robot_model()));
  std::array<double, kLegJoints> q{};
  q.fill(10.0);
  w.set_joint_targets(r, q, 10.0, 10.0);
  run(w, 1.0);
  const RobotSensorData s = w.robot_sensors(r);
  const model::RobotModel& m = w.robot_model();
  for (int i = 0; i < kLegJoints; ++i)
    EXPECT_LE(s.joint_angle[i], m.leg_limits[i % 3].upper + 0.01) << i;
  EXPECT_DOUBLE_EQ(s.head_pan, m.head_pan.upper);
  EXPECT_DOUBLE_EQ(s.head_tilt, m.head_tilt.upper);
}

TEST(PhysicsRobot, AccelerometerReadsGravityStandingAndShowsTheFall) {
  PhysicsWorld w(test_field(), test_robot());
  const int r = w.add_robot(red(1), {0, 0, 0.5});
  run(w, 0.5);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < 250; ++i) {
    w.step();
    mean += w.robot_sensors(r).accelerometer / 250.0;
  }
  EXPECT_NEAR(mean.x(), 0.0, 0.05);
  EXPECT_NEAR(mean.y(), 0.0, 0.05);
  EXPECT_NEAR(mean.z(), 9.81, 0.05);
  // a 1 N s sideways push (0.8 m/s on 1.3 kg) throws it over
  w.apply_impulse(r, {0, 1.0, 0});
  w.step();
  const Eigen::Vector3d hit = w.robot_sensors(r).accelerometer;
  EXPECT_GT(std::abs(hit.y()), 100.0);  // 1 N s over one 2 ms step: ~380 m/s^2
  run(w, 2.0);
  const Eigen::Vector3d lying = w.robot_sensors(r).accelerometer;
  EXPECT_TRUE(w.is_fallen(r));
  EXPECT_LT(lying.z(), 5.0);
  EXPECT_NEAR(lying.norm(), 9.81, 0.5);  // at rest again, gravity along another axis
  EXPECT_GT(tilt(w.trunk_state(r)), 1.0);
}

TEST(PhysicsRobot, SmallPushIsAbsorbed) {
  PhysicsWorld w(test_field(), test_robot());
  const int r = w.add_robot(red(1), {0, 0, 0});
  run(w, 0.2);
  w.apply_impulse(r, {0, 0.15, 0});
  run(w, 1.0);
  EXPECT_FALSE(w.is_fallen(r));
  EXPECT_LT(tilt(w.trunk_state(r)), 0.03);
}

TEST(PhysicsRobot, LimpRobotCollapsesAndRecoversOnReset) {
  PhysicsWorld w(test_field(), test_robot());
  const int r = w.add_robot(red(1), {0, 0, 0});
  w.set_limp(r, true);
  EXPECT_TRUE(w.is_limp(r));
  run(w, 1.5);
  EXPECT_LT(w.trunk_state(r).X_FieldTrunk.position.z(), 0.06);
  w.reset_robot(r, {0.3, 0.3, 0});
  EXPECT_FALSE(w.is_limp(r));
  run(w, 1.0);
  EXPECT_NEAR(w.trunk_state(r).X_FieldTrunk.position.z(), w.robot_model().stand_height(), 0.005);
  EXPECT_FALSE(w.is_fallen(r));
}

TEST(PhysicsRobot, NoSelfCollision) {
  // All angles zero: the thigh capsules overlap the trunk box. Colliding them would push
  // the bodies apart; without gravity nothing may move.
  PhysicsOptions o;
  o.gravity = 0;
  PhysicsWorld w(test_field(), test_robot(), o);
  const int r = w.add_robot(red(1), {0, 0, 0});
  Pose3 air;
  air.position = {0, 0, 0.5};
  w.place_robot(r, air, std::array<double, kLegJoints>{});
  run(w, 0.5);
  const TrunkState t = w.trunk_state(r);
  EXPECT_LT((t.X_FieldTrunk.position - air.position).norm(), 1e-6);
  EXPECT_LT(t.velocity.norm(), 1e-6);
  for (double a : w.robot_sensors(r).joint_angle) EXPECT_NEAR(a, 0.0, 1e-6);
}

TEST(PhysicsRobot, RobotsCollideWithEachOtherAndTheWalls) {
  PhysicsWorld w(test_field(), test_robot());
  const int a = w.add_robot(red(1), {0, 0, 0});
  const int b = w.add_robot(blue(1), {0.2, 0, M_PI});
  const double wall_y = 0.5 * w.field().width;
  const int c = w.add_robot(red(2), {0, wall_y - 0.12, M_PI / 2});  // nose 5 cm from the wall
  run(w, 0.2);
  w.apply_impulse(a, {0.8, 0, 0});
  w.apply_impulse(c, {0, 0.8, 0});
  double min_distance = 1, max_y = 0;
  for (int i = 0; i < 500; ++i) {
    w.step();
    min_distance = std::min(
        min_distance,
        (w.trunk_state(b).X_FieldTrunk.position - w.trunk_state(a).X_FieldTrunk.position).norm());
    // (the head is above the 10 cm wall and may look over it: only the paws must stay in)
    for (const Eigen::Vector3d& p : w.link_poses(c).paw) max_y = std::max(max_y, p.y());
  }
  // the trunks are 13 cm long and the heads stick out 8 cm: they cannot pass through
  EXPECT_GT(min_distance, w.robot_model().trunk_length);
  EXPECT_GT(w.trunk_state(b).X_FieldTrunk.position.x(), 0.2);  // b was pushed away
  EXPECT_LT(max_y, wall_y);
}

TEST(PhysicsRobot, DisabledRobotIsFrozenAndTransparent) {
  PhysicsWorld w(test_field(), test_robot());
  const int r = w.add_robot(red(1), {0.4, 0, M_PI});
  run(w, 0.2);
  w.set_enabled(r, false);
  EXPECT_FALSE(w.is_enabled(r));
  const Eigen::Vector3d p = w.trunk_state(r).X_FieldTrunk.position;
  const double radius = w.field().ball.radius;
  w.set_ball({0, -w.robot_model().hip_y, radius}, {1.0, 0, 0});
  for (int i = 0; i < 500; ++i) {
    w.step();
    EXPECT_TRUE(w.ball_touches().empty());
  }
  EXPECT_GT(w.ball_state().position.x(), 0.6);  // rolled through
  EXPECT_EQ(w.trunk_state(r).X_FieldTrunk.position, p);
  w.reset_robot(r, {0.4, 0, M_PI});
  EXPECT_TRUE(w.is_enabled(r));
}

TEST(PhysicsRobot, CameraPoseFollowsTrunkPanAndTilt) {
  PhysicsWorld w(test_field(), test_robot());
  const double heading = 0.8;
  const int r = w.add_robot(red(1), {0.1, 0.2, heading});
  const model::RobotModel& m = w.robot_model();
  const Pose3 c = w.camera_pose(r);
  const Eigen::Vector3d expected =
      w.trunk_state(r).X_FieldTrunk.isometry() * (m.neck_position + m.camera_offset);
  EXPECT_LT((c.position - expected).norm(), 1e-12);
  Eigen::Vector3d look = c.orientation * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(look.y(), look.x()), heading, 1e-9);
  w.set_joint_targets(r, stand_targets(m), 0.4, -0.3);
  run(w, 0.3);
  look = w.camera_pose(r).orientation * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(look.y(), look.x()), heading + 0.4, 0.01);
  EXPECT_NEAR(look.z(), std::sin(-0.3), 0.01);  // looking down
  const RobotLinkPoses links = w.link_poses(r);
  EXPECT_LT((links.head.isometry() * m.camera_offset - w.camera_pose(r).position).norm(), 1e-9);
}

// Numerical inverse kinematics against the model's forward kinematics (Gauss-Newton).
Eigen::Vector3d solve_leg(const model::RobotModel& m, int leg, const Eigen::Vector3d& paw,
                          Eigen::Vector3d q) {
  for (int it = 0; it < 20; ++it) {
    const Eigen::Vector3d f = m.paw_position(leg, q) - paw;
    if (f.norm() < 1e-8) break;
    Eigen::Matrix3d J;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d dq = q;
      dq[j] += 1e-6;
      J.col(j) = (m.paw_position(leg, dq) - m.paw_position(leg, q)) / 1e-6;
    }
    q -= J.colPivHouseholderQr().solve(f);
  }
  return q;
}

// The physics must let the paper's gait walk: an open-loop crawl (duty factor 3/4, T = 1 s,
// legs lifting in the order 1, 0, 2, 3, 5 cm stride, 1.5 cm sway toward the stance legs)
// gives a body speed of (1 - beta) / beta * swing speed, about 7 cm/s (the paper).
TEST(PhysicsRobot, OpenLoopCrawlWalksForward) {
  PhysicsWorld w(test_field(), test_robot());
  const model::RobotModel& m = w.robot_model();
  const int r = w.add_robot(red(1), {-0.8, 0, 0});
  const Eigen::Vector3d stand(m.stand_pose[0], m.stand_pose[1], m.stand_pose[2]);
  std::array<Eigen::Vector3d, kLegs> nominal, q;
  for (int leg = 0; leg < kLegs; ++leg) {
    nominal[leg] = m.paw_position(leg, stand) + Eigen::Vector3d(0.012, 0, 0);  // under G
    q[leg] = stand;
  }
  const double T = 1.0, beta = 0.75, stride = 0.05, sway = 0.015, lift = 0.02;
  const double lift_off[kLegs] = {0.25, 0.0, 0.5, 0.75};  // fraction of T, per leg
  const double duration = 12.0;
  double x_at_2s = 0, max_tilt = 0;
  const double dt = w.options().step;
  const int at_2s = static_cast<int>(std::lround(2.0 / dt));
  for (int i = 0; i < static_cast<int>(std::lround(duration / dt)); ++i) {
    const double t = i * dt;
    const double ramp = std::min(1.0, t / 2.0);
    std::array<double, kLegJoints> targets{};
    for (int leg = 0; leg < kLegs; ++leg) {
      const double phase = std::fmod(t / T - lift_off[leg] + 10.0, 1.0);
      Eigen::Vector3d p = nominal[leg];
      const double s = stride * ramp;
      if (phase < 1 - beta) {  // swing
        const double u = phase / (1 - beta);
        p.x() += -s / 2 + s * (0.5 - 0.5 * std::cos(M_PI * u));
        p.z() += lift * ramp * std::sin(M_PI * u);
      } else {  // support
        p.x() += s / 2 - s * (phase - (1 - beta)) / beta;
      }
      p.y() += sway * ramp * std::sin(2 * M_PI * t / T);
      q[leg] = solve_leg(m, leg, p, q[leg]);
      for (int j = 0; j < 3; ++j) targets[3 * leg + j] = q[leg][j];
    }
    w.set_joint_targets(r, targets, 0, 0);
    w.step();
    ASSERT_FALSE(w.is_fallen(r)) << "at " << t << " s";
    if (i == at_2s) x_at_2s = w.trunk_state(r).X_FieldTrunk.position.x();
    max_tilt = std::max(max_tilt, tilt(w.trunk_state(r)));
  }
  const TrunkState end = w.trunk_state(r);
  const double speed = (end.X_FieldTrunk.position.x() - x_at_2s) / (duration - 2.0);
  EXPECT_GT(speed, 0.055);
  EXPECT_LT(speed, 0.085);
  EXPECT_LT(std::abs(end.X_FieldTrunk.position.y()), 0.15);
  EXPECT_LT(max_tilt, 0.3);
}

}  // namespace
}  // namespace qs::physics
