#include "common/model/robot_model.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <functional>

#include "common/config/yaml_config.hpp"

using qs::config::ConfigError;
using qs::model::RobotModel;

namespace {

std::string source_dir() {
  const char* s = std::getenv("QS_SOURCE_DIR");
  return s ? s : ".";
}

std::string write_tmp(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/qs_robot_model_test_" + std::to_string(getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RobotModel, DeployFileMatchesTheDefaults) {
  const RobotModel m = qs::model::load_robot_model(source_dir() + "/deploy/robots/quadruped.yaml");
  const RobotModel d;
  EXPECT_EQ(m.name, "quadruped");
  EXPECT_DOUBLE_EQ(m.trunk_length, d.trunk_length);
  EXPECT_DOUBLE_EQ(m.trunk_mass, d.trunk_mass);
  EXPECT_TRUE(m.neck_position.isApprox(d.neck_position));
  EXPECT_TRUE(m.camera_offset.isApprox(d.camera_offset));
  EXPECT_DOUBLE_EQ(m.head_tilt.lower, d.head_tilt.lower);
  EXPECT_DOUBLE_EQ(m.thigh_length, d.thigh_length);
  EXPECT_DOUBLE_EQ(m.leg_limits[2].lower, d.leg_limits[2].lower);
  EXPECT_DOUBLE_EQ(m.stand_pose[2], d.stand_pose[2]);
  EXPECT_DOUBLE_EQ(m.servo.gain, d.servo.gain);
  EXPECT_NEAR(m.total_mass(), 1.3, 1e-9);
  d.validate("defaults");
}

TEST(RobotModel, ZeroAnglesHangThePawStraightDown) {
  const RobotModel m;
  for (int leg = 0; leg < qs::model::kLegs; ++leg) {
    const Eigen::Vector3d p = m.paw_position(leg, Eigen::Vector3d::Zero());
    const Eigen::Vector3d expected =
        m.hip(leg) - Eigen::Vector3d(0, 0, m.thigh_length + m.shin_length);
    EXPECT_TRUE(p.isApprox(expected, 1e-12)) << "leg " << leg << ": " << p.transpose();
  }
  EXPECT_GT(m.hip(qs::model::kFrontLeft).x(), 0);
  EXPECT_GT(m.hip(qs::model::kFrontLeft).y(), 0);
  EXPECT_LT(m.hip(qs::model::kHindLeft).x(), 0);
  EXPECT_LT(m.hip(qs::model::kHindRight).y(), 0);
  EXPECT_GT(m.hip(qs::model::kFrontRight).x(), 0);
}

TEST(RobotModel, JointSignsFollowTheHeaderConventions) {
  const RobotModel m;
  const double a = 0.3;
  for (int leg = 0; leg < qs::model::kLegs; ++leg) {
    const Eigen::Vector3d h = m.hip(leg);
    const double L = m.thigh_length + m.shin_length;
    // rotator: positive swings the paw forward
    Eigen::Vector3d p = m.paw_position(leg, {a, 0, 0});
    EXPECT_NEAR(p.x() - h.x(), L * std::sin(a), 1e-12);
    EXPECT_NEAR(p.z() - h.z(), -L * std::cos(a), 1e-12);
    // elevator: positive swings the paw outward
    p = m.paw_position(leg, {0, a, 0});
    const double out = qs::model::is_left(leg) ? 1.0 : -1.0;
    EXPECT_NEAR((p.y() - h.y()) * out, L * std::sin(a), 1e-12);
    // knee: positive swings the paw forward relative to the thigh
    p = m.paw_position(leg, {0, 0, a});
    EXPECT_NEAR(p.x() - h.x(), m.shin_length * std::sin(a), 1e-12);
    EXPECT_NEAR(p.z() - h.z(), -m.thigh_length - m.shin_length * std::cos(a), 1e-12);
  }
}

TEST(RobotModel, RollAxisTurnsWithThePitch) {
  // With the rotator at 90 degrees the thigh points forward and the elevator's axis is
  // vertical: the straight leg swings outward in the horizontal plane of the hip.
  const RobotModel m;
  const double L = m.thigh_length + m.shin_length;
  const Eigen::Vector3d h = m.hip(qs::model::kFrontRight);
  const Eigen::Vector3d p = m.paw_position(qs::model::kFrontRight, {M_PI / 2, 0.5, 0});
  EXPECT_NEAR(p.x() - h.x(), L * std::cos(0.5), 1e-12);
  EXPECT_NEAR(p.y() - h.y(), -L * std::sin(0.5), 1e-12);
  EXPECT_NEAR(p.z() - h.z(), 0.0, 1e-12);
}

TEST(RobotModel, StandPoseIsSymmetricAndBelowTheTrunk) {
  const RobotModel m;
  const Eigen::Vector3d q(m.stand_pose[0], m.stand_pose[1], m.stand_pose[2]);
  const Eigen::Vector3d fl = m.paw_position(qs::model::kFrontLeft, q);
  const Eigen::Vector3d fr = m.paw_position(qs::model::kFrontRight, q);
  const Eigen::Vector3d hl = m.paw_position(qs::model::kHindLeft, q);
  EXPECT_NEAR(fl.y(), -fr.y(), 1e-12);
  EXPECT_NEAR(fl.z(), hl.z(), 1e-12);
  EXPECT_NEAR(fl.x() - hl.x(), 2 * m.hip_x, 1e-12);
  // thigh and shin 0.7 rad each side of vertical: hip height (l1 + l2) cos 0.7
  EXPECT_NEAR(m.stand_height(),
              -m.hip_z + (m.thigh_length + m.shin_length) * std::cos(0.7) + m.paw_radius, 1e-12);
  EXPECT_TRUE(m.knee_position(0, q).isApprox(
      m.hip(0) + m.thigh_length * Eigen::Vector3d(std::sin(0.7), 0, -std::cos(0.7))));
}

TEST(RobotModel, CameraPanLeftAndTiltUp) {
  const RobotModel m;
  const Eigen::Isometry3d c0 = m.camera_in_trunk(0, 0);
  EXPECT_TRUE(c0.translation().isApprox(m.neck_position + m.camera_offset));
  const Eigen::Vector3d look_left = m.camera_in_trunk(0.5, 0).linear() * Eigen::Vector3d::UnitX();
  EXPECT_GT(look_left.y(), 0.4);
  const Eigen::Vector3d look_up = m.camera_in_trunk(0, 0.3).linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(look_up.z(), std::sin(0.3), 1e-12);
}

TEST(RobotModel, BadValueNamesFileLineKeyAndValue) {
  const auto path = write_tmp("bad.yaml", "name: x\nlegs:\n  thigh_length: -0.065\n");
  const auto msg = error_of([&] { qs::model::load_robot_model(path); });
  EXPECT_EQ(msg, path + ":3: key 'legs.thigh_length' = '-0.065': must lie in [0.01, 0.5]");
}

TEST(RobotModel, UnknownKeysAreRejected) {
  auto path = write_tmp("unknown.yaml", "trunk:\n  length: 0.13\n  colour: red\n");
  auto msg = error_of([&] { qs::model::load_robot_model(path); });
  EXPECT_NE(msg.find(path + ":3: unknown key 'trunk.colour'"), std::string::npos) << msg;
  path = write_tmp("unknown_top.yaml", "tail: 1\n");
  msg = error_of([&] { qs::model::load_robot_model(path); });
  EXPECT_NE(msg.find("unknown key 'tail'"), std::string::npos) << msg;
}

TEST(RobotModel, InconsistentValuesAreNamed) {
  auto path = write_tmp("limits.yaml", "legs:\n  knee:\n    lower: 0.5\n    upper: 0.2\n");
  auto msg = error_of([&] { qs::model::load_robot_model(path); });
  EXPECT_NE(msg.find("key 'legs.knee.upper' = '0.2': must be greater than lower"),
            std::string::npos)
      << msg;
  path = write_tmp("stand.yaml", "legs:\n  stand_pose: [0.7, 0.0, 1.4]\n");
  msg = error_of([&] { qs::model::load_robot_model(path); });
  EXPECT_NE(msg.find(path + ":2: key 'legs.stand_pose'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("element 2 = 1.4"), std::string::npos) << msg;
  path = write_tmp("vec.yaml", "head:\n  neck_position: [0.1, 0]\n");
  msg = error_of([&] { qs::model::load_robot_model(path); });
  EXPECT_NE(msg.find("must be a list of 3 numbers"), std::string::npos) << msg;
  path = write_tmp("hip.yaml", "legs:\n  hip_x: 0.09\n");
  msg = error_of([&] { qs::model::load_robot_model(path); });
  EXPECT_EQ(msg, path + ": legs.hip_x = 0.09: must not exceed trunk.length / 2");
}

TEST(RobotModel, SchemaWritesBackWhatItReads) {
  const RobotModel m = qs::model::load_robot_model(source_dir() + "/deploy/robots/quadruped.yaml");
  const std::string text = qs::model::robot_schema().yaml(m);
  const std::string path = write_tmp("roundtrip.yaml", text);
  const RobotModel n = qs::model::load_robot_model(path);
  EXPECT_EQ(qs::model::robot_schema().yaml(n), text);
  EXPECT_DOUBLE_EQ(n.leg_limits[2].lower, m.leg_limits[2].lower);
  EXPECT_DOUBLE_EQ(n.camera_offset.z(), m.camera_offset.z());
  EXPECT_NE(text.find("knee:"), std::string::npos) << text;
}
