// A robot process's DDS edge. The onboard modules never see DDS; this adapter turns
// samples into plain structs and back.
//
// Joins only partition robot/<team>/<n> (its own data) and "game" (read-only).
// Reads:  qs_game_state, qs_referee_event (game); qs_body_sensors, qs_camera_frame (own).
// Writes: qs_joint_command, qs_vision_report, qs_robot_status, qs_robot_belief (own).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "common/dds/types.hpp"
#include "common/util/robot_id.hpp"

namespace qs::robot {

// One camera image as received.
struct CameraImage {
  uint32_t frame = 0;
  uint32_t tick = 0;
  uint64_t capture_ns = 0;        // simulated capture time
  uint64_t captured_wall_ns = 0;  // CLOCK_REALTIME when the simulator published it (0 if unknown)
  uint64_t received_wall_ns = 0;  // CLOCK_REALTIME when taken from DDS
  qs_msg_PixelLayout layout = qs_msg_PIXEL_YUYV;
  int width = 0, height = 0;  // px
  std::vector<uint8_t> data;
  // The head angles (rad) of the body sensors that announced this frame: the head's pose at
  // the tick the image was taken. Unknown for a frame that arrived before those sensors.
  bool head_known = false;
  double head_pan = 0, head_tilt = 0;
};

class RobotNode {
 public:
  RobotNode(const dds::DomainConfig& domain, RobotKey key);
  ~RobotNode();
  const RobotKey& key() const { return key_; }
  int domain_id() const { return domain_id_; }

  // Waits for the simulator's game state (it says lockstep or real time); nullopt on shutdown.
  std::optional<qs_msg_GameState> wait_for_game();
  // Creates the sensor and command endpoints with the QoS the clock mode needs.
  void open_streams(bool lockstep);

  // Waits for the next body-sensor sample (oldest first); false on timeout or shutdown.
  bool next_sensors(qs_msg_BodySensors& out, std::chrono::nanoseconds timeout);
  // The writer's source timestamp (ns since the epoch) of the sample next_sensors gave last.
  int64_t last_sensors_source_ns() const { return last_sensors_source_ns_; }
  // Lockstep: waits until camera frame `number` (the one the tick's sensors announce)
  // arrived; frames of other numbers never stand in for it (a rogue frame numbered far ahead
  // is refused, not taken for the newest). False on timeout or shutdown.
  bool wait_frame(uint32_t number, CameraImage& out, std::chrono::nanoseconds timeout);
  // Real time, vision thread: waits for a frame newer than the last one taken and no newer
  // than the sensors have announced (plus the one in flight); false on timeout or shutdown.
  // Uses its own waitset, so it may run beside next_sensors().
  bool wait_new_frame(CameraImage& out, std::chrono::nanoseconds timeout);
  // Frames refused because the sensors never announced their number (or announced it long ago).
  uint64_t refused_frames() const;

  // Before exit: waits until every reliable reader (the simulator, the monitor)
  // acknowledged what this robot wrote; false on timeout.
  bool flush(std::chrono::milliseconds timeout) const;
  void send(const qs_msg_JointCommand& c) const;
  void send(const qs_msg_VisionReport& v) const;
  void send(const qs_msg_RobotStatus& s) const;
  void send(const qs_msg_RobotBelief& b) const;

  // Latest game state seen (updated by poll_game and sync_game).
  const qs_msg_GameState& game() const { return game_; }
  // Takes pending game states and referee events; calls on_event for each event not yet
  // delivered, in seq order, up to the newest state's event_seq (real time: whatever came).
  void poll_game(const std::function<void(const qs_msg_RefereeEvent&)>& on_event);
  // Lockstep: waits until the game state for `tick` (GameState.tick >= tick) and every
  // referee event it counts (seq <= its event_seq) have arrived, then delivers those
  // events in seq order. So act() for tick k sees exactly the simulator's state for tick
  // k, however late a sample travels. False on timeout or shutdown (whatever arrived
  // is delivered); `late_game_states` counts those.
  // Takes pending game states (and buffers events) without delivering any event.
  void refresh_game() { take_game(); }
  bool sync_game(uint32_t tick, std::chrono::nanoseconds timeout,
                 const std::function<void(const qs_msg_RefereeEvent&)>& on_event);
  uint64_t late_game_states() const { return late_game_states_; }

