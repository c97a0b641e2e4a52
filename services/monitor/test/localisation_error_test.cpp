// The localisation error of a recording: statuses matched with the ground truth of their
// tick, in play only, with exact figures on a hand-built log.
#include "common/recording/localisation_error.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/dds/cdr.hpp"
#include "common/dds/convert.hpp"
#include "common/recording/log_writer.hpp"
#include "services/monitor/test/samples.hpp"
#include "services/monitor/test/test_util.hpp"

using namespace qs;
using namespace qs::monitor;
using namespace qs::recording;
using qs::monitor::test::TempDir;
using qs::monitor::test::zeroed;

namespace {

const RobotKey kRed1{Team::kRed, 1};
const RobotKey kBlue2{Team::kBlue, 2};

// Where robot k truly is at tick t: walking along x, heading +x turned by a quarter for blue.
void truth_of(const RobotKey& k, uint32_t t, double& x, double& y, double& yaw) {
  x = -1.0 + 0.001 * t;
  y = k == kRed1 ? 0.3 : -0.4;
  yaw = k == kRed1 ? 0.0 : std::numbers::pi / 2;
}

std::vector<uint8_t> truth_sample(uint32_t tick) {
  std::vector<qs_msg_RobotTruth> robots;
  for (const RobotKey& k : {kRed1, kBlue2}) {
    auto r = zeroed<qs_msg_RobotTruth>();
    r.robot = dds::to_msg(k);
    double x, y, yaw;
    truth_of(k, tick, x, y, yaw);
    r.trunk.position = {x, y, 0.12};
    r.trunk.orientation = {std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)};
    robots.push_back(r);
  }
  auto g = zeroed<qs_msg_GroundTruth>();
  g.tick = tick;
  g.match_time = 0.01 * tick;
  qs_borrow(g.robots, robots.data(), static_cast<uint32_t>(robots.size()));
  return dds::cdr_encode(g);
}

// red/1 is 0.1 m off along y and claims sigma 0.06 (error within 2 sigma); blue/2 is 0.3 m
// off and 0.2 rad, claiming 0.1 (not within); blue/2 reports "not localised" every 4th time.
std::vector<uint8_t> status_sample(const RobotKey& k, uint32_t tick, int n) {
  auto s = zeroed<qs_msg_RobotStatus>();
  s.robot = dds::to_msg(k);
  s.tick = tick;
  double x, y, yaw;
  truth_of(k, tick, x, y, yaw);
  if (k == kRed1) {
    s.pose_estimate = {x, y + 0.1, yaw};
    s.pose_sigma = 0.06f;
  } else {
    s.pose_estimate = {x + 0.3, y, yaw - 0.2};
    s.pose_sigma = n % 4 == 0 ? -1.0f : 0.1f;
  }
  return dds::cdr_encode(s);
}

std::vector<uint8_t> game_sample(uint32_t tick, qs_msg_GamePhase phase) {
  auto g = test::game_state(tick);
  g.phase = phase;
  return dds::cdr_encode(g);
}

// 0 kick-off, 1..499 play, 500..509 half time, 510 kick-off, 511..999 play; truth every
// tick but 700; statuses every 20 ticks from 0.
std::string write_log(const TempDir& dir) {
  const std::string path = dir.file("loc.db");
  LogWriter log(path);
  const auto truth = test::log_stream(1, topics::kGroundTruth, "truth");
  const auto game = test::log_stream(2, topics::kGameState, "game");
  const auto red = test::log_stream(3, topics::kRobotStatus, kRed1.partition());
  const auto blue = test::log_stream(4, topics::kRobotStatus, kBlue2.partition());
  int n = 0;
  for (uint32_t t = 0; t < 1000; ++t) {
    const auto phase = t == 0 || t == 510    ? qs_msg_PHASE_KICKOFF
                       : t >= 500 && t < 510 ? qs_msg_PHASE_HALFTIME
                                             : qs_msg_PHASE_PLAYING;
    log.push({game, t, t, game_sample(t, phase)});
    if (t % 20 == 0) {  // statuses before the truth of their tick, as they may arrive
      log.push({red, t, t, status_sample(kRed1, t, n)});
      log.push({blue, t, t, status_sample(kBlue2, t, n)});
      ++n;
    }
    if (t != 700) log.push({truth, t, t, truth_sample(t)});
  }
  log.push({red, 1000, 1000, {0, 1, 0, 0, 1, 2, 3}});  // corrupt
  log.close();
  return path;
}

}  // namespace

TEST(LocalisationError, MatchesStatusesWithTheTruthOfTheirTickInPlayOnly) {
  TempDir dir;
  const LogReader log(write_log(dir));
  const LocalisationReport r = localisation_error(log);
  // statuses at ticks 0, 20, ..., 980: 50 per robot; not in play: 0 and 500 (and 510 is
  // not a multiple of 20); 700 has no truth
  EXPECT_EQ(r.undecodable, 1u);
  EXPECT_EQ(r.not_playing, 2u * 2);
  EXPECT_EQ(r.unmatched, 2u);
  ASSERT_EQ(r.robots.size(), 2u);
  const PoseErrorStats& red = r.robots[0];
  const PoseErrorStats& blue = r.robots[1];
  EXPECT_EQ(red.robot, "red/1");
  EXPECT_EQ(blue.robot, "blue/2");
  EXPECT_EQ(red.samples, 47u);
  EXPECT_EQ(red.localised, 47u);
  EXPECT_NEAR(red.median_m, 0.1, 1e-9);
  EXPECT_NEAR(red.max_m, 0.1, 1e-9);
  EXPECT_NEAR(red.heading_median_rad, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(red.within_2sigma, 1.0);
  EXPECT_NEAR(red.mean_sigma_m, 0.06, 1e-6);
  EXPECT_EQ(blue.samples, 47u);
  EXPECT_LT(blue.localised, blue.samples);
  EXPECT_GT(blue.localised, blue.samples / 2);
  EXPECT_NEAR(blue.median_m, 0.3, 1e-9);
  EXPECT_NEAR(blue.heading_p90_rad, 0.2, 1e-9);
  EXPECT_DOUBLE_EQ(blue.within_2sigma, 0.0);
  EXPECT_EQ(r.all.samples, 94u);
  EXPECT_NEAR(r.all.median_m, 0.2, 1e-9);  // half 0.1, half 0.3
  EXPECT_NEAR(r.all.p90_m, 0.3, 1e-9);

  const std::string table = format_localisation_report(r);
  EXPECT_NE(table.find("red/1"), std::string::npos);
  EXPECT_NE(table.find("all"), std::string::npos);
}

TEST(LocalisationError, LeavesOutTheSecondsAfterEachKickoff) {
  TempDir dir;
  const LogReader log(write_log(dir));
  // play starts at ticks 1 and 511; 1 s is 100 ticks: statuses at 20..100 and 520..600 go
  const LocalisationReport r = localisation_error(log, 1.0);
  EXPECT_EQ(r.robots[0].samples, 47u - 5 - 5);
}
