#include "services/robot/strategy/strategy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "common/config/yaml_config.hpp"
#include "services/robot/strategy/test/synthetic_world.hpp"
#include "services/robot/strategy/test/test_files.hpp"

namespace qs::strategy {
namespace {

class StrategyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    learning_.C = 150;
    learning_.weights_dir = (dir_.path() / "weights").string();
  }
  std::string rules(const std::string& text) { return dir_.write("rules.yaml", text); }
  // search unless the ball is seen
  std::string two_rules() {
    return rules(
        "rules:\n"
        "  - {name: chase, if: see_ball, then: go_to_ball}\n"
        "  - {name: look, if: {not: see_ball}, then: search}\n");
  }

  testing::TempDir dir_;
  model::FieldModel field_ = model::default_field_model();
  config::LearningConfig learning_;
  RobotKey red2_{Team::kRed, 2};
};

using testing::KickReport;
using testing::KinematicRobot;
using testing::play_until_kick;

TEST_F(StrategyTest, ProgramKinds) {
  EXPECT_EQ(parse_program_kind("learning", Team::kBlue), ProgramKind::kLearning);
  EXPECT_EQ(parse_program_kind("fixed", Team::kRed), ProgramKind::kFixed);
  EXPECT_EQ(parse_program_kind("stand", Team::kRed), ProgramKind::kStand);
  EXPECT_EQ(parse_program_kind("default", Team::kRed), ProgramKind::kLearning);
  EXPECT_EQ(parse_program_kind("default", Team::kBlue), ProgramKind::kFixed);
  EXPECT_THROW(parse_program_kind("clever", Team::kRed), std::invalid_argument);
}

TEST_F(StrategyTest, DecidesEvery200MillisecondsAndCountsRoleTime) {
  Strategy s(red2_, field_, ProgramKind::kLearning, two_rules(), learning_);
  for (int i = 0; i <= 200; ++i) s.update(StrategyInput{i * 0.01, nullptr, {}, 0, false, false});
  EXPECT_EQ(s.decisions(), 11u);  // t = 0, 0.2, ..., 2.0
  EXPECT_EQ(s.missed_decisions(), 0u);
  EXPECT_EQ(s.role(), Role::kSearch);
  EXPECT_EQ(s.selected_rule(), 1);
  EXPECT_EQ(s.rule_selections()[1], 11u);
  EXPECT_NEAR(s.role_time(Role::kSearch), 2.0, 1e-9);
  EXPECT_NEAR(s.played_time(), 2.0, 1e-9);
  // a late call: the skipped periods are counted, one decision is made
  s.update(StrategyInput{3.05, nullptr, {}, 0, false, false});
  EXPECT_EQ(s.decisions(), 12u);
  EXPECT_EQ(s.missed_decisions(), 4u);  // 2.2, 2.4, 2.6, 2.8 skipped; 3.0 decided
}

TEST_F(StrategyTest, LearningArithmeticThroughTheFacade) {
  Strategy s(red2_, field_, ProgramKind::kLearning, two_rules(), learning_);
  for (int i = 0; i < 50; ++i) s.update(StrategyInput{i * 0.2, nullptr, {}, 0, false, false});
  EXPECT_EQ(s.rule_weights()[1], 500.0);
  EXPECT_NEAR(s.rule_weights()[0], 500.0 * std::pow(0.997, 50), 1e-9);
  s.update(StrategyInput{10.05, nullptr, {}, 0, /*touched=*/true, false});  // between decisions
  EXPECT_EQ(s.rule_weights()[1], 650.0);
  EXPECT_EQ(s.touches(), 1u);
  s.update(StrategyInput{10.1, nullptr, {}, 0, false, /*scored=*/true});
  EXPECT_EQ(s.rule_weights()[1], 3650.0);
  EXPECT_EQ(s.goals(), 1u);
}

