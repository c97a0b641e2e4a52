#include "sim/referee/referee.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/model/field_model.hpp"

namespace qs::referee {
namespace {

constexpr double kDt = 0.01;  // s, 100 Hz ticks

RefereeConfig short_match() {
  RefereeConfig c;
  c.duration = 20.0;
  c.halves = 2;
  c.halftime_s = 2.0;
  c.kickoff_pause_s = 1.0;
  c.goal_reset_pause_s = 1.0;
  c.ball_stuck_s = 5.0;
  return c;
}

// A 3 v 3 match driven tick by tick; the referee's placements are applied to the world
// the way the bridge would.
struct Match {
  explicit Match(const RefereeConfig& config,
                 const model::FieldModel& field = model::default_field_model())
      : referee(config, field) {
    for (const Team team : {Team::kRed, Team::kBlue})
      for (int n = 1; n <= 3; ++n) {
        RobotSnapshot r;
        r.robot = {team, n};
        r.trunk_position = {team == Team::kRed ? -0.8 : 0.8, 0.4 * (n - 2), 0.08};
        world.robots.push_back(r);
      }
    world.ball_position = {0.3, 0.2, 0.04};
  }

  RobotSnapshot& robot(Team team, int n) {
    return *std::find_if(world.robots.begin(), world.robots.end(), [&](const RobotSnapshot& r) {
      return r.robot == RobotKey{team, n};
    });
  }

  // one tick at time tick * kDt; touches and command ages as set, then cleared/aged
  const RefereeActions& step() {
    world.time = kDt * world.tick;
    last = referee.step(world);
    events.insert(events.end(), last.events.begin(), last.events.end());
    if (last.ball) world.ball_position = last.ball->position;
    for (const auto& [key, pose] : last.robot_placements) {
      RobotSnapshot& r = robot(key.team, key.number);
      r.trunk_position = {pose.x, pose.y, 0.08};
      r.yaw = pose.theta;
      r.fallen = false;
    }
    for (auto& r : world.robots) r.touched_ball = false;
    ++world.tick;
    return last;
  }

  void step_until(GamePhase phase, int max_ticks = 100000) {
    for (int i = 0; i < max_ticks && referee.state().phase != phase; ++i) step();
    ASSERT_EQ(referee.state().phase, phase);
  }

  std::vector<RefereeEvent> of_kind(EventKind kind) const {
    std::vector<RefereeEvent> out;
    for (const auto& e : events)
      if (e.kind == kind) out.push_back(e);
    return out;
  }

  // events other than per-robot chatter (touches, joins)
  std::vector<EventKind> game_events() const {
    std::vector<EventKind> out;
    for (const auto& e : events)
      if (e.kind != EventKind::kBallTouched && e.kind != EventKind::kRobotJoined)
        out.push_back(e.kind);
    return out;
  }

