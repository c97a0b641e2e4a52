#include "services/robot/app/onboard_program.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

#include "common/util/clock.hpp"
#include "services/robot/vision/vision_msg.hpp"

namespace qs::robot {

namespace {
constexpr double kDecisionPeriod = 0.2;  // s, SPEC 2: the strategy timer
constexpr double kStatusPeriod = 0.2;    // s

vision::VisionCalibration calibration_for(const config::MatchConfig& m) {
  return m.calibration.empty() ? vision::default_calibration() : vision::load_calibration(m.calibration);
}

qs_msg_GaitMode gait_mode(const locomotion::MotionInfo& i) {
  using locomotion::Activity;
  using locomotion::GaitKind;
  if (i.activity == Activity::kFallen || i.activity == Activity::kStandUp) return qs_msg_GAIT_RECOVERY;
  if (i.activity == Activity::kKick) return qs_msg_GAIT_KICK;
  switch (i.gait) {
    case GaitKind::kStand: return qs_msg_GAIT_STAND;
    case GaitKind::kForward: return qs_msg_GAIT_FORWARD;
    case GaitKind::kBackward: return qs_msg_GAIT_BACKWARD;
    case GaitKind::kTurnLeft: return qs_msg_GAIT_TURN_LEFT;
    case GaitKind::kTurnRight: return qs_msg_GAIT_TURN_RIGHT;
    case GaitKind::kRotateCcw: return qs_msg_GAIT_ROTATE_CCW;
    case GaitKind::kRotateCw: return qs_msg_GAIT_ROTATE_CW;
  }
  return qs_msg_GAIT_STAND;
}
}  // namespace

OnboardProgram::OnboardProgram(RobotKey key, const config::MatchConfig& match)
    : key_(key),
      match_(match),
      model_(model::load_robot_model(match.robot_model)),
      field_(model::load_field_model(match.field)),
      tick_(match.tick),
      vision_(calibration_for(match), vision::beacon_table_from(field_)),
      locomotion_(model_) {}

qs_msg_VisionReport OnboardProgram::see(const CameraImage& image) {
  const uint64_t t0 = steady_ns();
  vision::ImageView view;
  view.width = image.width;
  view.height = image.height;
  view.layout = image.layout == qs_msg_PIXEL_YUV444 ? vision::PixelLayout::kYuv444 : vision::PixelLayout::kYuyv;
  view.data = image.data.data();
  view.size = image.data.size();
  // the camera's height and tilt from the head angles and the gait's body height
  const double pan = head_pan_.load(), tilt = head_tilt_.load();
  const Eigen::Isometry3d X_TrunkCamera = model_.camera_in_trunk(pan, tilt);
  vision::CameraGeometry camera;
  camera.height = locomotion_.parameters().gait.body_height + X_TrunkCamera.translation().z();
  camera.tilt = std::asin(std::clamp((X_TrunkCamera.linear() * Eigen::Vector3d::UnitX()).z(), -1.0, 1.0));
  const vision::VisionPercept& p = vision_.process(view, camera);

  FrameResult r;
  r.frame = image.frame;
  r.capture_ns = image.capture_ns;
  r.head_pan = pan;
  r.objects = p.objects;
  report_objects_.clear();
  for (const auto& o : p.objects) report_objects_.push_back(vision::to_msg(o));
  push(std::move(r));

  qs_msg_VisionReport v;
  std::memset(&v, 0, sizeof v);
  v.robot = key_.to_msg();
  v.frame = image.frame;
  v.capture_ns = image.capture_ns;
  const uint64_t us = (steady_ns() - t0) / 1000;
  v.processing_us = static_cast<uint32_t>(us);
  v.latency_us = static_cast<uint32_t>((wall_ns() - image.received_wall_ns) / 1000);
  vision_us_ = static_cast<uint32_t>(us);
  qs_borrow(v.objects, report_objects_.data(), static_cast<uint32_t>(report_objects_.size()));
  return v;
}

void OnboardProgram::push(FrameResult r) {
  std::lock_guard lock(mailbox_mutex_);
  mailbox_ = std::move(r);
}

std::optional<FrameResult> OnboardProgram::take_pushed() {
  std::lock_guard lock(mailbox_mutex_);
  std::optional<FrameResult> r;
  r.swap(mailbox_);
  return r;
}

TickOutput OnboardProgram::act(const qs_msg_BodySensors& sensors, const qs_msg_GameState& game) {
  const uint64_t t0 = steady_ns();
  ++ticks_;
  head_pan_ = sensors.head_pan;
  head_tilt_ = sensors.head_tilt;
  if (sensors.ball_touch) ++touches_;
  if (auto r = take_pushed()) latest_ = std::move(*r);
  const double now = sensors.tick * tick_;

  // the behaviour decides every 200 ms of sensor time; only while the game is on
  const bool playing = game.phase == qs_msg_PHASE_PLAYING;
  if (!decided_once_ || (sensors.tick - last_decision_tick_) * tick_ >= kDecisionPeriod - 1e-9) {
    const uint64_t s0 = steady_ns();
    decided_once_ = true;
    last_decision_tick_ = sensors.tick;
    locomotion::MotionRequest req;
    if (playing) {
      bool seen = false;
      double az = 0, pan = 0, age = 1e9;
      if (latest_) {
        for (const auto& o : latest_->objects)
          if (o.label == vision::ObjectLabel::kBall) {
            seen = true;
            az = o.azimuth;
            pan = latest_->head_pan;
          }
        age = now - static_cast<double>(latest_->capture_ns) * 1e-9;
      }
      if (seen) ball_seen_at_ = static_cast<double>(latest_->capture_ns) * 1e-9;
      req = behaviour_.decide(seen && age < 0.5, az, pan, now - ball_seen_at_);
    }
    locomotion_.set_request(req);
    strategy_us_ = static_cast<uint32_t>((steady_ns() - s0) / 1000);
  }

  // monitoring and recovery pre-empt the gait inside the locomotion tick
  const Eigen::Vector3d accel(sensors.accelerometer[0], sensors.accelerometer[1], sensors.accelerometer[2]);
  const locomotion::JointCommand& jc = locomotion_.tick(tick_, accel);
  TickOutput out;
  std::memset(&out.command, 0, sizeof out.command);
  out.command.robot = key_.to_msg();
  out.command.tick = sensors.tick;
  for (int i = 0; i < model::kLegJoints; ++i) out.command.leg_target[i] = static_cast<float>(jc.legs[i]);
  out.command.head_pan = static_cast<float>(jc.head_pan);
  out.command.head_tilt = static_cast<float>(jc.head_tilt);
  const uint64_t loco_us = (steady_ns() - t0) / 1000;
  locomotion_max_us_ = std::max(locomotion_max_us_, loco_us);

  if (!status_once_ || (sensors.tick - last_status_tick_) * tick_ >= kStatusPeriod - 1e-9) {
    status_once_ = true;
    last_status_tick_ = sensors.tick;
    const locomotion::MotionInfo info = locomotion_.info();
    qs_msg_RobotStatus s;
    std::memset(&s, 0, sizeof s);
    s.robot = key_.to_msg();
    s.tick = sensors.tick;
    s.role = qs_msg_ROLE_NONE;
    s.selected_rule = -1;
    s.gait = gait_mode(info);
    s.gait_phase = static_cast<float>(info.phase);
    s.fallen = info.fallen_side != locomotion::FallSide::kNone;
    s.falls = static_cast<uint32_t>(info.falls);
    s.touches = touches_;
    s.pose_sigma = -1;  // no self-localisation yet
    s.timings.locomotion_us = static_cast<uint32_t>(loco_us);
    s.timings.locomotion_max_us = static_cast<uint32_t>(locomotion_max_us_);
    s.timings.vision_us = vision_us_;
    s.timings.strategy_us = strategy_us_;
    out.status = s;
  }
  return out;
}

void OnboardProgram::on_event(const qs_msg_RefereeEvent& /*e*/) {}

std::string OnboardProgram::summary() const {
  const locomotion::MotionInfo info = locomotion_.info();
  std::ostringstream s;
  s << "touches " << touches_ << ", falls " << info.falls << ", stand-ups " << info.stand_up_attempts << ", kicks "
    << info.kicks << ", locomotion max " << locomotion_max_us_ << " us";
  return s.str();
}

}  // namespace qs::robot