TEST_F(StrategyTest, ATouchEarnsCOncePerTouchEpisode) {
  // the touch sensor is set on every tick with contact; the referee counts one BALL_TOUCHED
  // per episode (contacts less than touch_debounce apart): so does the learning
  Strategy s(red2_, field_, ProgramKind::kLearning, two_rules(), learning_);
  s.update(StrategyInput{0.0, nullptr, {}, 0, false, false});
  const double before = s.rule_weights()[1];
  for (int i = 1; i <= 15; ++i) s.update(StrategyInput{i * 0.01, nullptr, {}, 0, true, false});
  EXPECT_EQ(s.touches(), 1u) << "15 ticks of contact are one touch";
  EXPECT_EQ(s.rule_weights()[1], before + 150.0);
  // 0.1 s without contact: still the same episode; 0.25 s: a new one
  s.update(StrategyInput{0.25, nullptr, {}, 0, true, false});
  EXPECT_EQ(s.touches(), 1u);
  s.update(StrategyInput{0.50, nullptr, {}, 0, true, false});
  EXPECT_EQ(s.touches(), 2u);
  EXPECT_NEAR(s.rule_weights()[1], before + 300.0, 1e-9) << "the selected rule kept its weight";
}

TEST_F(StrategyTest, AKickIsAskedForFromTheStandOnlyAndOnceAtATime) {
  // one frame shows the ball in front of the left paw: a walking robot is stopped first,
  // a standing one kicks on the ball's line, and no new kick is asked while one is busy
  Strategy s(red2_, field_, ProgramKind::kLearning,
             rules("rules:\n  - {name: play, if: {ball_distance: [0, 1]}, then: go_to_ball}\n"),
             learning_);
  // camera at (0.11, 0) with the head straight: the ball 0.145 m ahead and 0.05 m left
  const Eigen::Vector2d ball(0.145, 0.05);
  const Eigen::Vector2d camera(0.11, 0);
  const Eigen::Vector2d d = ball - camera;
  Percept p{PerceptLabel::kBall, 0, std::atan2(d.y(), d.x()), 0, d.norm(), 3000};
  PerceptFrame f{0.0, {p}};
  StrategyInput walking{0.0, &f, {}, 0, false, false};
  walking.standing = false;
  StrategyOutput out = s.update(walking);
  EXPECT_FALSE(out.kick);
  EXPECT_EQ(out.motion.kind, MotionIntent::Kind::kStop) << "stop first";
  EXPECT_FALSE(out.motion.for_kick) << "a plain stop (StrategyParams::quick_kick_stop off)";
  {
    StrategyParams quick;
    quick.quick_kick_stop = true;
    Strategy q(red2_, field_, ProgramKind::kLearning,
               rules("rules:\n  - {name: play, if: {ball_distance: [0, 1]}, then: go_to_ball}\n"),
               learning_, quick);
    const StrategyOutput stop = q.update(walking);
    EXPECT_EQ(stop.motion.kind, MotionIntent::Kind::kStop);
    EXPECT_TRUE(stop.motion.for_kick) << "a stop for the kick: a creep stands at once";
  }
  PerceptFrame f2{0.01, {p}};
  out = s.update(StrategyInput{0.01, &f2, {}, 0, false, false});
  ASSERT_TRUE(out.kick);
  EXPECT_TRUE(out.kick_left);
  EXPECT_NEAR(out.kick_ball_y, 0.05, 0.01);
  PerceptFrame f3{0.02, {p}};
  StrategyInput busy{0.02, &f3, {}, 0, false, false};
  busy.kick_busy = true;
  out = s.update(busy);
  EXPECT_FALSE(out.kick) << "one kick at a time";
}

