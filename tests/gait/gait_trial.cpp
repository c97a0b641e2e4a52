#include "tests/gait/gait_trial.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "common/model/field_model.hpp"
#include "services/robot/locomotion/locomotion.hpp"
#include "sim/physics/physics_world.hpp"

namespace qs::gait_trial {

using locomotion::MotionRequest;

namespace {

double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

double tilt_of(const Eigen::Quaterniond& q) {
  return std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

// Least-squares circle through points (Kasa fit); returns the radius.
double fit_circle(const std::vector<Eigen::Vector2d>& p) {
  if (p.size() < 3) return 0;
  Eigen::MatrixXd A(p.size(), 3);
  Eigen::VectorXd b(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    A(i, 0) = 2 * p[i].x();
    A(i, 1) = 2 * p[i].y();
    A(i, 2) = 1;
    b(i) = p[i].squaredNorm();
  }
  const Eigen::Vector3d s = A.colPivHouseholderQr().solve(b);
  return std::sqrt(std::max(0.0, s(2) + s(0) * s(0) + s(1) * s(1)));
}

model::FieldModel open_carpet() {
  model::FieldModel f = model::default_field_model();
  const double sx = 30.0 / f.length, sy = 30.0 / f.width;
  f.length = 30;
  f.width = 30;
  for (auto& b : f.beacons) b.position = Eigen::Vector2d(b.position.x() * sx, b.position.y() * sy);
  return f;
}

physics::PhysicsOptions physics_options(const Options& o) {
  physics::PhysicsOptions p;
  p.step = o.physics_step;
  return p;
}

}  // namespace

MotionRequest request_for(const Options& o) {
  const locomotion::GaitParameters g;
  MotionRequest r;
  const double v = o.speed.value_or(g.default_speed());
  r.speed = std::abs(v);
  if (o.radius) r.turn_radius = *o.radius;
  if (o.rate) r.rotation_rate = *o.rate;
  if (o.gait == "forward")
    r.motion = MotionRequest::Motion::kWalk;
  else if (o.gait == "backward") {
    r.motion = MotionRequest::Motion::kWalk;
    r.speed = -std::abs(v);
  } else if (o.gait == "turn-left")
    r.motion = MotionRequest::Motion::kTurnLeft;
  else if (o.gait == "turn-right")
    r.motion = MotionRequest::Motion::kTurnRight;
  else if (o.gait == "rotate-cw")
    r.motion = MotionRequest::Motion::kRotateCw;
  else if (o.gait == "rotate-ccw")
    r.motion = MotionRequest::Motion::kRotateCcw;
  else if (o.gait == "orbit-cw")
    r.motion = MotionRequest::Motion::kRotateCw;
  else if (o.gait == "orbit-ccw")
    r.motion = MotionRequest::Motion::kRotateCcw;
  else
    throw std::invalid_argument(
        "unknown gait '" + o.gait +
        "' (forward, backward, turn-left, turn-right, rotate-cw, rotate-ccw, orbit-cw, orbit-ccw)");
  if (o.gait.rfind("orbit", 0) == 0) {
    r.rotation_pivot = o.pivot.value_or(0.2);
    // as fast as the legs allow round that pivot, unless a rate is given
    if (!o.rate) r.rotation_rate = g.max_rotation_rate;
  }
  return r;
}

RunResult run_walk(const Options& o, const model::RobotModel& robot, int run) {
  std::mt19937_64 rng(o.seed * 7919 + static_cast<uint64_t>(run));
  physics::PhysicsWorld world(open_carpet(), robot, physics_options(o));
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  world.add_robot(RobotKey{Team::kRed, 1}, {-8.0 + jitter(rng), jitter(rng), jitter(rng)});
  world.set_ball(Eigen::Vector3d(12, 12, robot.paw_radius + 0.04), Eigen::Vector3d::Zero());
  locomotion::LocomotionParameters lp;
  lp.gait.sway = !o.no_sway;
  if (o.cycle) lp.gait.cycle_period = *o.cycle;
  if (o.joint_speed_fraction) lp.gait.joint_speed_fraction = *o.joint_speed_fraction;
  lp.validate(robot);
  locomotion::Locomotion loco(robot, lp);
  const MotionRequest target = request_for(o);
  MotionRequest base;  // transitions alternate with the stand (forward for non-straight gaits)
  if (target.motion != MotionRequest::Motion::kWalk) {
    base.motion = MotionRequest::Motion::kWalk;
    base.speed = lp.gait.default_speed();
  }
  loco.set_request(target);
  const int steps = static_cast<int>(std::lround(kTick / world.options().step));
  const int ticks = static_cast<int>(std::lround(o.seconds / kTick));

  RunResult res;
  std::vector<Eigen::Vector2d> path;
  double yaw_acc = 0, yaw_prev = 0;
  Eigen::Vector2d start_pos = Eigen::Vector2d::Zero(), start_centre = Eigen::Vector2d::Zero();
  // the point an orbit turns about, in the field: G's x plus the pivot ahead of the trunk
  const auto orbit_centre = [&](const physics::TrunkState& ts, double yaw) {
    const double ahead = loco.geometry().com.x() + target.rotation_pivot;
    return Eigen::Vector2d(ts.X_FieldTrunk.position.head<2>() +
                           ahead * Eigen::Vector2d(std::cos(yaw), std::sin(yaw)));
  };
  double heading0 = 0;
  bool was_fallen = false, detector_fallen = false;
  int detector_falls_seen = 0, physics_falls_unreported = 0;
  double next_push = 2.4;
  std::uniform_real_distribution<double> push_gap(2.1, 2.7);
  std::uniform_real_distribution<double> toggle_gap(3.3, 4.7);
  double next_toggle = 4.0;
  bool on_target = true;
  int transitions_seen = 0;
  for (int k = 0; k < ticks; ++k) {
    const double t = k * kTick;
    const physics::RobotSensorData s = world.robot_sensors(0);
    const auto& cmd = loco.tick(kTick, s.accelerometer);
    world.set_joint_targets(0, cmd.legs, cmd.head_pan, cmd.head_tilt);
    if (o.push > 0 && t >= next_push) {
      const physics::TrunkState ts = world.trunk_state(0);
      const Eigen::Vector3d lateral = ts.X_FieldTrunk.orientation * Eigen::Vector3d::UnitY();
      const double sign = (rng() & 1) ? 1.0 : -1.0;
      world.apply_impulse(
          0, sign * o.push * Eigen::Vector3d(lateral.x(), lateral.y(), 0).normalized());
      next_push = t + push_gap(rng);
    }
    if (o.transitions && t >= next_toggle) {
      on_target = !on_target;
      loco.set_request(on_target ? target : base);
      next_toggle = t + toggle_gap(rng);
    }
    for (int i = 0; i < steps; ++i) world.step();

    const physics::TrunkState ts = world.trunk_state(0);
    const double yaw = yaw_of(ts.X_FieldTrunk.orientation);
    const locomotion::MotionInfo info = loco.info();
    if (info.transitions > transitions_seen) {
      if (o.transitions) res.switch_delays.push_back(info.last_switch_delay);
      transitions_seen = info.transitions;
    }
    // falls: physics truth against the detector
    const bool fallen = tilt_of(ts.X_FieldTrunk.orientation) > world.options().fallen_tilt;
    if (fallen && !was_fallen) {
      ++res.falls;
      ++physics_falls_unreported;
    }
    was_fallen = fallen;
    const bool det = info.fallen_side != locomotion::FallSide::kNone;
    if (det && !detector_fallen) {
      ++detector_falls_seen;
      if (tilt_of(ts.X_FieldTrunk.orientation) < 0.5 && !fallen)
        ++res.false_detections;
      else if (physics_falls_unreported > 0)
        --physics_falls_unreported;
    }
    detector_fallen = det;

    if (std::abs(t - kWarmup) < kTick / 2) {
      start_pos = ts.X_FieldTrunk.position.head<2>();
      start_centre = orbit_centre(ts, yaw);
      heading0 = yaw;
      yaw_acc = 0;
    }
    if (t > kWarmup) {
      double d = yaw - yaw_prev;
      while (d > M_PI) d -= 2 * M_PI;
      while (d < -M_PI) d += 2 * M_PI;
      yaw_acc += d;
      if (k % 10 == 0) path.push_back(ts.X_FieldTrunk.position.head<2>());
    }
    yaw_prev = yaw;
  }
  res.missed_detections = physics_falls_unreported;
  const double span = o.seconds - kWarmup;
  const Eigen::Vector2d end_pos = world.trunk_state(0).X_FieldTrunk.position.head<2>();
  const Eigen::Vector2d dir(std::cos(heading0), std::sin(heading0));
  if (target.motion == MotionRequest::Motion::kWalk) {
    res.distance = (end_pos - start_pos).dot(dir);
    res.speed = res.distance / span;
  } else {
    double arc = 0;
    for (size_t i = 1; i < path.size(); ++i) arc += (path[i] - path[i - 1]).norm();
    res.speed = arc / span;
  }
  res.rotation_rate = yaw_acc / span;
  res.nominal_rate = loco.info().yaw_rate;
  const physics::TrunkState end = world.trunk_state(0);
  if (target.rotation_pivot > 0 && std::abs(yaw_acc) > 1e-6)
    res.centre_drift =
        (orbit_centre(end, yaw_of(end.X_FieldTrunk.orientation)) - start_centre).norm() /
        std::abs(yaw_acc);
  if (target.motion == MotionRequest::Motion::kTurnLeft ||
      target.motion == MotionRequest::Motion::kTurnRight || target.rotation_pivot > 0)
    res.radius = fit_circle(path);
  return res;
}

RunResult run_standup(const Options& o, const model::RobotModel& robot, int run) {
  std::mt19937_64 rng(o.seed * 104729 + static_cast<uint64_t>(run));
  physics::PhysicsWorld world(open_carpet(), robot, physics_options(o));
  world.add_robot(RobotKey{Team::kRed, 1}, {0, 0, 0});
  world.set_ball(Eigen::Vector3d(12, 12, 0.05), Eigen::Vector3d::Zero());
  // lying on its side (rolled +-90 degrees about the trunk's x axis) or standing on an end
  // of the trunk (pitched +-90 degrees about its y axis: "front" nose down, "rear" nose up),
  // legs relaxed, with a little seeded variation of the angles
  std::uniform_real_distribution<double> jitter(-0.08, 0.08);
  const bool end = o.standup == "front" || o.standup == "rear";
  const double sign = (o.standup == "left" || o.standup == "front") ? 1.0 : -1.0;
  const double angle = sign * (M_PI / 2 + jitter(rng));
  physics::Pose3 pose;
  pose.orientation = Eigen::Quaterniond(
      Eigen::AngleAxisd(jitter(rng), Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(angle, end ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX()));
  pose.position = Eigen::Vector3d(0, 0, (end ? robot.trunk_length : robot.trunk_width) / 2 + 0.01);
  std::array<double, model::kLegJoints> q{};
  for (int i = 0; i < model::kLegJoints; ++i) q[i] = robot.stand_pose[i % 3] + jitter(rng);
  world.place_robot(0, pose, q);
  locomotion::Locomotion loco(robot);
  loco.set_request(MotionRequest{});  // stand
  const int steps = static_cast<int>(std::lround(kTick / world.options().step));
  RunResult res;
  double upright_since = -1;
  for (int k = 0; k < static_cast<int>(15.0 / kTick); ++k) {
    const double t = k * kTick;
    const physics::RobotSensorData s = world.robot_sensors(0);
    const auto& cmd = loco.tick(kTick, s.accelerometer);
    world.set_joint_targets(0, cmd.legs, cmd.head_pan, cmd.head_tilt);
    for (int i = 0; i < steps; ++i) world.step();
    const physics::TrunkState ts = world.trunk_state(0);
    const bool upright = tilt_of(ts.X_FieldTrunk.orientation) < 0.35 &&
                         ts.X_FieldTrunk.position.z() > 0.6 * robot.stand_height() &&
                         loco.info().activity == locomotion::Activity::kGait;
    if (upright) {
      if (upright_since < 0) upright_since = t;
      if (t - upright_since >= 1.0) {  // standing for a whole second
        res.stood_up = true;
        res.stand_time = upright_since;
        break;
      }
    } else {
      upright_since = -1;
    }
  }
  return res;
}

PushOverResult run_push_over(const model::RobotModel& robot, double impulse) {
  physics::PhysicsWorld world(open_carpet(), robot);
  world.add_robot(RobotKey{Team::kRed, 1}, {0, 0, 0});
  world.set_ball(Eigen::Vector3d(12, 12, 0.05), Eigen::Vector3d::Zero());
  locomotion::LocomotionParameters lp;
  lp.fall_recovery = false;  // watch the detector only
  locomotion::Locomotion loco(robot, lp);
  MotionRequest walk;
  walk.motion = MotionRequest::Motion::kWalk;
  walk.speed = lp.gait.default_speed();
  loco.set_request(walk);
  const int steps = static_cast<int>(std::lround(kTick / world.options().step));
  PushOverResult res;
  const double push_at = 4.0;
  for (int k = 0; k < static_cast<int>(8.0 / kTick); ++k) {
    const double t = k * kTick;
    const auto& cmd = loco.tick(kTick, world.robot_sensors(0).accelerometer);
    world.set_joint_targets(0, cmd.legs, cmd.head_pan, cmd.head_tilt);
    if (std::abs(t - push_at) < kTick / 2) {
      const Eigen::Vector3d lateral =
          world.trunk_state(0).X_FieldTrunk.orientation * Eigen::Vector3d::UnitY();
      world.apply_impulse(0, impulse * Eigen::Vector3d(lateral.x(), lateral.y(), 0).normalized());
    }
    for (int i = 0; i < steps; ++i) world.step();
    res.physics_fell = res.physics_fell || world.is_fallen(0);
    if (!res.detected && loco.info().fallen_side != locomotion::FallSide::kNone) {
      res.detected = true;
      res.detection_delay = t - push_at;
    }
  }
  return res;
}

KickResult run_kick(const Options& o, const model::RobotModel& robot, int run) {
  std::mt19937_64 rng(o.seed * 15485863 + static_cast<uint64_t>(run));
  std::uniform_real_distribution<double> along(0.15, 0.18), across(-0.01, 0.01), yaw(-0.05, 0.05);
  physics::PhysicsWorld world(open_carpet(), robot, physics_options(o));
  world.add_robot(RobotKey{Team::kRed, 1}, {0, 0, yaw(rng)});
  locomotion::LocomotionParameters lp;
  if (o.step_in_place) lp.gait.quick_stand_within = 0.0;
  locomotion::Locomotion loco(robot, lp);
  const bool left = run % 2 == 0;
  const double paw_y = loco.geometry().neutral[left ? model::kFrontLeft : model::kFrontRight].y();
  KickResult res;
  res.p_BodyBall0 = {along(rng), paw_y + across(rng)};
  double heading = 0;
  Eigen::Vector2d p_FieldBall0 = Eigen::Vector2d::Zero();
  // parked far away while the robot settles, so that it does not touch it
  world.set_ball(Eigen::Vector3d(12, 12, 0.04), Eigen::Vector3d::Zero());
  const int steps = static_cast<int>(std::lround(kTick / world.options().step));
  const bool creep = o.kick_from == "creep";
  if (!creep && o.kick_from != "stand")
    throw std::invalid_argument("--kick-from must be stand or creep, not '" + o.kick_from + "'");
  // creeping: asked for at a seeded instant of the cycle, so that the gait halts at either
  // of its two class-1 instants (their footholds are mirror images)
  std::uniform_real_distribution<double> cycle_phase(0.0, 1.0);
  const double request_at = creep ? 2.5 + std::round(100 * cycle_phase(rng)) / 100 : 1.0;
  double stopped_for = 0;
  Eigen::Vector2d last = Eigen::Vector2d::Zero();
  MotionRequest kick;
  kick.motion = MotionRequest::Motion::kKick;
  kick.kick_leg = left ? MotionRequest::KickLeg::kFrontLeft : MotionRequest::KickLeg::kFrontRight;
  kick.kick_angle = o.kick_angle;
  for (int k = 0; k < static_cast<int>((request_at + 15.0) / kTick); ++k) {
    const double t = k * kTick;
    if (creep && std::abs(t - 0.2) < kTick / 2) {
      MotionRequest walk;
      walk.motion = MotionRequest::Motion::kWalk;
      walk.speed = o.creep_speed;
      loco.set_request(walk);
    }
    if (std::abs(t - request_at) < kTick / 2) {
      // the ball in front of the paw where the robot now stands (creeping: a centimetre
      // farther, for the way to the halt)
      const physics::Pose3 X = world.trunk_state(0).X_FieldTrunk;
      heading = yaw_of(X.orientation);
      const Eigen::Vector2d p_BodyBall = res.p_BodyBall0 + Eigen::Vector2d(creep ? 0.01 : 0, 0);
      p_FieldBall0 = X.position.head<2>() + Eigen::Rotation2Dd(heading) * p_BodyBall;
      last = p_FieldBall0;
      world.set_ball(Eigen::Vector3d(p_FieldBall0.x(), p_FieldBall0.y(), 0.04),
                     Eigen::Vector3d::Zero());
      kick.kick_ball_y = p_BodyBall.y();
      kick.kick_ball_x = p_BodyBall.x();
      loco.set_request(kick);
    } else if (creep && t > request_at && loco.info().kick_pending) {
      // the request follows the ball, as the strategy's does, until the kick plays
      const physics::Pose3 X = world.trunk_state(0).X_FieldTrunk;
      const Eigen::Vector2d p_BodyBall =
          Eigen::Rotation2Dd(-yaw_of(X.orientation)) * (p_FieldBall0 - X.position.head<2>());
      heading = yaw_of(X.orientation);
      kick.kick_ball_y = p_BodyBall.y();
      kick.kick_ball_x = p_BodyBall.x();
      loco.set_request(kick);
    }
    const auto& cmd = loco.tick(kTick, world.robot_sensors(0).accelerometer);
    world.set_joint_targets(0, cmd.legs, cmd.head_pan, cmd.head_tilt);
    for (int i = 0; i < steps; ++i) {
      world.step();
      if (t >= request_at && res.time_to_contact < 0 &&
          world.ball_state().velocity.head<2>().norm() > 0.05) {
        res.time_to_contact = world.time() - request_at;
      }
    }
    const physics::TrunkState ts = world.trunk_state(0);
    res.max_tilt = std::max(res.max_tilt, tilt_of(ts.X_FieldTrunk.orientation));
    res.fell = res.fell || world.is_fallen(0);
    if (t < request_at) continue;
    if (!res.kicked && loco.info().kicks > 0) {
      res.kicked = true;
      res.time_to_done = t + kTick - request_at;
    }
    const physics::BallState b = world.ball_state();
    res.ball_speed = std::max(res.ball_speed, b.velocity.head<2>().norm());
    const Eigen::Vector2d p = b.position.head<2>();
    stopped_for = (p - last).norm() < 0.0005 ? stopped_for + kTick : 0;
    last = p;
    if (res.kicked && stopped_for >= 0.5) break;
  }
  const Eigen::Vector2d d = last - p_FieldBall0;
  res.travel = d.norm();
  res.direction_error =
      res.travel > 1e-3
          ? std::abs(std::remainder(std::atan2(d.y(), d.x()) - heading - o.kick_angle, 2 * M_PI))
          : M_PI;
  return res;
}

BallUnderResult run_ball_under(const Options& o, const model::RobotModel& robot, int run) {
  std::mt19937_64 rng(o.seed * 104729 + static_cast<uint64_t>(run));
  std::uniform_real_distribution<double> along(-0.06, 0.04), across(-0.02, 0.02);
  physics::PhysicsWorld world(open_carpet(), robot, physics_options(o));
  world.add_robot(RobotKey{Team::kRed, 1}, {0, 0, 0});
  world.set_ball(Eigen::Vector3d(12, 12, 0.04), Eigen::Vector3d::Zero());
  locomotion::LocomotionParameters lp;
  locomotion::Locomotion loco(robot, lp);
  const MotionRequest target = request_for(o);
  BallUnderResult res;
  res.p_BodyBall0 = {along(rng), across(rng)};
  const int steps = static_cast<int>(std::lround(kTick / world.options().step));
  constexpr double kStart = 1.0;
  for (int k = 0; k < static_cast<int>((kStart + 15.0) / kTick); ++k) {
    const double t = k * kTick;
    const physics::Pose3 X = world.trunk_state(0).X_FieldTrunk;
    const double heading = yaw_of(X.orientation);
    if (std::abs(t - kStart) < kTick / 2) {
      const Eigen::Vector2d p =
          X.position.head<2>() + Eigen::Rotation2Dd(heading) * res.p_BodyBall0;
      world.set_ball(Eigen::Vector3d(p.x(), p.y(), 0.04), Eigen::Vector3d::Zero());
      loco.set_request(target);
    }
    if (t > kStart) {
      const Eigen::Vector2d b = Eigen::Rotation2Dd(-heading) *
                                (world.ball_state().position.head<2>() - X.position.head<2>());
      if (b.x() > 0.16 || b.x() < -0.15 || std::abs(b.y()) > 0.11) {
        res.freed = true;
        res.time_to_free = t - kStart;
        res.p_BodyBallOut = b;
        break;
      }
    }
    const auto& cmd = loco.tick(kTick, world.robot_sensors(0).accelerometer);
    world.set_joint_targets(0, cmd.legs, cmd.head_pan, cmd.head_tilt);
    for (int i = 0; i < steps; ++i) world.step();
    res.fell = res.fell || world.is_fallen(0);
  }
  return res;
}

}  // namespace qs::gait_trial
