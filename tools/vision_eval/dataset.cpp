#include "tools/vision_eval/dataset.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace qs::vision::eval {

using render::Label;

void DatasetOptions::validate() const {
  render.validate();
  auto bad = [](const std::string& field, double v, const char* rule) {
    throw std::invalid_argument("DatasetOptions." + field + " = " + std::to_string(v) + ": " +
                                rule);
  };
  if (render.layout != render::PixelLayout::kYuyv) bad("render.layout", 1, "must be YUYV");
  if (max_other_robots < 0 || max_other_robots > 10)
    bad("max_other_robots", max_other_robots, "must lie in [0, 10]");
  const std::pair<const char*, double> ps[] = {{"p_ball_absent", p_ball_absent},
                                               {"p_ball_near", p_ball_near},
                                               {"p_look_at_ball", p_look_at_ball},
                                               {"p_occluder", p_occluder}};
  for (const auto& [name, p] : ps)
    if (!(p >= 0 && p <= 1)) bad(name, p, "must lie in [0, 1]");
  if (!(min_stand_rotator > 0 && min_stand_rotator <= max_stand_rotator && max_stand_rotator < 1.4))
    bad("min_stand_rotator", min_stand_rotator, "needs 0 < min <= max_stand_rotator < 1.4");
}

namespace {

// splitmix64: frame i's generator seed from (seed, i)
uint64_t mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

struct Random {
  std::mt19937_64 gen;
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(gen); }
  bool chance(double p) { return uniform(0, 1) < p; }
  double normal(double sigma) { return std::normal_distribution<double>(0, sigma)(gen); }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(gen); }
};

// A robot of `team` at (x, y, theta) crouched by stand rotator q0 (knee -2 q0 keeps the paws
// under the hips), head at pan and tilt.
render::SceneRobot crouched_robot(model::RobotModel m, render::Team team, double x, double y,
                                  double theta, double q0, double pan, double tilt) {
  m.stand_pose = {q0, 0.0, -2.0 * q0};
  return render::standing_robot(m, team, x, y, theta, pan, tilt);
}

double dist2d(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::hypot(a.x() - b.x(), a.y() - b.y());
}

constexpr double kRobotSpacing = 0.3;  // m, between trunk centres
constexpr double kBallSpacing = 0.2;   // m, ball centre to trunk centre

}  // namespace