TEST_F(StrategyTest, AKickAskedForIsCarriedThroughWhileTheGaitStops) {
  // the ball's belief flickers just out of the kick zone while the robot stops: the kick
  // stands (the robot keeps stopping, then kicks); a ball gone well out of the zone ends it
  Strategy s(red2_, field_, ProgramKind::kLearning,
             rules("rules:\n  - {name: play, if: {ball_distance: [0, 1]}, then: go_to_ball}\n"),
             learning_);
  const BehaviourParams& bp = s.behaviours().params();
  const Eigen::Vector2d camera(0.11, 0);
  auto frame_of = [&](double t, const Eigen::Vector2d& ball) {
    const Eigen::Vector2d d = ball - camera;
    return PerceptFrame{
        t, {Percept{PerceptLabel::kBall, 0, std::atan2(d.y(), d.x()), 0, d.norm(), 3000}}};
  };
  auto walking = [](double t, const PerceptFrame* f) {
    StrategyInput in{t, f, {}, 0, false, false};
    in.standing = false;
    return in;
  };
  PerceptFrame f1 = frame_of(0.0, {0.145, 0.06});
  StrategyOutput out = s.update(walking(0.0, &f1));
  ASSERT_FALSE(out.kick);
  ASSERT_EQ(out.motion.kind, MotionIntent::Kind::kStop);
  // just beyond the zone's far edge, within the margin: still stopping for the kick
  const double x_out = bp.kick_max_x + 0.5 * bp.kick_commit_margin;
  ASSERT_FALSE(s.behaviours().kickable({x_out, 0.06}));
  PerceptFrame f2 = frame_of(0.01, {x_out, 0.06});
  out = s.update(walking(0.01, &f2));
  EXPECT_FALSE(out.kick);
  EXPECT_EQ(out.motion.kind, MotionIntent::Kind::kStop) << "the kick asked for stands";
  EXPECT_EQ(s.committed_kick_calls(), 1u);
  // standing now: it kicks, on the ball's line
  PerceptFrame f3 = frame_of(0.02, {x_out, 0.06});
  out = s.update(StrategyInput{0.02, &f3, {}, 0, false, false});
  ASSERT_TRUE(out.kick);
  EXPECT_NEAR(out.kick_ball_x, x_out, 0.01);
  EXPECT_EQ(s.committed_kick_calls(), 2u);
  // the kick plays (busy), then a ball well out of the zone is walked to, not kicked
  PerceptFrame f4 = frame_of(0.03, {0.3, 0.06});
  StrategyInput busy{0.03, &f4, {}, 0, false, false};
  busy.kick_busy = true;
  EXPECT_FALSE(s.update(busy).kick);
  PerceptFrame f5 = frame_of(0.04, {0.3, 0.06});
  out = s.update(StrategyInput{0.04, &f5, {}, 0, false, false});
  EXPECT_FALSE(out.kick);
  EXPECT_EQ(s.committed_kick_calls(), 2u);
}

TEST_F(StrategyTest, AJumpOfTheBallsBeliefDoesNotEndAKickAskedFor) {
  // the belief of a ball at the feet jumps 2-3 cm from frame to frame: out of the grown zone
  // for less than kick_commit_grace the robot holds still and the kick comes; out for
  // longer, the role plays on
  Strategy s(red2_, field_, ProgramKind::kLearning,
             rules("rules:\n  - {name: play, if: {ball_distance: [0, 1]}, then: go_to_ball}\n"),
             learning_);
  const BehaviourParams& bp = s.behaviours().params();
  const Eigen::Vector2d camera(0.11, 0);
  auto frame_of = [&](double t, const Eigen::Vector2d& ball) {
    const Eigen::Vector2d d = ball - camera;
    return PerceptFrame{
        t, {Percept{PerceptLabel::kBall, 0, std::atan2(d.y(), d.x()), 0, d.norm(), 3000}}};
  };
  auto walking = [](double t, const PerceptFrame* f) {
    StrategyInput in{t, f, {}, 0, false, false};
    in.standing = false;
    return in;
  };
  const Eigen::Vector2d in_zone(0.145, 0.06), jumped(0.145, 0.06 + bp.kick_max_dy + 0.03);
  ASSERT_FALSE(s.behaviours().kickable(jumped, bp.kick_commit_margin));
  PerceptFrame f0 = frame_of(0.0, in_zone);
  ASSERT_EQ(s.update(walking(0.0, &f0)).motion.kind, MotionIntent::Kind::kStop);
  for (double t = 0.07; t < 0.07 + 0.8 * bp.kick_commit_grace; t += 0.07) {
    PerceptFrame f = frame_of(t, jumped);
    const StrategyOutput out = s.update(walking(t, &f));
    EXPECT_FALSE(out.kick);
    EXPECT_EQ(out.motion.kind, MotionIntent::Kind::kStop) << "held still at t " << t;
  }
  PerceptFrame back = frame_of(0.35, in_zone);
  EXPECT_TRUE(s.update(StrategyInput{0.35, &back, {}, 0, false, false}).kick);
  // another kick asked for, and then the ball out for longer than the grace: given up
  Strategy t(red2_, field_, ProgramKind::kLearning,
             rules("rules:\n  - {name: play, if: {ball_distance: [0, 1]}, then: go_to_ball}\n"),
             learning_);
  PerceptFrame g0 = frame_of(0.0, in_zone);
  ASSERT_EQ(t.update(walking(0.0, &g0)).motion.kind, MotionIntent::Kind::kStop);
  StrategyOutput last;
  for (double time = 0.07; time < 0.07 + bp.kick_commit_grace + 0.3; time += 0.07) {
    PerceptFrame g = frame_of(time, jumped);
    last = t.update(walking(time, &g));
  }
  EXPECT_FALSE(last.kick);
  EXPECT_NE(last.motion.kind, MotionIntent::Kind::kStop) << "the ball has gone: played on";
}

