// Sample builders and CDR peeks shared by the monitor's DDS tests.
#pragma once

#include <cstring>
#include <vector>

#include "common/dds/convert.hpp"
#include "common/dds/types.hpp"
#include "common/recording/log_writer.hpp"
#include "common/testing/test_domain.hpp"
#include "common/util/robot_id.hpp"

namespace qs::monitor::test {

inline dds::DomainConfig domain() {
  dds::DomainConfig c;
  c.domain_id = test_support::test_domain();
  return c;
}

template <class T>
T zeroed() {
  T t;
  std::memset(&t, 0, sizeof t);
  return t;
}

// A stream of `topic` in `partition` written by participant "test", for hand-built logs.
inline std::shared_ptr<recording::Stream> log_stream(int64_t id, const char* topic,
                                                     const std::string& partition) {
  auto s = std::make_shared<recording::Stream>();
  s->id = id;
  s->topic = topic;
  s->partition = partition;
  s->writer = "test";
  return s;
}

inline qs_msg_BodySensors body_sensors(RobotKey k, uint32_t tick) {
  auto s = zeroed<qs_msg_BodySensors>();
  s.robot = dds::to_msg(k);
  s.tick = tick;
  s.sim_ns = uint64_t{tick} * 10000000;
  for (int j = 0; j < 12; ++j) s.joint_angle[j] = 0.01f * static_cast<float>(j + tick);
  s.accelerometer[2] = 9.81f;
  return s;
}

inline qs_msg_JointCommand joint_command(RobotKey k, uint32_t tick) {
  auto c = zeroed<qs_msg_JointCommand>();
  c.robot = dds::to_msg(k);
  c.tick = tick;
  c.head_pan = 0.5f;
  return c;
}

inline qs_msg_GameState game_state(uint32_t tick, uint64_t seed = 1) {
  auto g = zeroed<qs_msg_GameState>();
  g.phase = qs_msg_PHASE_PLAYING;
  g.tick = tick;
  g.seed = seed;
  g.robots_total = 6;
  return g;
}

inline qs_msg_RefereeEvent referee_event(uint64_t seq) {
  auto e = zeroed<qs_msg_RefereeEvent>();
  e.seq = seq;
  e.kind = qs_msg_EVENT_BALL_TOUCHED;
  std::strcpy(e.detail, "touch");
  return e;
}

// A camera frame whose pixels live in `pixels` (176 x 144 YUYV, filled from the frame number).
inline qs_msg_CameraFrame camera_frame(RobotKey k, uint32_t frame, std::vector<uint8_t>& pixels) {
  pixels.assign(176 * 144 * 2, static_cast<uint8_t>(frame));
  auto f = zeroed<qs_msg_CameraFrame>();
  f.robot = dds::to_msg(k);
  f.frame = frame;
  f.width = 176;
  f.height = 144;
  qs_borrow(f.data, pixels.data(), static_cast<uint32_t>(pixels.size()));
  return f;
}

// The 32-bit member that follows an 8-byte RobotId (or GameState's phase and clock): the
// tick or frame number of every type above, at byte 12 of the XCDR1 encoding.
inline uint32_t u32_at_12(const uint8_t* cdr, size_t size) {
  uint32_t v = 0;
  if (size >= 16) std::memcpy(&v, cdr + 12, sizeof v);
  return v;
}

}  // namespace qs::monitor::test