Situation random_situation(const model::FieldModel& field, const model::RobotModel& robot,
                           const DatasetOptions& o, int index) {
  Random rng{std::mt19937_64(mix(mix(o.seed) ^ static_cast<uint64_t>(index)))};
  Situation s;
  s.noise_seed = rng.gen();
  const double hx = 0.5 * field.length, hy = 0.5 * field.width;
  const double r = field.ball.radius;

  // the camera robot
  const double q0 = rng.uniform(o.min_stand_rotator, o.max_stand_rotator);
  const double cx = rng.uniform(-hx + 0.15, hx - 0.15), cy = rng.uniform(-hy + 0.15, hy - 0.15);
  const double heading = rng.uniform(-std::numbers::pi, std::numbers::pi);
  const render::Team team = rng.chance(0.5) ? render::Team::kRed : render::Team::kBlue;
  std::vector<Eigen::Vector3d> centres = {{cx, cy, 0}};

  // the ball: near and ahead, or anywhere; never inside a robot
  s.scene.has_ball = !rng.chance(o.p_ball_absent);
  const bool near = rng.chance(o.p_ball_near);
  bool placed = false;
  for (int attempt = 0; attempt < 100 && !placed; ++attempt) {
    Eigen::Vector3d b;
    if (near) {
      const double d = rng.uniform(0.12, 0.6), a = heading + rng.uniform(-0.7, 0.7);
      b = {cx + d * std::cos(a), cy + d * std::sin(a), r};
    } else {
      b = {rng.uniform(-hx + r, hx - r), rng.uniform(-hy + r, hy - r), r};
    }
    if (std::abs(b.x()) > hx - r || std::abs(b.y()) > hy - r) continue;
    if (dist2d(b, centres[0]) < kBallSpacing) continue;
    s.scene.ball = b;
    placed = true;
  }
  s.scene.has_ball = s.scene.has_ball && placed;

  // other robots, the first possibly between the camera and the ball
  const int others = rng.integer(0, o.max_other_robots);
  const bool occlude = s.scene.has_ball && others > 0 && rng.chance(o.p_occluder);
  std::vector<render::SceneRobot> other_robots;
  for (int k = 0; k < others; ++k) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      Eigen::Vector3d c;
      if (occlude && k == 0) {
        const double t = rng.uniform(0.3, 0.7);
        c = centres[0] + t * (s.scene.ball - centres[0]);
        c += Eigen::Vector3d(rng.normal(0.04), rng.normal(0.04), 0);
      } else {
        c = {rng.uniform(-hx + 0.1, hx - 0.1), rng.uniform(-hy + 0.1, hy - 0.1), 0};
      }
      if (std::abs(c.x()) > hx - 0.08 || std::abs(c.y()) > hy - 0.08) continue;
      if (s.scene.has_ball && dist2d(c, s.scene.ball) < kBallSpacing) continue;
      if (std::any_of(centres.begin(), centres.end(),
                      [&](const Eigen::Vector3d& e) { return dist2d(c, e) < kRobotSpacing; }))
        continue;
      centres.push_back(c);
      other_robots.push_back(crouched_robot(
          robot, rng.chance(0.5) ? render::Team::kRed : render::Team::kBlue, c.x(), c.y(),
          rng.uniform(-std::numbers::pi, std::numbers::pi),
          rng.uniform(o.min_stand_rotator, o.max_stand_rotator),
          rng.uniform(robot.head_pan.lower, robot.head_pan.upper), rng.uniform(-0.6, 0.3)));
      break;
    }
  }

  // the head: at the ball with jitter, or uniform within the limits
  const render::SceneRobot level = crouched_robot(robot, team, cx, cy, heading, q0, 0, 0);
  double pan = rng.uniform(robot.head_pan.lower, robot.head_pan.upper);
  double tilt = rng.uniform(robot.head_tilt.lower, robot.head_tilt.upper);
  if (s.scene.has_ball && rng.chance(o.p_look_at_ball)) {
    const Eigen::Vector3d d =
        s.scene.ball - render::camera_pose(robot, level.X_FieldTrunk, 0, 0).translation();
    pan =
        std::remainder(std::atan2(d.y(), d.x()) - heading, 2 * std::numbers::pi) + rng.normal(0.25);
    tilt = std::atan2(d.z(), std::hypot(d.x(), d.y())) + rng.normal(0.15);
  }
  s.pan = std::clamp(pan, robot.head_pan.lower, robot.head_pan.upper);
  s.tilt = std::clamp(tilt, robot.head_tilt.lower, robot.head_tilt.upper);
  s.scene.robots.push_back(crouched_robot(robot, team, cx, cy, heading, q0, s.pan, s.tilt));
  for (render::SceneRobot& other : other_robots) s.scene.robots.push_back(other);
  s.X_FieldCamera = render::camera_pose(robot, s.scene.robots[0].X_FieldTrunk, s.pan, s.tilt);
  return s;
}

bool colour_of_label(const model::FieldModel& field, Label label, Colour* out) {
  if (render::is_beacon(label)) {
    const int id = render::beacon_id(label);
    for (const model::Beacon& b : field.beacons)
      if (b.id == id) return parse_colour(render::is_top_band(label) ? b.top : b.bottom, out);
    return false;
  }
  switch (label) {
    case Label::kBall:
      *out = Colour::kOrange;
      return true;
    case Label::kGoalYellow:
      *out = Colour::kYellow;
      return true;
    case Label::kGoalBlue:
      *out = Colour::kBlue;
      return true;
    case Label::kRobotRed:
      *out = Colour::kRed;
      return true;
    case Label::kRobotBlue:
      *out = Colour::kDarkBlue;
      return true;
    case Label::kWall:
    case Label::kLine:
    case Label::kBeaconPole:
      *out = Colour::kWhite;
      return true;
    default:
      return false;
  }
}