TEST_F(StrategyTest, AWalkThatFreesATrappedBallGoesOnOnceItsBeliefLeavesTheTrunk) {
  // the ball was last seen just in front, then vanished: it lies between the legs, and the
  // robot walks back. The caged ball moves with it while its belief moves with the
  // odometry and soon leaves the trunk's footprint; the walk goes on for free_ball_time,
  // and a ball seen in front ends it at once
  auto make = [&] {
    return Strategy(
        red2_, field_, ProgramKind::kLearning,
        rules("rules:\n  - {name: play, if: {ball_distance: [0, 1]}, then: go_to_ball}\n"),
        learning_);
  };
  Strategy s = make();
  const BehaviourParams& bp = s.behaviours().params();
  const Eigen::Vector2d camera(0.11, 0);
  auto frame_of = [&](double t, std::optional<Eigen::Vector2d> ball) {
    PerceptFrame f{t, {}};
    if (ball) {
      const Eigen::Vector2d d = *ball - camera;
      f.objects.push_back(
          Percept{PerceptLabel::kBall, 0, std::atan2(d.y(), d.x()), 0, d.norm(), 3000});
    }
    return f;
  };
  PerceptFrame f0 = frame_of(0.0, Eigen::Vector2d(0.12, 0.0));
  s.update(StrategyInput{0.0, &f0, {}, 0, false, false});
  double t = 0.1;
  int backing = 0;
  for (; t < bp.free_ball_time - 0.2; t += 0.1) {
    PerceptFrame f = frame_of(t, std::nullopt);
    StrategyInput in{t, &f, {}, 0, false, false};
    in.odometry.dx = -bp.free_ball_speed * 0.1;  // walked back: the belief moves ahead
    const StrategyOutput out = s.update(in);
    ASSERT_EQ(out.motion.kind, MotionIntent::Kind::kWalk) << "t " << t;
    EXPECT_LT(out.motion.speed, 0) << "t " << t;
    backing += s.behaviours().free_trapped_ball(s.world()) ? 0 : 1;
  }
  EXPECT_GT(backing, 10) << "the belief left the footprint early; the walk went on";
  EXPECT_GE(s.trapped_ball_calls(), 30u);
  // after free_ball_time the role plays again
  for (; t < bp.free_ball_time + 0.5; t += 0.1) {
    PerceptFrame f = frame_of(t, std::nullopt);
    s.update(StrategyInput{t, &f, {}, 0, false, false});
  }
  PerceptFrame late = frame_of(t, std::nullopt);
  const StrategyOutput after = s.update(StrategyInput{t, &late, {}, 0, false, false});
  EXPECT_FALSE(after.motion.kind == MotionIntent::Kind::kWalk && after.motion.speed < 0 &&
               after.head.tilt == bp.tilt_min)
      << "the freeing walk ended";

  // the ball seen in front, out of the footprint, ends the walk at once
  Strategy u = make();
  PerceptFrame g0 = frame_of(0.0, Eigen::Vector2d(0.12, 0.0));
  u.update(StrategyInput{0.0, &g0, {}, 0, false, false});
  for (double time = 0.1; time < 1.0; time += 0.1) {
    PerceptFrame g = frame_of(time, std::nullopt);
    StrategyInput in{time, &g, {}, 0, false, false};
    in.odometry.dx = -bp.free_ball_speed * 0.1;
    ASSERT_LT(u.update(in).motion.speed, 0);
  }
  const uint64_t calls = u.trapped_ball_calls();
  PerceptFrame seen = frame_of(1.0, Eigen::Vector2d(0.3, 0.0));
  u.update(StrategyInput{1.0, &seen, {}, 0, false, false});
  EXPECT_EQ(u.trapped_ball_calls(), calls) << "a ball seen 0.3 m ahead is free";
}

