// quadsoccer-gait-test: one robot in the ODE world driven by the locomotion module on a
// motion request; measures speed, turning radius, rotation rate, falls, transition delays,
// fall-detection errors and stand-up success, and prints them as JSON.
//
// The robot's program runs in-process and in lockstep with the physics (the same modules
// and the same world as a match, without DDS), on a 30 m x 30 m carpet so that walls never
// end a run. Each run has its own seed: the placement error and the push times and signs.
//
//   quadsoccer-gait-test --gait forward|backward|turn-left|turn-right|rotate-cw|rotate-ccw
//       [--speed M/S] [--radius M] [--rate RAD/S] [--seconds S] [--runs N] [--seed S]
//       [--push N_S] [--no-sway] [--transitions]
//   quadsoccer-gait-test --standup left|right [--runs N]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numeric>
#include <random>
#include <sstream>

#include "common/model/field_model.hpp"
#include "common/model/robot_model.hpp"
#include "services/robot/locomotion/locomotion.hpp"
#include "sim/physics/physics_world.hpp"

using namespace qs;
using locomotion::MotionRequest;

namespace {

constexpr double kTick = 0.01;  // s, control period as in a match
constexpr double kWarmup = 3.0; // s, excluded from the rate measurements (start from stand)

struct Options {
  std::string gait = "forward";
  std::optional<double> speed, radius, rate;
  double seconds = 60;
  int runs = 1;
  uint64_t seed = 1;
  double push = 0;           // N s, sideways pushes on the trunk, about every 2.4 s
  bool no_sway = false;
  bool transitions = false;  // toggle between stand/forward and the gait at random instants
  std::string standup;       // left | right
  std::string robot_file = "deploy/robots/quadruped.yaml";
};

struct RunResult {
  double speed = 0;           // m/s along the path (signed along the heading for straight gaits)
  double radius = 0;          // m, fitted circle (turns)
  double rotation_rate = 0;   // rad/s, mean yaw rate (signed, ccw positive)
  int falls = 0;              // the trunk tipped over (physics truth)
  int false_detections = 0;   // the fall detector fired while the trunk was upright
  int missed_detections = 0;  // physics fall that the detector never reported
  std::vector<double> switch_delays;  // s, request to gait switch
  bool stood_up = false;
  double stand_time = 0;      // s
};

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

MotionRequest request_for(const Options& o, const locomotion::GaitParameters& g) {
  MotionRequest r;
  const double v = o.speed.value_or(g.default_speed());
  r.speed = std::abs(v);
  if (o.radius) r.turn_radius = *o.radius;
  if (o.rate) r.rotation_rate = *o.rate;
  if (o.gait == "forward") r.motion = MotionRequest::Motion::kWalk;
  else if (o.gait == "backward") { r.motion = MotionRequest::Motion::kWalk; r.speed = -std::abs(v); }
  else if (o.gait == "turn-left") r.motion = MotionRequest::Motion::kTurnLeft;
  else if (o.gait == "turn-right") r.motion = MotionRequest::Motion::kTurnRight;
  else if (o.gait == "rotate-cw") r.motion = MotionRequest::Motion::kRotateCw;
  else if (o.gait == "rotate-ccw") r.motion = MotionRequest::Motion::kRotateCcw;
  else throw std::invalid_argument("unknown gait '" + o.gait + "' (forward, backward, turn-left, turn-right, rotate-cw, rotate-ccw)");
  return r;
}

RunResult run_walk(const Options& o, const model::RobotModel& robot, int run) {
  std::mt19937_64 rng(o.seed * 7919 + static_cast<uint64_t>(run));
  physics::PhysicsWorld world(open_carpet(), robot);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  world.add_robot(RobotKey{qs_msg_TEAM_RED, 1}, {-8.0 + jitter(rng), jitter(rng), jitter(rng)});
  world.set_ball(Eigen::Vector3d(12, 12, robot.paw_radius + 0.04), Eigen::Vector3d::Zero());
  locomotion::LocomotionParameters lp;
  lp.gait.sway = !o.no_sway;
  locomotion::Locomotion loco(robot, lp);
  const MotionRequest target = request_for(o, lp.gait);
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
  Eigen::Vector2d start_pos = Eigen::Vector2d::Zero();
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
      world.apply_impulse(0, sign * o.push * Eigen::Vector3d(lateral.x(), lateral.y(), 0).normalized());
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
      if (tilt_of(ts.X_FieldTrunk.orientation) < 0.5 && !fallen) ++res.false_detections;
      else if (physics_falls_unreported > 0) --physics_falls_unreported;
    }
    detector_fallen = det;

