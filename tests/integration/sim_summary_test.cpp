// quadsoccer-sim --summary FILE: the end-of-run JSON of a real 1 v 1 lockstep match agrees
// with what the simulator printed and with the match that was played.
#include <gtest/gtest.h>
#include <unistd.h>

#include <memory>
#include <regex>

#include "common/util/run_summary.hpp"
#include "tests/integration/harness.hpp"

using namespace qs::itest;
using namespace std::chrono_literals;

namespace {

std::string printed(const std::string& out, const std::string& pattern) {
  std::smatch m;
  return std::regex_search(out, m, std::regex(pattern)) ? m[1].str() : "";
}

}  // namespace

TEST(SimSummary, AMatchWritesItsSummaryAndItAgreesWithThePrintedReport) {
  const std::string match = write_match("summary", 1, 1, 2, 5, "timing:\n  tick_deadline: 10\n");
  const std::string file = "/tmp/qs-sim-summary-" + std::to_string(getpid()) + ".json";
  std::remove(file.c_str());
  ChildProcess sim("sim", {bin("quadsoccer-sim"), "--match", match, "--summary", file});
  ChildProcess red("red1",
                   {bin("quadsoccer-robot"), "--team", "red", "--number", "1", "--match", match});
  ChildProcess blue("blue1",
                    {bin("quadsoccer-robot"), "--team", "blue", "--number", "1", "--match", match});
  ASSERT_EQ(sim.wait(120s), 0) << sim.output();
  EXPECT_EQ(red.wait(10s), 0) << red.output();
  EXPECT_EQ(blue.wait(10s), 0) << blue.output();
  const std::string out = sim.output();
  const nlohmann::json s = qs::util::read_run_summary(file);
  EXPECT_EQ(s.at("program"), "quadsoccer-sim");
  EXPECT_EQ(s.at("exit_code"), 0);
  const std::string digest = printed(out, "hash trail digest (0x[0-9a-f]{16}) over");
  ASSERT_FALSE(digest.empty()) << out;
  EXPECT_EQ(s.at("hash_trail_digest"), digest);
  EXPECT_EQ(s.at("final_world_hash"), printed(out, "final world hash (0x[0-9a-f]{16})"));
  EXPECT_EQ(std::to_string(s.at("ticks").get<uint64_t>()), printed(out, "over ([0-9]+) ticks"));
  // 2 s of play plus the kick-off pause: more than 200 ticks of 10 ms
  EXPECT_GT(s.at("ticks").get<uint64_t>(), 200u);
  EXPECT_EQ(s.at("score").at("red").get<int>(), std::stoi(printed(out, "score red ([0-9]+) :")));
  EXPECT_EQ(s.at("score").at("blue").get<int>(), std::stoi(printed(out, ": ([0-9]+) blue")));
  EXPECT_EQ(s.at("lockstep_deadline_misses"), 0);
  EXPECT_TRUE(s.at("robots_lost").empty());
  EXPECT_GT(s.at("wall_s").get<double>(), 0);
  EXPECT_NEAR(s.at("real_time_factor").get<double>(),
              s.at("simulated_s").get<double>() / s.at("wall_s").get<double>(), 1e-9);
  ASSERT_EQ(s.at("robots").size(), 2u);
  for (const auto& r : s.at("robots")) {
    SCOPED_TRACE(r.dump());
    EXPECT_EQ(r.at("missed_ticks"), 0);
    EXPECT_EQ(r.at("accepted").get<uint64_t>(), s.at("ticks").get<uint64_t>())
        << "one command per tick";
    for (const char* why : {"stale", "future", "non_finite", "foreign"})
      EXPECT_EQ(r.at("rejected").at(why), 0) << why;
    EXPECT_FALSE(r.at("lost").get<bool>());
  }
  EXPECT_EQ(s.at("robots")[0].at("robot"), "red/1");
  EXPECT_EQ(s.at("robots")[1].at("robot"), "blue/1");
  std::remove(file.c_str());
}
