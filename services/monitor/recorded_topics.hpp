// The topics the monitor records and replay republishes: every topic of
// common/dds/types.hpp, with the QoS intent its writers use.
//
// Reading: state topics (qs_game_state, qs_robot_status, qs_referee_event) are read
// transient local and reliable, so a monitor started late still receives the latest game
// state, each robot's latest status and the recent events. Every other topic is read best effort with a deep keep-last history: such a
// reader matches best-effort and reliable writers alike and never slows a writer down.
//
// Writing (replay): state topics as their writers do (dds::Qos::state / events); the
// others reliable keep-last, which matches best-effort and reliable readers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/dds/types.hpp"

namespace qs::monitor {

enum class TopicKind {
  kStream,  // volatile; sensors, commands, reports
  kState,   // transient local, latest value per instance (qs_game_state, qs_robot_status)
  kEvents,  // transient local, recent history (qs_referee_event)
};

struct RecordedTopic {
  const char* name;                        // "qs_camera_frame"
  const dds_topic_descriptor_t* descriptor;
  TopicKind kind;
  // keep-last depth per instance of the recording reader: what may pile up should the
  // recorder thread be held up (a few seconds of each stream, less for camera frames)
  int32_t recording_depth;
};

// Every topic of types.hpp, in a fixed order.
const std::vector<RecordedTopic>& recorded_topics();
// The entry for a topic name, nullptr if the project has no such topic.
const RecordedTopic* find_recorded_topic(const std::string& name);

// Reader QoS for recording `topic`.
dds::Qos recording_qos(const RecordedTopic& topic);
// Writer QoS for replaying `topic`.
dds::Qos replay_qos(const RecordedTopic& topic);

}  // namespace qs::monitor
