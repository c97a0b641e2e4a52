// A synthetic camera for tests and the localisation benchmark: the percepts a robot at a
// known pose would get, with noise, from the field's beacons and goals, a ball and players.
// Visibility: an object is seen when its bearing lies within the horizontal field of view
// about the head direction and it is within max_range (no occlusion).
#pragma once

#include <vector>

#include "common/model/field_model.hpp"
#include "services/robot/strategy/geometry.hpp"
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
  Eigen::Vector2d ball_field{0, 0};          // m
  std::vector<Eigen::Vector2d> red_players;  // m, field frame
  std::vector<Eigen::Vector2d> blue_players;
};

// A body pose after an odometry step (the motion given in the body frame before it).
Pose2 moved(const Pose2& body_field, const Odometry& odometry);

class SyntheticCamera {
 public:
  SyntheticCamera(const model::FieldModel& field, const SyntheticCameraParams& params,
                  uint64_t seed);
  // What the camera sees from a body pose (field frame) with the head at `head_pan`.
  PerceptFrame see(const Pose2& body_field, double head_pan, double time, const Scene& scene = {});

 private:
  bool add(std::vector<Percept>& out, PerceptLabel label, const Eigen::Vector2d& target_field,
           const Pose2& body_field, double head_pan, bool with_distance);

  model::FieldModel field_;
  SyntheticCameraParams params_;
  Rng rng_;
};

}  // namespace qs::strategy::testing
