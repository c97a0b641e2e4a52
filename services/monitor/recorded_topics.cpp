#include "services/monitor/recorded_topics.hpp"

#include <cstring>

#include "common/dds/cdr.hpp"

namespace qs::monitor {

namespace {
constexpr int32_t kEventsDepth = 64;  // as the referee keeps them (dds::Qos::events)
}  // namespace

const std::vector<RecordedTopic>& recorded_topics() {
  static const std::vector<RecordedTopic> all = {
      // 2 s of frames at 15/s: 50 KB each, 6 robots
      {topics::kCameraFrame, &qs_msg_CameraFrame_desc, TopicKind::kStream, 32},
      // 5 s of the 100 Hz streams
      {topics::kBodySensors, &qs_msg_BodySensors_desc, TopicKind::kStream, 512},
      {topics::kJointCommand, &qs_msg_JointCommand_desc, TopicKind::kStream, 512},
      {topics::kVisionReport, &qs_msg_VisionReport_desc, TopicKind::kStream, 128},
      // robot status is state (transient local): a late monitor gets every robot's latest
      {topics::kRobotStatus, &qs_msg_RobotStatus_desc, TopicKind::kState, 64},
      {topics::kRobotBelief, &qs_msg_RobotBelief_desc, TopicKind::kState, 64},
      {topics::kGameState, &qs_msg_GameState_desc, TopicKind::kState, 512},
      {topics::kRefereeEvent, &qs_msg_RefereeEvent_desc, TopicKind::kEvents, 512},
      {topics::kGroundTruth, &qs_msg_GroundTruth_desc, TopicKind::kStream, 512},
  };
  return all;
}

const RecordedTopic* find_recorded_topic(const std::string& name) {
  for (const auto& t : recorded_topics())
    if (name == t.name) return &t;
  return nullptr;
}

namespace {
// decodes `T` and hands it to `fn`, which fills the numbers
template <class T, class Fn>
SampleNumbers numbers_of(const uint8_t* cdr, size_t size, Fn fn) {
  SampleNumbers n;
  dds::Decoded<T> d;
  if (d.decode(cdr, size)) fn(*d, n);
  return n;
}
}  // namespace

SampleNumbers sample_numbers(const RecordedTopic& topic, const uint8_t* cdr, size_t size) {
  const auto is = [&](const char* name) { return std::strcmp(topic.name, name) == 0; };
  if (is(topics::kCameraFrame))
    return numbers_of<qs_msg_CameraFrame>(cdr, size, [](const auto& s, SampleNumbers& n) {
      n.seq = s.frame;
      n.tick = s.tick;
    });
  if (is(topics::kBodySensors))
    return numbers_of<qs_msg_BodySensors>(
        cdr, size, [](const auto& s, SampleNumbers& n) { n.seq = n.tick = s.tick; });
  if (is(topics::kJointCommand))
    return numbers_of<qs_msg_JointCommand>(
        cdr, size, [](const auto& s, SampleNumbers& n) { n.seq = n.tick = s.tick; });
  if (is(topics::kVisionReport))
    return numbers_of<qs_msg_VisionReport>(
        cdr, size, [](const auto& s, SampleNumbers& n) { n.seq = s.frame; });
  if (is(topics::kRobotStatus))
    return numbers_of<qs_msg_RobotStatus>(cdr, size,
                                          [](const auto& s, SampleNumbers& n) { n.tick = s.tick; });
  if (is(topics::kRobotBelief))
    return numbers_of<qs_msg_RobotBelief>(cdr, size,
                                          [](const auto& s, SampleNumbers& n) { n.tick = s.tick; });
  if (is(topics::kGameState))
    return numbers_of<qs_msg_GameState>(cdr, size, [](const auto& s, SampleNumbers& n) {
      n.seq = s.tick;  // the tick played next, not one played: no `tick`
      n.lockstep = s.clock == qs_msg_CLOCK_MODE_LOCKSTEP;
    });
  if (is(topics::kRefereeEvent))
    return numbers_of<qs_msg_RefereeEvent>(cdr, size, [](const auto& s, SampleNumbers& n) {
      n.seq = s.seq;
      n.tick = s.tick;
    });
  if (is(topics::kGroundTruth))
    return numbers_of<qs_msg_GroundTruth>(
        cdr, size, [](const auto& s, SampleNumbers& n) { n.seq = n.tick = s.tick; });
  return {};
}

dds::Qos recording_qos(const RecordedTopic& topic, bool reliable) {
  switch (topic.kind) {
    case TopicKind::kState:
      return dds::Qos::state(1).history_depth(topic.recording_depth);
    case TopicKind::kEvents:
      return dds::Qos::events(kEventsDepth).history_depth(topic.recording_depth);
    case TopicKind::kStream:
      break;
  }
  if (!reliable) return dds::Qos::sensor_stream(topic.recording_depth, false);
  // a full history makes a reliable writer wait (and resend) rather than lose samples
  return dds::Qos::sensor_stream(topic.recording_depth, true).keep_all_up_to(topic.recording_depth);
}

dds::Qos replay_qos(const RecordedTopic& topic) {
  // late joiners still get what the original writers would give them (durability service)
  switch (topic.kind) {
    case TopicKind::kState:
      return dds::Qos::state(1).keep_all(kReplayMaxBlocking);
    case TopicKind::kEvents:
      return dds::Qos::events(kEventsDepth).keep_all(kReplayMaxBlocking);
    case TopicKind::kStream:
      break;
  }
  return dds::Qos::sensor_stream(1, true).keep_all(kReplayMaxBlocking);
}

}  // namespace qs::monitor
