#include "services/robot/app/onboard_program.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "common/dds/convert.hpp"
#include "common/util/clock.hpp"
#include "services/robot/app/robot_msg.hpp"
#include "services/robot/strategy/team_loader.hpp"

namespace qs::robot {

namespace {
constexpr double kDecisionPeriod = 0.2;  // s, the paper's strategy timer
constexpr double kStatusPeriod = 0.2;    // s

vision::VisionCalibration calibration_for(const config::MatchConfig& m) {
  return m.calibration.empty() ? vision::default_calibration()
                               : vision::load_calibration(m.calibration);
}

qs_msg_GaitMode gait_mode(const locomotion::MotionInfo& i) {
  using locomotion::Activity;
  using locomotion::GaitKind;
  if (i.activity == Activity::kFallen || i.activity == Activity::kStandUp)
    return qs_msg_GAIT_RECOVERY;
  if (i.activity == Activity::kKick) return qs_msg_GAIT_KICK;
  switch (i.gait) {
    case GaitKind::kStand:
      return qs_msg_GAIT_STAND;
    case GaitKind::kForward:
      return qs_msg_GAIT_FORWARD;
    case GaitKind::kBackward:
      return qs_msg_GAIT_BACKWARD;
    case GaitKind::kTurnLeft:
      return qs_msg_GAIT_TURN_LEFT;
    case GaitKind::kTurnRight:
      return qs_msg_GAIT_TURN_RIGHT;
    case GaitKind::kRotateCcw:
      return qs_msg_GAIT_ROTATE_CCW;
    case GaitKind::kRotateCw:
      return qs_msg_GAIT_ROTATE_CW;
  }
  return qs_msg_GAIT_STAND;
}
const config::TeamConfig& team_of(const RobotKey& k, const config::MatchConfig& m) {
  return k.team == Team::kRed ? m.red : m.blue;
}

strategy::ProgramKind program_for(const RobotKey& k, const config::MatchConfig& m) {
  return strategy::parse_program_kind(team_of(k, m).program, k.team);
}

strategy::StrategyParams strategy_params(const RobotKey& k, const config::MatchConfig& m) {
  strategy::StrategyParams p;
  p.seed = m.seed;
  p.team = strategy::load_team_library(team_of(k, m).library);
  return p;
}

strategy::Percept to_percept(const vision::ObjectPercept& o) {
  strategy::Percept p;
  p.label = to_percept_label(o.label);
  p.beacon_id = o.beacon_id;
  p.azimuth = o.azimuth;
  p.elevation = o.elevation;
  p.distance = o.distance;
  p.area = o.area;
  p.bbox_x0 = o.bbox.x0;
  p.bbox_y0 = o.bbox.y0;
  p.bbox_x1 = o.bbox.x1;
  p.bbox_y1 = o.bbox.y1;
  p.too_close = o.too_close;
  return p;
}

locomotion::MotionRequest to_request(const strategy::StrategyOutput& o) {
  using M = locomotion::MotionRequest::Motion;
  using K = strategy::MotionIntent::Kind;
  locomotion::MotionRequest r;
  r.head_pan = o.head.pan;
  r.head_tilt = o.head.tilt;
  if (o.kick) {
    r.motion = M::kKick;
    r.kick_leg = o.kick_left ? locomotion::MotionRequest::KickLeg::kFrontLeft
                             : locomotion::MotionRequest::KickLeg::kFrontRight;
    r.kick_ball_y = o.kick_ball_y;
    r.kick_ball_x = o.kick_ball_x;
    r.kick_angle = o.kick_angle;
    return r;
  }
  switch (o.motion.kind) {
    case K::kStop:
      r.motion = M::kStand;
      r.quick_stand = o.motion.for_kick;
      break;
    case K::kWalk:
      r.motion = M::kWalk;
      r.speed = o.motion.speed;
      break;
    case K::kTurn:
      r.motion = o.motion.turn_radius > 0 ? M::kTurnLeft : M::kTurnRight;
      r.turn_radius = std::abs(o.motion.turn_radius);
      r.speed = o.motion.speed;
      break;
    case K::kRotate:
      r.motion = o.motion.rotation == strategy::MotionIntent::Rotation::kCcw ? M::kRotateCcw
                                                                             : M::kRotateCw;
      r.rotation_rate = o.motion.rotation_rate;
      r.rotation_pivot = o.motion.rotation_pivot;
      break;
  }
  return r;
}

// A new request only when it differs enough to matter (each change may wait for a
// shared-foothold instant).
bool differs(const locomotion::MotionRequest& a, const locomotion::MotionRequest& b) {
  auto rel = [](double x, double y) {
    return std::abs(x - y) > 0.1 * std::max(std::abs(x), std::abs(y)) + 1e-3;
  };
  return a.motion != b.motion || a.kick_leg != b.kick_leg || a.quick_stand != b.quick_stand ||
         rel(a.speed, b.speed) || rel(a.turn_radius, b.turn_radius) ||
         rel(a.rotation_rate, b.rotation_rate) ||
         std::abs(a.rotation_pivot - b.rotation_pivot) > 0.01 ||
         std::abs(a.head_pan - b.head_pan) > 0.02 || std::abs(a.head_tilt - b.head_tilt) > 0.02;
}

}  // namespace

OnboardProgram::OnboardProgram(RobotKey key, const config::MatchConfig& match)
    : key_(key),
      match_(match),
      model_(model::load_robot_model(match.robot_model)),
      field_(model::load_field_model(match.field)),
      tick_(match.tick),
      vision_(calibration_for(match), vision::beacon_table_from(field_)),
      locomotion_(model_),
      strategy_(key, field_, program_for(key, match), team_of(key, match).rules, match.learning,
                strategy_params(key, match)) {
  weights_loaded_ = strategy_.load_weights();
  if (const char* dir = std::getenv("QS_STRATEGY_TRACE"); dir && *dir)
    trace_ = std::make_unique<std::ofstream>(std::string(dir) + "/" + team_name(key.team) + "_" +
                                             std::to_string(key.number) + ".trace");
}

qs_msg_VisionReport OnboardProgram::see(const CameraImage& image) {
  const uint64_t t0 = steady_ns();
  vision::ImageView view;
  view.width = image.width;
  view.height = image.height;
  view.layout = image.layout == qs_msg_PIXEL_YUV444 ? vision::PixelLayout::kYuv444
                                                    : vision::PixelLayout::kYuyv;
  view.data = image.data.data();
  view.size = image.data.size();
  // the camera's height and tilt from the head angles of the frame's own tick and the gait's
  // body height (the newest angles act() saw when the announcing sensors are not known)
  const double pan = image.head_known ? image.head_pan : head_pan_.load();
  const double tilt = image.head_known ? image.head_tilt : head_tilt_.load();
  const Eigen::Isometry3d X_TrunkCamera = model_.camera_in_trunk(pan, tilt);
  vision::CameraGeometry camera;
  camera.height = locomotion_.parameters().gait.body_height + X_TrunkCamera.translation().z();
  camera.ball_radius = field_.ball.radius;
  camera.tilt =
      std::asin(std::clamp((X_TrunkCamera.linear() * Eigen::Vector3d::UnitX()).z(), -1.0, 1.0));
  last_camera_ = camera;
  const vision::VisionPercept& p = vision_.process(view, camera);

  FrameResult r;
  r.frame = image.frame;
  r.capture_ns = image.capture_ns;
  r.head_pan = pan;
  r.percepts.capture_time = static_cast<double>(image.capture_ns) * 1e-9;
  for (const auto& o : p.objects) r.percepts.objects.push_back(to_percept(o));
  report_objects_.clear();
  for (const auto& o : p.objects) report_objects_.push_back(to_msg(o));
  mailbox_.put(std::move(r));

  qs_msg_VisionReport v;
  std::memset(&v, 0, sizeof v);
  v.robot = dds::to_msg(key_);
  v.frame = image.frame;
  v.capture_ns = image.capture_ns;
  const uint64_t ns = steady_ns() - t0;
  vision_ns_total_ += ns;
  const uint64_t us = ns / 1000;
  v.processing_us = static_cast<uint32_t>(us);
  // capture (the simulator's publication of the frame) to this report, DDS transfer included
  const uint64_t since = image.captured_wall_ns ? image.captured_wall_ns : image.received_wall_ns;
  v.latency_us = static_cast<uint32_t>((wall_ns() - std::min(since, wall_ns())) / 1000);
  vision_us_ = static_cast<uint32_t>(us);
  qs_borrow(v.objects, report_objects_.data(), static_cast<uint32_t>(report_objects_.size()));
  return v;
}

TickOutput OnboardProgram::act(const qs_msg_BodySensors& sensors, const qs_msg_GameState& game) {
  const uint64_t t0 = steady_ns();
  ++ticks_;
  head_pan_ = sensors.head_pan;
  head_tilt_ = sensors.head_tilt;
  if (sensors.ball_touch) ++touches_;
  const std::optional<FrameResult> pushed = mailbox_.take();
  const double now = sensors.tick * tick_;

  // strategy: decides every 200 ms of sensor time (inside), steers every tick; only in play
  const uint64_t s0 = steady_ns();
  const locomotion::MotionInfo motion = locomotion_.take_motion_info();
  locomotion::MotionRequest req;  // stand, head ahead, outside play
  if (game.phase == qs_msg_PHASE_PLAYING) {
    strategy::StrategyInput in;
    in.time = now;
    in.frame = pushed ? &pushed->percepts : nullptr;
    in.odometry = {motion.odometry_dx, motion.odometry_dy, motion.odometry_dtheta};
    in.head_pan = sensors.head_pan;
    in.head_tilt = sensors.head_tilt;
    in.touched = sensors.ball_touch;
    in.scored = scored_;
    in.standing = motion.activity == locomotion::Activity::kGait &&
                  motion.gait == locomotion::GaitKind::kStand && !motion.transition_pending;
    in.kick_busy = motion.kick_pending || motion.activity == locomotion::Activity::kKick;
    scored_ = false;
    req = to_request(strategy_.update(in));
    if (trace_) *trace_ << sensors.tick << ' ' << strategy_.trace_line() << '\n';
  }
  if (!request_sent_ || differs(req, request_)) {
    locomotion_.set_request(req);
    request_ = req;
    request_sent_ = true;
  }
  const uint64_t s1 = steady_ns();
  strategy_us_ = static_cast<uint32_t>((s1 - s0) / 1000);
  strategy_ns_total_ += s1 - s0;

  // monitoring and recovery pre-empt the gait inside the locomotion tick
  const Eigen::Vector3d accel(sensors.accelerometer[0], sensors.accelerometer[1],
                              sensors.accelerometer[2]);
  const locomotion::JointCommand& jc = locomotion_.tick(tick_, accel);
  TickOutput out;
  std::memset(&out.command, 0, sizeof out.command);
  out.command.robot = dds::to_msg(key_);
  out.command.tick = sensors.tick;
  for (int i = 0; i < model::kLegJoints; ++i)
    out.command.leg_target[i] = static_cast<float>(jc.legs[i]);
  out.command.head_pan = static_cast<float>(jc.head_pan);
  out.command.head_tilt = static_cast<float>(jc.head_tilt);
  const uint64_t done = steady_ns();
  gait_ns_total_ += done - s1;
  const uint64_t loco_us = (done - t0) / 1000;
  locomotion_max_us_ = std::max(locomotion_max_us_, loco_us);

  if (!status_once_ || (sensors.tick - last_status_tick_) * tick_ >= kStatusPeriod - 1e-9) {
    status_once_ = true;
    last_status_tick_ = sensors.tick;
    const locomotion::MotionInfo info = locomotion_.info();
    qs_msg_RobotStatus s;
    std::memset(&s, 0, sizeof s);
    s.robot = dds::to_msg(key_);
    s.tick = sensors.tick;
    s.role = dds::to_msg(strategy_.role());
    s.selected_rule = static_cast<int16_t>(strategy_.selected_rule());
    weights_out_.assign(strategy_.rule_weights().begin(), strategy_.rule_weights().end());
    if (weights_out_.size() > 64) weights_out_.resize(64);
    qs_borrow(s.rule_weights, weights_out_.data(), static_cast<uint32_t>(weights_out_.size()));
    roles_out_.assign(strategy_.role_times().begin(), strategy_.role_times().end());
    qs_borrow(s.role_seconds, roles_out_.data(), static_cast<uint32_t>(roles_out_.size()));
    s.goals = static_cast<uint32_t>(strategy_.goals());
    const Pose2 pose = strategy_.pose_estimate();
    s.pose_estimate = {pose.x, pose.y, pose.theta};
    s.gait = gait_mode(info);
    s.gait_phase = static_cast<float>(info.phase);
    s.fallen = info.fallen_side != locomotion::FallSide::kNone;
    s.falls = static_cast<uint32_t>(info.falls);
    s.touches = static_cast<uint32_t>(strategy_.touches());
    s.pose_sigma = static_cast<float>(strategy_.pose_sigma());
    s.timings.locomotion_us = static_cast<uint32_t>(loco_us);
    s.timings.locomotion_max_us = static_cast<uint32_t>(locomotion_max_us_);
    s.timings.vision_us = vision_us_;
    s.timings.strategy_us = strategy_us_;
    out.status = s;
    out.belief = to_belief(key_, sensors.tick, now, strategy_.world());
  }
  return out;
}

void OnboardProgram::on_event(const qs_msg_RefereeEvent& e) {
  if (e.kind == qs_msg_EVENT_KICKOFF) strategy_.on_kickoff();
  if (e.kind == qs_msg_EVENT_BALL_RESET) {
    // the detail is a bounded char array from the network: read at most its size
    const auto at = parse_ball_drop(std::string(e.detail, strnlen(e.detail, sizeof e.detail)));
    strategy_.on_ball_reset(at ? std::optional<Eigen::Vector2d>({at->x, at->y}) : std::nullopt);
  }
  if (e.kind == qs_msg_EVENT_GOAL && e.has_robot && dds::names(e.robot, key_) &&
      e.team == dds::to_msg(key_.team))
    scored_ = true;
}

ProgramCounts OnboardProgram::counts() const {
  ProgramCounts c{static_cast<uint64_t>(strategy_.touches()),
                  touches_,
                  static_cast<uint64_t>(strategy_.goals()),
                  vision_ns_total_ / 1e9,
                  strategy_ns_total_ / 1e9,
                  gait_ns_total_ / 1e9,
                  {}};
  const std::vector<double>& w = strategy_.rule_weights();
  for (size_t i = 0; i < w.size() && strategy_.rules() && i < strategy_.rules()->rules.size(); ++i)
    c.weights.emplace_back(strategy_.rules()->rules[i].name, w[i]);
  return c;
}

std::string OnboardProgram::finish() {
  strategy_.save_weights();
  const locomotion::MotionInfo info = locomotion_.info();
  std::ostringstream s;
  s << strategy::program_kind_name(strategy_.program()) << ": touches " << strategy_.touches()
    << " (contact ticks " << touches_ << "), goals " << strategy_.goals() << ", falls "
    << info.falls << ", stand-ups " << info.stand_up_attempts << ", kicks " << info.kicks;
  const double played = std::max(strategy_.played_time(), 1e-9);
  char ball[96];
  std::snprintf(ball, sizeof ball, "; ball seen %.0f%%, seen or certain %.0f%%",
                100 * strategy_.ball_seen_time() / played,
                100 * strategy_.ball_usable_time() / played);
  s << ball << "; roles";
  for (size_t r = 1; r < strategy_.role_times().size(); ++r) {
    const double t = strategy_.role_time(static_cast<Role>(r));
    if (t > 0)
      s << " " << strategy_.role_text(static_cast<Role>(r)) << " "
        << static_cast<int>(100 * t / played + 0.5) << "%";
  }
  const ProgramCounts c = counts();
  if (!c.weights.empty()) {
    s << "; weights";
    for (size_t i = 0; i < c.weights.size(); ++i)
      s << (i > 0 ? ", " : " ") << c.weights[i].first << " "
        << static_cast<int>(c.weights[i].second + 0.5);
    if (weights_loaded_)
      s << " (continued from " << strategy_.weights_path() << ")";
    else
      s << (strategy_.weights_path().empty()
                ? " (fresh, not saved)"
                : " (fresh, saved to " + strategy_.weights_path() + ")");
  }
  s << "; locomotion max " << locomotion_max_us_ << " us";
  return s.str();
}

}  // namespace qs::robot
