#include "services/robot/strategy/test/synthetic_camera.hpp"

#include <cmath>

namespace qs::strategy::testing {

Pose2 moved(const Pose2& body_field, const Odometry& odometry) {
  const Eigen::Vector2d p = body_field.to_parent({odometry.dx, odometry.dy});
  return Pose2{p.x(), p.y(), wrap_angle(body_field.theta + odometry.dtheta)};
}

SyntheticCamera::SyntheticCamera(const model::FieldModel& field,
                                 const SyntheticCameraParams& params, uint64_t seed)
    : field_(field), params_(params), rng_(seed) {}

bool SyntheticCamera::add(std::vector<Percept>& out, PerceptLabel label,
                          const Eigen::Vector2d& target_field, const Pose2& body_field,
                          double head_pan, bool with_distance) {
  const Eigen::Vector2d camera_body{
      params_.camera.neck_x + params_.camera.camera_forward * std::cos(head_pan),
      params_.camera.camera_forward * std::sin(head_pan)};
  const Eigen::Vector2d v = body_field.to_child(target_field) - camera_body;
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

PerceptFrame SyntheticCamera::see(const Pose2& body_field, double head_pan, double time,
                                  const Scene& scene) {
  PerceptFrame frame;
  frame.capture_time = time;
  for (const model::Beacon& b : field_.beacons)
    if (add(frame.objects, PerceptLabel::kBeacon, b.position, body_field, head_pan, true))
      frame.objects.back().beacon_id = b.id;
  if (params_.goals) {
    add(frame.objects, PerceptLabel::kGoalYellow, {field_.goals[0].x, 0}, body_field, head_pan,
        true);
    add(frame.objects, PerceptLabel::kGoalBlue, {field_.goals[1].x, 0}, body_field, head_pan, true);
  }
  if (scene.has_ball)
    add(frame.objects, PerceptLabel::kBall, scene.ball_field, body_field, head_pan, true);
  for (const Eigen::Vector2d& r : scene.red_players)
    add(frame.objects, PerceptLabel::kPlayerRed, r, body_field, head_pan, false);
  for (const Eigen::Vector2d& b : scene.blue_players)
    add(frame.objects, PerceptLabel::kPlayerBlue, b, body_field, head_pan, false);
  return frame;
}

}  // namespace qs::strategy::testing
