// The labelled data sets (eval/dataset.hpp) and the fitting (eval/fit.hpp): ground truth
// against hand-computed geometry, reproducible frames, plausible situations, a calibration
// fitted on a small rendered set that classifies held-out labelled pixels, table fitting.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <random>

#include "common/model/field_model.hpp"
#include "common/model/robot_model.hpp"
#include "common/testing/test_domain.hpp"
#include "tools/vision_eval/dataset.hpp"
#include "tools/vision_eval/evaluate.hpp"
#include "tools/vision_eval/fit.hpp"

namespace qs::vision::eval {
namespace {

using render::Label;

std::string deploy(const std::string& f) { return test_support::source_dir() + "/deploy/" + f; }

struct World {
  model::FieldModel field = model::load_field_model(deploy("fields/default.yaml"));
  model::RobotModel robot = model::load_robot_model(deploy("robots/quadruped.yaml"));
};

// A scene with nothing but the ball, seen by a level camera at E looking along +x.
Situation one_ball(const Eigen::Vector3d& eye, const Eigen::Vector3d& ball) {
  Situation s;
  s.scene.ball = ball;
  s.X_FieldCamera = render::look_at(eye, eye + Eigen::Vector3d(1, 0, 0));
  return s;
}

TEST(VisionEvalTruth, OneBallSceneAgreesWithGeometry) {
  const World w;
  DatasetOptions o;
  o.render.noise = false;
  DatasetGenerator gen(w.field, w.robot, o);
  // camera 0.15 m high at x = -0.5, ball centre 0.6 m ahead, 0.1 m to the left
  const Eigen::Vector3d eye(-0.5, 0.0, 0.15), ball(0.1, 0.1, 0.04);
  const LabelledFrame f = gen.render(one_ball(eye, ball));
  const ObjectTruth& t = f.truth.ball;
  ASSERT_TRUE(t.present);
  EXPECT_NEAR(t.distance, std::hypot(0.6, 0.1), 1e-12);
  EXPECT_NEAR(t.azimuth, std::atan2(0.1, 0.6), 1e-12);
  EXPECT_NEAR(t.elevation, std::atan2(-0.11, 0.6), 1e-12);
  EXPECT_TRUE(t.in_front);
  EXPECT_NEAR(f.truth.camera.height, 0.15, 1e-12);
  EXPECT_NEAR(f.truth.camera.tilt, 0.0, 1e-12);

  // the label image: the pixels counted are the ball's, their centroid is where the pinhole
  // puts the centre, their area the sphere's conic
  int n = 0;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) n += f.label(x, y) == Label::kBall;
  EXPECT_EQ(t.visible_px, n);
  const double fpx = Pinhole::of(f.width, f.height, o.render.horizontal_fov).f;
  const double col = 0.5 * (f.width - 1) - fpx * 0.1 / 0.6;
  const double row = 0.5 * (f.height - 1) + fpx * 0.11 / 0.6;
  EXPECT_NEAR(t.visible_cx, col, 0.6);
  EXPECT_NEAR(t.visible_cy, row, 0.6);
  EXPECT_NEAR(t.visible_azimuth, t.azimuth, 0.004);
  const double d = std::sqrt(0.6 * 0.6 + 0.1 * 0.1 + 0.11 * 0.11);
  const double r_img = fpx * std::tan(std::asin(0.04 / d));
  EXPECT_GT(t.projected_px, std::numbers::pi * r_img * r_img);  // off axis: larger than on axis
  EXPECT_NEAR(t.visible_px, t.projected_px, 0.03 * t.projected_px);
  EXPECT_TRUE(t.whole);
  EXPECT_FALSE(t.touches_border);
  EXPECT_LE(t.bbox.x0, col - 0.8 * r_img);
  EXPECT_GE(t.bbox.x1, col + 0.8 * r_img);

  // no ball: absent, nothing visible
  Situation none = one_ball(eye, ball);
  none.scene.has_ball = false;
  const LabelledFrame g = gen.render(none);
  EXPECT_FALSE(g.truth.ball.present);
  EXPECT_EQ(g.truth.ball.visible_px, 0);

