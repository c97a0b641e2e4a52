// Every topic type survives a trip through DDS (serialize, loopback, deserialize).
#include <gtest/gtest.h>

#include <cstring>
#include <thread>
#include <vector>

#include "common/dds/types.hpp"
#include "common/testing/test_domain.hpp"

using namespace qs;
using namespace std::chrono_literals;

namespace {

template <class T>
T zeroed() {
  T t;
  std::memset(&t, 0, sizeof t);
  return t;
}

// Writes `in` on a fresh topic and returns the received sample through `check`.
template <class T, class Check>
void roundtrip(const char* topic_name, const T& in, Check check) {
  dds::DomainConfig c;
  c.domain_id = test_support::test_domain();
  dds::Participant p(c, std::string("test/roundtrip/") + topic_name);
  dds::Topic<T> topic(p, topic_name);
  dds::Publisher pub(p, {"roundtrip"});
  dds::Subscriber sub(p, {"roundtrip"});
  dds::Reader<T> r(sub, topic, dds::Qos::command());
  dds::Writer<T> w(pub, topic, dds::Qos::command());
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  w.write(in);
  size_t got = 0;
  for (int i = 0; i < 300 && got == 0; ++i) {
    got = r.take_each([&](const T& out, const dds_sample_info_t&) { check(out); });
    if (!got) std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(got, 1u) << topic_name;
}

qs_msg_RobotId blue3() {
  qs_msg_RobotId id;
  id.team = qs_msg_TEAM_BLUE;
  id.number = 3;
  return id;
}

void expect_blue3(const qs_msg_RobotId& id) {
  EXPECT_EQ(id.team, qs_msg_TEAM_BLUE);
  EXPECT_EQ(id.number, 3);
}

}  // namespace

TEST(IdlRoundTrip, CameraFrame) {
  std::vector<uint8_t> pixels(176 * 144 * 2);
  for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<uint8_t>(i * 7);
  auto f = zeroed<qs_msg_CameraFrame>();
  f.robot = blue3();
  f.frame = 12;
  f.tick = 400;
  f.capture_ns = 123456789012ull;
  f.wall_ns = 5;
  f.layout = qs_msg_PIXEL_YUYV;
  f.width = 176;
  f.height = 144;
  qs_borrow(f.data, pixels.data(), static_cast<uint32_t>(pixels.size()));
  roundtrip(topics::kCameraFrame, f, [&](const qs_msg_CameraFrame& o) {
    expect_blue3(o.robot);
    EXPECT_EQ(o.frame, 12u);
    EXPECT_EQ(o.tick, 400u);
    EXPECT_EQ(o.capture_ns, 123456789012ull);
    EXPECT_EQ(o.layout, qs_msg_PIXEL_YUYV);
    EXPECT_EQ(o.width, 176);
    EXPECT_EQ(o.height, 144);
    ASSERT_EQ(o.data._length, pixels.size());
    EXPECT_EQ(std::memcmp(o.data._buffer, pixels.data(), pixels.size()), 0);
  });
}

TEST(IdlRoundTrip, BodySensors) {
  auto s = zeroed<qs_msg_BodySensors>();
  s.robot = blue3();
  s.tick = 9;
  s.sim_ns = 90000000;
  for (int i = 0; i < 12; ++i) {
    s.joint_angle[i] = 0.1f * static_cast<float>(i);
    s.joint_velocity[i] = -0.5f * static_cast<float>(i);
  }
  s.head_pan = 0.25f;
  s.head_tilt = -0.5f;
  s.accelerometer[2] = 9.81f;
  s.paw_contact[1] = true;
  s.ball_touch = true;
  s.camera_frame = 3;
  roundtrip(topics::kBodySensors, s, [&](const qs_msg_BodySensors& o) {
    expect_blue3(o.robot);
    EXPECT_EQ(o.tick, 9u);
    EXPECT_EQ(o.sim_ns, 90000000u);
    for (int i = 0; i < 12; ++i) {
      EXPECT_FLOAT_EQ(o.joint_angle[i], s.joint_angle[i]);
      EXPECT_FLOAT_EQ(o.joint_velocity[i], s.joint_velocity[i]);
    }
    EXPECT_FLOAT_EQ(o.head_pan, 0.25f);
    EXPECT_FLOAT_EQ(o.head_tilt, -0.5f);
    EXPECT_FLOAT_EQ(o.accelerometer[2], 9.81f);
    EXPECT_FALSE(o.paw_contact[0]);
    EXPECT_TRUE(o.paw_contact[1]);
    EXPECT_TRUE(o.ball_touch);
    EXPECT_EQ(o.camera_frame, 3u);
  });
}

TEST(IdlRoundTrip, JointCommand) {
  auto c = zeroed<qs_msg_JointCommand>();
  c.robot = blue3();
  c.tick = 77;
  for (int i = 0; i < 12; ++i) c.leg_target[i] = 0.05f * static_cast<float>(i) - 0.3f;
  c.head_pan = 0.7f;
  c.head_tilt = -0.2f;
  roundtrip(topics::kJointCommand, c, [&](const qs_msg_JointCommand& o) {
    expect_blue3(o.robot);
    EXPECT_EQ(o.tick, 77u);
    for (int i = 0; i < 12; ++i) EXPECT_FLOAT_EQ(o.leg_target[i], c.leg_target[i]);
    EXPECT_FLOAT_EQ(o.head_pan, 0.7f);
    EXPECT_FLOAT_EQ(o.head_tilt, -0.2f);
  });
}

TEST(IdlRoundTrip, VisionReport) {
  std::vector<qs_msg_VisionObject> objs(2);
  std::memset(objs.data(), 0, sizeof(qs_msg_VisionObject) * objs.size());
  objs[0].label = qs_msg_OBJ_BALL;
  objs[0].azimuth = 0.1f;
  objs[0].elevation = -0.2f;
  objs[0].distance = 0.8f;
  objs[0].area = 150;
  objs[0].bbox = {10, 20, 30, 40};
  objs[1].label = qs_msg_OBJ_BEACON;
  objs[1].beacon_id = 5;
  objs[1].too_close = true;
  auto v = zeroed<qs_msg_VisionReport>();
  v.robot = blue3();
  v.frame = 33;
  v.latency_us = 1500;
  v.processing_us = 40;
  qs_borrow(v.objects, objs.data(), 2);
  roundtrip(topics::kVisionReport, v, [&](const qs_msg_VisionReport& o) {
    expect_blue3(o.robot);
    EXPECT_EQ(o.frame, 33u);
    EXPECT_EQ(o.latency_us, 1500u);
    EXPECT_EQ(o.processing_us, 40u);
    ASSERT_EQ(o.objects._length, 2u);
    EXPECT_EQ(o.objects._buffer[0].label, qs_msg_OBJ_BALL);
    EXPECT_FLOAT_EQ(o.objects._buffer[0].azimuth, 0.1f);
    EXPECT_FLOAT_EQ(o.objects._buffer[0].elevation, -0.2f);
    EXPECT_FLOAT_EQ(o.objects._buffer[0].distance, 0.8f);
    EXPECT_EQ(o.objects._buffer[0].area, 150u);
    EXPECT_EQ(o.objects._buffer[0].bbox.x1, 30);
    EXPECT_EQ(o.objects._buffer[0].bbox.y1, 40);
    EXPECT_EQ(o.objects._buffer[1].beacon_id, 5);
    EXPECT_TRUE(o.objects._buffer[1].too_close);
  });
}

TEST(IdlRoundTrip, RobotStatus) {
  std::vector<float> weights{500.f, 498.5f, 3620.f};
  auto s = zeroed<qs_msg_RobotStatus>();
  s.robot = blue3();
  s.tick = 5;
  s.role = qs_msg_ROLE_INTERCEPTOR;
  s.selected_rule = 2;
  qs_borrow(s.rule_weights, weights.data(), 3);
  s.gait = qs_msg_GAIT_TURN_LEFT;
  s.gait_phase = 0.75f;
  s.fallen = true;
  s.falls = 2;
  s.touches = 4;
  s.pose_estimate = {0.5, -0.25, 1.5};
  s.pose_sigma = 0.1f;
  s.timings.locomotion_us = 12;
  s.timings.missed_ticks = 3;
  roundtrip(topics::kRobotStatus, s, [&](const qs_msg_RobotStatus& o) {
    expect_blue3(o.robot);
    EXPECT_EQ(o.role, qs_msg_ROLE_INTERCEPTOR);
    EXPECT_EQ(o.selected_rule, 2);
    ASSERT_EQ(o.rule_weights._length, 3u);
    EXPECT_FLOAT_EQ(o.rule_weights._buffer[2], 3620.f);
    EXPECT_EQ(o.gait, qs_msg_GAIT_TURN_LEFT);
    EXPECT_FLOAT_EQ(o.gait_phase, 0.75f);
    EXPECT_TRUE(o.fallen);
    EXPECT_EQ(o.falls, 2u);
    EXPECT_EQ(o.touches, 4u);
    EXPECT_DOUBLE_EQ(o.pose_estimate.y, -0.25);
    EXPECT_DOUBLE_EQ(o.pose_estimate.theta, 1.5);
    EXPECT_FLOAT_EQ(o.pose_sigma, 0.1f);
    EXPECT_EQ(o.timings.locomotion_us, 12u);
    EXPECT_EQ(o.timings.missed_ticks, 3u);
  });
}

TEST(IdlRoundTrip, RobotBelief) {
  std::vector<qs_msg_PerceivedPlayer> players{
      {qs_msg_PLAYER_PARTNER, 0.5, -0.25, 0.125f, 0.9f, true, false},
      {qs_msg_PLAYER_OPPONENT, -1.0, 0.75, 1.5f, 0.4f, false, true}};
  auto b = zeroed<qs_msg_RobotBelief>();
  b.robot = blue3();
  b.tick = 700;
  b.pose_estimate = {0.5, -0.25, 1.5};
  b.pose_sigma = 0.1f;
  b.heading_sigma = 0.05f;
  b.ball = {true, true, 0.25, -0.5, 0.12f, 0.05f, 1.0f};
  qs_borrow(b.players, players.data(), 2);
  roundtrip(topics::kRobotBelief, b, [&](const qs_msg_RobotBelief& o) {
    expect_blue3(o.robot);
    EXPECT_EQ(o.tick, 700u);
    EXPECT_DOUBLE_EQ(o.pose_estimate.theta, 1.5);
    EXPECT_FLOAT_EQ(o.heading_sigma, 0.05f);
    EXPECT_TRUE(o.ball.known && o.ball.seen);
    EXPECT_DOUBLE_EQ(o.ball.y, -0.5);
    EXPECT_FLOAT_EQ(o.ball.sigma, 0.12f);
    ASSERT_EQ(o.players._length, 2u);
    EXPECT_EQ(o.players._buffer[1].side, qs_msg_PLAYER_OPPONENT);
    EXPECT_DOUBLE_EQ(o.players._buffer[1].y, 0.75);
    EXPECT_TRUE(o.players._buffer[1].too_close);
    EXPECT_FLOAT_EQ(o.players._buffer[0].age, 0.125f);
  });
}

TEST(IdlRoundTrip, GameState) {
  auto g = zeroed<qs_msg_GameState>();
  g.phase = qs_msg_PHASE_PLAYING;
  g.clock = qs_msg_CLOCK_MODE_LOCKSTEP;
  g.tick = 1000;
  g.match_time = 10.0;
  g.duration = 600.0;
  g.half = 2;
  g.score_red = 1;
  g.score_blue = 2;
  g.kickoff = qs_msg_TEAM_BLUE;
  g.robots_alive = 5;
  g.robots_total = 6;
  g.real_time_factor = 4.5;
  g.world_hash = 0xdeadbeefcafef00dull;
  g.seed = 42;
  roundtrip(topics::kGameState, g, [&](const qs_msg_GameState& o) {
    EXPECT_EQ(o.phase, qs_msg_PHASE_PLAYING);
    EXPECT_EQ(o.clock, qs_msg_CLOCK_MODE_LOCKSTEP);
    EXPECT_EQ(o.tick, 1000u);
    EXPECT_DOUBLE_EQ(o.match_time, 10.0);
    EXPECT_DOUBLE_EQ(o.duration, 600.0);
    EXPECT_EQ(o.half, 2);
    EXPECT_EQ(o.score_red, 1);
    EXPECT_EQ(o.score_blue, 2);
    EXPECT_EQ(o.kickoff, qs_msg_TEAM_BLUE);
    EXPECT_EQ(o.robots_alive, 5);
    EXPECT_EQ(o.robots_total, 6);
    EXPECT_DOUBLE_EQ(o.real_time_factor, 4.5);
    EXPECT_EQ(o.world_hash, 0xdeadbeefcafef00dull);
    EXPECT_EQ(o.seed, 42u);
  });
}

TEST(IdlRoundTrip, RefereeEvent) {
  char detail[] = "ball wholly past the blue goal line";
  auto e = zeroed<qs_msg_RefereeEvent>();
  e.seq = 8;
  e.kind = qs_msg_EVENT_GOAL;
  e.tick = 321;
  e.match_time = 3.21;
  e.team = qs_msg_TEAM_RED;
  e.has_robot = true;
  e.robot = blue3();
  std::strncpy(e.detail, detail, sizeof e.detail - 1);
  roundtrip(topics::kRefereeEvent, e, [&](const qs_msg_RefereeEvent& o) {
    EXPECT_EQ(o.seq, 8u);
    EXPECT_EQ(o.kind, qs_msg_EVENT_GOAL);
    EXPECT_EQ(o.tick, 321u);
    EXPECT_DOUBLE_EQ(o.match_time, 3.21);
    EXPECT_EQ(o.team, qs_msg_TEAM_RED);
    EXPECT_TRUE(o.has_robot);
    expect_blue3(o.robot);
    EXPECT_STREQ(o.detail, detail);
  });
}

TEST(IdlRoundTrip, GroundTruth) {
  std::vector<qs_msg_RobotTruth> robots(2);
  std::memset(robots.data(), 0, sizeof(qs_msg_RobotTruth) * 2);
  robots[1].robot = blue3();
  robots[1].trunk.position = {1.0, -0.5, 0.1};
  robots[1].trunk.orientation = {1.0, 0.0, 0.0, 0.0};
  robots[1].trunk.angular_velocity.z = 0.3;
  robots[1].fallen = true;
  auto t = zeroed<qs_msg_GroundTruth>();
  t.tick = 11;
  t.match_time = 0.11;
  t.ball.position = {0.2, 0.3, 0.04};
  t.ball.linear_velocity = {-1.0, 0.0, 0.0};
  qs_borrow(t.robots, robots.data(), 2);
  roundtrip(topics::kGroundTruth, t, [&](const qs_msg_GroundTruth& o) {
    EXPECT_EQ(o.tick, 11u);
    EXPECT_DOUBLE_EQ(o.ball.position.y, 0.3);
    EXPECT_DOUBLE_EQ(o.ball.linear_velocity.x, -1.0);
    ASSERT_EQ(o.robots._length, 2u);
    expect_blue3(o.robots._buffer[1].robot);
    EXPECT_DOUBLE_EQ(o.robots._buffer[1].trunk.position.y, -0.5);
    EXPECT_DOUBLE_EQ(o.robots._buffer[1].trunk.orientation.w, 1.0);
    EXPECT_DOUBLE_EQ(o.robots._buffer[1].trunk.angular_velocity.z, 0.3);
    EXPECT_TRUE(o.robots._buffer[1].fallen);
  });
}
