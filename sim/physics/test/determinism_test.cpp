// Determinism (same inputs, bit-identical state) and robustness against non-finite inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim/physics/test/test_world.hpp"

namespace qs::physics {
namespace {

using namespace testing;

// Six robots marching their legs to a fixed script, and a ball rolled at them.
struct Scenario {
  explicit Scenario(const PhysicsOptions& o = {}) : w(test_field(), test_robot(), o) {
    for (int i = 0; i < 6; ++i) {
      const bool red_team = i < 3;
      w.add_robot(red_team ? red(i + 1) : blue(i - 2),
                  {red_team ? -0.5 : 0.5, 0.4 * (i % 3) - 0.4, red_team ? 0.0 : M_PI});
    }
    w.set_ball({-0.2, 0.05, w.field().ball.radius}, {0.8, 0.0, 0});
  }
  std::array<double, kLegJoints> targets(int robot, std::uint64_t step) const {
    auto q = stand_targets(w.robot_model());
    const double phase = 2 * M_PI * static_cast<double>(step) * w.options().step + robot;
    for (int leg = 0; leg < kLegs; ++leg) {
      q[3 * leg] += 0.15 * std::sin(phase + leg * M_PI / 2);
      q[3 * leg + 2] -= 0.2 * std::max(0.0, std::sin(phase + leg * M_PI / 2));
    }
    return q;
  }
  void step() {
    for (int r = 0; r < w.robot_count(); ++r)
      w.set_joint_targets(r, targets(r, w.step_count()), 0.3 * std::sin(0.01 * w.step_count()),
                          -0.2);
    w.step();
    touches += static_cast<int>(w.ball_touches().size());
  }
  PhysicsWorld w;
  int touches = 0;
};

TEST(PhysicsDeterminism, IdenticalInputsGiveIdenticalHashes) {
  Scenario a, b;
  EXPECT_EQ(a.w.state_hash(), b.w.state_hash());
  // interleaved stepping: nothing global (allocator, ODE state) may leak between worlds
  for (int i = 0; i < 2000; ++i) {
    a.step();
    b.step();
    if (i % 100 == 0) {
      ASSERT_EQ(a.w.state_hash(), b.w.state_hash()) << "step " << i;
    }
  }
  EXPECT_EQ(a.w.state_hash(), b.w.state_hash());
  EXPECT_EQ(a.w.ball_state().position, b.w.ball_state().position);
  EXPECT_EQ(a.w.robot_sensors(3).joint_angle, b.w.robot_sensors(3).joint_angle);
  // the ball hit somebody on the way, so contacts between bodies were exercised
  EXPECT_GT(a.touches, 0);
}

TEST(PhysicsDeterminism, IslandThreadsGiveTheSameStateBitForBit) {
  // robots apart are islands of their own; the ball joins the one it touches
  PhysicsOptions threaded;
  threaded.island_threads = 2;
  Scenario one, two(threaded);
  for (int i = 0; i < 2000; ++i) {
    one.step();
    two.step();
    if (i % 100 == 0) {
      ASSERT_EQ(one.w.state_hash(), two.w.state_hash()) << "step " << i;
    }
  }
  EXPECT_EQ(one.w.state_hash(), two.w.state_hash());
  EXPECT_EQ(one.w.robot_sensors(4).joint_angle, two.w.robot_sensors(4).joint_angle);
  EXPECT_GT(two.touches, 0);
}

TEST(PhysicsDeterminism, AWorldBuiltLaterRepeatsTheFirst) {
  std::uint64_t first = 0;
  {
    Scenario a;
    for (int i = 0; i < 1000; ++i) a.step();
    first = a.w.state_hash();
  }
  Scenario b;
  for (int i = 0; i < 1000; ++i) b.step();
  EXPECT_EQ(b.w.state_hash(), first);
}

TEST(PhysicsDeterminism, DifferentInputGivesADifferentHash) {
  Scenario a, b;
  for (int i = 0; i < 500; ++i) {
    a.step();
    b.step();
  }
  ASSERT_EQ(a.w.state_hash(), b.w.state_hash());
  // one joint target off by a micro-radian for one step
  auto q = b.targets(2, b.w.step_count());
  q[4] += 1e-6;
  a.step();
  b.w.set_joint_targets(2, q, 0.3 * std::sin(0.01 * b.w.step_count()), -0.2);
  b.w.step();
  EXPECT_NE(a.w.state_hash(), b.w.state_hash());
  // and the same holds for a changed ball or an impulse
  Scenario c, d;
  d.w.set_ball({-0.2, 0.05, d.w.field().ball.radius}, {0.8 + 1e-9, 0.0, 0});
  EXPECT_NE(c.w.state_hash(), d.w.state_hash());
  Scenario e, f;
  f.w.apply_impulse(0, {1e-6, 0, 0});
  EXPECT_NE(e.w.state_hash(), f.w.state_hash());
}

TEST(PhysicsDeterminism, NonFiniteTargetsAreIgnoredAndNeverReachTheBodies) {
  Scenario a, b;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 1500; ++i) {
    a.step();
    // b: the same, then garbage that must change nothing
    b.step();
    if (i % 7 == 0) {
      for (int r = 0; r < b.w.robot_count(); ++r) {
        auto q = b.targets(r, b.w.step_count() - 1);
        std::array<double, kLegJoints> bad{};
        bad.fill(i % 2 ? nan : -inf);
        b.w.set_joint_targets(r, bad, nan, inf);
        // and the real targets again, as a was given
        b.w.set_joint_targets(r, q, 0.3 * std::sin(0.01 * (b.w.step_count() - 1)), -0.2);
      }
      const float fbad[kLegJoints] = {NAN, INFINITY, -INFINITY, NAN, NAN, NAN,
                                      NAN, NAN,      NAN,       NAN, NAN, NAN};
      b.w.set_joint_targets(0, fbad, NAN, NAN);
      b.w.set_joint_targets(0, b.targets(0, b.w.step_count() - 1),
                            0.3 * std::sin(0.01 * (b.w.step_count() - 1)), -0.2);
      b.w.apply_impulse(1, {nan, 0, 0});
      b.w.reset_robot(2, {inf, 0, 0});
      b.w.set_ball({nan, 0, 0}, {0, 0, 0});
    }
  }
  EXPECT_EQ(a.w.state_hash(), b.w.state_hash());
  EXPECT_GT(b.w.anomalies().nonfinite_targets, 0u);
  EXPECT_GT(b.w.anomalies().nonfinite_inputs, 0u);
  EXPECT_EQ(b.w.anomalies().robot_resets, 0u);
  for (int r = 0; r < b.w.robot_count(); ++r) {
    const TrunkState t = b.w.trunk_state(r);
    EXPECT_TRUE(t.X_FieldTrunk.position.allFinite());
    EXPECT_TRUE(t.velocity.allFinite());
    for (const Eigen::Vector3d& p : b.w.link_poses(r).paw) EXPECT_TRUE(p.allFinite());
    const RobotSensorData s = b.w.robot_sensors(r);
    for (double v : s.joint_angle) EXPECT_TRUE(std::isfinite(v));
    EXPECT_TRUE(s.accelerometer.allFinite());
  }
}

TEST(PhysicsDeterminism, OptionsAreValidatedByName) {
  PhysicsOptions o;
  o.step = -0.002;
  try {
    PhysicsWorld w(test_field(), test_robot(), o);
    FAIL() << "accepted a negative step";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "PhysicsOptions.step = -0.002: must lie in (0, 0.02] s");
  }
  PhysicsWorld w(test_field(), test_robot());
  EXPECT_THROW(w.robot_sensors(0), std::out_of_range);
}

}  // namespace
}  // namespace qs::physics
