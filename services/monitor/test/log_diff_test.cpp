// replay --diff and --trail on hand-built recordings (LogWriter): identical games, a
// changed command, a moved body, a hash-only difference, game state and referee events,
// different lengths, recorder gaps, and bad input; then the tool's exit codes.
#include "common/recording/log_diff.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <sstream>

#include "common/dds/cdr.hpp"
#include "common/dds/convert.hpp"
#include "common/recording/log_writer.hpp"
#include "common/util/hash.hpp"
#include "services/monitor/test/samples.hpp"
#include "services/monitor/test/test_util.hpp"

using namespace qs;
using namespace qs::monitor;
using namespace qs::recording;
using qs::monitor::test::TempDir;
using qs::monitor::test::zeroed;

namespace {

const RobotKey kRed1{Team::kRed, 1};
const RobotKey kBlue1{Team::kBlue, 1};

// A synthetic match of `ticks` ticks: per tick a command of each robot, the ground truth
// and the game state of the next tick; referee events at ticks 10 (kick-off), 20 (touch)
// and 30 (goal). Each hook may change or drop (return false) a sample.
struct Match {
  uint32_t ticks = 50;
  double real_time_factor = 2.5;  // wall-clock measure: never compared
  std::function<bool(qs_msg_JointCommand&)> command = [](qs_msg_JointCommand&) { return true; };
  std::function<bool(qs_msg_GroundTruth&, qs_msg_RobotTruth*)> truth =
      [](qs_msg_GroundTruth&, qs_msg_RobotTruth*) { return true; };
  std::function<bool(qs_msg_GameState&)> game = [](qs_msg_GameState&) { return true; };
  std::function<bool(qs_msg_RefereeEvent&)> event = [](qs_msg_RefereeEvent&) { return true; };
};

uint64_t hash_of_tick(uint32_t t) { return fnv_mix(kFnvOffsetBasis, t); }

std::string write(const TempDir& dir, const std::string& name, const Match& m) {
  const std::string path = dir.file(name);
  LogWriter log(path, {{"seed", "1"}});
  const auto red = test::log_stream(1, topics::kJointCommand, kRed1.partition());
  const auto blue = test::log_stream(2, topics::kJointCommand, kBlue1.partition());
  const auto truth = test::log_stream(3, topics::kGroundTruth, topics::kTruthPartition);
  const auto game = test::log_stream(4, topics::kGameState, topics::kGamePartition);
  const auto events = test::log_stream(5, topics::kRefereeEvent, topics::kGamePartition);
  int64_t ns = 1'000'000'000;
  auto push = [&](const std::shared_ptr<Stream>& s, std::vector<uint8_t> cdr) {
    ns += 1000;
    log.push(Record{s, ns, ns + static_cast<int64_t>(m.real_time_factor * 1000), std::move(cdr)});
  };
  uint64_t seq = 0;
  uint16_t score_red = 0;
  for (uint32_t t = 0; t < m.ticks; ++t) {
    for (const RobotKey& k : {kRed1, kBlue1}) {
      auto c = test::joint_command(k, t);
      for (int j = 0; j < 12; ++j)
        c.leg_target[j] = 0.01f * static_cast<float>(j) + 0.001f * static_cast<float>(t);
      if (m.command(c)) push(k == kRed1 ? red : blue, dds::cdr_encode(c));
    }
    if (t == 10 || t == 20 || t == 30) {
      auto e = test::referee_event(++seq);
      e.tick = t;
      e.kind = t == 10   ? qs_msg_EVENT_KICKOFF
               : t == 20 ? qs_msg_EVENT_BALL_TOUCHED
                         : qs_msg_EVENT_GOAL;
      e.has_robot = t == 20;
      e.robot = dds::to_msg(kRed1);
      if (t == 30) ++score_red;
      if (m.event(e)) push(events, dds::cdr_encode(e));
    }
    auto g = test::game_state(t + 1);
    g.score_red = score_red;
    g.real_time_factor = m.real_time_factor;
    g.world_hash = hash_of_tick(t);
    g.event_seq = seq;
    if (m.game(g)) push(game, dds::cdr_encode(g));
    qs_msg_RobotTruth robots[2];
    for (int i = 0; i < 2; ++i) {
      robots[i] = zeroed<qs_msg_RobotTruth>();
      robots[i].robot = dds::to_msg((i == 0 ? kRed1 : kBlue1));
      robots[i].trunk.position = {i == 0 ? -1.0 : 1.0, 0.001 * t, 0.12};
      robots[i].trunk.orientation = {1, 0, 0, 0};
    }
    auto gt = zeroed<qs_msg_GroundTruth>();
    gt.tick = t;
    gt.match_time = 0.01 * t;
    gt.world_hash = hash_of_tick(t);
    gt.ball.position = {0.002 * t, 0, 0.04};
    gt.ball.orientation = {1, 0, 0, 0};
    qs_borrow(gt.robots, robots, 2);
    if (m.truth(gt, robots)) push(truth, dds::cdr_encode(gt));
  }
  log.close();
  return path;
}

LogDiff diff(const std::string& a, const std::string& b) {
  return diff_logs(LogReader(a), LogReader(b));
}

const DiffFinding* find(const LogDiff& d, const std::string& kind) {
  for (const auto& f : d.findings)
    if (f.kind == kind) return &f;
  return nullptr;
}

}  // namespace

