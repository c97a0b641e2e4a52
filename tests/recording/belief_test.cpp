// Beliefs on the wire, end to end, on the recording of a real match (the fixture
// recorded_match: the launcher, the simulator, the robots' own programs and the monitor):
// every robot published its belief with its status, the monitor recorded it, and what a
// robot believed about the ball while it saw it agrees with the ball's ground truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "common/dds/cdr.hpp"
#include "common/dds/types.hpp"
#include "common/recording/log_reader.hpp"
#include "common/util/stats.hpp"
#include "tests/recording/recorded_match.hpp"

using namespace qs;

namespace {

struct BallTruth {
  double x = 0, y = 0;
};

double median(const std::vector<double>& v) { return v.empty() ? NAN : median_of(v); }

}  // namespace

TEST(RobotBelief, RobotsPublishWhatTheyBelieveAndTheMonitorRecordsIt) {
  const recording::LogReader reader(rectest::recorded_match_path());
  std::map<uint32_t, BallTruth> truth;  // by tick
  std::map<std::string, int> beliefs;   // per partition
  std::vector<double> seen_errors, seen_ages;
  int seen = 0, unknown_with_values = 0;
  std::map<int64_t, recording::Stream> stream_of;
  for (const auto& s : reader.streams()) stream_of[s.id] = s;
  reader.for_each_of(
      {topics::kGroundTruth, topics::kRobotBelief}, [&](const recording::LoggedSample& s) {
        const recording::Stream& stream = stream_of[s.stream];
        if (stream.topic == topics::kGroundTruth) {
          dds::Decoded<qs_msg_GroundTruth> gt;
          if (gt.decode(s.cdr, s.size))
            truth[gt->tick] = {gt->ball.position.x, gt->ball.position.y};
          return true;
        }
        dds::Decoded<qs_msg_RobotBelief> b;
        EXPECT_TRUE(b.decode(s.cdr, s.size));
        ++beliefs[stream.partition];
        EXPECT_TRUE(std::isfinite(b->pose_sigma) && b->pose_sigma > 0) << b->pose_sigma;
        EXPECT_TRUE(std::isfinite(b->heading_sigma) && b->heading_sigma > 0);
        EXPECT_LE(b->players._length, 16u);
        if (!b->ball.known) {
          unknown_with_values += b->ball.x != 0 || b->ball.seen;
          return true;
        }
        EXPECT_TRUE(std::isfinite(b->ball.sigma) && b->ball.sigma > 0) << b->ball.sigma;
        EXPECT_GE(b->ball.age, 0.0f);
        if (!b->ball.seen) return true;
        ++seen;
        seen_ages.push_back(b->ball.age);
        // the ground truth of the tick before the belief's (the sensors it acted on)
        const auto t = truth.find(b->tick == 0 ? 0 : b->tick - 1);
        if (t != truth.end())
          seen_errors.push_back(std::hypot(b->ball.x - t->second.x, b->ball.y - t->second.y));
        return true;
      });
  // every robot's belief recorded in its own partition, about one per 200 ms of the match
  for (const char* p : {"robot/red/1", "robot/red/2", "robot/blue/1"})
    EXPECT_GE(beliefs[p], 30) << p;
  EXPECT_EQ(beliefs.size(), 3u);
  EXPECT_EQ(unknown_with_values, 0);
  // the robots saw the ball, and where they saw it is where it was
  ASSERT_GE(seen, 10);
  ASSERT_GE(seen_errors.size(), 10u);
  EXPECT_LT(median(seen_errors), 0.3) << "median field error of the believed ball";
  EXPECT_LT(median(seen_ages), 0.2) << "a ball seen now was last seen within a few frames";
}