    if (std::abs(t - kWarmup) < kTick / 2) {
      start_pos = ts.X_FieldTrunk.position.head<2>();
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
    res.speed = (end_pos - start_pos).dot(dir) / span;
  } else {
    double arc = 0;
    for (size_t i = 1; i < path.size(); ++i) arc += (path[i] - path[i - 1]).norm();
    res.speed = arc / span;
  }
  res.rotation_rate = yaw_acc / span;
  if (target.motion == MotionRequest::Motion::kTurnLeft || target.motion == MotionRequest::Motion::kTurnRight)
    res.radius = fit_circle(path);
  return res;
}

RunResult run_standup(const Options& o, const model::RobotModel& robot, int run) {
  std::mt19937_64 rng(o.seed * 104729 + static_cast<uint64_t>(run));
  physics::PhysicsWorld world(open_carpet(), robot);
  world.add_robot(RobotKey{qs_msg_TEAM_RED, 1}, {0, 0, 0});
  world.set_ball(Eigen::Vector3d(12, 12, 0.05), Eigen::Vector3d::Zero());
  // lying on its side: rolled +-90 degrees about the trunk's x axis, legs relaxed,
  // with a little seeded variation of the roll and the joint angles
  std::uniform_real_distribution<double> jitter(-0.08, 0.08);
  const double roll = (o.standup == "left" ? 1.0 : -1.0) * (M_PI / 2 + jitter(rng));
  physics::Pose3 pose;
  pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(jitter(rng), Eigen::Vector3d::UnitZ()) *
                                        Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
  pose.position = Eigen::Vector3d(0, 0, robot.trunk_width / 2 + 0.01);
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
    const bool upright = tilt_of(ts.X_FieldTrunk.orientation) < 0.35 && ts.X_FieldTrunk.position.z() > 0.6 * robot.stand_height() &&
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

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::string list(const std::vector<double>& v, int precision) {
  std::ostringstream s;
  s.precision(precision);
  s << std::fixed << "[";
  for (size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  s << "]";
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"quadsoccer gait test: one robot in ODE on a motion request; figures as JSON"};
  app.add_option("--gait", o.gait, "forward|backward|turn-left|turn-right|rotate-cw|rotate-ccw");
  app.add_option("--speed", o.speed, "m/s (default: the gait's default speed)");
  app.add_option("--radius", o.radius, "m, turning radius (turns)");
  app.add_option("--rate", o.rate, "rad/s, rotation rate (rotations)");
  app.add_option("--seconds", o.seconds, "simulated seconds per run")->check(CLI::Range(4.0, 3600.0));
  app.add_option("--runs", o.runs, "runs, each with its own seed")->check(CLI::Range(1, 1000));
  app.add_option("--seed", o.seed, "first seed");
  app.add_option("--push", o.push, "N s, sideways pushes about every 2.4 s (random sign)")->check(CLI::Range(0.0, 2.0));
  app.add_flag("--no-sway", o.no_sway, "the plain crawl, without the sideways sway");
  app.add_flag("--transitions", o.transitions, "switch to and from the gait at random instants; report delays");
  app.add_option("--standup", o.standup, "left|right: stand-up trials from lying on that side");
  app.add_option("--robot", o.robot_file, "robot model file");
  CLI11_PARSE(app, argc, argv);
  try {
    const model::RobotModel robot = model::load_robot_model(o.robot_file);
    if (!o.standup.empty()) {
      if (o.standup != "left" && o.standup != "right") throw std::invalid_argument("--standup must be left or right");
      int ok = 0;
      std::vector<double> times;
      for (int r = 0; r < o.runs; ++r) {
        const RunResult res = run_standup(o, robot, r);
        if (res.stood_up) {
          ++ok;
          times.push_back(res.stand_time);
        }
      }
      std::printf("{\"standup\": \"%s\", \"runs\": %d, \"stood_up\": %d, \"success_rate\": %.3f, "
                  "\"time_to_stand_s\": {\"median\": %.2f, \"max\": %.2f}}\n",
                  o.standup.c_str(), o.runs, ok, static_cast<double>(ok) / o.runs, median(times),
                  times.empty() ? 0.0 : *std::max_element(times.begin(), times.end()));
      return 0;
    }
    locomotion::LocomotionParameters lp;
    const MotionRequest target = request_for(o, lp.gait);
    std::vector<double> speeds, radii, rates, delays;
    int falls = 0, false_det = 0, missed_det = 0, runs_with_fall = 0;
    for (int r = 0; r < o.runs; ++r) {
      const RunResult res = run_walk(o, robot, r);
      speeds.push_back(res.speed);
      radii.push_back(res.radius);
      rates.push_back(res.rotation_rate * 180 / M_PI);
      falls += res.falls;
      runs_with_fall += res.falls > 0;
      false_det += res.false_detections;
      missed_det += res.missed_detections;
      delays.insert(delays.end(), res.switch_delays.begin(), res.switch_delays.end());
    }
    const bool turning = target.motion == MotionRequest::Motion::kTurnLeft || target.motion == MotionRequest::Motion::kTurnRight;
    std::printf("{\"gait\": \"%s\", \"runs\": %d, \"seconds\": %.0f, \"sway\": %s, \"push_Ns\": %.3f,\n", o.gait.c_str(),
                o.runs, o.seconds, o.no_sway ? "false" : "true", o.push);
    std::printf(" \"commanded\": {\"speed_mps\": %.4f, \"radius_m\": %s, \"rotation_rate_dps\": %s},\n",
                target.speed, turning ? std::to_string(target.turn_radius).c_str() : "null",
                target.motion == MotionRequest::Motion::kRotateCw || target.motion == MotionRequest::Motion::kRotateCcw
                    ? std::to_string(target.rotation_rate * 180 / M_PI * (target.motion == MotionRequest::Motion::kRotateCw ? -1 : 1)).c_str()
                    : "null");
    std::printf(" \"speed_mps\": {\"median\": %.4f, \"min\": %.4f, \"max\": %.4f},\n", median(speeds),
                *std::min_element(speeds.begin(), speeds.end()), *std::max_element(speeds.begin(), speeds.end()));
    if (turning) std::printf(" \"turning_radius_m\": {\"median\": %.3f, \"runs\": %s},\n", median(radii), list(radii, 3).c_str());
    std::printf(" \"rotation_rate_dps\": {\"median\": %.2f},\n", median(rates));
    std::printf(" \"falls\": %d, \"runs_with_a_fall\": %d, \"fall_detector\": {\"false_detections\": %d, \"missed\": %d},\n",
                falls, runs_with_fall, false_det, missed_det);
    std::printf(" \"transition_delays_s\": {\"count\": %zu, \"median\": %.3f, \"max\": %.3f}}\n", delays.size(),
                median(delays), delays.empty() ? 0.0 : *std::max_element(delays.begin(), delays.end()));
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "quadsoccer-gait-test: " << e.what() << "\n";
    return 2;
  }
}