TEST(LogDiff, IdenticalGamesCompareEqualAndSayHowManyTicks) {
  TempDir dir;
  Match m;
  const std::string a = write(dir, "a.db", m);
  m.real_time_factor = 7.25;  // measured on the wall clock: not part of the game
  const std::string b = write(dir, "b.db", m);
  const LogDiff d = diff(a, b);
  EXPECT_EQ(d.result, LogDiff::Result::kIdentical);
  EXPECT_EQ(diff_exit_code(d), 0);
  EXPECT_FALSE(d.first_difference);
  EXPECT_TRUE(d.findings.empty());
  EXPECT_TRUE(d.gaps.empty());
  // truth and commands 0..49, game states 1..50
  EXPECT_EQ(d.first, 0u);
  EXPECT_EQ(d.last, 50u);
  EXPECT_EQ(d.ticks, 51u);
  EXPECT_EQ(d.commands, 100u);
  EXPECT_EQ(d.truths, 50u);
  EXPECT_EQ(d.game_states, 50u);
  EXPECT_EQ(d.events, 3u);
  EXPECT_EQ(
      format_diff(d, a, b).rfind("identical: compared 51 ticks (0..50): 100 joint commands", 0), 0u)
      << format_diff(d, a, b);
}

TEST(LogDiff, AChangedCommandNamesTheTickTheRobotAndTheField) {
  TempDir dir;
  Match m;
  const std::string a = write(dir, "a.db", m);
  m.command = [](qs_msg_JointCommand& c) {
    if (c.tick >= 23 && c.robot.team == qs_msg_TEAM_BLUE) c.leg_target[5] += 1e-6f;
    return true;
  };
  const std::string b = write(dir, "b.db", m);
  const LogDiff d = diff(a, b);
  EXPECT_EQ(d.result, LogDiff::Result::kDifferent);
  EXPECT_EQ(diff_exit_code(d), 1);
  ASSERT_TRUE(d.first_difference);
  EXPECT_EQ(*d.first_difference, 23u);
  ASSERT_EQ(d.findings.size(), 1u) << format_diff(d, a, b);
  const DiffFinding& f = d.findings[0];
  EXPECT_EQ(format_diff(d, a, b).find("the world parts"), std::string::npos);
  EXPECT_EQ(f.kind, "command");
  EXPECT_EQ(f.tick, 23u);
  EXPECT_EQ(f.subject, "blue/1");
  EXPECT_EQ(f.field, "leg_target[5]");
  EXPECT_EQ(f.fields_differing, 1);
  EXPECT_NE(f.a, f.b);
  const std::string text = format_diff(d, a, b);
  EXPECT_NE(text.find("different: first difference at tick 23; compared 51 ticks"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("tick 23  command blue/1: leg_target[5]"), std::string::npos) << text;
  const std::string json = diff_json(d, a, b);
  EXPECT_NE(json.find("\"result\":\"different\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"first_difference\":23"), std::string::npos) << json;
  EXPECT_NE(json.find("\"subject\":\"blue/1\",\"field\":\"leg_target[5]\""), std::string::npos)
      << json;
}

TEST(LogDiff, AMovedBodyIsNamedWithItsDistanceAndTheHashTrailPartsThere) {
  TempDir dir;
  Match m;
  const std::string a = write(dir, "a.db", m);
  m.truth = [](qs_msg_GroundTruth& t, qs_msg_RobotTruth* robots) {
    if (t.tick >= 31) {
      robots[1].trunk.position.x += 0.003;
      robots[1].trunk.position.y -= 0.004;
      t.world_hash ^= 1;
    }
    return true;
  };
  const std::string b = write(dir, "b.db", m);
  const LogDiff d = diff(a, b);
  ASSERT_EQ(d.result, LogDiff::Result::kDifferent);
  EXPECT_EQ(*d.first_difference, 31u);
  const DiffFinding* body = find(d, "body");
  ASSERT_NE(body, nullptr) << format_diff(d, a, b);
  EXPECT_EQ(body->tick, 31u);
  EXPECT_EQ(body->subject, "blue/1");
  EXPECT_EQ(body->field, "position");
  EXPECT_NEAR(body->distance_m, 0.005, 1e-9);
  EXPECT_NE(
      format_diff(d, a, b).find(
          "  tick 31  body blue/1: position 1 0.031 0.12 vs 1.003 0.027 0.12 (0.005 m apart)"),
      std::string::npos)
      << format_diff(d, a, b);
  const DiffFinding* hash = find(d, "hash");
  ASSERT_NE(hash, nullptr);
  EXPECT_EQ(hash->tick, 31u);
  EXPECT_EQ(
      hash->a, "0x" + [] {
        char b[17];
        std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(hash_of_tick(31)));
        return std::string(b);
      }());
  EXPECT_EQ(find(d, "command"), nullptr);
  EXPECT_EQ(d.findings.size(), 2u) << format_diff(d, a, b);
  EXPECT_NE(
      format_diff(d, a, b).find(
          "the world parts at tick 31 while every recorded joint command up to tick 50 is equal"),
      std::string::npos);
}