TEST_F(StrategyTest, GivesUpItsPlanWithinOneDecisionWhenTheBallAppears) {
  Strategy s(red2_, field_, ProgramKind::kLearning, two_rules(), learning_);
  for (int i = 0; i < 30; ++i) s.update(StrategyInput{i * 0.01, nullptr, {}, 0, false, false});
  ASSERT_EQ(s.role(), Role::kSearch);
  PerceptFrame f{0.3, {Percept{PerceptLabel::kBall, 0, 0.1, 0, 0.8, 100}}};
  double switched = -1;
  for (int i = 30; i < 80 && switched < 0; ++i) {
    s.update(StrategyInput{i * 0.01, i % 7 == 2 ? &f : nullptr, {}, 0, false, false});
    f.capture_time = i * 0.01;
    if (s.role() == Role::kGoToBall) switched = i * 0.01;
  }
  EXPECT_GE(switched, 0.3);
  EXPECT_LE(switched, 0.5 + 1e-9);
  EXPECT_TRUE(s.situation().holds(Predicate::kSeeBall));
}

TEST_F(StrategyTest, WeightsSavedAtTheEndAreLoadedByTheNextMatch) {
  std::vector<double> learned;
  {
    Strategy s(red2_, field_, ProgramKind::kLearning, two_rules(), learning_);
    EXPECT_FALSE(s.load_weights()) << "first match of the series: no file yet";
    for (int i = 0; i < 20; ++i) s.update(StrategyInput{i * 0.2, nullptr, {}, 0, i == 7, false});
    learned = s.rule_weights();
    s.save_weights();
    EXPECT_EQ(s.weights_path(), (dir_.path() / "weights" / "red_2.yaml").string());
  }
  Strategy next(red2_, field_, ProgramKind::kLearning, two_rules(), learning_);
  EXPECT_TRUE(next.load_weights());
  EXPECT_EQ(next.rule_weights(), learned);
  EXPECT_EQ(next.matches_learned(), 1);
  next.save_weights();
  EXPECT_EQ(load_weights(next.weights_path(), *next.rules()).matches, 2);
  // no weights_dir: nothing is read or written
  config::LearningConfig none = learning_;
  none.weights_dir = "";
  Strategy alone(red2_, field_, ProgramKind::kLearning, two_rules(), none);
  EXPECT_EQ(alone.weights_path(), "");
  EXPECT_FALSE(alone.load_weights());
}

TEST_F(StrategyTest, SameInputsSameOutputs) {
  const auto run = [&]() {
    Strategy s(red2_, field_, ProgramKind::kLearning, testing::source_path("deploy/rules/red.yaml"),
               learning_);
    KinematicRobot robot{Pose2{-0.8, 0.3, 0.2}};
    const KickReport k = play_until_kick(s, robot, {0.1, -0.2}, 20);
    return std::tuple{k.kicked,        k.time, robot.pose.x, robot.pose.y, s.pose_estimate().x,
                      s.rule_weights()};
  };
  EXPECT_EQ(run(), run());
}

TEST_F(StrategyTest, GoToBallDrivesARobotToTheBallAndKicks) {
  Strategy s(
      red2_, field_, ProgramKind::kLearning,
      rules("default_role: go_to_ball\nrules: [{name: chase, if: see_ball, then: go_to_ball}]\n"),
      learning_);
  KinematicRobot robot{Pose2{-0.8, 0.3, 0.0}};
  const KickReport k = play_until_kick(s, robot, {0.2, -0.3}, 60);
  ASSERT_TRUE(k.kicked) << "robot ended at (" << k.pose.x << ", " << k.pose.y << ")";
  EXPECT_GT(k.p_BodyBall.x(), 0.05);
  EXPECT_LT(k.p_BodyBall.x(), 0.3);
  EXPECT_LT(std::abs(k.p_BodyBall.y()), 0.1);
}

