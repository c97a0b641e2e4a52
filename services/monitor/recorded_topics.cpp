#include "services/monitor/recorded_topics.hpp"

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

dds::Qos recording_qos(const RecordedTopic& topic) {
  switch (topic.kind) {
    case TopicKind::kState:
      return dds::Qos::state(1).history_depth(topic.recording_depth);
    case TopicKind::kEvents:
      return dds::Qos::events(kEventsDepth).history_depth(topic.recording_depth);
    case TopicKind::kStream:
      break;
  }
  return dds::Qos::sensor_stream(topic.recording_depth, false);
}

dds::Qos replay_qos(const RecordedTopic& topic) {
  switch (topic.kind) {
    case TopicKind::kState:
      return dds::Qos::state(1);
    case TopicKind::kEvents:
      return dds::Qos::events(kEventsDepth);
    case TopicKind::kStream:
      break;
  }
  return dds::Qos::sensor_stream(16, true);
}

}  // namespace qs::monitor
