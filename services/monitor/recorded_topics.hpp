// The topics the monitor records and replay republishes: every topic of
// common/dds/types.hpp, with the QoS intent its writers use.
//
// Reading: state topics (qs_game_state, qs_robot_status, qs_robot_belief, qs_referee_event)
// are read transient local and reliable, so a monitor started late still receives the
// latest game state, each robot's latest status and belief and the recent events. Every other topic
// is read by two readers with a deep keep-last history: a reliable one (matches reliable writers
// only; what the network drops is resent) and a best-effort one that keeps only the
// samples of best-effort writers. A keep-last reader never slows a writer down.
//
// Writing (replay): state topics as their writers do (dds::Qos::state / events) but
// keep-all, the others reliable keep-all: a write waits while the readers have not
// acknowledged enough, so replaying as fast as possible loses nothing.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/dds/types.hpp"

namespace qs::monitor {

enum class TopicKind {
  kStream,  // volatile; sensors, commands, reports
  kState,   // transient local, latest value per instance (game state, robot status, belief)
  kEvents,  // transient local, recent history (qs_referee_event)
};

struct RecordedTopic {
  const char* name;  // "qs_camera_frame"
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

// The numbers a sample carries, decoded from its bytes (nothing if they do not decode).
struct SampleNumbers {
  // The number that counts up by one per sample of a writer's instance, for gap counting:
  // tick (body sensors, joint commands, ground truth, game state), frame (camera frames,
  // vision reports), seq (referee events). Robot statuses and beliefs have none (every 200 ms).
  std::optional<uint64_t> seq;
  std::optional<uint64_t>
      tick;               // the simulator tick played that the sample belongs to, when it says
  bool lockstep = false;  // game state only: its clock mode
};
SampleNumbers sample_numbers(const RecordedTopic& topic, const uint8_t* cdr, size_t size);

// Reader QoS for recording `topic`. Stream topics get two readers: a reliable one, which
// receives everything a reliable writer keeps (retransmissions included), and a best-effort
// one for best-effort writers (`reliable` false); state and event topics are reliable.
dds::Qos recording_qos(const RecordedTopic& topic, bool reliable = true);
// How long a replay write may wait for acknowledgements before it counts as undelivered.
inline constexpr std::chrono::milliseconds kReplayMaxBlocking{10000};
// Writer QoS for replaying `topic`.
dds::Qos replay_qos(const RecordedTopic& topic);

}  // namespace qs::monitor