  Referee referee;
  WorldSnapshot world;
  RefereeActions last;
  std::vector<RefereeEvent> events;
};

TEST(Referee, StateMachineRunsAWholeMatch) {
  Match m(short_match());
  EXPECT_EQ(m.referee.state().phase, GamePhase::kInitial);

  // tick 0: every robot is live, so the first kick-off: red, formation, ball at the centre
  m.step();
  EXPECT_EQ(m.referee.state().phase, GamePhase::kKickoff);
  EXPECT_EQ(m.of_kind(EventKind::kRobotJoined).size(), 6u);
  ASSERT_EQ(m.of_kind(EventKind::kKickoff).size(), 1u);
  EXPECT_EQ(m.of_kind(EventKind::kKickoff)[0].team, Team::kRed);
  EXPECT_EQ(m.last.robot_placements.size(), 6u);
  ASSERT_TRUE(m.last.ball);
  EXPECT_EQ(m.last.ball->position, Eigen::Vector3d(0, 0, 0.04));
  EXPECT_EQ(m.referee.state().kickoff, Team::kRed);

  // play starts after the kick-off pause, the clock with it
  m.step_until(GamePhase::kPlaying);
  EXPECT_NEAR(m.world.time, 1.0, 1e-9);
  EXPECT_EQ(m.referee.state().match_time, 0.0);

  // red/2 shoots into the blue goal
  for (int i = 0; i < 100; ++i) m.step();
  m.robot(Team::kRed, 2).touched_ball = true;
  m.step();
  m.world.ball_position = {1.5, 0.0, 0.04};
  m.step();
  ASSERT_EQ(m.of_kind(EventKind::kGoal).size(), 1u);
  const RefereeEvent goal = m.of_kind(EventKind::kGoal)[0];
  EXPECT_EQ(goal.team, Team::kRed);
  EXPECT_EQ(goal.robot, (RobotKey{Team::kRed, 2}));
  EXPECT_NEAR(goal.match_time, 1.02, 1e-9);  // 102 ticks of play
  EXPECT_EQ(m.referee.state().score_red, 1);
  EXPECT_EQ(m.referee.state().kickoff, Team::kBlue);
  EXPECT_EQ(m.referee.state().phase, GamePhase::kPlaying);  // the goal pause

  // after the pause, blue (conceding) kicks off
  m.step_until(GamePhase::kKickoff);
  EXPECT_NEAR(m.events.back().time - goal.time, 1.0, 1e-9);
  EXPECT_EQ(m.events.back().kind, EventKind::kKickoff);
  EXPECT_EQ(m.events.back().team, Team::kBlue);
  EXPECT_EQ(m.last.robot_placements.size(), 6u);

  // the first half ends at 10 s of playing time
  m.step_until(GamePhase::kHalftime);
  EXPECT_EQ(m.events.back().kind, EventKind::kHalftime);
  EXPECT_DOUBLE_EQ(m.referee.state().match_time, 10.0);
  EXPECT_EQ(m.referee.state().half, 1);
  EXPECT_EQ(m.referee.state().kickoff, Team::kBlue);  // halves alternate
  const double halftime_at = m.events.back().time;

  // half-time lasts 2 s; the second half: blue kicks off
  m.step_until(GamePhase::kKickoff);
  EXPECT_NEAR(m.events.back().time - halftime_at, 2.0, 1e-9);
  EXPECT_EQ(m.events.back().team, Team::kBlue);
  EXPECT_EQ(m.referee.state().half, 2);
  EXPECT_DOUBLE_EQ(m.referee.state().match_time, 10.0);

  // the match ends at 20 s of playing time (the ball, untouched for 5 s then 10 s, is
  // dropped once: not again at the final whistle)
  m.step_until(GamePhase::kFinished);
  EXPECT_EQ(m.events.back().kind, EventKind::kMatchEnd);
  EXPECT_EQ(m.events.back().team, Team::kRed);
  EXPECT_NE(m.events.back().detail.find("red 1 - 0 blue"), std::string::npos);
  EXPECT_DOUBLE_EQ(m.referee.state().match_time, 20.0);

  // nothing more happens
  m.world.ball_position = {-1.5, 0.0, 0.04};
  EXPECT_TRUE(m.step().empty());

  const std::vector<EventKind> expected = {
      EventKind::kKickoff,   EventKind::kGoal,    EventKind::kKickoff,  // first half
      EventKind::kBallReset,                                            // 5 s untouched
      EventKind::kHalftime,  EventKind::kKickoff,                       // second half
      EventKind::kBallReset, EventKind::kMatchEnd};
  EXPECT_EQ(m.game_events(), expected);
  // events numbered from 1 without gaps
  for (std::size_t i = 0; i < m.events.size(); ++i) EXPECT_EQ(m.events[i].seq, i + 1);
}

TEST(Referee, GoalCountedOnceWhileTheBallSitsInTheGoal) {
  Match m(short_match());
  m.step_until(GamePhase::kPlaying);
  m.world.ball_position = {-1.5, 0.1, 0.04};  // yellow goal: blue scores
  for (int i = 0; i < 100; ++i) m.step();     // the goal and the whole pause after it
  EXPECT_EQ(m.of_kind(EventKind::kGoal).size(), 1u);
  EXPECT_EQ(m.referee.state().score_blue, 1);
  EXPECT_EQ(m.referee.state().phase, GamePhase::kPlaying);
  m.step();  // the reset puts the ball back at the centre (its state was lost)
  EXPECT_EQ(m.referee.state().phase, GamePhase::kKickoff);
  EXPECT_EQ(m.world.ball_position, Eigen::Vector3d(0, 0, 0.04));
  EXPECT_EQ(m.events.back().team, Team::kRed);
  // re-armed: the next crossing counts
  m.step_until(GamePhase::kPlaying);
  m.world.ball_position = {-1.5, 0.1, 0.04};
  m.step();
  EXPECT_EQ(m.of_kind(EventKind::kGoal).size(), 2u);
  EXPECT_EQ(m.referee.state().score_blue, 2);
}

TEST(Referee, OwnGoalNamesTheRobotInTheDetail) {
  Match m(short_match());
  m.step_until(GamePhase::kPlaying);
  m.robot(Team::kRed, 3).touched_ball = true;
  m.step();
  m.world.ball_position = {-1.5, 0.0, 0.04};
  m.step();
  const auto goals = m.of_kind(EventKind::kGoal);
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_EQ(goals[0].team, Team::kBlue);
  EXPECT_EQ(goals[0].robot, (RobotKey{Team::kRed, 3}));
  EXPECT_NE(goals[0].detail.find("own goal by red/3"), std::string::npos) << goals[0].detail;
  EXPECT_EQ(m.referee.state().score_blue, 1);
}

// The goal rule's credit: the scorer is the last toucher when of the scoring team; a last
// touch by the conceding team is an own goal by that robot, counted apart (the event names
// a robot of the other team; nobody of the scoring team is credited).
TEST(Referee, GoalCreditsTheLastToucherOfTheScoringTeam) {
  Match m(short_match());
  m.step_until(GamePhase::kPlaying);
  m.robot(Team::kRed, 2).touched_ball = true;
  m.step();
  for (int i = 0; i < 30; ++i) m.step();
  m.robot(Team::kRed, 3).touched_ball = true;  // the pass to red/3, who shoots
  m.step();
  m.world.ball_position = {1.5, 0.0, 0.04};
  m.step();
  const auto goals = m.of_kind(EventKind::kGoal);
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_EQ(goals[0].team, Team::kRed);
  EXPECT_EQ(goals[0].robot, (RobotKey{Team::kRed, 3}));
  EXPECT_NE(goals[0].detail.find("; by red/3"), std::string::npos) << goals[0].detail;
  EXPECT_EQ(goals[0].detail.find("own goal"), std::string::npos) << goals[0].detail;
}

TEST(Referee, ADefendersLastTouchMakesItAnOwnGoal) {
  Match m(short_match());
  m.step_until(GamePhase::kPlaying);
  m.robot(Team::kRed, 2).touched_ball = true;  // red shoots ...
  m.step();
  m.robot(Team::kBlue, 1).touched_ball = true;  // ... and blue/1 deflects it in
  m.step();
  m.world.ball_position = {1.5, 0.0, 0.04};
  m.step();
  const auto goals = m.of_kind(EventKind::kGoal);
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_EQ(goals[0].team, Team::kRed);
  EXPECT_EQ(goals[0].robot, (RobotKey{Team::kBlue, 1}));
  EXPECT_NE(goals[0].detail.find("own goal by blue/1"), std::string::npos) << goals[0].detail;
  EXPECT_EQ(m.referee.state().score_red, 1);
}

TEST(Referee, GoalWithNoToucherSinceTheKickoffNamesNoRobot) {
  Match m(short_match());
  m.robot(Team::kBlue, 1).touched_ball = true;  // before the kick-off reset
  m.step_until(GamePhase::kPlaying);
  m.world.ball_position = {1.5, 0.0, 0.04};
  m.step();
  const auto goals = m.of_kind(EventKind::kGoal);
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_EQ(goals[0].robot, std::nullopt);
}

TEST(Referee, GoalOnTheLastTickOfAHalfCounts) {
  RefereeConfig c = short_match();
  c.ball_stuck_s = 0;
  Match m(c);
  m.step_until(GamePhase::kPlaying);
  // the half's playing time ends 10 s after play started
  const double end = m.world.time + 10.0;
  while (m.world.tick * kDt < end - 1e-9) m.step();
  m.world.ball_position = {1.5, 0.0, 0.04};
  m.step();
  EXPECT_EQ(m.referee.state().score_red, 1);
  EXPECT_EQ(m.referee.state().phase, GamePhase::kHalftime);
  const auto kinds = m.game_events();
  EXPECT_EQ(kinds[kinds.size() - 2], EventKind::kGoal);
  EXPECT_EQ(kinds.back(), EventKind::kHalftime);
}

TEST(Referee, StuckBallDroppedAtTheNearestNeutralSpotAfterExactlyTheConfiguredTime) {
  Match m(short_match());
  m.step_until(GamePhase::kPlaying);
  const double play_from = m.world.time;
  m.world.ball_position = {0.9, -0.7, 0.04};
  // touched 2 s into play, then left alone
  for (int i = 0; i < 200; ++i) m.step();
  m.robot(Team::kBlue, 2).touched_ball = true;
  m.step();
  const double touched_at = play_from + 2.01;
  while (m.of_kind(EventKind::kBallReset).empty()) m.step();
  const RefereeEvent reset = m.of_kind(EventKind::kBallReset)[0];
  EXPECT_NEAR(reset.time - touched_at, 5.0, 1e-9);
  EXPECT_EQ(reset.team, Team::kBlue);
  ASSERT_TRUE(m.last.ball);
  // lying in blue's half on the -y side: the neutral spot there
  EXPECT_EQ(m.last.ball->position, Eigen::Vector3d(0.7, -0.45, 0.04));
  EXPECT_NE(reset.detail.find("dropped at (0.70, -0.45)"), std::string::npos) << reset.detail;
  // the robots read the spot back from the detail
  const auto read = parse_ball_drop(reset.detail);
  ASSERT_TRUE(read) << reset.detail;
  EXPECT_DOUBLE_EQ(read->x, 0.7);
  EXPECT_DOUBLE_EQ(read->y, -0.45);
}

TEST(BallDropText, ReadsBackWhatItWritesAndRefusesAnythingElse) {
  const auto read = parse_ball_drop("ball untouched for 15.0 s; " + ball_drop_text({-0.7, 0.45}));
  ASSERT_TRUE(read);
  EXPECT_DOUBLE_EQ(read->x, -0.7);
  EXPECT_DOUBLE_EQ(read->y, 0.45);
  EXPECT_EQ(ball_drop_text({0.004, -1.236}), "dropped at (0.00, -1.24)");
  for (const char* bad : {"", "ball untouched for 15.0 s", "dropped at (", "dropped at (0.7, ",
                          "dropped at (0.7, 0.45", "dropped at (0.7; 0.45)", "dropped at (x, 1)",
                          "dropped at (nan, 0)", "dropped at (0, inf)", "dropped at (1e300, 0)",
                          "dropped at (150, 0)"})
    EXPECT_FALSE(parse_ball_drop(bad)) << bad;
}

TEST(Referee, StuckBallAtTheCentreWithoutNeutralSpots) {
  model::FieldModel field = model::default_field_model();
  field.neutral_spots = {0, 0};
  Match m(short_match(), field);
  m.step_until(GamePhase::kPlaying);
  m.world.ball_position = {0.9, -0.7, 0.04};
  while (m.of_kind(EventKind::kBallReset).empty()) m.step();
  ASSERT_TRUE(m.last.ball);
  EXPECT_EQ(m.last.ball->position, Eigen::Vector3d(0, 0, 0.04));
}

TEST(Referee, StuckBallAvoidsARobotOnTheCentreSpot) {
  Match m(short_match());
  m.step_until(GamePhase::kPlaying);
  // a robot on every neutral spot: the free point nearest the centre
  m.robot(Team::kRed, 1).trunk_position = {0.0, 0.0, 0.08};
  m.robot(Team::kRed, 2).trunk_position = {0.7, 0.45, 0.08};
  m.robot(Team::kRed, 3).trunk_position = {0.7, -0.45, 0.08};
  m.robot(Team::kBlue, 1).trunk_position = {-0.7, 0.45, 0.08};
  m.robot(Team::kBlue, 2).trunk_position = {-0.7, -0.45, 0.08};
  while (m.of_kind(EventKind::kBallReset).empty()) m.step();
  ASSERT_TRUE(m.last.ball);
  EXPECT_GE(m.last.ball->position.head<2>().norm(), 0.15 - 1e-9);
  EXPECT_LT(m.last.ball->position.head<2>().norm(), 0.3);
}

TEST(Referee, FallenRobotResetIsOffByDefault) {
  Match m(short_match());
  m.step_until(GamePhase::kPlaying);
  m.robot(Team::kRed, 1).fallen = true;
  for (int i = 0; i < 300; ++i) {
    m.step();
    ASSERT_EQ(m.last.robot_placements.count({Team::kRed, 1}), 0u);
  }
  EXPECT_EQ(m.of_kind(EventKind::kRobotFallen).size(), 1u);
  EXPECT_TRUE(m.of_kind(EventKind::kRobotReset).empty());
}

TEST(Referee, FallenRobotPutBackStandingWhereItLiesWhenConfigured) {
  RefereeConfig c = short_match();
  c.fallen_reset_s = 2.0;
  Match m(c);
  m.step_until(GamePhase::kPlaying);
  RobotSnapshot& r = m.robot(Team::kBlue, 3);
  r.trunk_position = {0.5, 0.3, 0.03};
  r.yaw = 1.0;
  r.fallen = true;
  const double fell_at = m.world.tick * kDt;
  while (m.of_kind(EventKind::kRobotReset).empty()) m.step();
  EXPECT_EQ(m.of_kind(EventKind::kRobotFallen).size(), 1u);
  const RefereeEvent reset = m.of_kind(EventKind::kRobotReset)[0];
  EXPECT_NEAR(reset.time - fell_at, 2.0, 1e-9);
  EXPECT_EQ(reset.robot, (RobotKey{Team::kBlue, 3}));
  const Pose2 pose = m.last.robot_placements.at({Team::kBlue, 3});
  EXPECT_DOUBLE_EQ(pose.x, 0.5);
  EXPECT_DOUBLE_EQ(pose.y, 0.3);
  EXPECT_DOUBLE_EQ(pose.theta, 1.0);
}

TEST(Referee, LostRobotGoesLimpTheMatchGoesOnAndItRejoins) {
  Match m(short_match());
  m.step_until(GamePhase::kPlaying);
  RobotSnapshot& r = m.robot(Team::kRed, 2);
  // its process stops: command age grows
  bool limp = false;
  for (int i = 0; i <= 200 && !limp; ++i) {
    r.command_age_s = kDt * i;
    m.step();
    limp = std::count(m.last.make_limp.begin(), m.last.make_limp.end(), r.robot) > 0;
  }
  EXPECT_TRUE(limp);
  EXPECT_NEAR(r.command_age_s, 2.0, 1e-9);
  ASSERT_EQ(m.of_kind(EventKind::kRobotLost).size(), 1u);
  EXPECT_EQ(m.of_kind(EventKind::kRobotLost)[0].robot, r.robot);
  EXPECT_EQ(m.referee.state().robots_alive, 5);
  EXPECT_EQ(m.referee.state().robots_total, 6);
  // its limp body falls: no fall event for a lost robot
  r.fallen = true;
  for (int i = 0; i < 100; ++i) {
    r.command_age_s += kDt;
    m.step();
  }
  EXPECT_TRUE(m.of_kind(EventKind::kRobotFallen).empty());
  EXPECT_EQ(m.referee.state().phase, GamePhase::kPlaying);
  // restarted, it commands again
  r.command_age_s = 0.0;
  m.step();
  EXPECT_EQ(m.last.revive, std::vector{r.robot});
  EXPECT_EQ(m.events.back().kind, EventKind::kRobotFallen);  // still lying: now noticed
  EXPECT_EQ(m.of_kind(EventKind::kRobotJoined).back().robot, r.robot);
  EXPECT_EQ(m.referee.state().robots_alive, 6);
}

TEST(Referee, InitialWaitsForEveryRobotOrAStartRequest) {
  Match m(short_match());
  m.robot(Team::kBlue, 3).command_age_s = 5.0;  // never started
  for (int i = 0; i < 50; ++i) m.step();
  EXPECT_EQ(m.referee.state().phase, GamePhase::kInitial);
  EXPECT_EQ(m.of_kind(EventKind::kRobotLost).size(), 1u);
  m.referee.request_start();
  m.step();
  EXPECT_EQ(m.referee.state().phase, GamePhase::kKickoff);
  // the silent robot is placed in formation all the same
  EXPECT_EQ(m.last.robot_placements.size(), 6u);

  Match late(short_match());
  late.robot(Team::kRed, 1).command_age_s = 5.0;
  late.step();
  EXPECT_EQ(late.referee.state().phase, GamePhase::kInitial);
  late.robot(Team::kRed, 1).command_age_s = 0.0;  // it joins
  late.step();
  EXPECT_EQ(late.referee.state().phase, GamePhase::kKickoff);
}

TEST(Referee, TouchEventsAndSensorFlag) {
  Match m(short_match());
  m.step_until(GamePhase::kPlaying);
  const RobotKey red1{Team::kRed, 1};
  const RobotKey blue1{Team::kBlue, 1};
  // both touch in one tick: the nearer one is the last toucher
  m.robot(Team::kRed, 1).trunk_position = {0.1, 0.0, 0.08};
  m.robot(Team::kBlue, 1).trunk_position = {0.3, 0.0, 0.08};
  m.world.ball_position = {0.0, 0.0, 0.04};
  for (int i = 0; i < 10; ++i) {
    m.robot(Team::kRed, 1).touched_ball = true;
    m.robot(Team::kBlue, 1).touched_ball = true;
    m.step();
  }
  const auto touches = m.of_kind(EventKind::kBallTouched);
  ASSERT_EQ(touches.size(), 2u);
  EXPECT_EQ(touches[0].robot, red1);
  EXPECT_EQ(touches[1].robot, blue1);
  EXPECT_EQ(m.referee.last_toucher(), red1);
  EXPECT_TRUE(m.referee.take_ball_touch(red1));
  EXPECT_FALSE(m.referee.take_ball_touch(red1));
  EXPECT_TRUE(m.referee.take_ball_touch(blue1));
}

TEST(Referee, NonFiniteBallIsResetNotACrash) {
  Match m(short_match());
  m.step_until(GamePhase::kPlaying);
  m.world.ball_position.x() = std::numeric_limits<double>::quiet_NaN();
  m.step();
  EXPECT_EQ(m.events.back().kind, EventKind::kBallReset);
  ASSERT_TRUE(m.last.ball);
  EXPECT_TRUE(m.world.ball_position.allFinite());
  EXPECT_EQ(m.referee.state().phase, GamePhase::kPlaying);
}

TEST(Referee, SameSnapshotsGiveTheSameActions) {
  auto run = [] {
    Match m(short_match());
    for (int i = 0; i < 3000; ++i) {
      // a scripted ball that wanders into both goals
      const double t = m.world.tick * kDt;
      m.world.ball_position = {1.6 * std::sin(0.3 * t), 0.1 * std::cos(t), 0.04};
      m.robot(Team::kRed, 1 + i % 3).touched_ball = i % 11 == 0;
      m.step();
    }
    return m.events;
  };
  const auto a = run();
  const auto b = run();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_GT(a.size(), 10u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].kind, b[i].kind);
    EXPECT_EQ(a[i].tick, b[i].tick);
    EXPECT_EQ(a[i].detail, b[i].detail);
  }
}

TEST(RefereeDeathTest, BrokenSnapshotInvariantsAbort) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  Match backwards(short_match());
  backwards.world.tick = 10;
  backwards.step();
  backwards.world.tick = 5;
  EXPECT_DEATH(backwards.step(), "invariant failed");
  Match twice(short_match());
  twice.world.robots.push_back(twice.world.robots.front());
  EXPECT_DEATH(twice.step(), "invariant failed: unique_robots");
}

TEST(Referee, RejectsAnInvalidConfig) {
  RefereeConfig c;
  c.duration = -1;
  EXPECT_THROW(Referee(c, model::default_field_model()), std::invalid_argument);
}

}  // namespace
}  // namespace qs::referee
