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
        modeller_(qs_msg_TEAM_RED, field_, {}, {}, 11),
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
  Pose2 estimate() const { return modeller_.model().self.pose_field; }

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
