#include "services/robot/strategy/self_localiser.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "services/robot/strategy/test/synthetic_world.hpp"
#include "services/robot/strategy/world_model.hpp"

namespace qs::strategy {
namespace {

double heading_error(const Pose2& a, const Pose2& b) {
  return std::abs(wrap_angle(a.theta - b.theta));
}
double position_error(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// The robot stands at `truth` and pans its head left and right, 15 frames/s.
class LocalisationTest : public ::testing::Test {
 protected:
  LocalisationTest()
      : field_(model::default_field_model()),
        modeller_(Team::kRed, field_, {}, {}, 11),
        camera_(field_, {}, 5) {}

  double pan_at(double t) const { return 1.4 * std::sin(2 * std::numbers::pi * t / 3.0); }

  // frames from time t0 for `seconds`, the body moving by `per_frame` (body frame) each frame
  void run(Pose2& truth, double t0, double seconds, const Odometry& per_frame = {}) {
    for (double t = t0; t < t0 + seconds; t += 1.0 / 15) {
      truth = testing::moved(truth, per_frame);
      const double pan = pan_at(t);
      const PerceptFrame f = camera_.see(truth, pan, t);
      modeller_.update(t, &f, per_frame, pan);
    }
  }
  Pose2 estimate() const { return modeller_.model().self.X_FieldBody; }

  model::FieldModel field_;
  WorldModeller modeller_;
  testing::SyntheticCamera camera_;
};

TEST_F(LocalisationTest, ConvergesFromAnywhereToTheTruePoseWithinTenCentimetres) {
  for (const Pose2& start : {Pose2{0.5, -0.3, 0.7}, Pose2{-1.1, 0.6, -2.5}, Pose2{0.0, 0.0, 3.0},
                             Pose2{1.2, 0.7, -1.0}, Pose2{-0.4, -0.75, 1.6}}) {
    modeller_.localiser().reset_uniform(-1.4, 1.4, -0.9, 0.9);
    Pose2 truth = start;
    run(truth, 0, 6.0);
    EXPECT_LT(position_error(estimate(), truth), 0.10)
        << "true (" << truth.x << ", " << truth.y << ", " << truth.theta << ") estimated ("
        << estimate().x << ", " << estimate().y << ", " << estimate().theta << ")";
    EXPECT_LT(heading_error(estimate(), truth), 0.1);
    EXPECT_LT(modeller_.model().self.sigma, 0.15);
  }
}

TEST_F(LocalisationTest, FollowsOdometryBetweenSightings) {
  Pose2 truth{-0.6, 0.2, 0.3};
  modeller_.localiser().reset_uniform(-1.4, 0, -0.9, 0.9);
  run(truth, 0, 5.0);
  ASSERT_LT(position_error(estimate(), truth), 0.10);
  // blind walk: 0.4 m forward on exact odometry, then a quarter turn
  for (int i = 0; i < 40; ++i) {
    truth = testing::moved(truth, Odometry{0.01, 0, 0});
    modeller_.update(5.0 + 0.05 * i, nullptr, Odometry{0.01, 0, 0}, 0);
  }
  truth.theta = wrap_angle(truth.theta + std::numbers::pi / 2);
  modeller_.update(7.1, nullptr, Odometry{0, 0, std::numbers::pi / 2}, 0);
  EXPECT_LT(position_error(estimate(), truth), 0.10);
  EXPECT_LT(heading_error(estimate(), truth), 0.15);
  // walking on a curve while seeing: the estimate stays with the truth
  run(truth, 7.2, 8.0, Odometry{0.004, 0, 0.01});
  EXPECT_LT(position_error(estimate(), truth), 0.10);
  EXPECT_LT(heading_error(estimate(), truth), 0.1);
}

TEST_F(LocalisationTest, RecoversWhenPickedUpAndPutDownElsewhere) {
  Pose2 truth{-0.8, 0.0, 0.0};
  modeller_.localiser().reset_around(truth, 0.05, 0.05);
  run(truth, 0, 2.0);
  ASSERT_LT(position_error(estimate(), truth), 0.10);
  truth = Pose2{0.9, -0.5, 2.0};  // kidnapped: no odometry says so
  run(truth, 2.0, 12.0);
  EXPECT_LT(position_error(estimate(), truth), 0.10);
  EXPECT_GT(modeller_.localiser().resets(), 0);
}

// The gait's odometry says the robot walks while it pushes against a wall (or the ball, or
// a robot): the sightings must pull the estimate back to where it stands, and the claimed
// sigma must cover the error meanwhile.
TEST_F(LocalisationTest, ConvergesBackWhenTheOdometryWalksWhileTheRobotIsBlocked) {
  Pose2 truth{-0.5, 0.3, 0.4};
  modeller_.localiser().reset_around(truth, 0.05, 0.05);
  run(truth, 0, 3.0);
  ASSERT_LT(position_error(estimate(), truth), 0.08);
  // 8 s at 5 cm/s in odometry: 0.4 m, not a millimetre in truth
  const Odometry walk{0.05 / 15, 0, 0};
  int covered = 0, frames = 0;
  double worst_late = 0;
  for (int i = 0; i < 120; ++i) {
    const double t = 3.0 + i / 15.0;
    const double pan = pan_at(t);
    const PerceptFrame f = camera_.see(truth, pan, t);
    modeller_.update(t, &f, walk, pan);
    const double e = position_error(estimate(), truth);
    ++frames;
    covered += e <= 2 * modeller_.model().self.sigma;
    if (i >= 45) worst_late = std::max(worst_late, e);  // after 3 s blocked
  }
  EXPECT_LT(worst_late, 0.08) << "the estimate walked away with the odometry";
  EXPECT_GE(covered, frames * 8 / 10) << "sigma claimed too little while blocked";
  // free again: it follows the odometry once more
  run(truth, 11.0, 4.0, Odometry{0.05 / 15, 0, 0});
  EXPECT_LT(position_error(estimate(), truth), 0.08);
}

// Frames without landmarks (the head tracks the ball elsewhere) and blind odometry make the
// claimed uncertainty grow, so that the truth stays within it.
TEST_F(LocalisationTest, SigmaGrowsWhileNoLandmarkIsInView) {
  Pose2 truth{0.2, -0.3, 1.0};
  modeller_.localiser().reset_around(truth, 0.05, 0.05);
  run(truth, 0, 3.0);
  const double seeing = modeller_.model().self.sigma;
  ASSERT_LT(seeing, 0.06);
  // 10 s standing, 15 frames/s, nothing identifiable in them
  for (int i = 0; i < 150; ++i) {
    const PerceptFrame f{3.0 + i / 15.0, {}};
    modeller_.update(f.capture_time, &f, {}, 0);
  }
  const double standing = modeller_.model().self.sigma;
  EXPECT_GT(standing, seeing + 0.02);
  // then 0.5 m walking blind: the odometry may be blocked, sigma grows with the path
  for (int i = 0; i < 100; ++i) {
    const PerceptFrame f{13.0 + i / 15.0, {}};
    modeller_.update(f.capture_time, &f, Odometry{0.005, 0, 0}, 0);
  }
  EXPECT_GT(modeller_.model().self.sigma, standing + 0.1);
  // seeing again: it comes back down
  truth = testing::moved(truth, Odometry{0.5, 0, 0});
  run(truth, 20.0, 3.0);
  EXPECT_LT(position_error(estimate(), truth), 0.1);
  EXPECT_LT(modeller_.model().self.sigma, 0.08);
}

// A sighting of a landmark point from a body pose, with the camera at the neck.
LandmarkSighting sighting_of(const Eigen::Vector2d& point, const Eigen::Vector2d& landmark,
                             const Pose2& body, double range_factor, double half_width) {
  const Eigen::Vector2d camera{0.1, 0.0};
  const Eigen::Vector2d cam = Eigen::Vector2d(body.x, body.y) + rotated(camera, body.theta);
  const Eigen::Vector2d v = point - cam;
  return {landmark, camera, wrap_angle(std::atan2(v.y(), v.x()) - body.theta),
          range_factor * (landmark - cam).norm(), half_width};
}

// A goal seen in part: its blob's centre lies toward one post, frame after frame. The
// pose must not move until the blob's centre is the mouth's.
TEST(SelfLocaliserTest, AGoalSeenInPartDoesNotPullThePose) {
  const model::FieldModel field = model::default_field_model();
  SelfLocaliser loc(field, {}, 3);
  const Pose2 truth{-0.3, 0.1, 3.0};
  loc.reset_around(truth, 0.03, 0.03);
  const Eigen::Vector2d goal{field.goals[0].x, 0.0};
  const Eigen::Vector2d beacon = field.beacons[1].position;  // (-1.47, -0.97)
  for (int i = 0; i < 150; ++i) {
    const std::vector<LandmarkSighting> s = {
        sighting_of(goal + Eigen::Vector2d(0, 0.25), goal, truth, 1.0, 0.5 * field.goal_width),
        sighting_of(beacon, beacon, truth, 1.0, 0)};
    loc.correct(s);
  }
  EXPECT_LT(position_error(loc.estimate(), truth), 0.06);
  EXPECT_LT(heading_error(loc.estimate(), truth), 0.05);
}

// Blobs cut by the image edge or hidden in part give ranges too long, seldom too short:
// one beacon's range 40 % too long (the vision's p95 for cut beacons) frame after frame
// must pull the pose less than a symmetric range model would.
TEST(SelfLocaliserTest, ARangeTooLongDoesNotPullThePose) {
  const model::FieldModel field = model::default_field_model();
  const auto error_with = [&](const LocalisationParams& params) {
    SelfLocaliser loc(field, params, 4);
    const Pose2 truth{0.4, -0.2, 1.2};
    loc.reset_around(truth, 0.03, 0.03);
    const Eigen::Vector2d a = field.beacons[2].position, b = field.beacons[4].position;
    for (int i = 0; i < 150; ++i) {
      const std::vector<LandmarkSighting> s = {sighting_of(a, a, truth, 1.4, 0),
                                               sighting_of(b, b, truth, 1.0, 0)};
      loc.correct(s);
    }
    return position_error(loc.estimate(), truth);
  };
  LocalisationParams symmetric;
  symmetric.long_range_share = 0;
  const double with_tail = error_with({}), without = error_with(symmetric);
  // both beacons on one side: the bearings leave the pose free along a circle through
  // them, and only the ranges place it there (measured: 0.134 m with the tail, 0.213 m without)
  EXPECT_LT(with_tail, 0.16);
  EXPECT_LT(with_tail, 0.75 * without) << "without the tail: " << without;
}

TEST(SelfLocaliserTest, SameSeedSameEstimate) {
  const model::FieldModel field = model::default_field_model();
  SelfLocaliser a(field, {}, 42), b(field, {}, 42), c(field, {}, 43);
  testing::SyntheticCamera cam_a(field, {}, 1), cam_b(field, {}, 1);
  const Pose2 truth{0.3, 0.3, 1.0};
  const WorldModelParams wp;
  for (int i = 0; i < 20; ++i) {
    for (auto [loc, cam] : {std::pair{&a, &cam_a}, std::pair{&b, &cam_b}}) {
      const PerceptFrame f = cam->see(truth, 0.5 * i / 20.0, i);
      std::vector<LandmarkSighting> s;
      for (const Percept& p : f.objects)
        if (p.label == PerceptLabel::kBeacon)
          s.push_back({field.beacons[p.beacon_id - 1].position,
                       {wp.neck_x + wp.camera_forward, 0},
                       p.azimuth + 0.5 * i / 20.0,
                       p.distance,
                       0});
      loc->predict({0.001, 0, 0});
      loc->correct(s);
    }
    c.predict({0.001, 0, 0});
  }
  EXPECT_EQ(a.estimate().x, b.estimate().x);
  EXPECT_EQ(a.estimate().y, b.estimate().y);
  EXPECT_EQ(a.estimate().theta, b.estimate().theta);
  EXPECT_NE(a.estimate().x, c.estimate().x);
}

TEST(SelfLocaliserTest, UncertaintyGrowsWithOdometryAndParamsAreChecked) {
  const model::FieldModel field = model::default_field_model();
  SelfLocaliser loc(field, {}, 1);
  loc.reset_around(Pose2{0, 0, 0}, 0.01, 0.01);
  const double before = loc.sigma();
  for (int i = 0; i < 100; ++i) loc.predict({0.01, 0, 0});
  EXPECT_NEAR(loc.estimate().x, 1.0, 0.05);
  EXPECT_GT(loc.sigma(), before);
  LocalisationParams bad;
  bad.particles = 3;
  try {
    SelfLocaliser broken(field, bad, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "LocalisationParams.particles = 3: must lie in [10, 100000]");
  }
}

}  // namespace
}  // namespace qs::strategy
