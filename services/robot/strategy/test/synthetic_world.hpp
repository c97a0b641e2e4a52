// A synthetic world for tests and the strategy benchmark: a camera giving the percepts a
// robot at a known pose would get, with noise, from the field's beacons and goals, a ball
// and players (seen when within the horizontal field of view about the head direction and
// within max_range; no occlusion); a robot moved exactly as its motion intent asks (the
// paper's odometry body model); a loop playing one strategy against a still ball.
#pragma once

#include <vector>

#include "common/model/field_model.hpp"
#include "services/robot/strategy/geometry.hpp"
#include "services/robot/strategy/strategy.hpp"
#include "services/robot/strategy/strategy_io.hpp"
#include "services/robot/strategy/world_model.hpp"

namespace qs::strategy::testing {

struct SyntheticCameraParams {
  double bearing_noise = 0.01;  // rad, 1 sigma (about 3 px at 176 px over 52 degrees)
  double range_noise = 0.15;    // 1 sigma of ln(distance): the look-up tables are rough
  double max_range = 4.0;       // m
  bool goals = true;            // report goals (their mouth centre)
  WorldModelParams camera;      // geometry: neck, camera offset, field of view, focal length
};

struct Scene {
  bool has_ball = false;
  Eigen::Vector2d p_FieldBall{0, 0};         // m
  std::vector<Eigen::Vector2d> red_players;  // m, field frame
  std::vector<Eigen::Vector2d> blue_players;
};

// A body pose after an odometry step (the motion given in the body frame before it).
Pose2 moved(const Pose2& X_FieldBody, const Odometry& odometry);

class SyntheticCamera {
 public:
  SyntheticCamera(const model::FieldModel& field, const SyntheticCameraParams& params,
                  uint64_t seed);
  // What the camera sees from a body pose (field frame) with the head at `head_pan`.
  PerceptFrame see(const Pose2& X_FieldBody, double head_pan, double time, const Scene& scene = {});

 private:
  bool add(std::vector<Percept>& out, PerceptLabel label, const Eigen::Vector2d& p_FieldTarget,
           const Pose2& X_FieldBody, double head_pan, bool with_distance);

  model::FieldModel field_;
  SyntheticCameraParams params_;
  Rng rng_;
};

// A robot moved exactly as asked; the head turns toward its target at head_rate.
struct KinematicRobot {
  Pose2 pose;              // field frame
  double pan = 0;          // rad
  double head_rate = 3.0;  // rad/s
  // Moves by one step of dt (s); returns the step as odometry.
  Odometry step(const StrategyOutput& out, double dt);
};

struct KickReport {
  bool kicked = false;
  double time = 0;                   // s, of the kick (or the end)
  Pose2 pose;                        // true robot pose then
  Eigen::Vector2d p_BodyBall{0, 0};  // true ball position in the body frame then, m
  double kick_angle = 0;             // rad, the kick's direction off the body axis asked for
};

// Runs the strategy on the robot (100 calls/s, a frame every 7th call: 14.3 frames/s)
// with a still ball until the first kick or `seconds` of simulated time. With QS_BENCH_TRACE
// set, prints the true pose, the true ball and Strategy::trace_line() every 0.5 s.
KickReport play_until_kick(Strategy& strategy, KinematicRobot& robot,
                           const Eigen::Vector2d& p_FieldBall, double seconds,
                           uint64_t camera_seed = 9);

}  // namespace qs::strategy::testing