  // Participant names of every writer the robot's readers are matched with.
  std::vector<std::string> matched_writer_participants() const;
  uint64_t sensor_samples() const { return sensor_samples_; }
  uint64_t foreign_samples() const { return foreign_samples_; }
  uint64_t repeated_sensors() const { return repeated_sensors_; }  // ticks seen again, dropped

 private:
  void drain_frames();
  void attach_head(CameraImage& image) const;
  void take_game();
  void deliver_events(uint64_t up_to,
                      const std::function<void(const qs_msg_RefereeEvent&)>& on_event);
  RobotKey key_;
  int domain_id_;
  dds::Participant participant_;
  dds::Topic<qs_msg_GameState> game_topic_;
  dds::Topic<qs_msg_RefereeEvent> event_topic_;
  dds::Topic<qs_msg_BodySensors> sensors_topic_;
  dds::Topic<qs_msg_CameraFrame> camera_topic_;
  dds::Topic<qs_msg_JointCommand> command_topic_;
  dds::Topic<qs_msg_VisionReport> vision_topic_;
  dds::Topic<qs_msg_RobotStatus> status_topic_;
  dds::Topic<qs_msg_RobotBelief> belief_topic_;
  dds::Subscriber game_sub_;
  dds::Subscriber own_sub_;
  dds::Publisher own_pub_;
  dds::Reader<qs_msg_GameState> game_reader_;
  dds::Reader<qs_msg_RefereeEvent> event_reader_;
  std::unique_ptr<dds::Reader<qs_msg_BodySensors>> sensors_reader_;
  std::unique_ptr<dds::Reader<qs_msg_CameraFrame>> camera_reader_;
  std::unique_ptr<dds::Writer<qs_msg_JointCommand>> command_writer_;
  std::unique_ptr<dds::Writer<qs_msg_VisionReport>> vision_writer_;
  std::unique_ptr<dds::Writer<qs_msg_RobotStatus>> status_writer_;
  std::unique_ptr<dds::Writer<qs_msg_RobotBelief>> belief_writer_;
  std::unique_ptr<dds::ReadCondition> sensors_ready_;
  std::unique_ptr<dds::ReadCondition> camera_ready_;
  dds::GuardCondition shutdown_guard_;
  dds::WaitSet waitset_;         // sensors (and frames in lockstep), shutdown
  dds::WaitSet camera_waitset_;  // frames in real time, shutdown
  qs_msg_GameState game_{};
  std::unique_ptr<dds::ReadCondition> game_ready_;
  std::unique_ptr<dds::ReadCondition> event_ready_;
  dds::WaitSet game_waitset_;                       // game state, events, shutdown
  std::map<uint64_t, qs_msg_RefereeEvent> events_;  // received, not yet delivered, by seq
  uint64_t delivered_seq_ = 0;  // every event up to this seq is delivered (or predates joining)
  uint64_t late_game_states_ = 0;
  std::vector<std::pair<qs_msg_BodySensors, int64_t>> pending_sensors_;  // with source time
  int64_t last_sensors_source_ns_ = 0;
  uint32_t last_sensors_tick_ = 0;
  bool have_sensors_tick_ = false;
  uint64_t repeated_sensors_ = 0;
  CameraImage latest_frame_;
  bool frame_fresh_ = false;
  bool lockstep_ = false;
  std::map<uint32_t, CameraImage> pending_frames_;  // lockstep: by number, at most kPendingFrames
  std::atomic<uint32_t> announced_frame_{0};        // newest frame number the sensors named
  std::atomic<uint64_t> refused_frames_{0};
  // head angles of the newest announced frames, by number (sensors thread writes, vision reads)
  mutable std::mutex heads_mutex_;
  std::map<uint32_t, std::pair<float, float>> announced_heads_;
  uint64_t sensor_samples_ = 0;
  uint64_t foreign_samples_ = 0;
};

}  // namespace qs::robot