TEST_F(StrategyTest, KickerKicksTowardTheOpponentGoal) {
  Strategy s(red2_, field_, ProgramKind::kLearning,
             rules("default_role: kicker\nrules: [{name: shoot, if: see_ball, then: kicker}]\n"),
             learning_);
  KinematicRobot robot{Pose2{0.4, 0.3, std::numbers::pi}};  // on the goal side of the ball
  const Eigen::Vector2d ball(0.0, -0.2);
  const KickReport k = play_until_kick(s, robot, ball, 120);
  ASSERT_TRUE(k.kicked) << "robot ended at (" << k.pose.x << ", " << k.pose.y << ", "
                        << k.pose.theta << ")";
  // 1.4 m from the goal, beyond shoot_range: kicked on toward the goal within advance_aim,
  // or within loose_aim once it has waited at the ball (BehaviourParams::patience_*)
  const double to_goal = std::atan2(0.0 - ball.y(), 1.4 - ball.x());
  const BehaviourParams& p = s.behaviours().params();
  ASSERT_GT((Eigen::Vector2d(1.4, 0) - ball).norm(), p.shoot_range);
  // the kick leaves along the body axis turned by the angled kick's angle
  EXPECT_LE(std::abs(k.kick_angle), p.kick_max_angle + 1e-9);
  EXPECT_LT(std::abs(wrap_angle(k.pose.theta + k.kick_angle - to_goal)),
            std::max(p.advance_aim, p.loose_aim) + 0.05)
      << "heading " << k.pose.theta << ", kick angle " << k.kick_angle;
  EXPECT_LT(std::abs(k.p_BodyBall.y()), 0.1);
}

TEST_F(StrategyTest, NonFiniteInputsAndABackwardClockAreCountedAndSurvived) {
  Strategy s(red2_, field_, ProgramKind::kLearning, two_rules(), learning_);
  const double nan = std::nan("");
  s.update(StrategyInput{0, nullptr, {}, 0, false, false});
  PerceptFrame f{0.1,
                 {Percept{PerceptLabel::kBall, 0, nan, 0, 0.8, 100},
                  Percept{PerceptLabel::kBall, 0, 0.1, 0, 0.8, 100}}};
  s.update(StrategyInput{0.1, &f, Odometry{nan, 0, 0}, nan, false, false});
  EXPECT_EQ(s.rejected_inputs(), 3u);
  EXPECT_TRUE(s.world().ball.seen) << "the finite percept is kept";
  EXPECT_TRUE(std::isfinite(s.pose_estimate().x));
  const uint64_t decisions = s.decisions();
  s.update(StrategyInput{0.05, nullptr, {}, 0, false, false});  // a new clock
  EXPECT_EQ(s.clock_restarts(), 1u);
  EXPECT_EQ(s.decisions(), decisions + 1);
  EXPECT_GE(s.played_time(), 0);
}

TEST_F(StrategyTest, FixedProgramReportsItsCaseAndLearnsNothing) {
  Strategy s(RobotKey{Team::kBlue, 2}, field_, ProgramKind::kFixed, "", learning_);
  s.update(StrategyInput{0, nullptr, {}, 0, true, false});
  EXPECT_EQ(s.fixed_case(), FixedCase::kSearch);
  EXPECT_EQ(s.role(), Role::kSearch);
  EXPECT_TRUE(s.rule_weights().empty());
  EXPECT_EQ(s.selected_rule(), -1);
  EXPECT_EQ(s.rules(), nullptr);
  EXPECT_EQ(s.touches(), 1u);
  EXPECT_EQ(s.weights_path(), (dir_.path() / "weights" / "blue_2.yaml").string());
  s.save_weights();
  EXPECT_FALSE(std::filesystem::exists(s.weights_path()));
}

TEST_F(StrategyTest, StandProgramStandsStill) {
  Strategy s(red2_, field_, ProgramKind::kStand, "", learning_);
  const StrategyOutput out = s.update(StrategyInput{0, nullptr, {}, 0, false, false});
  EXPECT_EQ(out.motion.kind, MotionIntent::Kind::kStop);
  EXPECT_FALSE(out.kick);
  EXPECT_EQ(out.head.pan, 0);
}