namespace {

// Pixel statistics of one label set, accumulated over the label image.
struct PixelSums {
  int n = 0;
  double sx = 0, sy = 0;
  BoundingBox box;
  bool border = false;

  void add(int x, int y, int w, int h) {
    if (n == 0) box = {x, y, x, y};
    box = box_union(box, {x, y, x, y});
    ++n;
    sx += x;
    sy += y;
    border = border || x == 0 || y == 0 || x == w - 1 || y == h - 1;
  }
};

// Geometry of an object centre seen from the camera.
void set_geometry(const Eigen::Isometry3d& X_FieldCamera, const Eigen::Vector3d& p_Field,
                  ObjectTruth* t) {
  const Eigen::Vector3d p = X_FieldCamera.inverse() * p_Field;
  t->in_front = p.x() > 0;
  t->azimuth = std::atan2(p.y(), p.x());
  t->elevation = std::atan2(p.z(), p.x());
  t->distance = dist2d(p_Field, X_FieldCamera.translation());
}

void set_pixels(const PixelSums& s, const vision::Pinhole& pinhole, ObjectTruth* t) {
  t->visible_px = s.n;
  if (s.n == 0) return;
  t->bbox = s.box;
  t->visible_cx = s.sx / s.n;
  t->visible_cy = s.sy / s.n;
  t->visible_azimuth = pinhole.azimuth(t->visible_cx);
  t->touches_border = s.border;
}

// Image area of a sphere of radius r centred at p (camera frame): the conic cut by the image
// plane of the cone tangent to the sphere, pi f^2 sin^2(a) cos(a) / (cos^2(t) - sin^2(a))^1.5
// with a the cone's half angle and t the angle of its axis off the optical axis.
double sphere_area(const Eigen::Vector3d& p, double r, double f) {
  const double d = p.norm();
  if (!(d > r) || p.x() <= 0) return 0;
  const double sa = r / d, ca = std::sqrt(1 - sa * sa), ct = p.x() / d;
  const double q = ct * ct - sa * sa;
  if (!(q > 0)) return 0;
  return std::numbers::pi * f * f * sa * sa * ca / std::pow(q, 1.5);
}

}  // namespace