TEST(LogDiff, AHashThatPartsBeforeAnyVisibleBodyIsReportedAlone) {
  TempDir dir;
  Match m;
  const std::string a = write(dir, "a.db", m);
  m.truth = [](qs_msg_GroundTruth& t, qs_msg_RobotTruth*) {
    if (t.tick >= 40) t.world_hash += 1;  // a leg joint the truth does not show
    return true;
  };
  const std::string b = write(dir, "b.db", m);
  const LogDiff d = diff(a, b);
  ASSERT_EQ(d.result, LogDiff::Result::kDifferent);
  EXPECT_EQ(*d.first_difference, 40u);
  ASSERT_EQ(d.findings.size(), 1u) << format_diff(d, a, b);
  EXPECT_EQ(d.findings[0].kind, "hash");
}

TEST(LogDiff, GameStateAndRefereeEventsAtTheirTick) {
  TempDir dir;
  Match m;
  const std::string a = write(dir, "a.db", m);
  m.event = [](qs_msg_RefereeEvent& e) { return e.kind != qs_msg_EVENT_GOAL; };  // never scored
  m.game = [](qs_msg_GameState& g) {
    if (g.tick > 30) g.score_red = 0, g.event_seq = 2;
    return true;
  };
  const std::string b = write(dir, "b.db", m);
  const LogDiff d = diff(a, b);
  ASSERT_EQ(d.result, LogDiff::Result::kDifferent) << format_diff(d, a, b);
  EXPECT_EQ(*d.first_difference, 30u);
  const DiffFinding* events = find(d, "events");
  ASSERT_NE(events, nullptr) << format_diff(d, a, b);
  EXPECT_EQ(events->tick, 30u);
  EXPECT_EQ(events->a, "goal red (touch) #3");  // kind, team (no robot), detail, number
  EXPECT_EQ(events->b, "none");
  const DiffFinding* game = find(d, "game_state");
  ASSERT_NE(game, nullptr);
  EXPECT_EQ(game->tick, 31u);
  EXPECT_EQ(game->field, "score");
  EXPECT_EQ(game->a, "1:0");
  EXPECT_EQ(game->b, "0:0");
  EXPECT_TRUE(d.gaps.empty())
      << "a missing last event is a difference, not a hole in the numbering";
}

TEST(LogDiff, DifferentLengthsCompareTheCommonRangeAndSayWhichIsLonger) {
  TempDir dir;
  Match m;
  const std::string a = write(dir, "a.db", m);
  m.ticks = 60;
  const std::string b = write(dir, "b.db", m);
  const LogDiff d = diff(a, b);
  EXPECT_EQ(d.result, LogDiff::Result::kIncomplete);
  EXPECT_EQ(diff_exit_code(d), 3);
  EXPECT_EQ(d.last, 50u);
  EXPECT_EQ(d.b_last, 60u);
  EXPECT_TRUE(d.findings.empty());
  const std::string text = format_diff(d, "A", "B");
  EXPECT_NE(text.find("no difference in what both hold, but not identical"), std::string::npos)
      << text;
  EXPECT_NE(text.find("B also holds ticks 51..60 (10, after the other one's), not compared"),
            std::string::npos)
      << text;

  // a difference in the common range is still a difference
  m.command = [](qs_msg_JointCommand& c) {
    if (c.tick == 44) c.head_tilt = -0.25f;
    return true;
  };
  const std::string c = write(dir, "c.db", m);
  const LogDiff dc = diff(a, c);
  EXPECT_EQ(dc.result, LogDiff::Result::kDifferent);
  EXPECT_EQ(*dc.first_difference, 44u);
  EXPECT_EQ(dc.findings.size(), 2u);  // both robots at tick 44
  EXPECT_EQ(dc.findings[0].field, "head_tilt");
}

