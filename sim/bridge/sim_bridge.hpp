// The simulator's DDS edge: turns the core's plain outputs (sim/core/sim_world.hpp) into
// samples and robots' commands into validated servo targets. No physics or referee logic
// here; enums and robot ids convert through common/dds/convert.hpp.
//
// Writes, per robot partition robot/<team>/<n>: qs_camera_frame, qs_body_sensors
//   (sensor stream; reliable in lockstep so no tick is lost).
// Writes, per robot, to record/robot/<team>/<n>: the camera frames due for recording (1 in
//   `record_camera_every`, frames 1, 1 + N, ...) once more, with the same QoS, so that the
//   monitor receives those alone (types.hpp); only while a reader there is matched.
// Writes to "game": qs_game_state (state, transient local), qs_referee_event (events).
// Writes to "truth": qs_ground_truth (only the monitor joins it).
// Reads, per robot partition: qs_joint_command (command), validated by CommandValidator.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/dds/types.hpp"
#include "common/model/robot_model.hpp"
#include "sim/bridge/command_validator.hpp"
#include "sim/core/sim_world.hpp"
#include "sim/referee/referee_actions.hpp"

namespace qs::sim {

class SimBridge {
 public:
  // `record_camera_every`: 1 in N frames per robot also go to the record partition; 0 none.
  SimBridge(const dds::DomainConfig& domain, const model::RobotModel& model,
            const std::vector<RobotKey>& robots, bool lockstep, int record_camera_every = 0);
  ~SimBridge();

  size_t robot_count() const { return robots_.size(); }
  const RobotKey& robot(size_t i) const;

  // Robot i's body sensors of the tick (they name the frame to come, if any), then
  // publish_frame() once that frame is rendered (`pixels` holds it): robots without a frame
  // act while the frames render. Lockstep keeps both to write them again, while the tick
  // waits, to a sensor reader that matched after they were sent (a restarted robot).
  void publish_body(size_t i, const Sensing& s);
  void publish_frame(size_t i, const Sensing& s, const std::vector<uint8_t>& pixels);
  uint64_t republished() const { return republished_; }
  // Frames written to the record partitions so far (all robots).
  uint64_t recorded_frames() const { return recorded_frames_; }
  // The game state in `phase` (the view's own phase, or INITIAL while waiting, FINISHED at
  // the end); carries the clock mode and the seq of the last event published.
  void publish_game_state(const GameView& g, GamePhase phase, double real_time_factor);
  // Numbers the event (seq 1, 2, ... over the match; the referee's own seq is not used).
  void publish_event(const referee::RefereeEvent& e);
  void publish_truth(const WorldTruth& t);

  // Takes every command that arrived; the valid ones update the robot's targets.
  // Returns how many were rejected (each also reported through take_rejections).
  // Only commands for ticks in [current - window, current] are accepted (the others are
  // counted as stale or future).
  size_t poll_commands(uint32_t current, uint32_t window);
  // Lockstep: waits until every robot i with need[i] has answered `tick` (or a later
  // tick) or the wall deadline passes; a robot with no matched command writer (process
  // gone, lease expired) is not waited for. Returns which robots answered; one with need[i]
  // that did not counts a missed tick.
  std::vector<bool> wait_commands(uint32_t tick, const std::vector<bool>& need,
                                  std::chrono::steady_clock::time_point deadline);

  // The last accepted targets of robot i (stand targets until a command arrives).
  const ServoTargets& targets(size_t i) const;
  // Tick of the last accepted command of robot i, -1 if none yet.
  int64_t last_command_tick(size_t i) const;
  // Wall time of the last accepted command of robot i.
  std::chrono::steady_clock::time_point last_command_time(size_t i) const;
  const CommandCounters& command_counters(size_t i) const;
  // Lockstep: ticks robot i was waited for (its process alive or not) and did not answer.
  uint64_t missed_ticks(size_t i) const;
  // A restarted robot must count ticks from `tick` on.
  void reset_command_tick(size_t i, uint32_t tick);
  // (robot index, verdict) of every rejected or clamped command since the last call.
  std::vector<std::pair<size_t, Verdict>> take_rejections();

  // Discovery: robot i's command writer and sensor reader are matched.
  bool robot_connected(size_t i) const;
  // Robot i's command writer is matched (its process is alive as far as DDS knows).
  bool command_writer_alive(size_t i) const;
  // What robot i still lacks to be connected ("" if nothing): "no command writer",
  // "no sensor reader" or both.
  std::string robot_missing(size_t i) const;
  size_t truth_readers() const { return truth_writer_->matched_readers(); }
  // A monitor is matched: it reads ground truth and, when frames are recorded, every robot's
  // record partition (so that it misses none of the first frames).
  bool monitor_matched() const;
  // Before exit: waits (up to `timeout` in all) until every reliable reader, the monitor's
  // among them, acknowledged every sample written; false if some did not.
  bool flush(std::chrono::milliseconds timeout) const;
  // Sleeps until the shutdown guard fires or `d` passes; true if shutdown was requested.
  bool sleep_or_shutdown(std::chrono::nanoseconds d) const;

 private:
  struct RobotLink;
  void republish_to_new_readers(size_t i);
  bool lockstep_;
  int record_camera_every_;
  uint64_t recorded_frames_ = 0;
  dds::Participant participant_;
  dds::Topic<qs_msg_CameraFrame> camera_topic_;
  dds::Topic<qs_msg_BodySensors> sensors_topic_;
  dds::Topic<qs_msg_JointCommand> command_topic_;
  dds::Topic<qs_msg_GameState> game_topic_;
  dds::Topic<qs_msg_RefereeEvent> event_topic_;
  dds::Topic<qs_msg_GroundTruth> truth_topic_;
  dds::Publisher game_pub_;
  dds::Publisher truth_pub_;
  std::unique_ptr<dds::Writer<qs_msg_GameState>> game_writer_;
  std::unique_ptr<dds::Writer<qs_msg_RefereeEvent>> event_writer_;
  std::unique_ptr<dds::Writer<qs_msg_GroundTruth>> truth_writer_;
  std::vector<std::unique_ptr<RobotLink>> robots_;
  dds::GuardCondition shutdown_guard_;
  dds::WaitSet waitset_;
  dds::WaitSet sleep_waitset_;  // only the shutdown guard
  std::vector<std::pair<size_t, Verdict>> rejections_;
  uint64_t republished_ = 0;
  uint64_t event_seq_ = 0;
  std::vector<qs_msg_RobotTruth> truth_robots_;
};

}  // namespace qs::sim
