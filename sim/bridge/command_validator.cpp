#include "sim/bridge/command_validator.hpp"

#include <algorithm>
#include <cmath>

#include "common/dds/convert.hpp"

namespace qs::sim {

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::kAccepted:
      return "accepted";
    case Verdict::kClamped:
      return "clamped to joint limits";
    case Verdict::kNonFinite:
      return "rejected: non-finite target";
    case Verdict::kStale:
      return "rejected: tick from the past";
    case Verdict::kWrongRobot:
      return "rejected: robot id not of this partition";
    case Verdict::kFuture:
      return "rejected: tick not sent yet";
  }
  return "?";
}

CommandValidator::CommandValidator(const model::RobotModel& model, RobotKey owner)
    : model_(model), owner_(owner) {}

Verdict CommandValidator::check(const qs_msg_JointCommand& cmd, ServoTargets& out) {
  if (!dds::names(cmd.robot, owner_)) {
    ++counters_.wrong_robot;
    return Verdict::kWrongRobot;
  }
  if (bounded_ && cmd.tick > current_) {
    ++counters_.future;
    return Verdict::kFuture;
  }
  if (static_cast<int64_t>(cmd.tick) <= last_tick_ ||
      (bounded_ && static_cast<int64_t>(cmd.tick) < static_cast<int64_t>(current_) - window_)) {
    ++counters_.stale;
    return Verdict::kStale;
  }
  bool finite = std::isfinite(cmd.head_pan) && std::isfinite(cmd.head_tilt);
  for (float v : cmd.leg_target) finite = finite && std::isfinite(v);
  if (!finite) {
    ++counters_.non_finite;
    return Verdict::kNonFinite;
  }
  bool clamped = false;
  auto clamp = [&](float v, const model::JointLimits& l) {
    const float c = std::clamp(v, static_cast<float>(l.lower), static_cast<float>(l.upper));
    clamped = clamped || c != v;
    return c;
  };
  for (int i = 0; i < model::kLegJoints; ++i)
    out.leg[i] = clamp(cmd.leg_target[i], model_.leg_limits[i % model::kJointsPerLeg]);
  out.head_pan = clamp(cmd.head_pan, model_.head_pan);
  out.head_tilt = clamp(cmd.head_tilt, model_.head_tilt);
  last_tick_ = cmd.tick;
  if (clamped) {
    ++counters_.clamped;
    return Verdict::kClamped;
  }
  ++counters_.accepted;
  return Verdict::kAccepted;
}

}  // namespace qs::sim
