// The simulator converts PhysicsWorld::link_poses() into SceneRobot field by field
// (sim/core/sim_world.cpp); this checks that the physics' link frames are the frames
// robot_in_pose() builds from the model, so that tools rendering scenes from joint angles
// show what the simulator shows.
#include <gtest/gtest.h>

#include "sim/physics/physics_world.hpp"
#include "sim/render/scene.hpp"

namespace qs::render {
namespace {

void expect_same_frame(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const char* what) {
  EXPECT_LT((a.translation() - b.translation()).norm(), 1e-6) << what;
  EXPECT_LT((a.linear() - b.linear()).norm(), 1e-6) << what;
}

TEST(RenderPhysicsAgreement, LinkPosesAreTheModelsForwardKinematics) {
  const model::FieldModel field = model::default_field_model();
  const model::RobotModel m;
  physics::PhysicsWorld world(field, m);
  const int r = world.add_robot(RobotKey{Team::kBlue, 2}, {0.2, -0.3, 0.4});
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.3, 0.1, 0.2);
  X.linear() = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  std::array<double, kLegJoints> q{};
  for (int i = 0; i < kLegJoints; ++i) q[i] = m.stand_pose[i % 3] + 0.05 * (i - 6);
  physics::Pose3 P;
  P.position = X.translation();
  P.orientation = Eigen::Quaterniond(X.linear());
  world.place_robot(r, P, q, 0.4, -0.3);

  const physics::RobotLinkPoses p = world.link_poses(r);
  const SceneRobot s = robot_in_pose(m, Team::kBlue, X, q, 0.4, -0.3);
  expect_same_frame(p.trunk.isometry(), s.X_FieldTrunk, "trunk");
  expect_same_frame(p.head.isometry(), s.X_FieldHead, "head");
  for (int leg = 0; leg < kLegs; ++leg) {
    expect_same_frame(p.thigh[leg].isometry(), s.X_FieldThigh[leg], "thigh");
    expect_same_frame(p.shin[leg].isometry(), s.X_FieldShin[leg], "shin");
    EXPECT_LT((p.paw[leg] - s.paw[leg]).norm(), 1e-6) << "paw " << leg;
  }
  expect_same_frame(world.camera_pose(r).isometry(), camera_pose(m, X, 0.4, -0.3), "camera");
}

}  // namespace
}  // namespace qs::render
