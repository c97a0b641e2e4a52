#include "services/robot/app/onboard_program.hpp"

#include <cstring>

#include "common/model/robot_model.hpp"
#include "common/util/clock.hpp"

namespace qs::robot {

namespace {
constexpr uint32_t kStatusPeriodTicks = 20;  // 200 ms at the default 10 ms tick
}

OnboardProgram::OnboardProgram(RobotKey key, const config::MatchConfig& match) : key_(key), match_(match) {}

TickOutput OnboardProgram::step(const qs_msg_BodySensors& sensors, const CameraImage* image,
                                const qs_msg_GameState& /*game*/) {
  const uint64_t t0 = steady_ns();
  TickOutput out;
  std::memset(&out.command, 0, sizeof out.command);
  out.command.robot = key_.to_msg();
  out.command.tick = sensors.tick;
  // stand controller: hold the stand pose
  const model::RobotModel model;
  for (int i = 0; i < model::kLegJoints; ++i)
    out.command.leg_target[i] = static_cast<float>(model.stand_pose[i % model::kJointsPerLeg]);
  if (sensors.ball_touch) ++touches_;
  const uint64_t loco_us = (steady_ns() - t0) / 1000;
  locomotion_max_us_ = std::max(locomotion_max_us_, loco_us);

  if (image) {
    qs_msg_VisionReport v;
    std::memset(&v, 0, sizeof v);
    v.robot = key_.to_msg();
    v.frame = image->frame;
    v.capture_ns = image->capture_ns;
    v.latency_us = static_cast<uint32_t>((wall_ns() - image->received_wall_ns) / 1000);
    out.vision = v;
  }
  if (sensors.tick >= last_status_tick_ + kStatusPeriodTicks || last_status_tick_ == 0) {
    last_status_tick_ = sensors.tick == 0 ? 1 : sensors.tick;
    qs_msg_RobotStatus s;
    std::memset(&s, 0, sizeof s);
    s.robot = key_.to_msg();
    s.tick = sensors.tick;
    s.role = qs_msg_ROLE_NONE;
    s.selected_rule = -1;
    s.gait = qs_msg_GAIT_STAND;
    s.touches = touches_;
    s.timings.locomotion_us = static_cast<uint32_t>(loco_us);
    s.timings.locomotion_max_us = static_cast<uint32_t>(locomotion_max_us_);
    out.status = s;
  }
  return out;
}

void OnboardProgram::on_event(const qs_msg_RefereeEvent& /*e*/) {}

void OnboardProgram::finish() {}

}  // namespace qs::robot
