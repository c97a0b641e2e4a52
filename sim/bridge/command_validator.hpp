// Validates joint commands from the network before they reach the physics.
//
// Reads: a qs_msg_JointCommand sample as received in a robot's partition.
// Writes: accepted servo targets (clamped to the joint limits) or a rejection reason.
// Never lets a non-finite value through; every rejection and clamp is counted.
#pragma once

#include <cstdint>
#include <string>

#include "commands.h"
#include "common/model/robot_model.hpp"
#include "common/util/robot_id.hpp"
#include "sim/core/servo_targets.hpp"

namespace qs::sim {

struct CommandCounters {
  uint64_t accepted = 0;
  uint64_t clamped = 0;      // accepted with at least one target clamped to its limit
  uint64_t non_finite = 0;   // rejected: NaN or infinity
  uint64_t stale = 0;        // rejected: tick older than the latest accepted, or than the window
  uint64_t future = 0;       // rejected: a tick the simulator has not sent sensors for yet
  uint64_t wrong_robot = 0;  // rejected: robot id is not the partition's robot
};

enum class Verdict { kAccepted, kClamped, kNonFinite, kStale, kWrongRobot, kFuture };
const char* verdict_name(Verdict v);

class CommandValidator {
 public:
  CommandValidator(const model::RobotModel& model, RobotKey owner);
  // Checks `cmd`; on acceptance writes `out` and remembers the tick.
  Verdict check(const qs_msg_JointCommand& cmd, ServoTargets& out);
  // Bounds the ticks accepted from now on to [current - window, current]: a command can
  // only answer sensors the simulator has sent (so one sample with a far-future tick
  // cannot make every genuine command look stale), and not ones long gone. Lockstep uses
  // window 0: only the tick it waits for.
  void expect(uint32_t current, uint32_t window) {
    current_ = current;
    window_ = window;
    bounded_ = true;
  }
  const CommandCounters& counters() const { return counters_; }
  // A tick number newer than every accepted one is required from now on (a restarted
  // robot process begins again from the simulator's current tick).
  void reset_tick(uint32_t tick) { last_tick_ = tick == 0 ? -1 : static_cast<int64_t>(tick) - 1; }

 private:
  model::RobotModel model_;
  RobotKey owner_;
  int64_t last_tick_ = -1;
  bool bounded_ = false;  // until expect(): any tick newer than the last accepted
  uint32_t current_ = 0, window_ = 0;
  CommandCounters counters_;
};

}  // namespace qs::sim
