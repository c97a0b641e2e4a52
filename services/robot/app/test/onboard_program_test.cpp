// The onboard program without processes: a camera frame is interpreted with the head angles
// of its own tick (the sensors that announced it), not with those of the tick act() saw last.
#include "services/robot/app/onboard_program.hpp"

#include <gtest/gtest.h>

#include "common/testing/test_domain.hpp"

namespace qs::robot {
namespace {

config::MatchConfig match() {
  config::MatchConfig m;
  m.field = test_support::source_dir() + "/deploy/fields/default.yaml";
  m.robot_model = test_support::source_dir() + "/deploy/robots/quadruped.yaml";
  m.red.program = "stand";
  return m;
}

qs_msg_BodySensors sensors(uint32_t tick, float pan, float tilt) {
  qs_msg_BodySensors s{};
  s.tick = tick;
  s.head_pan = pan;
  s.head_tilt = tilt;
  s.accelerometer[2] = 9.81f;
  return s;
}

qs_msg_GameState game() {
  qs_msg_GameState g{};
  g.phase = qs_msg_PHASE_INITIAL;
  return g;
}

CameraImage frame(bool head_known, double pan, double tilt) {
  CameraImage im;
  im.frame = 1;
  im.tick = 2;
  im.width = 176;
  im.height = 144;
  im.data.assign(176 * 144 * 2, 0x80);
  im.head_known = head_known;
  im.head_pan = pan;
  im.head_tilt = tilt;
  return im;
}

// The camera tilt a program reads a frame with after act() saw the head at `act_tilt`.
double camera_tilt(float act_tilt, const CameraImage& image) {
  OnboardProgram p(RobotKey{Team::kRed, 1}, match());
  p.act(sensors(1, 0.0f, act_tilt), game());
  p.see(image);
  return p.last_camera().tilt;
}

TEST(OnboardProgram, AFrameIsReadWithTheHeadAnglesOfItsOwnTick) {
  // the head moved from level (tick 1, what act() saw) to 0.5 rad down when the frame was taken
  const double own_tick = camera_tilt(0.0f, frame(true, 0.0, -0.5));
  const double previous_tick = camera_tilt(0.0f, frame(false, 0, 0));  // announcing sensors unknown
  const double head_down = camera_tilt(-0.5f, frame(false, 0, 0));
  EXPECT_NEAR(own_tick, head_down, 1e-9);
  EXPECT_GT(std::abs(own_tick - previous_tick), 0.3);
}

}  // namespace
}  // namespace qs::robot
