// The external robot's test, on the test kit: a 10 s match (examples/external_robot/
// match.yaml) in which the launcher leaves red/3 to this program; from the recording, red/3's
// trunk moved and its vision reports saw the ball.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "common/testkit/testkit.hpp"

using namespace qs;
using namespace std::chrono_literals;

TEST(ExternalRobot, WalksAndSeesTheBallInTheRecording) {
  testkit::MatchOptions options;
  options.config = "examples/external_robot/match.yaml";
  options.duration = 10;
  options.external = {"red/3"};
  testkit::Match match(options);
  testkit::ChildProcess robot(
      "red3", {std::getenv("QS_EXTERNAL_ROBOT"), "--team", "red", "--number", "3", "--domain",
               std::to_string(match.domain()), "--match", options.config});
  ASSERT_TRUE(match.wait_ready(90s)) << match.output() << robot.output();
  ASSERT_EQ(match.wait(150s), 0) << match.output() << robot.output();
  ASSERT_EQ(robot.wait(20s), 0) << robot.output();

  const testkit::Recording log(match.recording());
  double first_x = NAN, first_y = NAN, farthest = 0;  // red/3's trunk, m
  log.each<qs_msg_GroundTruth>(
      topics::kGroundTruth, [&](const qs_msg_GroundTruth& gt, const std::string&) {
        for (uint32_t i = 0; i < gt.robots._length; ++i) {
          const qs_msg_RobotTruth& r = gt.robots._buffer[i];
          if (r.robot.team != qs_msg_TEAM_RED || r.robot.number != 3) continue;
          if (std::isnan(first_x)) first_x = r.trunk.position.x, first_y = r.trunk.position.y;
          farthest = std::max(
              farthest, std::hypot(r.trunk.position.x - first_x, r.trunk.position.y - first_y));
        }
      });
  EXPECT_GT(farthest, 0.2) << "red/3 walked (m from where it started)";
  int ball_frames = 0;
  const size_t reports = log.each<qs_msg_VisionReport>(
      topics::kVisionReport,
      [&](const qs_msg_VisionReport& v, const std::string&) {
        for (uint32_t i = 0; i < v.objects._length; ++i)
          if (v.objects._buffer[i].label == qs_msg_OBJ_BALL) return void(++ball_frames);
      },
      "robot/red/3");
  EXPECT_GT(reports, 50u) << "a vision report per camera frame";
  EXPECT_GT(ball_frames, 5) << "frames in which red/3 saw the ball";
}
