// Figures of the strategy on synthetic data (test/synthetic_world.hpp). A benchmark prints
// figures; it asserts nothing.
//  1. self-localisation: robots at random poses on the default field pan their heads
//     (1.4 rad amplitude, 3 s period) at 15 frames/s from a uniform prior over the whole
//     field; then they walk a curve on odometry 10 % too long. Position and heading errors.
//     Then, from each localised pose: 6 s in which the odometry says the robot walks at
//     5 cm/s while it is blocked (against a wall, the ball, a robot), seeing; and 5 s of
//     walking blind (no landmark in view) on exact odometry: the error and the claimed sigma.
//     The CPU cost of WorldModeller::update per frame (localiser included).
//  2. closed loop: a robot at a random pose, a still ball at a random spot, the kinematic
//     robot model; go_to_ball and kicker: how often and how fast they kick, how well the
//     kicker aims at the goal; the cost of Strategy::update.
//
// Usage: strategy_bench [poses=200] [seed=1] [--json]   (--json: the figures as one JSON
// object on stdout, the lines on stderr)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <vector>

#include "common/util/cli.hpp"
#include "common/util/json_stdout.hpp"
#include "common/util/stats.hpp"
#include "services/robot/strategy/strategy.hpp"
#include "services/robot/strategy/test/synthetic_world.hpp"
#include "services/robot/strategy/world_model.hpp"