FrameTruth compute_truth(const model::FieldModel& field, const render::Scene& scene,
                         const Eigen::Isometry3d& X_FieldCamera, const render::RenderOptions& ro,
                         const std::vector<Label>& labels) {
  const int w = ro.width, h = ro.height;
  if (labels.size() != static_cast<size_t>(w) * static_cast<size_t>(h))
    throw std::invalid_argument("compute_truth: " + std::to_string(labels.size()) +
                                " labels for a " + std::to_string(w) + "x" + std::to_string(h) +
                                " image");
  FrameTruth t;
  const Eigen::Vector3d axis = X_FieldCamera.linear().col(0);
  t.camera.horizontal_fov = ro.horizontal_fov;
  t.camera.height = X_FieldCamera.translation().z();
  t.camera.tilt = std::asin(std::clamp(axis.z(), -1.0, 1.0));
  const vision::Pinhole pinhole = vision::Pinhole::of(w, h, ro.horizontal_fov);

  // one pass over the labels
  PixelSums ball, goal[2], band[6][2];
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Label l = labels[static_cast<size_t>(y) * w + x];
      if (l == Label::kBall)
        ball.add(x, y, w, h);
      else if (l == Label::kGoalYellow)
        goal[0].add(x, y, w, h);
      else if (l == Label::kGoalBlue)
        goal[1].add(x, y, w, h);
      else if (l == Label::kRobotRed)
        ++t.red_px;
      else if (l == Label::kRobotBlue)
        ++t.blue_px;
      else if (render::is_beacon(l) && render::beacon_id(l) >= 1 && render::beacon_id(l) <= 6)
        band[render::beacon_id(l) - 1][render::is_top_band(l) ? 0 : 1].add(x, y, w, h);
    }
  const Eigen::Isometry3d X_CameraField = X_FieldCamera.inverse();

  // ball
  t.ball.present = scene.has_ball;
  if (scene.has_ball) {
    set_geometry(X_FieldCamera, scene.ball, &t.ball);
    set_pixels(ball, pinhole, &t.ball);
    t.ball.projected_px = sphere_area(X_CameraField * scene.ball, field.ball.radius, pinhole.f);
    t.ball.whole = t.ball.visible_px > 0 && !t.ball.touches_border &&
                   t.ball.visible_px >= kWholeFraction * t.ball.projected_px;
  }

  // beacons: the axis at mid-band; the silhouette of both bands, 2 R by 2 H at the range
  for (size_t i = 0; i < field.beacons.size(); ++i) {
    const model::Beacon& b = field.beacons[i];
    BeaconTruth& bt = t.beacons[i];
    bt.id = b.id;
    bt.present = true;
    const Eigen::Vector3d c(b.position.x(), b.position.y(),
                            field.beacon_base_height + field.beacon_band_height);
    set_geometry(X_FieldCamera, c, &bt);
    const int k = (b.id >= 1 && b.id <= 6) ? b.id - 1 : static_cast<int>(i);
    PixelSums both = band[k][0];
    if (band[k][1].n > 0) {
      both.box = both.n ? box_union(both.box, band[k][1].box) : band[k][1].box;
      both.n += band[k][1].n;
      both.sx += band[k][1].sx;
      both.sy += band[k][1].sy;
      both.border = both.border || band[k][1].border;
    }
    set_pixels(both, pinhole, &bt);
    bt.top_px = band[k][0].n;
    bt.bottom_px = band[k][1].n;
    const Eigen::Vector3d p = X_CameraField * c;
    if (p.x() > field.beacon_radius)
      bt.projected_px = pinhole.f * pinhole.f * 2 * field.beacon_radius * 2 *
                        field.beacon_band_height / p.squaredNorm();
    bt.whole = bt.top_px > 0 && bt.bottom_px > 0 && !bt.touches_border &&
               bt.visible_px >= kWholeFraction * bt.projected_px;
  }

  // goals: the middle of the mouth
  for (size_t g = 0; g < 2; ++g) {
    ObjectTruth& gt = t.goals[g];
    gt.present = true;
    const Eigen::Vector3d c(field.goals[g].x, 0, 0.5 * field.goal_height);
    set_geometry(X_FieldCamera, c, &gt);
    set_pixels(goal[g], pinhole, &gt);
    gt.whole = gt.visible_px > 0 && !gt.touches_border;
  }
  return t;
}

DatasetGenerator::DatasetGenerator(const model::FieldModel& field, const model::RobotModel& robot,
                                   const DatasetOptions& options)
    : field_(field), robot_(robot), options_(options), renderer_(field, robot, options.render) {
  options_.validate();
}

LabelledFrame DatasetGenerator::render(const Situation& situation, int index) {
  LabelledFrame f;
  f.index = index;
  f.situation = situation;
  f.width = options_.render.width;
  f.height = options_.render.height;
  render::CameraNoise noise(situation.noise_seed);
  renderer_.render(situation.scene, situation.X_FieldCamera, noise, f.pixels, &f.labels);
  f.truth =
      compute_truth(field_, situation.scene, situation.X_FieldCamera, options_.render, f.labels);
  return f;
}

LabelledFrame DatasetGenerator::frame(int index) {
  return render(random_situation(field_, robot_, options_, index), index);
}

}  // namespace qs::vision::eval
