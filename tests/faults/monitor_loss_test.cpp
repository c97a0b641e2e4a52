// A monitor lost during the match is loud at once: the launcher announces it on stderr and
// the progress line with the match time and tick, and exits 3. By default the match stops
// (every process stopped); with --on-monitor-loss continue it is played to its end
// unrecorded, and the end says the recording is incomplete.
#include <gtest/gtest.h>
#include <signal.h>

#include <thread>

#include "tests/integration/harness.hpp"

using namespace qs::itest;
using namespace std::chrono_literals;

namespace {

struct Loss {
  std::string output;
  double announced_after_s = -1;  // SIGKILL to the announcement in the launcher's output
  std::vector<pid_t> children;    // the launcher's children when the monitor was killed
};

// Plays `match` with a recording, SIGKILLs the monitor 1 s after kick-off and waits for the
// launcher's announcement; `launch` is left running.
Loss kill_monitor_mid_match(ChildProcess& launch) {
  Loss l;
  EXPECT_TRUE(eventually(
      [&] { return launch.output().find("every process ready") != std::string::npos; }, 60s))
      << launch.output();
  std::this_thread::sleep_for(1s);
  const pid_t monitor = child_with(launch.pid(), "quadsoccer-monitor");
  EXPECT_GT(monitor, 0) << launch.output();
  if (monitor <= 0) return l;
  l.children = children_of(launch.pid());
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(kill(monitor, SIGKILL), 0);
  while (launch.output().find("monitor lost at t ") == std::string::npos &&
         std::chrono::steady_clock::now() - t0 < 10s)
    std::this_thread::sleep_for(5ms);
  l.announced_after_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return l;
}

std::string log_path(const std::string& name) {
  return "/tmp/qs-fault-" + std::to_string(getpid()) + "-" + name + ".db";
}

}  // namespace

TEST(MonitorLoss, ByDefaultTheMatchStopsAtOnceWithExit3) {
  const std::string match = write_match("loss_stop", 1, 1, 60, 1);
  const std::string log = log_path("stop");
  ChildProcess launch("launch", {bin("quadsoccer-launch"), "--config", match, "--log", log});
  const Loss l = kill_monitor_mid_match(launch);
  EXPECT_LT(l.announced_after_s, 1.0) << l.output;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(launch.wait(30s), 3) << launch.output();
  const double stop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string out = launch.output();
  EXPECT_NE(out.find("quadsoccer match: monitor lost at t "), std::string::npos) << out;
  EXPECT_NE(out.find("(killed by signal Killed): the recording " + log +
                     " ends there; stopping the match"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("MONITOR LOST at t "), std::string::npos) << out;  // the progress line
  EXPECT_NE(out.find("(stopped: the monitor was lost)"), std::string::npos) << out;
  EXPECT_NE(out.find("the recording is incomplete: the monitor was lost at t "), std::string::npos)
      << out;
  for (const pid_t c : l.children) EXPECT_FALSE(process_running(c)) << c << " still runs";
  std::printf("monitor SIGKILL: announced after %.3f s, launcher exit 3 %.2f s later\n",
              l.announced_after_s, stop_s);
  std::remove(log.c_str());
  std::remove((log + "-wal").c_str());
  std::remove((log + "-shm").c_str());
}

TEST(MonitorLoss, WithContinueTheMatchIsPlayedToItsEndUnrecorded) {
  const std::string match = write_match("loss_continue", 1, 1, 20, 1);
  const std::string log = log_path("continue");
  ChildProcess launch("launch", {bin("quadsoccer-launch"), "--config", match, "--log", log,
                                 "--on-monitor-loss", "continue"});
  const Loss l = kill_monitor_mid_match(launch);
  EXPECT_LT(l.announced_after_s, 1.0) << l.output;
  EXPECT_EQ(launch.wait(90s), 3) << launch.output();
  const std::string out = launch.output();
  EXPECT_NE(out.find("ends there; playing on unrecorded (--on-monitor-loss continue)"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("sim: finished: "), std::string::npos) << out;
  EXPECT_NE(out.find("final: red 0 : 0 blue after 20"), std::string::npos) << out;
  EXPECT_NE(out.find("the recording is incomplete: the monitor was lost at t "), std::string::npos)
      << out;
  // figures from the recording, if any, say that it is truncated
  for (size_t at = out.find("localisation error p50"); at != std::string::npos;
       at = out.find("localisation error p50", at + 1))
    EXPECT_NE(out.substr(at, out.find('\n', at) - at).find("from a truncated recording"),
              std::string::npos)
        << out;
  std::remove(log.c_str());
  std::remove((log + "-wal").c_str());
  std::remove((log + "-shm").c_str());
}
