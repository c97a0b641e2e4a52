// The onboard program of one robot, independent of how it is scheduled: step() runs the
// modules for one tick in a fixed order (lockstep); the real-time scheduler calls the same
// modules from its threads.
//
// Reads: the robot's body sensors, its camera image when one arrived, the game state.
// Writes: the joint command for this tick, a vision report per image, a status every
//         200 ms of simulated time.
// Current modules: stand controller (holds the model's stand pose). Vision, locomotion
// and strategy plug in here.
#pragma once

#include <optional>

#include "common/config/match_config.hpp"
#include "common/dds/types.hpp"
#include "services/robot/app/robot_node.hpp"

namespace qs::robot {

struct TickOutput {
  qs_msg_JointCommand command;
  std::optional<qs_msg_VisionReport> vision;
  std::optional<qs_msg_RobotStatus> status;
};

class OnboardProgram {
 public:
  OnboardProgram(RobotKey key, const config::MatchConfig& match);
  TickOutput step(const qs_msg_BodySensors& sensors, const CameraImage* image, const qs_msg_GameState& game);
  void on_event(const qs_msg_RefereeEvent& e);
  // End of match: persist what must survive (learned weights).
  void finish();

 private:
  RobotKey key_;
  config::MatchConfig match_;
  uint32_t last_status_tick_ = 0;
  uint32_t touches_ = 0;
  uint64_t locomotion_max_us_ = 0;
};

}  // namespace qs::robot
