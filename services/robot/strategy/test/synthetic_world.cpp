#include "services/robot/strategy/test/synthetic_world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace qs::strategy::testing {

Pose2 moved(const Pose2& X_FieldBody, const Odometry& odometry) {
  const Eigen::Vector2d p = X_FieldBody.to_parent({odometry.dx, odometry.dy});
  return Pose2{p.x(), p.y(), wrap_angle(X_FieldBody.theta + odometry.dtheta)};
}

SyntheticCamera::SyntheticCamera(const model::FieldModel& field,
                                 const SyntheticCameraParams& params, uint64_t seed)
    : field_(field), params_(params), rng_(seed) {}

bool SyntheticCamera::add(std::vector<Percept>& out, PerceptLabel label,
                          const Eigen::Vector2d& p_FieldTarget, const Pose2& X_FieldBody,
                          double head_pan, bool with_distance) {
  const Eigen::Vector2d p_BodyCamera{
      params_.camera.neck_x + params_.camera.camera_forward * std::cos(head_pan),
      params_.camera.camera_forward * std::sin(head_pan)};
  const Eigen::Vector2d v = X_FieldBody.to_child(p_FieldTarget) - p_BodyCamera;
  const double d = v.norm();
  const double azimuth = wrap_angle(std::atan2(v.y(), v.x()) - head_pan);
  if (std::abs(azimuth) > 0.5 * params_.camera.horizontal_fov || d > params_.max_range)
    return false;
  Percept p;
  p.label = label;
  p.azimuth = azimuth + params_.bearing_noise * rng_.normal();
  p.distance = with_distance ? d * std::exp(params_.range_noise * rng_.normal()) : -1;
  const double f = params_.camera.focal_px();
  p.area = label == PerceptLabel::kPlayerRed || label == PerceptLabel::kPlayerBlue
               ? f * f * params_.camera.player_area / (d * d)
               : 100;
  out.push_back(p);
  return true;
}

PerceptFrame SyntheticCamera::see(const Pose2& X_FieldBody, double head_pan, double time,
                                  const Scene& scene) {
  PerceptFrame frame;
  frame.capture_time = time;
  for (const model::Beacon& b : field_.beacons)
    if (add(frame.objects, PerceptLabel::kBeacon, b.position, X_FieldBody, head_pan, true))
      frame.objects.back().beacon_id = b.id;
  if (params_.goals) {
    add(frame.objects, PerceptLabel::kGoalYellow, {field_.goals[0].x, 0}, X_FieldBody, head_pan,
        true);
    add(frame.objects, PerceptLabel::kGoalBlue, {field_.goals[1].x, 0}, X_FieldBody, head_pan,
        true);
  }
  if (scene.has_ball)
    add(frame.objects, PerceptLabel::kBall, scene.p_FieldBall, X_FieldBody, head_pan, true);
  for (const Eigen::Vector2d& r : scene.red_players)
    add(frame.objects, PerceptLabel::kPlayerRed, r, X_FieldBody, head_pan, false);
  for (const Eigen::Vector2d& b : scene.blue_players)
    add(frame.objects, PerceptLabel::kPlayerBlue, b, X_FieldBody, head_pan, false);
  return frame;
}

Odometry KinematicRobot::step(const StrategyOutput& out, double dt) {
  pan += std::clamp(out.head.pan - pan, -head_rate * dt, head_rate * dt);
  double v = 0, w = 0, ahead = 0;
  switch (out.motion.kind) {
    case MotionIntent::Kind::kStop:
      break;
    case MotionIntent::Kind::kWalk:
      v = out.motion.speed;
      break;
    case MotionIntent::Kind::kTurn:
      v = out.motion.speed;
      w = out.motion.speed / out.motion.turn_radius;
      break;
    case MotionIntent::Kind::kRotate:
      w = out.motion.rotation == MotionIntent::Rotation::kCcw ? out.motion.rotation_rate
                                                              : -out.motion.rotation_rate;
      if (out.motion.rotation_pivot > 0) {
        // an orbit about a point ahead (G about 2 cm ahead of the body centre); the legs
        // carry G sideways at about 5 cm/s (docs/walking.md)
        ahead = out.motion.rotation_pivot + 0.02;
        w = std::clamp(w, -0.05 / out.motion.rotation_pivot, 0.05 / out.motion.rotation_pivot);
      }
      break;
  }
  // a rotation by w dt about the point `ahead` on the body axis moves the body centre too
  const Odometry o{v * dt + ahead * (1 - std::cos(w * dt)), -ahead * std::sin(w * dt), w * dt};
  pose = moved(pose, o);
  return o;
}

KickReport play_until_kick(Strategy& strategy, KinematicRobot& robot,
                           const Eigen::Vector2d& p_FieldBall, double seconds,
                           uint64_t camera_seed) {
  SyntheticCamera camera(model::default_field_model(), {}, camera_seed);
  Scene scene;
  scene.has_ball = true;
  scene.p_FieldBall = p_FieldBall;
  Odometry since_last;
  const int ticks = static_cast<int>(seconds * 100);
  for (int tick = 0; tick < ticks; ++tick) {
    const double t = tick * 0.01;
    StrategyInput in;
    in.time = t;
    in.odometry = since_last;
    in.head_pan = robot.pan;
    PerceptFrame frame;
    if (tick % 7 == 0) {
      frame = camera.see(robot.pose, robot.pan, t, scene);
      in.frame = &frame;
    }
    const StrategyOutput out = strategy.update(in);
    if (std::getenv("QS_BENCH_TRACE") && tick % 50 == 0) {
      const Eigen::Vector2d b = robot.pose.to_child(p_FieldBall);
      std::printf("TRUE (%.2f %.2f %.2f) ball_b (%.3f %.3f) %s\n", robot.pose.x, robot.pose.y,
                  robot.pose.theta, b.x(), b.y(), strategy.trace_line().c_str());
    }
    if (out.kick)
      return KickReport{true, t, robot.pose, robot.pose.to_child(p_FieldBall), out.kick_angle};
    since_last = robot.step(out, 0.01);
  }
  return KickReport{false, seconds, robot.pose, robot.pose.to_child(p_FieldBall)};
}

}  // namespace qs::strategy::testing
