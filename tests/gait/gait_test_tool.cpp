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
//   quadsoccer-gait-test --standup left|right|front|rear [--runs N]
//   quadsoccer-gait-test --gait kick [--runs N] [--seed S]: kicks from a standing approach
//       (ball travel, direction error, falls, time to execute; per run and medians)
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numeric>
#include <random>
#include <sstream>

#include "common/model/robot_model.hpp"
#include "common/util/cli.hpp"
#include "services/robot/locomotion/locomotion.hpp"
#include "tests/gait/gait_trial.hpp"

using namespace qs;
using locomotion::MotionRequest;
using namespace qs::gait_trial;

namespace {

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

// --gait kick: per run and medians of travel, direction error, time; falls
int print_kicks(const Options& o, const model::RobotModel& robot) {
  std::vector<double> travel, error, contact, done, speed;
  int falls = 0, kicked = 0;
  std::printf("{\"gait\": \"kick\", \"runs\": %d, \"seed\": %llu,\n \"per_run\": [\n", o.runs,
              static_cast<unsigned long long>(o.seed));
  for (int r = 0; r < o.runs; ++r) {
    const KickResult k = run_kick(o, robot, r);
    travel.push_back(k.travel);
    error.push_back(k.direction_error * 180 / M_PI);
    if (k.time_to_contact >= 0) contact.push_back(k.time_to_contact);
    if (k.kicked) done.push_back(k.time_to_done);
    speed.push_back(k.ball_speed);
    falls += k.fell;
    kicked += k.kicked;
    std::printf(
        "  {\"run\": %d, \"paw\": \"%s\", \"ball_body_xy_m\": [%.4f, %.4f], \"kicked\": %s, "
        "\"travel_m\": %.3f, \"direction_error_deg\": %.2f, \"ball_speed_mps\": %.3f, "
        "\"time_to_contact_s\": %.2f, \"time_to_execute_s\": %.2f, \"fell\": %s, "
        "\"max_tilt_rad\": %.3f}%s\n",
        r, r % 2 == 0 ? "left" : "right", k.p_BodyBall0.x(), k.p_BodyBall0.y(),
        k.kicked ? "true" : "false", k.travel, k.direction_error * 180 / M_PI, k.ball_speed,
        k.time_to_contact, k.time_to_done, k.fell ? "true" : "false", k.max_tilt,
        r + 1 < o.runs ? "," : "");
  }
  std::printf(
      " ],\n \"kicked\": %d, \"falls\": %d, \"upright_share\": %.3f,\n \"median\": "
      "{\"travel_m\": %.3f, \"direction_error_deg\": %.2f, \"ball_speed_mps\": %.3f, "
      "\"time_to_contact_s\": %.2f, \"time_to_execute_s\": %.2f},\n"
      " \"min_travel_m\": %.3f, \"max_direction_error_deg\": %.2f}\n",
      kicked, falls, 1.0 - static_cast<double>(falls) / o.runs, median(travel), median(error),
      median(speed), median(contact), median(done), *std::min_element(travel.begin(), travel.end()),
      *std::max_element(error.begin(), error.end()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"quadsoccer gait test: one robot in ODE on a motion request; figures as JSON"};
  app.add_option("--gait", o.gait,
                 "forward|backward|turn-left|turn-right|rotate-cw|rotate-ccw|kick");
  app.add_option("--speed", o.speed, "m/s (default: the gait's default speed)");
  app.add_option("--radius", o.radius, "m, turning radius (turns)");
  app.add_option("--rate", o.rate, "rad/s, rotation rate (rotations)");
  app.add_option("--seconds", o.seconds, "simulated seconds per run")
      ->check(CLI::Range(4.0, 3600.0));
  app.add_option("--runs", o.runs, "runs, each with its own seed")->check(CLI::Range(1, 1000));
  app.add_option("--seed", o.seed, "first seed");
  app.add_option("--push", o.push, "N s, sideways pushes about every 2.4 s (random sign)")
      ->check(CLI::Range(0.0, 2.0));
  app.add_flag("--no-sway", o.no_sway, "the plain crawl, without the sideways sway");
  app.add_option("--cycle", o.cycle, "s, gait cycle period T (default 1)")
      ->check(CLI::Range(0.3, 3.0));
  app.add_option("--joint-speed-fraction", o.joint_speed_fraction,
                 "share of the servo speed limit a gait may use (default 1)")
      ->check(CLI::Range(0.1, 2.0));
  app.add_flag("--transitions", o.transitions,
               "switch to and from the gait at random instants; report delays");
  app.add_option("--standup", o.standup,
                 "left|right|front|rear: stand-up trials from lying on that side (front, rear: "
                 "standing on the trunk's front or rear end)");
  app.add_option("--robot", o.robot_file, "robot model file");
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "quadsoccer-gait-test")) return *rc;
  try {
    const model::RobotModel robot = model::load_robot_model(o.robot_file);
    if (!o.standup.empty()) {
      if (o.standup != "left" && o.standup != "right" && o.standup != "front" &&
          o.standup != "rear")
        throw std::invalid_argument("--standup must be left, right, front or rear");
      int ok = 0;
      std::vector<double> times;
      for (int r = 0; r < o.runs; ++r) {
        const RunResult res = run_standup(o, robot, r);
        if (res.stood_up) {
          ++ok;
          times.push_back(res.stand_time);
        }
      }
      std::printf(
          "{\"standup\": \"%s\", \"runs\": %d, \"stood_up\": %d, \"success_rate\": %.3f, "
          "\"time_to_stand_s\": {\"median\": %.2f, \"max\": %.2f}}\n",
          o.standup.c_str(), o.runs, ok, static_cast<double>(ok) / o.runs, median(times),
          times.empty() ? 0.0 : *std::max_element(times.begin(), times.end()));
      return 0;
    }
    if (o.gait == "kick") return print_kicks(o, robot);
    const MotionRequest target = request_for(o);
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
    const bool turning = target.motion == MotionRequest::Motion::kTurnLeft ||
                         target.motion == MotionRequest::Motion::kTurnRight;
    std::printf(
        "{\"gait\": \"%s\", \"runs\": %d, \"seconds\": %.0f, \"sway\": %s, \"push_Ns\": %.3f,\n",
        o.gait.c_str(), o.runs, o.seconds, o.no_sway ? "false" : "true", o.push);
    std::printf(
        " \"commanded\": {\"speed_mps\": %.4f, \"radius_m\": %s, \"rotation_rate_dps\": %s},\n",
        target.speed, turning ? std::to_string(target.turn_radius).c_str() : "null",
        target.motion == MotionRequest::Motion::kRotateCw ||
                target.motion == MotionRequest::Motion::kRotateCcw
            ? std::to_string(target.rotation_rate * 180 / M_PI *
                             (target.motion == MotionRequest::Motion::kRotateCw ? -1 : 1))
                  .c_str()
            : "null");
    std::printf(" \"speed_mps\": {\"median\": %.4f, \"min\": %.4f, \"max\": %.4f},\n",
                median(speeds), *std::min_element(speeds.begin(), speeds.end()),
                *std::max_element(speeds.begin(), speeds.end()));
    if (turning)
      std::printf(" \"turning_radius_m\": {\"median\": %.3f, \"runs\": %s},\n", median(radii),
                  list(radii, 3).c_str());
    std::printf(" \"rotation_rate_dps\": {\"median\": %.2f},\n", median(rates));
    std::printf(
        " \"falls\": %d, \"runs_with_a_fall\": %d, \"fall_detector\": {\"false_detections\": %d, "
        "\"missed\": %d},\n",
        falls, runs_with_fall, false_det, missed_det);
    std::printf(" \"transition_delays_s\": {\"count\": %zu, \"median\": %.3f, \"max\": %.3f}}\n",
                delays.size(), median(delays),
                delays.empty() ? 0.0 : *std::max_element(delays.begin(), delays.end()));
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "quadsoccer-gait-test: " << e.what() << "\n";
    return 2;
  }
}
