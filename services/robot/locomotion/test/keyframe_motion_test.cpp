#include "services/robot/locomotion/keyframe_motion.hpp"

#include <gtest/gtest.h>

#include <limits>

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
    // G stays inside the support triangle, statically, with the paw up (the whip itself is
    // over in about 0.1 s; gait-test --gait kick --runs 50: 50 of 50 kickers upright)
    EXPECT_GT(worst, 0.003) << "leg " << leg;
    EXPECT_GT(reach, w.loco.geometry().neutral[leg].x() + 0.03);
    EXPECT_EQ(m.at(m.duration()), w.loco.stand_joints());
  }
}

// Frame `name` of m and the joint targets before it.
std::pair<const Keyframe*, LegJoints> frame_named(const KeyframeMotion& m, const std::string& name,
                                                  const LegJoints& from) {
  LegJoints prev = from;
  for (const Keyframe& f : m.frames()) {
    if (f.name == name) return {&f, prev};
    prev = f.q;
  }
  return {nullptr, prev};
}

TEST(Kick, TargetsMoveWithinTheServoLimitButTheWhipsLead) {
  const World w;
  const double vmax = w.model.leg_limits[0].max_speed;
  for (int leg : {model::kFrontLeft, model::kFrontRight}) {
    const KeyframeMotion m = make_kick(w.loco.kinematics(), w.loco.geometry(), leg, {}, 0.0, 0.11);
    LegJoints prev = w.loco.stand_joints();
    for (const Keyframe& f : m.frames()) {
      for (size_t j = 0; j < prev.size(); ++j) {
        const double step = std::abs(f.q[j] - prev[j]);
        if (f.name == "whip-start")  // one tick's jump ahead by the servo's lag at vmax
          EXPECT_LE(step, vmax / w.model.servo.gain + vmax * f.duration + 1e-9) << j;
        else
          EXPECT_LE((f.linear ? 1.0 : 1.5) * step / f.duration, vmax + 1e-9) << f.name << j;
      }
      prev = f.q;
    }
  }
}

TEST(Kick, WhipRunsItsFastestJointAtTheLimitAndDrivesThePawForward) {
  const World w;
  const KickParameters p;
  const double vmax = w.model.leg_limits[0].max_speed;
  for (int leg : {model::kFrontLeft, model::kFrontRight}) {
    const Eigen::Vector3d foothold(w.loco.geometry().neutral[leg].x() + 0.05,
                                   w.loco.geometry().neutral[leg].y(),
                                   w.loco.geometry().ground_z + 0.03);
    const Eigen::Vector3d q = w.loco.kinematics().solve(leg, foothold).q;
    const WhipRates whip = whip_rates(w.model, leg, q, vmax, p.max_rise);
    EXPECT_NEAR(whip.rate.cwiseAbs().maxCoeff(), vmax, 1e-9);
    EXPECT_GE(whip.rise, 0.0);
    EXPECT_LE(whip.rise, p.max_rise * whip.forward + 1e-9);
    EXPECT_GT(whip.forward, 0.6) << "m/s";
    const WhipRates looser = whip_rates(w.model, leg, q, vmax, 10.0);
    EXPECT_GE(looser.forward, whip.forward - 1e-9) << "a looser rise allows at least as much";
    // the whip frame moves the joints at the limit, forward, on the ball's line
    std::vector<double> mid_y;
    for (double dy : {0.0, 0.015, 0.2}) {
      const KeyframeMotion m = make_kick(w.loco.kinematics(), w.loco.geometry(), leg, p, dy, 0.11);
      const auto [whip_frame, before] = frame_named(m, "whip", w.loco.stand_joints());
      ASSERT_NE(whip_frame, nullptr);
      ASSERT_TRUE(whip_frame->linear);
      double fastest = 0;
      for (size_t j = 0; j < before.size(); ++j)
        fastest = std::max(fastest, std::abs(whip_frame->q[j] - before[j]) / whip_frame->duration);
      EXPECT_NEAR(fastest, vmax, 1e-6) << "leg " << leg << " dy " << dy;
      const Eigen::Vector3d a = w.model.paw_position(leg, leg_q(before, leg));
      const Eigen::Vector3d b = w.model.paw_position(leg, leg_q(whip_frame->q, leg));
      EXPECT_LT(a.x(), b.x()) << "the whip runs forward";
      EXPECT_LT(std::abs(a.y() - b.y()), 0.004) << "and stays on its line";
      mid_y.push_back(0.5 * (a.y() + b.y()));
    }
    EXPECT_NEAR(mid_y[1] - mid_y[0], 0.015, 2e-3) << "the paw moves onto the ball's line";
    EXPECT_NEAR(mid_y[2] - mid_y[0], p.max_aim_offset, 2e-3) << "by at most max_aim_offset";
  }
}

TEST(Kick, AnAngledKickMeetsTheBallOffItsLineByTheContactGapTowardTheAngle) {
  // the ball leaves along the line of centres: for a direction theta off the body axis the
  // paw meets it contact_gap sin(theta) beside its line, on the side away from the direction
  const World w;
  const KickParameters p;
  for (int leg : {model::kFrontLeft, model::kFrontRight}) {
    const auto whip_y = [&](double angle) {
      const KeyframeMotion m =
          make_kick(w.loco.kinematics(), w.loco.geometry(), leg, p, 0.0, 0.11, angle);
      const auto [whip_frame, before] = frame_named(m, "whip", w.loco.stand_joints());
      const Eigen::Vector3d a = w.model.paw_position(leg, leg_q(before, leg));
      const Eigen::Vector3d b = w.model.paw_position(leg, leg_q(whip_frame->q, leg));
      return 0.5 * (a.y() + b.y());
    };
    // (the whip's mid-point: the contact lies 2 mm farther ahead, and the whip's straight
    // line in joint space drifts a few millimetres sideways along its way)
    const double straight = whip_y(0.0);
    EXPECT_NEAR(whip_y(0.3) - straight, -p.contact_gap * std::sin(0.3), 5e-3) << leg;
    EXPECT_NEAR(whip_y(-0.3) - straight, p.contact_gap * std::sin(0.3), 5e-3) << leg;
    // beyond max_angle the angle is clamped; the paw never moves past max_aim_offset
    EXPECT_NEAR(whip_y(0.7), whip_y(p.max_angle), 1e-9) << leg;
    EXPECT_GE(whip_y(0.7) - straight, -p.max_aim_offset - 2e-3) << leg;
    // an unknown ball (NaN) gets a straight kick whatever the angle
    const KeyframeMotion unknown = make_kick(w.loco.kinematics(), w.loco.geometry(), leg, p,
                                             std::numeric_limits<double>::quiet_NaN(), 0.11, 0.3);
    const KeyframeMotion plain = make_kick(w.loco.kinematics(), w.loco.geometry(), leg, p,
                                           std::numeric_limits<double>::quiet_NaN(), 0.11, 0.0);
    EXPECT_EQ(frame_named(unknown, "whip", w.loco.stand_joints()).first->q,
              frame_named(plain, "whip", w.loco.stand_joints()).first->q);
  }
}

}  // namespace
}  // namespace qs::locomotion
