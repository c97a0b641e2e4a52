#include "services/robot/locomotion/keyframe_motion.hpp"

#include <gtest/gtest.h>

#include "common/config/yaml_config.hpp"
#include "services/robot/locomotion/locomotion.hpp"
#include "services/robot/locomotion/stability.hpp"

namespace qs::locomotion {
namespace {

struct World {
  model::RobotModel model;
  Locomotion loco{model};
};

Eigen::Vector3d leg_q(const LegJoints& q, int leg) {
  return {q[3 * leg], q[3 * leg + 1], q[3 * leg + 2]};
}

TEST(StandUp, StaysInsideTheJointRangesAndSpeeds) {
  const World w;
  for (FallSide side : {FallSide::kLeft, FallSide::kRight}) {
    KeyframeMotion m = make_stand_up(side, w.loco.stand_joints(), StandUpParameters{});
    m.start(w.loco.stand_joints());
    for (const Keyframe& f : m.frames())
      for (int leg = 0; leg < 4; ++leg)
        for (int j = 0; j < 3; ++j) {
          EXPECT_GE(f.q[3 * leg + j], w.model.leg_limits[j].lower) << f.name;
          EXPECT_LE(f.q[3 * leg + j], w.model.leg_limits[j].upper) << f.name;
        }
    EXPECT_LE(m.peak_speed(), w.model.leg_limits[0].max_speed);
    // ends in the gait's stand pose
    while (!m.done()) m.step(0.01);
    EXPECT_EQ(m.at(m.duration() + 1.0), w.loco.stand_joints());
  }
}

TEST(StandUp, SweepsTheGroundSidePawsBeyondTheTopFaceAndPushes) {
  const World w;
  const double top = 0.5 * w.model.trunk_height;
  for (FallSide side : {FallSide::kLeft, FallSide::kRight}) {
    const KeyframeMotion m = make_stand_up(side, w.loco.stand_joints(), StandUpParameters{});
    const auto frame = [&](const std::string& name) {
      for (const Keyframe& f : m.frames())
        if (f.name == name) return f.q;
      ADD_FAILURE() << name;
      return LegJoints{};
    };
    const std::array<int, 2> ground =
        side == FallSide::kLeft ? std::array<int, 2>{model::kFrontLeft, model::kHindLeft}
                                : std::array<int, 2>{model::kHindRight, model::kFrontRight};
    const double outward = side == FallSide::kLeft ? 1.0 : -1.0;  // trunk y toward the ground
    for (int leg : ground) {
      const Eigen::Vector3d swept = w.model.paw_position(leg, leg_q(frame("sweep"), leg));
      const Eigen::Vector3d pushed = w.model.paw_position(leg, leg_q(frame("push"), leg));
      // swept along the ground plane, lifted off it, to beyond the trunk's top face
      EXPECT_GT(swept.z(), top) << "leg " << leg;
      EXPECT_LT(outward * swept.y(), w.model.hip_y) << "leg " << leg;
      EXPECT_GT(std::abs(swept.x()), 0.5 * w.model.trunk_length) << "leg " << leg;
      // pressed well into the ground (beyond the side face) while still above the top face
      EXPECT_GT(outward * pushed.y(), 0.5 * w.model.trunk_width + 0.05) << "leg " << leg;
      EXPECT_GT(pushed.z(), top) << "leg " << leg;
    }
  }
}

TEST(StandUp, RightIsTheMirrorOfLeft) {
  const World w;
  const auto l = make_stand_up(FallSide::kLeft, w.loco.stand_joints(), StandUpParameters{});
  const auto r = make_stand_up(FallSide::kRight, w.loco.stand_joints(), StandUpParameters{});
  const int mirror[4] = {model::kFrontRight, model::kHindRight, model::kHindLeft,
                         model::kFrontLeft};
  for (size_t f = 0; f < l.frames().size(); ++f)
    for (int leg = 0; leg < 4; ++leg)
      EXPECT_LT((leg_q(l.frames()[f].q, leg) - leg_q(r.frames()[f].q, mirror[leg])).norm(), 1e-12);
}

TEST(StandUp, RollOverIsTheLeftSideLeverWithoutTheRecovery) {
  const World w;
  const KeyframeMotion roll = make_roll_over(w.loco.stand_joints(), StandUpParameters{});
  const KeyframeMotion left =
      make_stand_up(FallSide::kLeft, w.loco.stand_joints(), StandUpParameters{});
  ASSERT_EQ(roll.frames().size(), 4u);
  for (size_t f = 0; f < roll.frames().size(); ++f)
    EXPECT_EQ(roll.frames()[f].q, left.frames()[f].q);
  EXPECT_EQ(roll.frames().back().name, "hold");
}

TEST(StandUp, ParametersAreChecked) {
  const model::RobotModel m;
  StandUpParameters p;
  p.sweep_rotator = 2.5;
  EXPECT_THROW(p.validate(m), config::ConfigError);
}

TEST(Kick, KeepsGInsideTheSupportTriangleWhileThePawIsUp) {
  const World w;
  for (int leg : {model::kFrontLeft, model::kFrontRight}) {
    KeyframeMotion m = make_kick(w.loco.kinematics(), w.loco.geometry(), leg, KickParameters{});
    m.start(w.loco.stand_joints());
    const double shift_end = m.frames()[0].duration;
    const double lower_end = m.duration() - m.frames().back().duration;
    double worst = 1.0, reach = -1.0;
    for (double t = shift_end; t <= lower_end; t += 0.01) {
      const LegJoints q = m.at(t);
      std::vector<Eigen::Vector2d> support;
      for (int l = 0; l < 4; ++l)
        if (l != leg) support.push_back(w.model.paw_position(l, leg_q(q, l)).head<2>());
      const Eigen::Vector2d g = w.loco.kinematics().centre_of_mass(q).head<2>();
      worst = std::min(worst, support_margin(support, g));
      reach = std::max(reach, w.model.paw_position(leg, leg_q(q, leg)).x());
    }
    EXPECT_GT(worst, 0.01) << "leg " << leg;
    EXPECT_GT(reach, w.loco.geometry().neutral[leg].x() + 0.03);
    EXPECT_LE(m.peak_speed(), w.model.leg_limits[0].max_speed + 1e-9);
    EXPECT_EQ(m.at(m.duration()), w.loco.stand_joints());
  }
}

TEST(Kick, StrikesOnTheBallsLineAtConstantSpeedWithinTheServoLimit) {
  const World w;
  const KickParameters p;
  for (int leg : {model::kFrontLeft, model::kFrontRight}) {
    KeyframeMotion straight = make_kick(w.loco.kinematics(), w.loco.geometry(), leg, p, 0.0);
    const KeyframeMotion aside = make_kick(w.loco.kinematics(), w.loco.geometry(), leg, p, 0.015);
    const KeyframeMotion far = make_kick(w.loco.kinematics(), w.loco.geometry(), leg, p, 0.2);
    double vmax = 0;
    for (size_t f = 0; f < straight.frames().size(); ++f) {
      if (straight.frames()[f].name != "strike") continue;
      ASSERT_TRUE(straight.frames()[f].linear);
      const Eigen::Vector3d a = w.model.paw_position(leg, leg_q(straight.frames()[f].q, leg));
      const Eigen::Vector3d b = w.model.paw_position(leg, leg_q(aside.frames()[f].q, leg));
      const Eigen::Vector3d c = w.model.paw_position(leg, leg_q(far.frames()[f].q, leg));
      // (the strike's last target lies at the edge of reach: clamped by under a millimetre)
      EXPECT_NEAR(b.y() - a.y(), 0.015, 1e-3) << "the paw moves onto the ball's line";
      EXPECT_NEAR(c.y() - a.y(), p.max_aim_offset, 1e-3) << "by at most max_aim_offset";
      EXPECT_NEAR(a.z(), w.loco.geometry().ground_z + p.strike_height, 1e-3);
      const LegJoints& prev = straight.frames()[f - 1].q;
      for (size_t j = 0; j < prev.size(); ++j)
        vmax = std::max(
            vmax, std::abs(straight.frames()[f].q[j] - prev[j]) / straight.frames()[f].duration);
    }
    // the joint that moves most runs at the servo's speed limit during the strike
    EXPECT_NEAR(vmax, w.model.leg_limits[0].max_speed, 1e-9);
    straight.start(w.loco.stand_joints());
    EXPECT_LE(straight.peak_speed(), w.model.leg_limits[0].max_speed + 1e-9);
  }
}

}  // namespace
}  // namespace qs::locomotion
