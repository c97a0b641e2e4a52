#include "services/robot/locomotion/leg_kinematics.hpp"

#include <gtest/gtest.h>

#include <random>

namespace qs::locomotion {
namespace {

TEST(LegKinematics, ReproducesForwardKinematicsOverTheWorkspace) {
  const model::RobotModel m;
  const LegKinematics kin(m);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int tried = 0;
  for (int i = 0; i < 4000; ++i) {
    const int leg = i % model::kLegs;
    // joint angles inside the limits on the knee-forward branch (knee <= 0)
    Eigen::Vector3d q;
    for (int j = 0; j < 3; ++j) {
      const auto& lim = m.leg_limits[j];
      q[j] = lim.lower + u(rng) * (lim.upper - lim.lower);
    }
    q[2] = m.leg_limits[2].lower * u(rng) * 0.98 - 0.02;
    const Eigen::Vector3d paw = m.paw_position(leg, q);
    const LegSolution s = kin.solve(leg, paw);
    if (!s.reachable) continue;  // the same point needs a rotator beyond its limit
    ++tried;
    EXPECT_LT((m.paw_position(leg, s.q) - paw).norm(), 1e-4) << "leg " << leg;
    EXPECT_LT(s.error, 1e-9);
  }
  EXPECT_GT(tried, 3000);
}

TEST(LegKinematics, StandPoseRoundTrip) {
  const model::RobotModel m;
  const LegKinematics kin(m);
  const Eigen::Vector3d q(m.stand_pose[0], m.stand_pose[1], m.stand_pose[2]);
  for (int leg = 0; leg < model::kLegs; ++leg) {
    const LegSolution s = kin.solve(leg, m.paw_position(leg, q));
    EXPECT_TRUE(s.reachable);
    EXPECT_NEAR((s.q - q).norm(), 0.0, 1e-9) << "leg " << leg;
  }
}

TEST(LegKinematics, FlagsTargetsOutOfReach) {
  const model::RobotModel m;
  const LegKinematics kin(m);
  const Eigen::Vector3d far = m.hip(0) + Eigen::Vector3d(0.0, 0.0, -0.2);
  const LegSolution s = kin.solve(0, far);
  EXPECT_FALSE(s.reachable);
  EXPECT_GT(s.error, 0.05);
}

TEST(LegKinematics, HeadMovesTheCentreOfMassForward) {
  const model::RobotModel m;
  const LegKinematics kin(m);
  LegJoints q{};
  for (int leg = 0; leg < model::kLegs; ++leg)
    for (int j = 0; j < 3; ++j) q[3 * leg + j] = m.stand_pose[j];
  const Eigen::Vector3d g = kin.centre_of_mass(q);
  EXPECT_GT(g.x(), 0.008);  // about 12 mm for a similar robot
  EXPECT_LT(g.x(), 0.025);
  EXPECT_NEAR(g.y(), 0.0, 1e-12);
  EXPECT_LT(g.z(), 0.0);  // the legs hang below the trunk centre
}

}  // namespace
}  // namespace qs::locomotion