  // half outside the image: cut by the border, not whole
  const double edge_y = 0.6 * std::tan(0.5 * o.render.horizontal_fov);  // the left image edge
  const LabelledFrame h = gen.render(one_ball(eye, {0.1, edge_y, 0.04}));
  EXPECT_TRUE(h.truth.ball.touches_border);
  EXPECT_FALSE(h.truth.ball.whole);
  EXPECT_NEAR(h.truth.ball.visible_px, 0.5 * h.truth.ball.projected_px,
              0.1 * h.truth.ball.projected_px);
}

TEST(VisionEvalTruth, BeaconAndGoalTruth) {
  const World w;
  DatasetOptions o;
  o.render.noise = false;
  DatasetGenerator gen(w.field, w.robot, o);
  // looking at beacon 3 (pink over green at x = 0, y = 0.97) from the centre spot
  Situation s;
  s.scene.has_ball = false;
  s.X_FieldCamera = render::look_at({0, 0, 0.15}, {0, 1, 0.15});
  const LabelledFrame f = gen.render(s);
  const BeaconTruth& b = f.truth.beacons[2];
  ASSERT_EQ(b.id, 3);
  EXPECT_NEAR(b.distance, 0.97, 1e-12);
  EXPECT_NEAR(b.azimuth, 0.0, 1e-12);
  EXPECT_NEAR(b.elevation, std::atan2(0.2 - 0.15, 0.97), 1e-12);
  EXPECT_GT(b.top_px, 100);
  EXPECT_GT(b.bottom_px, 100);
  EXPECT_EQ(b.visible_px, b.top_px + b.bottom_px);
  EXPECT_TRUE(b.whole);
  EXPECT_NEAR(b.visible_cx, 0.5 * (f.width - 1), 0.6);
  for (const BeaconTruth& other : f.truth.beacons)
    if (other.id != 3) {
      EXPECT_EQ(other.visible_px, 0) << other.id;
    }
  // the goals are present but not in view; their distance is to the mouth's middle
  EXPECT_EQ(f.truth.goals[0].visible_px + f.truth.goals[1].visible_px, 0);
  EXPECT_NEAR(f.truth.goals[0].distance, 1.4, 1e-12);
  // the yellow goal from 1 m in front of its mouth
  s.X_FieldCamera = render::look_at({-0.4, 0, 0.15}, {-1.4, 0, 0.05});
  const LabelledFrame g = gen.render(s);
  EXPECT_GT(g.truth.goals[0].visible_px, 500);
  EXPECT_NEAR(g.truth.goals[0].distance, 1.0, 1e-12);
  EXPECT_NEAR(g.truth.goals[0].azimuth, 0.0, 1e-9);
  EXPECT_NEAR(g.truth.goals[0].visible_azimuth, 0.0, 0.01);
}

TEST(VisionEvalDataset, FramesAreReproducibleAndSeedsDiffer) {
  const World w;
  DatasetOptions o;
  o.seed = 7;
  DatasetGenerator a(w.field, w.robot, o), b(w.field, w.robot, o);
  const LabelledFrame a3 = a.frame(3);
  b.frame(0);  // order does not matter
  const LabelledFrame b3 = b.frame(3);
  EXPECT_EQ(a3.pixels, b3.pixels);
  EXPECT_EQ(a3.labels, b3.labels);
  o.seed = 8;
  DatasetGenerator c(w.field, w.robot, o);
  EXPECT_NE(c.frame(3).pixels, a3.pixels);
}

TEST(VisionEvalDataset, SituationsArePlausible) {
  const World w;
  DatasetOptions o;
  o.seed = 3;
  int ball_ahead = 0, others = 0;
  double h_min = 1, h_max = 0;
  for (int i = 0; i < 400; ++i) {
    const Situation s = random_situation(w.field, w.robot, o, i);
    ASSERT_GE(s.scene.robots.size(), 1u);
    ASSERT_LE(s.scene.robots.size(), 6u);
    others += static_cast<int>(s.scene.robots.size()) - 1;
    EXPECT_GE(s.pan, w.robot.head_pan.lower);
    EXPECT_LE(s.pan, w.robot.head_pan.upper);
    EXPECT_GE(s.tilt, w.robot.head_tilt.lower);
    EXPECT_LE(s.tilt, w.robot.head_tilt.upper);
    const double h = s.X_FieldCamera.translation().z();
    h_min = std::min(h_min, h);
    h_max = std::max(h_max, h);
    // the camera is the first robot's, and the ball lies on the carpet clear of every robot
    const Eigen::Isometry3d cam =
        render::camera_pose(w.robot, s.scene.robots[0].X_FieldTrunk, s.pan, s.tilt);
    EXPECT_TRUE(cam.isApprox(s.X_FieldCamera, 1e-12));
    if (!s.scene.has_ball) continue;
    EXPECT_NEAR(s.scene.ball.z(), w.field.ball.radius, 1e-12);
    EXPECT_LE(std::abs(s.scene.ball.x()), 0.5 * w.field.length - w.field.ball.radius);
    EXPECT_LE(std::abs(s.scene.ball.y()), 0.5 * w.field.width - w.field.ball.radius);
    for (const render::SceneRobot& r : s.scene.robots)
      EXPECT_GE((r.X_FieldTrunk.translation() - s.scene.ball).head<2>().norm(), 0.2 - 1e-9);
    const Eigen::Vector3d p = s.X_FieldCamera.inverse() * s.scene.ball;
    ball_ahead += p.x() > 0 && std::abs(std::atan2(p.y(), p.x())) < 0.45;
  }
  // match-like camera heights, often the ball ahead, some other robots
  EXPECT_GT(h_min, 0.09);
  EXPECT_LT(h_max, 0.22);
  EXPECT_LT(h_min, 0.13);
  EXPECT_GT(h_max, 0.18);
  EXPECT_GT(ball_ahead, 400 / 3);
  EXPECT_GT(others, 400);
}

// Calibrated on 150 rendered frames (overhead light), the templates classify the labelled
// pixels of 60 frames of another seed: each colour's own pixels get its bit >= 88 % of the
// time (measured: red 91 %, green 95 %, the others 96-99.4 %), and pixels of other classes
// or the background take a colour's bit < 0.2 % of the time (measured <= 0.03 %).
TEST(VisionEvalFit, CalibrationFromASmallSetClassifiesHeldOutPixels) {
  const World w;
  DatasetOptions train;
  train.seed = 11;
  DatasetGenerator gen(w.field, w.robot, train);
  std::vector<LabelledFrame> frames;
  for (int i = 0; i < 150; ++i) frames.push_back(gen.frame(i));
  const CalibrationFit fit = fit_calibration(frames, w.field, default_calibration());
  for (Colour c : kAllColours) EXPECT_TRUE(fit.templates[colour_index(c)].fitted) << colour_name(c);
  // written and read back as a file
  const std::string path = "/tmp/qs_vision_eval_test_" + std::to_string(getpid()) + ".yaml";
  {
    std::ofstream out(path);
    out << calibration_to_yaml(fit.calibration, "test\nfitted: seed 11, frames 150");
  }
  const VisionCalibration back = load_calibration(path);
  std::remove(path.c_str());
  EXPECT_TRUE(back.same_as(fit.calibration));

  // held-out frames of another seed
  DatasetOptions test;
  test.seed = 12;
  DatasetGenerator held(w.field, w.robot, test);
  const ColourTable table = make_colour_table(back.templates());
  std::array<int64_t, kColours> own{}, hit{}, false_hit{};
  int64_t pixels = 0;
  for (int i = 0; i < 60; ++i) {
    const LabelledFrame f = held.frame(i);
    const ClassImage want = ideal_classes(w.field, f);
    for (int y = 0; y < f.height; ++y)
      for (int x = 0; x < f.width; ++x) {
        const size_t p = static_cast<size_t>(y) * f.width + x;
        const uint8_t* pair = &f.pixels[4 * (p / 2)];
        const uint8_t got = table.classify(f.pixels[2 * p], pair[1], pair[3]);
        ++pixels;
        for (int k = 0; k < kColours; ++k) {
          const uint8_t bit = static_cast<uint8_t>(1u << k);
          if (want.at(x, y) & bit) {
            ++own[k];
            hit[k] += (got & bit) != 0;
          } else {
            false_hit[k] += (got & bit) != 0;
          }
        }
      }
  }
  for (Colour c : kAllColours) {
    const int k = colour_index(c);
    ASSERT_GT(own[k], 500) << colour_name(c);
    EXPECT_GE(static_cast<double>(hit[k]) / own[k], 0.88) << colour_name(c);
    EXPECT_LT(static_cast<double>(false_hit[k]) / (pixels - own[k]), 0.002) << colour_name(c);
  }

  // the tables came from enough samples and follow perspective: area ~ 1 / d^2
  EXPECT_GT(fit.ball_samples.size(), 20u);
  const DistanceTable& ball = fit.calibration.ball_area;
  EXPECT_NE(ball, default_calibration().ball_area);
  const double ratio = ball.distance(100) / ball.distance(400);
  EXPECT_NEAR(ratio, 2.0, 0.3);
}

TEST(VisionEvalFit, TableFromNoisyPowerLaw) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 0.03);
  std::uniform_real_distribution<double> lf(std::log(10.0), std::log(5000.0));
  std::vector<TableSample> s;
  for (int i = 0; i < 400; ++i) {
    const double f = std::exp(lf(rng));
    s.push_back({f, 2.0 * std::pow(f / 100, -0.5) * std::exp(noise(rng))});
  }
  const DistanceTable t = fit_table(s, {}, 10, 8);
  ASSERT_GE(t.points.size(), 5u);
  for (size_t i = 1; i < t.points.size(); ++i) {
    EXPECT_GT(t.points[i].feature, t.points[i - 1].feature);
    EXPECT_LT(t.points[i].distance, t.points[i - 1].distance);
  }
  for (double f : {5.0, 30.0, 100.0, 700.0, 4000.0, 20000.0})
    EXPECT_NEAR(t.distance(f), 2.0 * std::pow(f / 100, -0.5), 0.04 * 2.0 * std::pow(f / 100, -0.5))
        << f;
  // too few samples: the fallback
  const DistanceTable fallback = default_calibration().ball_area;
  EXPECT_EQ(fit_table({s.begin(), s.begin() + 10}, fallback, 10, 8), fallback);
}

