// The robot's edge conversions (robot_msg.hpp): a vision percept becomes the IDL object the
// vision report carries, field by field, with the clamps the wire types need.
#include "services/robot/app/robot_msg.hpp"

#include <gtest/gtest.h>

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
  for (int r = 0; r < kRoleCount; ++r) {
    const auto m = dds::to_msg(static_cast<Role>(r));
    EXPECT_TRUE(dds::valid_role(m)) << r;
    EXPECT_EQ(dds::from_msg(m), static_cast<Role>(r));
  }
  EXPECT_FALSE(dds::valid_role(static_cast<qs_msg_Role>(kRoleCount)));
}

}  // namespace
}  // namespace qs::robot
