// The robot's edge conversions (robot_msg.hpp): a vision percept becomes the IDL object the
// vision report carries, field by field, with the clamps the wire types need; the world
// model becomes the belief sample, in the field frame.
#include "services/robot/app/robot_msg.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/dds/convert.hpp"

namespace qs::robot {
namespace {

TEST(RobotMsg, AVisionPerceptBecomesItsIdlObject) {
  vision::ObjectPercept p;
  p.label = ObjectLabel::kBeacon;
  p.beacon_id = 3;
  p.azimuth = 0.25f;
  p.elevation = -0.1f;
  p.distance = 1.5f;
  p.area = 300;
  p.bbox = {60, 90, 80, 110};
  p.too_close = true;
  const qs_msg_VisionObject m = to_msg(p);
  EXPECT_EQ(m.label, qs_msg_OBJ_BEACON);
  EXPECT_EQ(m.beacon_id, 3);
  EXPECT_FLOAT_EQ(m.azimuth, 0.25f);
  EXPECT_FLOAT_EQ(m.elevation, -0.1f);
  EXPECT_FLOAT_EQ(m.distance, 1.5f);
  EXPECT_EQ(m.area, 300u);
  EXPECT_EQ(m.bbox.x0, 60);
  EXPECT_EQ(m.bbox.y0, 90);
  EXPECT_EQ(m.bbox.x1, 80);
  EXPECT_EQ(m.bbox.y1, 110);
  EXPECT_TRUE(m.too_close);
}

TEST(RobotMsg, OutOfRangeValuesAreClampedToTheWireTypes) {
  vision::ObjectPercept p;
  p.beacon_id = 300;
  p.bbox = {-5, 0, 70000, 10};
  const qs_msg_VisionObject m = to_msg(p);
  EXPECT_EQ(m.beacon_id, 255);
  EXPECT_EQ(m.bbox.x0, 0);
  EXPECT_EQ(m.bbox.x1, 0xFFFF);
}

TEST(RobotMsg, LabelsAndRolesKeepTheirMeaning) {
  EXPECT_EQ(to_msg(ObjectLabel::kEdge), qs_msg_OBJ_EDGE);
  EXPECT_EQ(to_percept_label(ObjectLabel::kGoalBlue), PerceptLabel::kGoalBlue);
  EXPECT_EQ(dds::to_msg(Role::kGoalie), qs_msg_ROLE_GOALIE);
  EXPECT_EQ(dds::to_msg(Role::kGoToBall), qs_msg_ROLE_GO_TO_BALL);
  for (int r = 0; r < kMaxRoles; ++r) {
    const auto m = dds::to_msg(static_cast<Role>(r));
    EXPECT_TRUE(dds::valid_role(m)) << r;
    EXPECT_EQ(dds::from_msg(m), static_cast<Role>(r));
  }
  EXPECT_EQ(dds::to_msg(team_role(0)), qs_msg_ROLE_TEAM_1);
  EXPECT_STREQ(role_name(team_role(0)), "team_1");
  EXPECT_FALSE(dds::valid_role(static_cast<qs_msg_Role>(kMaxRoles)));
}

TEST(RobotMsg, TheWorldModelBecomesTheBeliefInTheFieldFrame) {
  strategy::WorldModel w;
  w.self.X_FieldBody = {1.0, 0.5, M_PI / 2};  // at (1, 0.5), facing +y
  w.self.sigma = 0.1;
  w.self.heading_sigma = 0.05;
  w.ball.known = w.ball.seen = true;
  w.ball.p_Body = {2.0, 0.0};  // 2 m straight ahead
  w.ball.last_seen = 9.9;
  w.ball.certainty = 1;
  strategy::PlayerModel partner;
  partner.known = true;
  partner.p_Body = {0.0, 1.0};  // 1 m to the left: -x on the field
  partner.last_seen = 9.0;
  partner.too_close = true;
  strategy::PlayerModel forgotten;  // not known: not sent
  w.partners = {partner, forgotten};
  BeliefSample b = to_belief(RobotKey{Team::kBlue, 2}, 1000, 10.0, w);
  const qs_msg_RobotBelief& m = b.msg();
  EXPECT_EQ(m.robot.team, qs_msg_TEAM_BLUE);
  EXPECT_EQ(m.robot.number, 2);
  EXPECT_EQ(m.tick, 1000u);
  EXPECT_DOUBLE_EQ(m.pose_estimate.y, 0.5);
  EXPECT_FLOAT_EQ(m.heading_sigma, 0.05f);
  EXPECT_TRUE(m.ball.known && m.ball.seen);
  EXPECT_NEAR(m.ball.x, 1.0, 1e-12);
  EXPECT_NEAR(m.ball.y, 2.5, 1e-12);
  EXPECT_NEAR(m.ball.age, 0.1, 1e-6);
  // pose 0.1, heading 0.05 rad at 2 m, range 7 % of 2 m
  EXPECT_NEAR(m.ball.sigma, std::sqrt(0.01 + 0.01 + 0.14 * 0.14), 1e-6);
  ASSERT_EQ(m.players._length, 1u);
  EXPECT_EQ(m.players._buffer[0].side, qs_msg_PLAYER_PARTNER);
  EXPECT_NEAR(m.players._buffer[0].x, 0.0, 1e-12);
  EXPECT_NEAR(m.players._buffer[0].y, 0.5, 1e-12);
  EXPECT_NEAR(m.players._buffer[0].age, 1.0, 1e-6);
  EXPECT_TRUE(m.players._buffer[0].too_close);
  // an unknown ball is all zero
  w.ball.known = false;
  const qs_msg_BallBelief unknown = to_belief(RobotKey{Team::kBlue, 2}, 1000, 10.0, w).msg().ball;
  EXPECT_FALSE(unknown.seen);
  EXPECT_EQ(unknown.x, 0.0);
  EXPECT_EQ(unknown.sigma, 0.0f);
}

}  // namespace
}  // namespace qs::robot