TEST(VisionEvalReport, MatchesPerceptsToTheObjectsTheyShow) {
  const World w;
  DatasetOptions o;
  o.render.noise = false;
  DatasetGenerator gen(w.field, w.robot, o);
  const LabelledFrame f = gen.render(one_ball({-0.5, 0.0, 0.15}, {0.1, 0.1, 0.04}));
  VisionPercept p;
  ObjectPercept on_ball;
  on_ball.label = ObjectLabel::kBall;
  on_ball.bbox = f.truth.ball.bbox;
  on_ball.area = static_cast<uint32_t>(f.truth.ball.visible_px);
  on_ball.azimuth = static_cast<float>(f.truth.ball.azimuth + 0.01);
  on_ball.distance = static_cast<float>(1.1 * f.truth.ball.distance);
  ObjectPercept elsewhere = on_ball;
  elsewhere.bbox = {0, 0, 10, 10};
  elsewhere.area = 50;
  p.objects = {on_ball, elsewhere};
  const auto m = match_percepts(f, p);
  EXPECT_EQ(m[0].kind, PerceptMatch::kBall);
  EXPECT_EQ(m[1].kind, PerceptMatch::kNone);
  AccuracyReport r;
  r.add(f, p);
  EXPECT_DOUBLE_EQ(r.ball_precision(), 0.5);
  EXPECT_DOUBLE_EQ(r.ball_recall(20), 1.0);
  EXPECT_NEAR(r.ball_azimuth_deg(false).median, 0.01 * 180 / std::numbers::pi, 1e-4);
  EXPECT_NEAR(r.ball_distance_rel(false).median, 0.1, 1e-5);
  EXPECT_DOUBLE_EQ(r.false_objects_per_frame(), 1.0);
}

}  // namespace
}  // namespace qs::vision::eval
