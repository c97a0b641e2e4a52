// One seed, one match: seeded lockstep matches of the default 3 v 3 give one
// per-tick hash trail (the simulator's digest of every tick's world hash) alone, side by
// side with another match, with an extra reader on every topic (a second monitor) and with
// both cores loaded. The phase changes (kick-off, half-time, second kick-off) are where a
// robot acting on "the newest game state" used to diverge.
//
// The default suite plays short matches; the label "long" plays the 20 runs of one seed.
#include <gtest/gtest.h>

#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "common/testing/test_domain.hpp"
#include "tests/integration/harness.hpp"

using namespace qs::itest;
using namespace std::chrono_literals;

namespace {

struct Outcome {
  int rc = -1;
  std::string digest;  // "0x... over N ticks"
  std::string output;
};

// Which disturbances a run gets.
struct Setting {
  bool extra_reader = false;  // a second monitor: a reader on every topic of every partition
  bool load = false;          // two busy loops, one per core
};

class Match {
 public:
  Match(uint64_t seed, double duration, uint32_t domain, Setting setting) {
    const std::string d = std::to_string(domain);
    if (setting.load)
      for (int i = 0; i < 2; ++i)
        hogs_.push_back(std::make_unique<ChildProcess>(
            "hog" + std::to_string(i) + "-" + d,
            std::vector<std::string>{"/bin/sh", "-c", "while :; do :; done"}));
    if (setting.extra_reader)
      reader_ = std::make_unique<ChildProcess>(
          "reader-" + d,
          std::vector<std::string>{bin("quadsoccer-monitor"), "--log",
                                   "/tmp/qs-det-" + std::to_string(getpid()) + "-" + d + ".db",
                                   "--domain", d, "--camera-every", "1"});
    launch_ = std::make_unique<ChildProcess>(
        "launch-" + d, summary_.with({bin("quadsoccer-launch"), "--config",
                                      source_path("deploy/matches/default.yaml"), "--seed",
                                      std::to_string(seed), "--duration", std::to_string(duration),
                                      "--domain", d, "--no-log", "--weights-dir", ""}));
  }
  Outcome finish() {
    Outcome o;
    o.rc = launch_->wait(300s);
    o.output = launch_->output();
    o.digest = hash_trail(summary_.read());
    return o;
  }

 private:
  SummaryFile summary_;
  std::vector<std::unique_ptr<ChildProcess>> hogs_;
  std::unique_ptr<ChildProcess> reader_;
  std::unique_ptr<ChildProcess> launch_;
};

Outcome play(uint64_t seed, double duration, Setting setting = {}) {
  Match m(seed, duration, qs::test_support::another_test_domain(), setting);
  return m.finish();
}

// Two matches of one seed at once, each on its own domain.
std::pair<Outcome, Outcome> play_side_by_side(uint64_t seed, double duration) {
  Match a(seed, duration, qs::test_support::another_test_domain(), {});
  Match b(seed, duration, qs::test_support::another_test_domain(), {});
  Outcome oa = a.finish();
  return {oa, b.finish()};
}

size_t count(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// A clean run: no process missed a sample in time (which the processes would announce as
// making the course timing-dependent).
void expect_clean(const Outcome& o, const std::string& what) {
  EXPECT_EQ(o.rc, 0) << what << "\n" << o.output;
  ASSERT_NE(o.digest, "") << what << "\n" << o.output;
  EXPECT_NE(o.output.find("lockstep deadline misses 0 "), std::string::npos) << what << "\n"
                                                                             << o.output;
  EXPECT_EQ(count(o.output, "missing frames 0, late game states 0,"), 6u) << what << "\n"
                                                                          << o.output;
  EXPECT_EQ(o.output.find("no longer follows from its seed"), std::string::npos) << what << "\n"
                                                                                 << o.output;
}

}  // namespace

#ifndef QS_LONG_CHECKS
// 8 s: kick-off, half-time at 4 s, the half-time break and the second kick-off.
TEST(OneSeedOneMatch, PlainLoadedWithAnExtraReaderAndSideBySideGiveOneHashTrail) {
  const uint64_t seed = 11;
  const double duration = 8;
  const Outcome plain = play(seed, duration);
  expect_clean(plain, "plain");
  const Outcome disturbed = play(seed, duration, {.extra_reader = true, .load = true});
  expect_clean(disturbed, "extra reader and load");
  const auto [a, b] = play_side_by_side(seed, duration);
  expect_clean(a, "side by side, first");
  expect_clean(b, "side by side, second");
  EXPECT_EQ(disturbed.digest, plain.digest);
  EXPECT_EQ(a.digest, plain.digest);
  EXPECT_EQ(b.digest, plain.digest);
  // the trail is a property of the seed, not a constant
  const Outcome other = play(seed + 1, duration);
  expect_clean(other, "other seed");
  EXPECT_NE(other.digest, plain.digest);
}

#else
// The acceptance check: 20 runs of seed 11 for 30 s (14 alone, 2 pairs side by side, one
// with an extra reader on every topic, one with that reader and both cores loaded).
TEST(OneSeedOneMatchLong, TwentyRunsOfOneSeedGiveOneHashTrail) {
  const uint64_t seed = 11;
  const double duration = 30;
  std::vector<Outcome> runs;
  for (int i = 0; i < 14; ++i) runs.push_back(play(seed, duration));
  for (int i = 0; i < 2; ++i) {
    auto [a, b] = play_side_by_side(seed, duration);
    runs.push_back(a);
    runs.push_back(b);
  }
  runs.push_back(play(seed, duration, {.extra_reader = true, .load = false}));
  runs.push_back(play(seed, duration, {.extra_reader = true, .load = true}));
  std::set<std::string> digests;
  for (size_t i = 0; i < runs.size(); ++i) {
    expect_clean(runs[i], "run " + std::to_string(i + 1));
    digests.insert(runs[i].digest);
    std::cout << "run " << i + 1 << ": hash trail digest " << runs[i].digest << "\n";
  }
  EXPECT_EQ(runs.size(), 20u);
  EXPECT_EQ(digests.size(), 1u) << "distinct hash trails in 20 runs of one seed";
  if (digests.size() > 1)
    for (size_t i = 0; i < runs.size(); ++i)
      if (runs[i].digest != runs[0].digest)
        std::cout << "run " << i + 1 << " differs from run 1; its output:\n"
                  << runs[i].output << "\n";
}
#endif