namespace qs::strategy {
namespace {

struct Errors {
  std::vector<double> position, heading, sigma;
};

double percentile(const std::vector<double>& v, double q) { return quantile_of(v, q); }

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

void print(const char* what, const Errors& e, nlohmann::json& out) {
  out.push_back(
      {{"what", what},
       {"position_error_m",
        {{"mean", mean(e.position)},
         {"p50", percentile(e.position, 0.5)},
         {"p95", percentile(e.position, 0.95)},
         {"max", percentile(e.position, 1.0)}}},
       {"heading_error_rad", {{"mean", mean(e.heading)}, {"p95", percentile(e.heading, 0.95)}}},
       {"sigma_m_mean", mean(e.sigma)}});
  std::printf(
      "%-34s pos err m: mean %.3f  p50 %.3f  p95 %.3f  max %.3f | heading err rad: mean %.3f  p95 "
      "%.3f | "
      "sigma m: mean %.3f\n",
      what, mean(e.position), percentile(e.position, 0.5), percentile(e.position, 0.95),
      percentile(e.position, 1.0), mean(e.heading), percentile(e.heading, 0.95), mean(e.sigma));
}

void closed_loop(const char* role, int trials, Rng& rng, nlohmann::json& out) {
  const model::FieldModel field = model::default_field_model();
  const std::string rules =
      (std::filesystem::temp_directory_path() / (std::string("strategy_bench_") + role + ".yaml"))
          .string();
  std::ofstream(rules) << "default_role: " << role
                       << "\nrules: [{name: r, if: see_ball, then: " << role << "}]\n";
  config::LearningConfig learning;
  learning.weights_dir = "";
  std::vector<double> times, aim;
  double seconds = 0, update_ns = 0;
  uint64_t calls = 0;
  int kicked = 0;
  for (int k = 0; k < trials; ++k) {
    StrategyParams params;
    params.seed = rng.next();
    Strategy s(RobotKey{Team::kRed, 2}, field, ProgramKind::kLearning, rules, learning, params);
    testing::KinematicRobot robot{Pose2{rng.uniform(-1.2, 1.2), rng.uniform(-0.7, 0.7),
                                        rng.uniform(-std::numbers::pi, std::numbers::pi)}};
    Eigen::Vector2d ball;
    do {
      ball = {rng.uniform(-1.1, 1.1), rng.uniform(-0.6, 0.6)};
    } while ((ball - robot.pose.position()).norm() < 0.4);
    const std::clock_t start = std::clock();
    const testing::KickReport r = testing::play_until_kick(s, robot, ball, 120, rng.next());
    update_ns += 1e9 * static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
    calls += static_cast<uint64_t>(r.time * 100) + 1;
    seconds += r.time;
    if (!r.kicked) continue;
    ++kicked;
    times.push_back(r.time);
    const Eigen::Vector2d to_goal = Eigen::Vector2d(0.5 * field.length, 0) - ball;
    aim.push_back(std::abs(wrap_angle(r.pose.theta - std::atan2(to_goal.y(), to_goal.x()))));
  }
  std::filesystem::remove(rules);
  std::printf("%-11s kicked %d of %d within 120 s; time to kick s: p50 %.1f  p95 %.1f", role,
              kicked, trials, times.empty() ? 0.0 : percentile(times, 0.5),
              times.empty() ? 0.0 : percentile(times, 0.95));
  if (std::string(role) == "kicker" && !aim.empty())
    std::printf("; heading vs ball-to-goal at the kick rad: p50 %.2f  p95 %.2f",
                percentile(aim, 0.5), percentile(aim, 0.95));
  std::printf(
      "\n%-11s Strategy::update %.1f us of CPU per call on average (100 calls/s, 14.3 frames/s, "
      "%.0f s simulated, synthetic camera included)\n",
      "", update_ns / 1000.0 / static_cast<double>(calls), seconds);
  out[role] = {{"trials", trials},
               {"kicked", kicked},
               {"time_to_kick_s",
                {{"p50", times.empty() ? 0.0 : percentile(times, 0.5)},
                 {"p95", times.empty() ? 0.0 : percentile(times, 0.95)}}},
               {"update_cpu_us", update_ns / 1000.0 / static_cast<double>(calls)},
               {"simulated_s", seconds}};
  if (!aim.empty())
    out[role]["kick_heading_error_rad"] = {{"p50", percentile(aim, 0.5)},
                                           {"p95", percentile(aim, 0.95)}};
}

nlohmann::json do_main(int poses, uint64_t seed) {
  nlohmann::json localisation = nlohmann::json::array(), loop = nlohmann::json::object();
  const model::FieldModel field = model::default_field_model();
  Rng rng(seed);
  const std::vector<double> checkpoints = {1.0, 2.0, 4.0, 6.0};
  std::vector<Errors> at(checkpoints.size());
  Errors walking, blocked, blind;
  size_t blocked_in_2sigma = 0, blind_in_2sigma = 0;
  double update_ns = 0;
  uint64_t updates = 0;
  Pose2 worst;
  double worst_error = -1;
  for (int k = 0; k < poses; ++k) {
    WorldModeller modeller(Team::kRed, field, {}, {}, rng.next());
    testing::SyntheticCamera camera(field, {}, rng.next());
    modeller.localiser().reset_uniform(-0.5 * field.length, 0.5 * field.length, -0.5 * field.width,
                                       0.5 * field.width);
    Pose2 truth{rng.uniform(-1.3, 1.3), rng.uniform(-0.8, 0.8),
                rng.uniform(-std::numbers::pi, std::numbers::pi)};
    const auto record = [&](Errors& e) {
      const Pose2 est = modeller.model().self.X_FieldBody;
      e.position.push_back(std::hypot(est.x - truth.x, est.y - truth.y));
      e.heading.push_back(std::abs(wrap_angle(est.theta - truth.theta)));
      e.sigma.push_back(modeller.model().self.sigma);
    };
    // standing, panning
    size_t next = 0;
    int frame = 0;
    for (; next < checkpoints.size(); ++frame) {
      const double t = frame / 15.0;
      const double pan = 1.4 * std::sin(2 * std::numbers::pi * t / 3.0);
      const PerceptFrame f = camera.see(truth, pan, t);
      const std::clock_t start = std::clock();
      modeller.update(t, &f, {}, pan);
      update_ns += 1e9 * static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
      ++updates;
      while (next < checkpoints.size() && t + 1e-9 >= checkpoints[next]) record(at[next++]);
    }
    if (at.back().position.back() > worst_error) {
      worst_error = at.back().position.back();
      worst = truth;
    }
    // walking on a circle of 0.4 m radius for 10 s at 5 cm/s; odometry 10 % off in length
    for (int i = 0; i < 150; ++i) {
      const double t = frame++ / 15.0;
      const Odometry real{0.05 / 15, 0, 0.05 / 15 / 0.4};
      truth = testing::moved(truth, real);
      // the wall stops a real robot: keep the truth on the carpet
      truth.x = std::clamp(truth.x, -1.3, 1.3);
      truth.y = std::clamp(truth.y, -0.8, 0.8);
      const double pan = 1.4 * std::sin(2 * std::numbers::pi * t / 3.0);
      const PerceptFrame f = camera.see(truth, pan, t);
      const std::clock_t start = std::clock();
      modeller.update(t, &f, Odometry{real.dx * 1.1, 0, real.dtheta}, pan);
      update_ns += 1e9 * static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
      ++updates;
    }
    record(walking);
    // blocked: the odometry walks 5 cm/s, the robot stays where it is, 6 s seeing
    for (int i = 0; i < 90; ++i) {
      const double t = frame++ / 15.0;
      const double pan = 1.4 * std::sin(2 * std::numbers::pi * t / 3.0);
      const PerceptFrame f = camera.see(truth, pan, t);
      modeller.update(t, &f, Odometry{0.05 / 15, 0, 0}, pan);
    }
    record(blocked);
    blocked_in_2sigma += blocked.position.back() <= 2 * blocked.sigma.back();
    // blind: 5 s walking at 5 cm/s on exact odometry, frames without landmarks
    for (int i = 0; i < 75; ++i) {
      const double t = frame++ / 15.0;
      const Odometry real{0.05 / 15, 0, 0};
      truth = testing::moved(truth, real);
      truth.x = std::clamp(truth.x, -1.3, 1.3);
      truth.y = std::clamp(truth.y, -0.8, 0.8);
      const PerceptFrame f{t, {}};
      modeller.update(t, &f, real, 0);
    }
    record(blind);
    blind_in_2sigma += blind.position.back() <= 2 * blind.sigma.back();
  }
  std::printf(
      "strategy_bench: %d poses, seed %llu, 15 frames/s, bearing noise 0.01 rad, range noise "
      "15 %%\n",
      poses, static_cast<unsigned long long>(seed));
  for (size_t i = 0; i < checkpoints.size(); ++i) {
    char what[64];
    std::snprintf(what, sizeof what, "standing, after %.0f s from uniform", checkpoints[i]);
    print(what, at[i], localisation);
  }
  print("walking 10 s, odometry +10 %", walking, localisation);
  print("then blocked 6 s, odometry 5 cm/s", blocked, localisation);
  print("then blind 5 s walking, exact odo", blind, localisation);
  std::printf("within 2 sigma: blocked %.0f %%, blind %.0f %%\n",
              100.0 * static_cast<double>(blocked_in_2sigma) / poses,
              100.0 * static_cast<double>(blind_in_2sigma) / poses);
  std::printf("WorldModeller::update with a frame: %.1f us of CPU on average (%llu calls)\n",
              update_ns / 1000.0 / static_cast<double>(updates),
              static_cast<unsigned long long>(updates));
  std::printf("worst standing pose after %.0f s: (%.2f, %.2f, %.2f), error %.3f m\n",
              checkpoints.back(), worst.x, worst.y, worst.theta, worst_error);
  std::printf("\nclosed loop: kinematic robot, still ball, random starts at least 0.4 m apart\n");
  const int trials = std::max(1, poses / 4);
  closed_loop("go_to_ball", trials, rng, loop);
  closed_loop("kicker", trials, rng, loop);
  return {{"program", "strategy_bench"},
          {"poses", poses},
          {"seed", seed},
          {"localisation", localisation},
          {"within_2_sigma",
           {{"blocked", static_cast<double>(blocked_in_2sigma) / poses},
            {"blind", static_cast<double>(blind_in_2sigma) / poses}}},
          {"world_modeller_update_cpu_us", update_ns / 1000.0 / static_cast<double>(updates)},
          {"closed_loop", loop}};
}

}  // namespace
}  // namespace qs::strategy

int main(int argc, char** argv) {
  CLI::App app{"strategy_bench: self-localisation and closed-loop figures on synthetic data"};
  int poses = 200;
  uint64_t seed = 1;
  bool json = false;
  app.add_option("poses", poses, "random poses (closed loop: a quarter as many trials)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("seed", seed, "random seed");
  app.add_flag("--json", json, qs::util::kJsonFlagHelp);
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "strategy_bench")) return *rc;
  const qs::util::JsonStdout json_stdout(json);
  return json_stdout.print(qs::strategy::do_main(poses, seed)) ? 0 : 1;
}