TEST(LogDiff, RecorderGapsAreReportedNeverCalledADifferenceOrEquality) {
  TempDir dir;
  Match m;
  const std::string a = write(dir, "a.db", m);
  m.command = [](qs_msg_JointCommand& c) {
    return !(c.robot.team == qs_msg_TEAM_RED && c.tick >= 12 && c.tick <= 14);
  };
  m.truth = [](qs_msg_GroundTruth& t, qs_msg_RobotTruth*) { return t.tick != 40; };
  m.event = [](qs_msg_RefereeEvent& e) { return e.seq != 2; };  // a hole in the numbering
  const std::string b = write(dir, "b.db", m);
  const LogDiff d = diff(a, b);
  EXPECT_EQ(d.result, LogDiff::Result::kIncomplete) << format_diff(d, a, b);
  EXPECT_EQ(diff_exit_code(d), 3);
  EXPECT_TRUE(d.findings.empty()) << format_diff(d, a, b);
  ASSERT_EQ(d.gaps.size(), 3u) << format_diff(d, a, b);
  EXPECT_EQ(d.gaps[0].topic, topics::kJointCommand);
  EXPECT_EQ(d.gaps[0].series, "red/1");
  EXPECT_EQ(d.gaps[0].only_in, 'a');
  EXPECT_EQ(d.gaps[0].first, 12u);
  EXPECT_EQ(d.gaps[0].last, 14u);
  EXPECT_EQ(d.gaps[0].count, 3u);
  EXPECT_EQ(d.gaps[1].topic, topics::kGroundTruth);
  EXPECT_EQ(d.gaps[1].first, 40u);
  EXPECT_EQ(d.gaps[1].count, 1u);
  EXPECT_EQ(d.gaps[2].topic, topics::kRefereeEvent);
  EXPECT_EQ(d.gaps[2].count, 1u);
  EXPECT_EQ(d.gaps[2].first, 10u);  // between the events it holds
  EXPECT_EQ(d.gaps[2].last, 30u);
  EXPECT_EQ(d.gap_samples, 5u);
  EXPECT_EQ(d.commands, 97u);
  const std::string text = format_diff(d, "A", "B");
  EXPECT_NE(text.find("gap: 3 qs_joint_command red/1 at ticks 12..14 only in A (recorder gap or "
                      "never sent), not "
                      "compared"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("gap: 1 qs_ground_truth at ticks 40 only in A"), std::string::npos) << text;
  EXPECT_NE(diff_json(d, "A", "B")
                .find("\"gaps\":[{\"topic\":\"qs_joint_command\",\"series\":\"red/1\",\"only_in\":"
                      "\"a\",\"first_tick\":12,\"last_tick\":14,\"count\":3}"),
            std::string::npos);
}

TEST(LogDiff, ADifferenceNextToAGapIsStillFound) {
  TempDir dir;
  Match m;
  const std::string a = write(dir, "a.db", m);
  m.command = [](qs_msg_JointCommand& c) {
    if (c.robot.team == qs_msg_TEAM_RED && c.tick == 12) return false;
    if (c.robot.team == qs_msg_TEAM_RED && c.tick == 13) c.leg_target[0] = 9;
    return true;
  };
  const std::string b = write(dir, "b.db", m);
  const LogDiff d = diff(a, b);
  EXPECT_EQ(d.result, LogDiff::Result::kDifferent);
  EXPECT_EQ(*d.first_difference, 13u);
  ASSERT_EQ(d.gaps.size(), 1u);
  EXPECT_EQ(d.gaps[0].first, 12u);
}

TEST(HashTrail, ListsEveryTickAndDigestsLikeTheSimulator) {
  TempDir dir;
  Match m;
  m.ticks = 30;
  const std::string a = write(dir, "a.db", m);
  const HashTrail t = hash_trail(LogReader(a));
  ASSERT_EQ(t.links.size(), 30u);
  EXPECT_EQ(t.missing, 0u);
  uint64_t digest = kFnvOffsetBasis;  // the simulator's fold: one mix per tick
  for (uint32_t k = 0; k < 30; ++k) {
    EXPECT_EQ(t.links[k].tick, k);
    EXPECT_EQ(t.links[k].hash, hash_of_tick(k));
    digest = fnv_mix(digest, hash_of_tick(k));
  }
  EXPECT_EQ(t.digest(), digest);
  std::ostringstream out, err;
  EXPECT_EQ(run_trail(a, true, out, err), 0);
  char expect[80];
  std::snprintf(expect, sizeof expect, "hash trail digest 0x%016llx over 30 ticks (0..29)\n",
                static_cast<unsigned long long>(digest));
  EXPECT_EQ(out.str(), expect);
  EXPECT_EQ(err.str(), "");

  m.truth = [](qs_msg_GroundTruth& g, qs_msg_RobotTruth*) { return g.tick != 7 && g.tick != 8; };
  const std::string b = write(dir, "b.db", m);
  std::ostringstream lines, err_b;
  EXPECT_EQ(run_trail(b, false, lines, err_b), 1);
  EXPECT_EQ(test::count_lines(lines.str()), 28u);
  char first[40];
  std::snprintf(first, sizeof first, "0 0x%016llx\n",
                static_cast<unsigned long long>(hash_of_tick(0)));
  EXPECT_EQ(lines.str().substr(0, 21), first);
  EXPECT_NE(err_b.str().find("lacks 2 of the ticks 0..29"), std::string::npos) << err_b.str();

  // the ends count too: the game states say the simulator walked ticks 0..29
  m.truth = [](qs_msg_GroundTruth& g, qs_msg_RobotTruth*) { return g.tick != 0 && g.tick != 29; };
  const std::string c = write(dir, "c.db", m);
  std::ostringstream out_c, err_c;
  EXPECT_EQ(run_trail(c, true, out_c, err_c), 1);
  EXPECT_NE(out_c.str().find("over 28 ticks (1..28)"), std::string::npos) << out_c.str();
  EXPECT_NE(err_c.str().find("lacks 2 of the ticks 0..29"), std::string::npos) << err_c.str();
}

TEST(LogDiff, BadInputIsALogErrorNamingTheFile) {
  TempDir dir;
  const std::string good = write(dir, "a.db", Match{});
  std::ostringstream out;
  try {
    run_diff(good, dir.file("missing.db"), false, out);
    ADD_FAILURE() << "no error for a missing file";
  } catch (const LogError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.db"), std::string::npos) << e.what();
  }
  const std::string text = dir.file("notes.db");
  std::ofstream(text) << "not a database\n";
  EXPECT_THROW(run_diff(text, good, false, out), LogError);
  // a recording that holds none of the compared topics
  const std::string empty = dir.file("empty.db");
  {
    LogWriter log(empty);
    log.push(Record{test::log_stream(1, topics::kBodySensors, kRed1.partition()), 1, 2,
                    dds::cdr_encode(test::body_sensors(kRed1, 0))});
    log.close();
  }
  try {
    run_diff(good, empty, false, out);
    ADD_FAILURE() << "no error for a recording without the compared topics";
  } catch (const LogError& e) {
    EXPECT_NE(std::string(e.what()).find("empty.db' holds no joint command"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(run_trail(empty, false, out, out), LogError);
  EXPECT_EQ(out.str(), "");
}

TEST(ReplayTool, DiffAndTrailExitCodes) {
  TempDir dir;
  Match m;
  const std::string a = write(dir, "a.db", m);
  const std::string same = write(dir, "same.db", m);
  m.command = [](qs_msg_JointCommand& c) {
    if (c.tick == 5 && c.robot.team == qs_msg_TEAM_RED) c.head_pan = 0;
    return true;
  };
  const std::string other = write(dir, "other.db", m);
  const std::string replay = test::bin("quadsoccer-replay");
  auto r = test::run_tool({replay, "--diff", a, same});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out.rfind("identical: compared 51 ticks (0..50)", 0), 0u) << r.out;
  r = test::run_tool({replay, "--diff", a, other, "--json"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.out.rfind("{\"result\":\"different\",\"exit_code\":1,", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\"first_difference\":5,"), std::string::npos) << r.out;
  r = test::run_tool({replay, "--diff", a, dir.file("nope.db")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(test::count_lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("nope.db"), std::string::npos) << r.err;
  r = test::run_tool({replay, "--diff", a});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(test::count_lines(r.err), 1u) << r.err;
  r = test::run_tool({replay, "--trail", "--digest", a});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("hash trail digest 0x", 0), 0u) << r.out;
  const auto same_digest = test::run_tool({replay, "--trail", "--digest", same});
  EXPECT_EQ(same_digest.out, r.out);
}
