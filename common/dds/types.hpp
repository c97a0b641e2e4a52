// The project's topic types and names, registered with the DDS layer.
//
// Topic names and the partition scheme (docs/architecture.md):
//   robot/<team>/<number>  a robot's camera frames, body sensors, joint commands,
//                          vision reports, status and belief
//   game                   game state and referee events (everyone reads)
//   truth                  ground truth (only the monitor reads)
//   record/robot/<team>/<number>  the simulator's copies of that robot's camera frames due
//                          for recording (1 in monitor.camera_every; only the monitor reads)
#pragma once

#include <string>

#include "commands.h"
#include "common.h"
#include "common/dds/dds.hpp"
#include "game.h"
#include "perception.h"
#include "sensors.h"

#define QS_DDS_TYPE(T)                                                      \
  template <>                                                               \
  struct qs::dds::TypeTraits<T> {                                           \
    static const dds_topic_descriptor_t* descriptor() { return &T##_desc; } \
  };

QS_DDS_TYPE(qs_msg_CameraFrame)
QS_DDS_TYPE(qs_msg_BodySensors)
QS_DDS_TYPE(qs_msg_JointCommand)
QS_DDS_TYPE(qs_msg_VisionReport)
QS_DDS_TYPE(qs_msg_RobotStatus)
QS_DDS_TYPE(qs_msg_RobotBelief)
QS_DDS_TYPE(qs_msg_GameState)
QS_DDS_TYPE(qs_msg_RefereeEvent)
QS_DDS_TYPE(qs_msg_GroundTruth)

namespace qs::topics {
inline constexpr const char* kCameraFrame = "qs_camera_frame";
inline constexpr const char* kBodySensors = "qs_body_sensors";
inline constexpr const char* kJointCommand = "qs_joint_command";
inline constexpr const char* kVisionReport = "qs_vision_report";
inline constexpr const char* kRobotStatus = "qs_robot_status";
inline constexpr const char* kRobotBelief = "qs_robot_belief";
inline constexpr const char* kGameState = "qs_game_state";
inline constexpr const char* kRefereeEvent = "qs_referee_event";
inline constexpr const char* kGroundTruth = "qs_ground_truth";

inline constexpr const char* kGamePartition = "game";
inline constexpr const char* kTruthPartition = "truth";

// The partition of the camera frames due for recording: "record/robot/red/1" holds the
// frames of "robot/red/1" that a monitor keeping 1 in N records, so that it receives those
// alone; its recording stores them under the robot's partition, as if read there.
inline constexpr const char* kRecordPrefix = "record/";
inline std::string record_partition(const std::string& robot_partition) {
  return kRecordPrefix + robot_partition;
}
inline bool is_record_partition(const std::string& partition) {
  return partition.rfind(kRecordPrefix, 0) == 0;
}
// "record/robot/red/1" -> "robot/red/1"; any other partition as it is.
inline std::string recorded_from(const std::string& partition) {
  return is_record_partition(partition)
             ? partition.substr(std::char_traits<char>::length(kRecordPrefix))
             : partition;
}
// Whether camera frame `frame` (1, 2, ... per robot) is recorded when 1 in `every` is kept:
// frames 1, 1 + every, 1 + 2 every, ...
inline bool frame_due_for_recording(uint64_t frame, int every) {
  return frame >= 1 && (every <= 1 || (frame - 1) % static_cast<uint64_t>(every) == 0);
}
}  // namespace qs::topics

// Points a bounded sequence at caller-owned memory (no copy; not released by DDS).
template <class Seq, class E>
void qs_borrow(Seq& seq, E* data, uint32_t n) {
  seq._buffer = data;
  seq._length = n;
  seq._maximum = n;
  seq._release = false;
}
