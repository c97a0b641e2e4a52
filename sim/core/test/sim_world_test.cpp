// One simulator tick without DDS or processes: the real physics, referee and cameras behind
// SimWorld, fed plain inputs as the DDS edge would.
#include "sim/core/sim_world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace qs::sim {
namespace {

config::MatchConfig match_1v1(uint64_t seed = 3) {
  config::MatchConfig m;
  m.red.numbers = {1};
  m.blue.numbers = {1};
  m.duration = 60;
  m.seed = seed;
  return m;
}

referee::RefereeConfig rules_for(const config::MatchConfig& m) {
  referee::RefereeConfig r;
  r.duration = m.duration;
  r.halves = 1;
  r.kickoff_pause_s = 0.1;
  r.lost_after_s = 0.2;  // 20 ticks
  r.validate();
  return r;
}

struct Rig {
  explicit Rig(const config::MatchConfig& m = match_1v1())
      : match(m), world(m, rules_for(m), model::default_field_model(), model::RobotModel{}) {}
  config::MatchConfig match;
  SimWorld world;
};

ServoTargets stand() {
  ServoTargets t;
  const model::RobotModel robot;
  for (int i = 0; i < model::kLegJoints; ++i)
    t.leg[i] = static_cast<float>(robot.stand_pose[i % model::kJointsPerLeg]);
  return t;
}

// Every robot answers the tick about to run with `targets`, except the silent ones.
TickInputs answering(const SimWorld& w, const std::vector<bool>& silent = {},
                     ServoTargets targets = stand()) {
  TickInputs in;
  for (size_t i = 0; i < w.robots().size(); ++i) {
    RobotInput r;
    r.targets = targets;
    r.last_command_tick = (i < silent.size() && silent[i]) ? -1 : static_cast<int64_t>(w.tick());
    in.robots.push_back(r);
  }
  return in;
}

// sense() then step(): one whole tick.
TickOutputs tick(SimWorld& w, const TickInputs& in) {
  w.sense();
  return w.step(in);
}

std::optional<referee::RefereeEvent> find_event(const TickOutputs& out, EventKind kind) {
  for (const auto& e : out.events)
    if (e.kind == kind) return e;
  return std::nullopt;
}

TEST(SimWorld, KickoffOnceEveryRobotAnswersWithTheTeamsInTheirHalves) {
  Rig rig;
  EXPECT_EQ(rig.world.game().phase, GamePhase::kInitial);
  const TickOutputs out = tick(rig.world, answering(rig.world));
  ASSERT_TRUE(find_event(out, EventKind::kKickoff))
      << "no kick-off at the first tick every robot answered";
  EXPECT_EQ(rig.world.game().phase, GamePhase::kKickoff);
  EXPECT_EQ(rig.world.tick(), 1u);
  EXPECT_EQ(out.truth.tick, 0u);
  ASSERT_EQ(out.truth.robots.size(), 2u);
  EXPECT_LT(out.truth.robots[0].trunk.X_FieldTrunk.position.x(), 0) << "red defends -x";
  EXPECT_GT(out.truth.robots[1].trunk.X_FieldTrunk.position.x(), 0) << "blue defends +x";
  EXPECT_NEAR(out.truth.ball.position.head<2>().norm(), 0, 1e-6) << "ball at the centre spot";
  // play starts after the kick-off pause (0.1 s)
  for (int i = 0; i < 11; ++i) tick(rig.world, answering(rig.world));
  EXPECT_EQ(rig.world.game().phase, GamePhase::kPlaying);
}

TEST(SimWorld, ACommandMovesOnlyItsRobotsJoints) {
  Rig rig;
  ServoTargets turned = stand();
  turned.head_pan = 0.5f;
  for (int i = 0; i < 60; ++i) {
    TickInputs in = answering(rig.world);
    in.robots[0].targets = turned;
    tick(rig.world, in);
  }
  const Sensing& s = rig.world.sense();
  EXPECT_NEAR(s.robots[0].body.head_pan, 0.5, 0.05);
  EXPECT_NEAR(s.robots[1].body.head_pan, 0.0, 0.05);
  for (int j = 0; j < model::kLegJoints; ++j)
    EXPECT_NEAR(s.robots[0].body.joint_angle[j], stand().leg[j], 0.15) << j;
}

TEST(SimWorld, ARobotWithoutCommandsForLostAfterGoesLimpAndRejoins) {
  Rig rig;
  rig.world.request_start();
  const std::vector<bool> blue_silent = {false, true};
  std::optional<uint32_t> lost_at;
  for (uint32_t k = 0; k < 40 && !lost_at; ++k)
    if (const auto e =
            find_event(tick(rig.world, answering(rig.world, blue_silent)), EventKind::kRobotLost)) {
      ASSERT_TRUE(e->robot);
      EXPECT_EQ(e->robot->name(), "blue/1");
      lost_at = e->tick;
    }
  ASSERT_TRUE(lost_at) << "blue/1 silent for 40 ticks, lost_after 20 ticks";
  EXPECT_GE(*lost_at, 19u);
  EXPECT_LE(*lost_at, 21u);
  EXPECT_TRUE(rig.world.robots()[1].lost);
  EXPECT_FALSE(rig.world.robots()[0].lost);
  EXPECT_TRUE(rig.world.physics().is_limp(1));
  EXPECT_EQ(rig.world.game().robots_alive, 1);
  // a lost robot keeps its body sensors but gets no camera frames
  const uint32_t frames_before = rig.world.robots()[1].frame;
  for (int i = 0; i < 30; ++i) {
    EXPECT_EQ(rig.world.sense().robots[1].camera_frame, 0u);
    rig.world.step(answering(rig.world, blue_silent));
  }
  EXPECT_EQ(rig.world.robots()[1].frame, frames_before);
  // its commands come again: the referee revives it
  const TickOutputs back = tick(rig.world, answering(rig.world));
  ASSERT_TRUE(find_event(back, EventKind::kRobotJoined));
  EXPECT_FALSE(rig.world.robots()[1].lost);
  EXPECT_FALSE(rig.world.physics().is_limp(1));
}

TEST(SimWorld, TheBallWhollyInTheBlueGoalIsARedGoalAndCountsInTheHash) {
  Rig rig;
  for (int k = 0; k < 50 && rig.world.game().phase != GamePhase::kPlaying; ++k)
    tick(rig.world, answering(rig.world));
  ASSERT_EQ(rig.world.game().phase, GamePhase::kPlaying);
  const model::FieldModel field = model::default_field_model();
  const double r = field.ball.radius;
  const uint64_t hash_before = rig.world.world_hash();
  rig.world.physics().set_ball(Eigen::Vector3d(field.length / 2 + r + 0.03, 0, r),
                               Eigen::Vector3d(0.2, 0, 0));
  const TickOutputs out = tick(rig.world, answering(rig.world));
  const auto goal = find_event(out, EventKind::kGoal);
  ASSERT_TRUE(goal);
  EXPECT_EQ(goal->team, Team::kRed);
  EXPECT_EQ(rig.world.game().score_red, 1);
  EXPECT_EQ(rig.world.game().score_blue, 0);
  EXPECT_NE(out.truth.world_hash, hash_before);
  EXPECT_EQ(out.truth.world_hash, rig.world.world_hash());
}

TEST(SimWorld, SameInputsGiveTheSameHashTrailAnotherSeedAnother) {
  Rig a, b, c(match_1v1(4));
  ServoTargets crouch = stand();
  for (int j = 1; j < model::kLegJoints; j += 3) crouch.leg[j] += 0.2f;
  for (int k = 0; k < 150; ++k) {
    const ServoTargets t = (k / 25) % 2 ? crouch : stand();
    const uint64_t ha = tick(a.world, answering(a.world, {}, t)).truth.world_hash;
    const uint64_t hb = tick(b.world, answering(b.world, {}, t)).truth.world_hash;
    tick(c.world, answering(c.world, {}, t));
    ASSERT_EQ(ha, hb) << "tick " << k;
  }
  EXPECT_EQ(a.world.trail_digest(), b.world.trail_digest());
  EXPECT_NE(a.world.trail_digest(), c.world.trail_digest()) << "the kick-off placements are seeded";
}

TEST(SimWorld, CameraFramesAtTheConfiguredRateTakingTurns) {
  config::MatchConfig m = match_1v1();
  m.camera_rate = 10;
  Rig rig(m);
  std::vector<std::vector<uint32_t>> frames(2);
  for (int k = 0; k < 100; ++k) {
    const Sensing& s = rig.world.sense();
    int taken = 0;
    for (size_t i = 0; i < 2; ++i)
      if (s.robots[i].camera_frame != 0) {
        frames[i].push_back(s.robots[i].camera_frame);
        EXPECT_EQ(rig.world.robots()[i].pixels.size(),
                  static_cast<size_t>(m.camera_width * m.camera_height * 2));
        ++taken;
      }
    EXPECT_LE(taken, 1) << "tick " << k << ": the cameras take turns";
    rig.world.step(answering(rig.world));
  }
  for (const auto& f : frames) {
    ASSERT_EQ(f.size(), 10u) << "10 frames/s over 1 s";
    for (size_t n = 0; n < f.size(); ++n) EXPECT_EQ(f[n], n + 1);
  }
}

}  // namespace
}  // namespace qs::sim
