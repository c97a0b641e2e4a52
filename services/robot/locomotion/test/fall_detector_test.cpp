#include "services/robot/locomotion/fall_detector.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace qs::locomotion {
namespace {

constexpr double kDt = 0.01;
constexpr double kG = 9.81;

// Specific force of a body rolled by `roll` (rad, about x; positive lifts the left side)
// and pitched by `pitch` (rad, about y; positive lowers the nose).
Eigen::Vector3d gravity_reading(double roll, double pitch) {
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                                .toRotationMatrix();
  return r.transpose() * Eigen::Vector3d(0, 0, kG);  // world "up" seen in the trunk frame
}

TEST(FallDetector, FiresOnATiltedHistoryAndTellsTheSide) {
  for (double roll : {-M_PI / 2, M_PI / 2}) {
    FallDetector d;
    double t = 0.0, fired_at = -1.0;
    // upright for 1 s, then tipping over in 0.3 s and lying still
    for (int i = 0; i < 300; ++i, t += kDt) {
      const double angle = t < 1.0 ? 0.0 : roll * std::min(1.0, (t - 1.0) / 0.3);
      d.update(gravity_reading(angle, 0.0), kDt);
      if (d.fallen() && fired_at < 0) fired_at = t;
    }
    ASSERT_TRUE(d.fallen());
    EXPECT_GT(fired_at, 1.0 + 0.3);
    EXPECT_LT(fired_at, 1.0 + 0.3 + 0.5 + 0.3);  // tipping + persistence + filter lag
    // rolled by -90 degrees the left side is down
    EXPECT_EQ(d.side(), roll < 0 ? FallSide::kLeft : FallSide::kRight);
    EXPECT_NEAR(d.tilt(), M_PI / 2, 0.01);
  }
}

TEST(FallDetector, ClassifiesFrontRearAndBack) {
  EXPECT_EQ(FallDetector::classify(gravity_reading(0.0, M_PI / 2)), FallSide::kFront);
  EXPECT_EQ(FallDetector::classify(gravity_reading(0.0, -M_PI / 2)), FallSide::kRear);
  EXPECT_EQ(FallDetector::classify(gravity_reading(M_PI, 0.0)), FallSide::kUpsideDown);
  EXPECT_EQ(FallDetector::classify(Eigen::Vector3d(0, -kG, 0)), FallSide::kLeft);
}

TEST(FallDetector, StaysQuietWhileWalkingUpright) {
  FallDetector d;
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 2.5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double t = 0.0;
  for (int i = 0; i < 6000; ++i, t += kDt) {
    // the gait's rocking (1 Hz sway, 4 Hz footfalls), servo noise and paw-impact spikes
    const double roll = 0.08 * std::sin(2 * M_PI * t), pitch = 0.05 * std::sin(2 * M_PI * 4 * t);
    Eigen::Vector3d a = gravity_reading(roll, pitch);
    a += Eigen::Vector3d(1.5 * std::sin(2 * M_PI * 4 * t), 2.0 * std::sin(2 * M_PI * t),
                         3.0 * std::sin(2 * M_PI * 4 * t));
    a += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    if (u(rng) < 0.02) a += Eigen::Vector3d(0, 15.0 * (u(rng) - 0.5), -12.0);  // impacts
    d.update(a, kDt);
    ASSERT_FALSE(d.fallen()) << "at t = " << t << " tilt " << d.tilt();
  }
  EXPECT_LT(d.tilt(), 0.3);
}

TEST(FallDetector, IgnoresBriefTiltsAndClearsWhenUpright) {
  FallDetector d;
  for (int i = 0; i < 100; ++i) d.update(gravity_reading(0, 0), kDt);
  // a 0.2 s knock past the threshold is no fall
  for (int i = 0; i < 20; ++i) d.update(gravity_reading(1.4, 0), kDt);
  for (int i = 0; i < 100; ++i) d.update(gravity_reading(0, 0), kDt);
  EXPECT_FALSE(d.fallen());
  for (int i = 0; i < 150; ++i) d.update(gravity_reading(1.4, 0), kDt);
  EXPECT_TRUE(d.fallen());
  for (int i = 0; i < 150; ++i) d.update(gravity_reading(0, 0), kDt);
  EXPECT_FALSE(d.fallen());
  EXPECT_EQ(d.side(), FallSide::kNone);
}

TEST(FallDetector, RejectsNonFiniteSamples) {
  FallDetector d;
  EXPECT_TRUE(d.update(gravity_reading(0, 0), kDt));
  EXPECT_FALSE(d.update(Eigen::Vector3d(NAN, 0, 0), kDt));
  EXPECT_FALSE(d.update(gravity_reading(0, 0), 0.0));
  EXPECT_NEAR(d.filtered().z(), kG, 1e-9);
}

}  // namespace
}  // namespace qs::locomotion
