// Bounded inputs: a rogue participant on the match's domain, named like
// the simulator, publishes one camera frame numbered 1000000 into robot/red/2 and one joint
// command for red/1 with a far-future tick. Both are refused and counted; the match keeps
// its pace and every robot's play is unchanged: the same hash trail as without them.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <regex>
#include <thread>
#include <vector>

#include "common/dds/convert.hpp"
#include "common/dds/types.hpp"
#include "common/testing/test_domain.hpp"
#include "common/util/robot_id.hpp"
#include "tests/faults/rogue_samples.hpp"
#include "tests/integration/harness.hpp"

using namespace qs;
using namespace qs::itest;
using namespace std::chrono_literals;

namespace {

std::vector<std::string> launch_args() {
  return {bin("quadsoccer-launch"),
          "--config",
          source_path("deploy/matches/default.yaml"),
          "--red",
          "2",
          "--blue",
          "1",
          "--duration",
          "6",
          "--seed",
          "3",
          "--domain",
          std::to_string(test_support::test_domain()),
          "--no-log",
          "--weights-dir",
          ""};
}

struct Played {
  std::string output;
  std::string digest;  // the launcher's summary: the simulator's hash trail, "0x... over N ticks"
  int rc = -1;
  double wall_s = 0;
};

// The rogue: a participant named "sim" writing where only the simulator should.
void publish_rogue_samples() {
  dds::DomainConfig cfg;
  cfg.domain_id = test_support::test_domain();
  dds::Participant p(cfg, "sim");
  dds::Topic<qs_msg_CameraFrame> camera_topic(p, topics::kCameraFrame);
  dds::Topic<qs_msg_JointCommand> command_topic(p, topics::kJointCommand);
  const RobotKey red2{Team::kRed, 2}, red1{Team::kRed, 1};
  dds::Publisher to_red2(p, {red2.partition()}), to_red1(p, {red1.partition()});
  dds::Writer<qs_msg_CameraFrame> camera(to_red2, camera_topic, dds::Qos::sensor_stream(2, true));
  dds::Writer<qs_msg_JointCommand> command(to_red1, command_topic, dds::Qos::command(16));
  ASSERT_TRUE(camera.wait_for_readers(1, 10s));
  ASSERT_TRUE(command.wait_for_readers(1, 10s));

  // an orange blob filling the image: a "ball" right in front of red/2
  std::vector<uint8_t> pixels(176 * 144 * 2);
  for (size_t i = 0; i < pixels.size(); i += 4) {
    pixels[i] = 150;      // Y0
    pixels[i + 1] = 60;   // U
    pixels[i + 2] = 150;  // Y1
    pixels[i + 3] = 220;  // V
  }
  camera.write(far_future_frame(red2, pixels));
  command.write(far_future_command(red1));
  // stay until both are delivered
  EXPECT_TRUE(camera.wait_for_acks(5000ms));
  EXPECT_TRUE(command.wait_for_acks(5000ms));
}

Played play(bool rogue) {
  Played out;
  const auto t0 = std::chrono::steady_clock::now();
  const SummaryFile summary;
  ChildProcess launch("launch" + std::string(rogue ? "-rogue" : ""), summary.with(launch_args()));
  if (rogue) {
    EXPECT_TRUE(
        eventually([&] { return launch.output().find("kick-off") != std::string::npos; }, 60s))
        << launch.output();
    std::this_thread::sleep_for(500ms);
    publish_rogue_samples();
  }
  out.rc = launch.wait(120s);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.output = launch.output();
  out.digest = hash_trail(summary.read());
  return out;
}

}  // namespace

TEST(RogueSamples, AFarFutureFrameAndCommandAreRefusedCountedAndChangeNothing) {
  const Played clean = play(false);
  ASSERT_EQ(clean.rc, 0) << clean.output;
  const Played attacked = play(true);
  ASSERT_EQ(attacked.rc, 0) << attacked.output;
  ASSERT_NE(clean.digest, "") << clean.output;
  // every robot's play unchanged: the world took the same course, tick by tick
  EXPECT_EQ(attacked.digest, clean.digest) << attacked.output;
  // refused and counted where they arrived
  EXPECT_EQ(
      capture(
          attacked.output,
          "red/1: missed ticks [0-9]+, commands accepted [0-9]+, clamped [0-9]+, rejected [0-9]+ "
          "\\(stale [0-9]+, future ([0-9]+)"),
      "1")
      << attacked.output;
  EXPECT_EQ(capture(attacked.output, "robot/red/2: sensor samples [^\\n]*frames refused ([0-9]+)"),
            "1")
      << attacked.output;
  EXPECT_EQ(capture(attacked.output, "robot/red/2: sensor samples [^\\n]*missing frames ([0-9]+)"),
            "0")
      << attacked.output;
  // the pace holds (before the bound, one such frame cut the match to 3.6 ticks/s)
  EXPECT_LT(attacked.wall_s, 2 * clean.wall_s + 3)
      << "clean " << clean.wall_s << " s, attacked " << attacked.wall_s << " s";
  std::cout << "clean match " << clean.wall_s << " s wall, with the rogue samples "
            << attacked.wall_s << " s\n";
}