TEST_F(StrategyTest, BadRuleFileIsAConfigError) {
  EXPECT_THROW(Strategy(red2_, field_, ProgramKind::kLearning, rules("rules: 3\n"), learning_),
               config::ConfigError);
  EXPECT_THROW(Strategy(red2_, field_, ProgramKind::kLearning,
                        (dir_.path() / "missing.yaml").string(), learning_),
               config::ConfigError);
}

TEST_F(StrategyTest, KickOffForgetsTheBallAndPutsThePosePriorInTheOwnHalf) {
  Strategy s(RobotKey{Team::kBlue, 3}, field_, ProgramKind::kFixed, "", learning_);
  PerceptFrame f{0, {Percept{PerceptLabel::kBall, 0, 0.1, 0, 0.8, 100}}};
  s.update(StrategyInput{0, &f, {}, 0, false, false});
  ASSERT_TRUE(s.world().ball.known);
  s.on_kickoff();
  EXPECT_FALSE(s.world().ball.known);
  EXPECT_GT(s.pose_estimate().x, 0) << "blue's half is x > 0";
  EXPECT_GT(std::abs(s.pose_estimate().theta), 2.0) << "facing the yellow goal";
}

TEST_F(StrategyTest, ABallDroppedBackIsBelievedWhereAnnouncedElseAtTheSpotNearestItsBelief) {
  Strategy s(RobotKey{Team::kBlue, 3}, field_, ProgramKind::kFixed, "", learning_);
  const auto believed = [&] { return s.world().to_field(s.world().ball.p_Body); };
  // nothing known of the ball: the centre spot
  s.on_ball_reset();
  ASSERT_TRUE(s.world().ball.known);
  EXPECT_LT(believed().norm(), 1e-9);
  // a ball seen: the spot nearest where it is believed (looked for off the centre spot)
  Eigen::Vector2d seen = Eigen::Vector2d::Zero(), nearest = Eigen::Vector2d::Zero();
  double t = 0;
  for (const double azimuth : {0.6, -0.6})
    for (const double distance : {0.3, 0.6, 1.0}) {
      if (nearest.norm() > 0) break;
      t += 0.01;
      PerceptFrame f{0, {Percept{PerceptLabel::kBall, 0, azimuth, 0, distance, 100}}};
      s.update(StrategyInput{t, &f, {}, 0, false, false});
      seen = believed();
      for (const auto& spot : field_.drop_spots())
        if ((spot - seen).norm() < (nearest - seen).norm()) nearest = spot;
    }
  ASSERT_GT(nearest.norm(), 0.5) << "blue/3 sees the ball near a spot off the centre";
  s.on_ball_reset();
  EXPECT_LT((believed() - nearest).norm(), 1e-9) << seen.transpose();
  EXPECT_NEAR(s.world().ball.certainty, StrategyParams{}.reset_ball_certainty, 1e-9);
  // the spot the referee announced wins over the belief
  s.on_ball_reset(Eigen::Vector2d(-0.7, -0.45));
  EXPECT_LT((believed() - Eigen::Vector2d(-0.7, -0.45)).norm(), 1e-9);
  // a field without neutral spots: always the centre
  model::FieldModel centre_only = field_;
  centre_only.neutral_spots = {0, 0};
  Strategy c(RobotKey{Team::kBlue, 3}, centre_only, ProgramKind::kFixed, "", learning_);
  PerceptFrame f{0, {Percept{PerceptLabel::kBall, 0, 0.6, 0, 0.3, 100}}};
  c.update(StrategyInput{0, &f, {}, 0, false, false});
  ASSERT_GT(c.world().to_field(c.world().ball.p_Body).norm(), 0.3);
  c.on_ball_reset();
  EXPECT_LT(c.world().to_field(c.world().ball.p_Body).norm(), 1e-9);
}

TEST_F(StrategyTest, DefaultHomeFollowsTheFormation) {
  const Pose2 red1 = default_home(RobotKey{Team::kRed, 1}, field_);
  EXPECT_NEAR(red1.x, -1.25, 1e-12);
  EXPECT_NEAR(red1.theta, 0, 1e-12);
  const Pose2 blue1 = default_home(RobotKey{Team::kBlue, 1}, field_);
  EXPECT_NEAR(blue1.x, 1.25, 1e-12);
  EXPECT_NEAR(std::abs(blue1.theta), std::numbers::pi, 1e-12);
}

}  // namespace
}  // namespace qs::strategy
