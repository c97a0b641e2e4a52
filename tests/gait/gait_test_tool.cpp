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
//   quadsoccer-gait-test --gait orbit-cw|orbit-ccw [--pivot M] [--rate RAD/S] ...: a rotation
//       about a point ahead (default 0.2 m ahead of G, at the fastest rate the legs allow)
//   quadsoccer-gait-test --standup left|right|front|rear [--runs N]
//   quadsoccer-gait-test --gait G --ball-under [--speed M/S] [--runs N]: a ball under the
//       trunk; how long the gait takes to walk it out
//   quadsoccer-gait-test --gait kick [--runs N] [--seed S]: kicks from a standing approach
//       (ball travel, direction error, falls, time to execute; per run and medians)
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>

#include "common/model/robot_model.hpp"
#include "common/util/cli.hpp"
#include "common/util/stats.hpp"
#include "services/robot/locomotion/locomotion.hpp"
#include "tests/gait/gait_trial.hpp"

using namespace qs;
using locomotion::MotionRequest;
using namespace qs::gait_trial;

namespace {

using Json = nlohmann::ordered_json;  // keys in the order written

double median(const std::vector<double>& v) { return median_of(v); }
double smallest(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
}
double largest(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

void print(const Json& j) { std::cout << j.dump(1) << std::endl; }

// --gait kick: per run and medians of travel, direction error, time; falls
int print_kicks(const Options& o, const model::RobotModel& robot) {
  std::vector<double> travel, error, contact, done, speed;
  int falls = 0, kicked = 0;
  Json runs = Json::array();
  for (int r = 0; r < o.runs; ++r) {
    const KickResult k = run_kick(o, robot, r);
    travel.push_back(k.travel);
    error.push_back(k.direction_error * 180 / M_PI);
    if (k.time_to_contact >= 0) contact.push_back(k.time_to_contact);
    if (k.kicked) done.push_back(k.time_to_done);
    speed.push_back(k.ball_speed);
    falls += k.fell;
    kicked += k.kicked;
    runs.push_back({{"run", r},
                    {"paw", r % 2 == 0 ? "left" : "right"},
                    {"ball_body_xy_m", {k.p_BodyBall0.x(), k.p_BodyBall0.y()}},
                    {"kicked", k.kicked},
                    {"travel_m", k.travel},
                    {"direction_error_deg", k.direction_error * 180 / M_PI},
                    {"ball_speed_mps", k.ball_speed},
                    {"time_to_contact_s", k.time_to_contact},
                    {"time_to_execute_s", k.time_to_done},
                    {"fell", k.fell},
                    {"max_tilt_rad", k.max_tilt}});
  }
  print({{"gait", "kick"},
         {"kick_from", o.kick_from},
         {"kick_angle_deg", o.kick_angle * 180.0 / M_PI},
         {"runs", o.runs},
         {"seed", o.seed},
         {"per_run", runs},
         {"kicked", kicked},
         {"falls", falls},
         {"upright_share", 1.0 - static_cast<double>(falls) / o.runs},
         {"median",
          {{"travel_m", median(travel)},
           {"direction_error_deg", median(error)},
           {"ball_speed_mps", median(speed)},
           {"time_to_contact_s", median(contact)},
           {"time_to_execute_s", median(done)}}},
         {"min_travel_m", smallest(travel)},
         {"max_direction_error_deg", largest(error)}});
  return 0;
}

// --standup SIDE: success rate and time to stand
int print_standups(const Options& o, const model::RobotModel& robot) {
  if (o.standup != "left" && o.standup != "right" && o.standup != "front" && o.standup != "rear")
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
  print({{"standup", o.standup},
         {"runs", o.runs},
         {"stood_up", ok},
         {"success_rate", static_cast<double>(ok) / o.runs},
         {"time_to_stand_s", {{"median", median(times)}, {"max", largest(times)}}}});
  return 0;
}

// what the request asked for: speed, and the radius or rotation rate of turns and rotations
Json commanded(const MotionRequest& target) {
  using M = MotionRequest::Motion;
  const bool turning = target.motion == M::kTurnLeft || target.motion == M::kTurnRight;
  const bool rotating = target.motion == M::kRotateCw || target.motion == M::kRotateCcw;
  return {{"speed_mps", target.speed},
          {"radius_m", turning ? Json(target.turn_radius) : Json(nullptr)},
          {"rotation_rate_dps", rotating ? Json(target.rotation_rate * 180 / M_PI *
                                                (target.motion == M::kRotateCw ? -1 : 1))
                                         : Json(nullptr)},
          {"pivot_m", rotating ? Json(target.rotation_pivot) : Json(nullptr)}};
}

// a walking gait: speed, turning radius, rotation rate, falls, detector errors, delays
int print_walks(const Options& o, const model::RobotModel& robot) {
  const MotionRequest target = request_for(o);
  std::vector<double> speeds, radii, rates, delays, nominal, drifts;
  int falls = 0, false_det = 0, missed_det = 0, runs_with_fall = 0;
  for (int r = 0; r < o.runs; ++r) {
    const RunResult res = run_walk(o, robot, r);
    speeds.push_back(res.speed);
    radii.push_back(res.radius);
    rates.push_back(res.rotation_rate * 180 / M_PI);
    nominal.push_back(res.nominal_rate * 180 / M_PI);
    drifts.push_back(res.centre_drift);
    falls += res.falls;
    runs_with_fall += res.falls > 0;
    false_det += res.false_detections;
    missed_det += res.missed_detections;
    delays.insert(delays.end(), res.switch_delays.begin(), res.switch_delays.end());
  }
  Json out = {{"gait", o.gait},
              {"runs", o.runs},
              {"seconds", o.seconds},
              {"sway", !o.no_sway},
              {"push_Ns", o.push},
              {"commanded", commanded(target)},
              {"speed_mps",
               {{"median", median(speeds)}, {"min", smallest(speeds)}, {"max", largest(speeds)}}}};
  const bool orbit = target.rotation_pivot > 0;
  if (!out["commanded"]["radius_m"].is_null() || orbit)
    out["turning_radius_m"] = {{"median", median(radii)}, {"runs", radii}};
  out["rotation_rate_dps"] = {{"median", median(rates)}};
  if (orbit) {
    // the rate the gait ran at after the stroke and servo limits, and how well the point it
    // turned about stayed put (a ball there would stay in front)
    out["gait_rotation_rate_dps"] = median(nominal);
    out["centre_drift_m_per_rad"] = {{"median", median(drifts)}, {"max", largest(drifts)}};
  }
  out["falls"] = falls;
  out["runs_with_a_fall"] = runs_with_fall;
  out["fall_detector"] = {{"false_detections", false_det}, {"missed", missed_det}};
  out["transition_delays_s"] = {
      {"count", delays.size()}, {"median", median(delays)}, {"max", largest(delays)}};
  print(out);
  return 0;
}

// --ball-under: how long the gait takes to walk out a ball trapped under the trunk
int print_ball_under(const Options& o, const model::RobotModel& robot) {
  std::vector<double> times;
  int freed = 0, falls = 0;
  Json runs = Json::array();
  for (int r = 0; r < o.runs; ++r) {
    const BallUnderResult b = run_ball_under(o, robot, r);
    freed += b.freed;
    falls += b.fell;
    if (b.freed) times.push_back(b.time_to_free);
    runs.push_back({{"run", r},
                    {"ball_body_xy_m", {b.p_BodyBall0.x(), b.p_BodyBall0.y()}},
                    {"freed", b.freed},
                    {"time_to_free_s", b.time_to_free},
                    {"ball_out_body_xy_m", {b.p_BodyBallOut.x(), b.p_BodyBallOut.y()}},
                    {"fell", b.fell}});
  }
  print({{"gait", o.gait},
         {"ball_under", true},
         {"commanded", commanded(request_for(o))},
         {"runs", o.runs},
         {"seed", o.seed},
         {"per_run", runs},
         {"freed", freed},
         {"falls", falls},
         {"time_to_free_s", {{"median", median(times)}, {"max", largest(times)}}}});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"quadsoccer gait test: one robot in ODE on a motion request; figures as JSON"};
  app.add_option(
      "--gait", o.gait,
      "forward|backward|turn-left|turn-right|rotate-cw|rotate-ccw|orbit-cw|orbit-ccw|kick");
  app.add_option("--speed", o.speed, "m/s (default: the gait's default speed)");
  app.add_option("--radius", o.radius, "m, turning radius (turns)");
  app.add_option("--rate", o.rate, "rad/s, rotation rate (rotations; orbits: default the fastest)");
  app.add_option("--pivot", o.pivot, "m, orbits: the centre's distance ahead of G (default 0.2)")
      ->check(CLI::Range(0.0, 1.0));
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
  app.add_option("--kick-from", o.kick_from,
                 "kicks: stand (a standing approach) or creep (asked for while creeping forward, "
                 "as in a match)")
      ->check(CLI::IsMember({"stand", "creep"}));
  app.add_option("--creep-speed", o.creep_speed, "m/s, --kick-from creep: the creep's speed")
      ->check(CLI::Range(0.01, 0.06));
  double kick_angle_deg = 0.0;
  app.add_option("--kick-angle", kick_angle_deg,
                 "deg, kicks: the ball's direction off the body axis (+ left; an angled kick)")
      ->check(CLI::Range(-45.0, 45.0));
  app.add_flag("--step-in-place", o.step_in_place,
               "every stop steps in place onto the stand footholds first (no quick stand)");
  app.add_flag("--ball-under", o.ball_under,
               "walking gaits: a ball placed under the trunk; time until the gait walks it out");
  app.add_option("--robot", o.robot_file, "robot model file");
  app.add_option("--physics-step", o.physics_step, "s, ODE step, a divisor of the 10 ms tick")
      ->check(CLI::Range(0.0005, 0.01));
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "quadsoccer-gait-test")) return *rc;
  o.kick_angle = kick_angle_deg * M_PI / 180.0;
  if (const double n = kTick / o.physics_step; std::abs(n - std::round(n)) > 1e-6) {
    std::cerr << "quadsoccer-gait-test: --physics-step " << o.physics_step
              << " s does not divide the 10 ms tick\n";
    return 2;
  }
  if (o.ball_under && (o.gait == "kick" || !o.standup.empty())) {
    std::cerr << "quadsoccer-gait-test: --ball-under goes with a walking gait (forward, "
                 "backward, turns, rotations), not with "
              << (o.standup.empty() ? "--gait kick" : "--standup") << "\n";
    return 2;
  }
  if (o.pivot && (o.gait.rfind("orbit", 0) != 0 || !o.standup.empty())) {
    std::cerr << "quadsoccer-gait-test: --pivot goes with --gait orbit-cw or orbit-ccw, not with "
              << (o.standup.empty() ? "--gait " + o.gait : "--standup") << "\n";
    return 2;
  }
  try {
    const model::RobotModel robot = model::load_robot_model(o.robot_file);
    if (!o.standup.empty()) return print_standups(o, robot);
    if (o.gait == "kick") return print_kicks(o, robot);
    if (o.ball_under) return print_ball_under(o, robot);
    return print_walks(o, robot);
  } catch (const std::exception& e) {
    std::cerr << "quadsoccer-gait-test: " << e.what() << "\n";
    return 2;
  }
}
