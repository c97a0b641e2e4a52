// The onboard program of one robot, independent of how it is scheduled (docs/paper.md):
//   see()  the vision module: one camera image -> identified and spotted objects and the
//          vision report; runs on the vision thread in real time (lower priority);
//   act()  locomotion and supervision: one servo period; takes the newest percept that
//          vision pushed (it never waits for vision), runs the monitoring (fall detection
//          pre-empts the gait and plays the stand-up), the behaviour every 200 ms of
//          sensor time, and the gait; returns the joint command and, every 200 ms, the status
//          and the belief.
// In lockstep the robot calls see() then act() in that fixed order within the tick, so a
// match is reproducible; in real time they run on their own threads (robot_scheduler.hpp).
//
// Reads: body sensors, camera images, game state and referee events of this robot only.
// Writes: JointCommand every tick, a VisionReport per image, a RobotStatus and a RobotBelief
//         every 200 ms.
#pragma once

#include <atomic>
#include <fstream>
#include <memory>
#include <optional>

#include "common/config/match_config.hpp"
#include "common/dds/types.hpp"
#include "common/model/field_model.hpp"
#include "common/model/robot_model.hpp"
#include "services/robot/app/mailbox.hpp"
#include "services/robot/app/robot_msg.hpp"
#include "services/robot/app/robot_node.hpp"
#include "services/robot/locomotion/locomotion.hpp"
#include "services/robot/strategy/strategy.hpp"
#include "services/robot/vision/pipeline.hpp"

namespace qs::robot {

struct TickOutput {
  qs_msg_JointCommand command;
  std::optional<qs_msg_RobotStatus> status;
  std::optional<BeliefSample> belief;  // with the status: the world model's belief
};

// What the vision module hands to locomotion: the percepts of one frame.
struct FrameResult {
  uint32_t frame = 0;
  uint64_t capture_ns = 0;
  double head_pan = 0;  // rad, at capture
  strategy::PerceptFrame percepts;
};

// What the program counted, for the end-of-run summary.
struct ProgramCounts {
  uint64_t touches = 0;        // ball touches the strategy counted (docs/paper.md)
  uint64_t contact_ticks = 0;  // ticks whose sensors said the robot touched the ball
  uint64_t goals = 0;          // goals this robot scored (referee events naming it)
  // CPU-bound stage times summed over the run, in seconds: vision (see()), strategy (the
  // rules and behaviours in act()) and gait (the locomotion tick in act())
  double vision_s = 0, strategy_s = 0, gait_s = 0;
  // the learned weight of each rule, by rule name in the rule file's order (learning only)
  std::vector<std::pair<std::string, double>> weights;
};

class OnboardProgram {
 public:
  OnboardProgram(RobotKey key, const config::MatchConfig& match);

  // Vision module: processes one image; returns the report to publish. Thread: vision.
  qs_msg_VisionReport see(const CameraImage& image);
  // The report's objects stay valid until the next see().
  // Locomotion, supervision and behaviour for one tick. Thread: locomotion.
  TickOutput act(const qs_msg_BodySensors& sensors, const qs_msg_GameState& game);
  void on_event(const qs_msg_RefereeEvent& e);
  // End of match: saves the learned weights; returns a summary line for people and logs.
  std::string finish();
  ProgramCounts counts() const;

  double tick_period() const { return tick_; }
  // The camera geometry the last see() interpreted its frame with. Thread: vision.
  const vision::CameraGeometry& last_camera() const { return last_camera_; }

 private:
  RobotKey key_;
  config::MatchConfig match_;
  model::RobotModel model_;
  model::FieldModel field_;
  double tick_;
  // vision (vision thread)
  vision::VisionPipeline vision_;
  std::vector<qs_msg_VisionObject> report_objects_;
  vision::CameraGeometry last_camera_;
  std::atomic<double> head_pan_{0.0},
      head_tilt_{0.0};  // rad, latest act() saw: the fallback camera geometry
  // the mailbox vision pushes into
  Mailbox<FrameResult> mailbox_;
  // locomotion thread
  locomotion::Locomotion locomotion_;
  strategy::Strategy strategy_;
  locomotion::MotionRequest request_;
  bool request_sent_ = false;
  bool scored_ = false;  // this robot scored since the last strategy call
  std::vector<float> weights_out_, roles_out_;
  bool weights_loaded_ = false;
  uint32_t last_status_tick_ = 0;
  bool status_once_ = false;
  uint32_t touches_ = 0;
  uint64_t locomotion_max_us_ = 0;
  std::atomic<uint32_t> vision_us_{0};
  uint32_t strategy_us_ = 0;
  uint64_t vision_ns_total_ = 0;  // thread: vision (read once the threads are joined)
  uint64_t strategy_ns_total_ = 0, gait_ns_total_ = 0;
  uint64_t ticks_ = 0;
  // debug: one strategy trace line per tick when QS_STRATEGY_TRACE names a directory
  std::unique_ptr<std::ofstream> trace_;
};

}  // namespace qs::robot
