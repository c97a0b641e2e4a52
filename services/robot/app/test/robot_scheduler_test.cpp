// The robot scheduler's parts that need no process: the one-slot mailbox between its
// threads and the watchdog that says when a loop stalls.
#include "services/robot/app/robot_scheduler.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "common/util/clock.hpp"

namespace qs::robot {
namespace {

using namespace std::chrono_literals;

TEST(RobotMailbox, TheReaderGetsTheNewestValueOnce) {
  Mailbox<int> box;
  EXPECT_FALSE(box.take().has_value());
  box.put(1);
  box.put(2);  // replaces 1, which was never taken
  EXPECT_EQ(box.take(), 2);
  EXPECT_FALSE(box.take().has_value());
}

TEST(RobotMailbox, WaitTakeWakesForAValuePutByAnotherThread) {
  Mailbox<int> box;
  std::thread writer([&] {
    std::this_thread::sleep_for(20ms);
    box.put(7);
  });
  const uint64_t t0 = steady_ns();
  const auto v = box.wait_take(5s);
  writer.join();
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(*v, 7);
  EXPECT_LT(steady_ns() - t0, 2'000'000'000ull);  // woken, not timed out
}

TEST(RobotMailbox, WaitTakeTimesOutEmptyAndCloseStopsWaiting) {
  Mailbox<int> box;
  EXPECT_FALSE(box.wait_take(10ms).has_value());
  std::thread closer([&] {
    std::this_thread::sleep_for(20ms);
    box.close();
  });
  const uint64_t t0 = steady_ns();
  EXPECT_FALSE(box.wait_take(5s).has_value());
  closer.join();
  EXPECT_LT(steady_ns() - t0, 2'000'000'000ull);
  const uint64_t t1 = steady_ns();
  EXPECT_FALSE(box.wait_take(5s).has_value());  // closed: returns at once
  EXPECT_LT(steady_ns() - t1, 1'000'000'000ull);
}

constexpr uint64_t kMs = 1'000'000;

TEST(RobotWatchdog, SaysASilentBodyOnceUntilItRecovers) {
  Watchdog w;
  const uint64_t t = 10'000 * kMs;
  EXPECT_FALSE(w.check(t, t - 900 * kMs, t).body_silent);
  EXPECT_TRUE(w.check(t, t - 1100 * kMs, t).body_silent);
  EXPECT_FALSE(w.check(t + 500 * kMs, t - 1100 * kMs, t).body_silent);  // said already
  EXPECT_FALSE(w.check(t + 600 * kMs, t + 550 * kMs, t).body_silent);   // recovered (50 ms)
  EXPECT_TRUE(w.check(t + 2000 * kMs, t + 550 * kMs, t + 2000 * kMs).body_silent);  // stalls again
}

TEST(RobotWatchdog, SaysSilentVisionOnlyWhileTheBodyRuns) {
  Watchdog w;
  const uint64_t t = 10'000 * kMs;
  // vision silent 3 s but the body silent too (simulator paused): no vision warning
  EXPECT_FALSE(w.check(t, t - 3000 * kMs, t - 3000 * kMs).vision_silent);
  // the body runs: now it is vision's fault, said once
  EXPECT_TRUE(w.check(t, t - 10 * kMs, t - 3000 * kMs).vision_silent);
  EXPECT_FALSE(w.check(t + 100 * kMs, t + 90 * kMs, t - 3000 * kMs).vision_silent);
  // a frame within 200 ms re-arms it
  EXPECT_FALSE(w.check(t + 200 * kMs, t + 190 * kMs, t + 100 * kMs).vision_silent);
  EXPECT_TRUE(w.check(t + 2400 * kMs, t + 2390 * kMs, t + 100 * kMs).vision_silent);
}

TEST(RobotWatchdog, ProgressStampedAfterNowIsNoStall) {
  // the locomotion thread may stamp its progress between the monitor reading the clock and
  // reading the stamp: that is progress, not an age of 2^64 ns
  Watchdog w;
  const uint64_t t = 10'000 * kMs;
  const Watchdog::Warnings r = w.check(t, t + 1 * kMs, t + 1 * kMs);
  EXPECT_FALSE(r.body_silent);
  EXPECT_FALSE(r.vision_silent);
}

}  // namespace
}  // namespace qs::robot
