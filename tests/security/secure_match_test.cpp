// A secure match (./quadsoccer match --secure DIR) against the same seed without security:
// the same hash trail, tick by tick. Throughout both, an unauthenticated participant in the
// test listens on every partition to every topic; in the secure match it also publishes a
// far-future camera frame into robot/red/2 and a far-future command for red/1 (the rogue
// samples of the bounded-input test). Without security it hears the match; with it, it
// receives 0 samples and the simulator and robots count nothing refused: nothing arrived.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
#include <thread>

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

// The unauthenticated participant: a reader of every topic on "*" (counting what arrives)
// and, when told to inject, the rogue samples written every 100 ms.
class Outsider {
 public:
  explicit Outsider(bool inject) : inject_(inject), thread_([this] { run(); }) {}
  ~Outsider() {
    stop_ = true;
    thread_.join();
  }
  long received() const { return received_; }
  long written() const { return written_; }

 private:
  template <class T>
  struct Listen {
    Listen(const dds::Participant& p, const dds::Subscriber& s, const char* name)
        : topic(p, name), reader(s, topic, not_own(dds::Qos::sensor_stream(16))) {}
    // what it writes itself is not what it hears
    static dds::Qos not_own(dds::Qos q) {
      dds_qset_ignorelocal(q.get(), DDS_IGNORELOCAL_PARTICIPANT);
      return q;
    }
    long take() const {
      return static_cast<long>(reader.take_each([](const T&, const dds_sample_info_t&) {}));
    }
    dds::Topic<T> topic;
    dds::Reader<T> reader;
  };

  void run() {
    dds::DomainConfig cfg;
    cfg.domain_id = test_support::test_domain();
    dds::Participant p(cfg, "sim");  // named like the simulator, as the rogue test's
    dds::Subscriber all(p, {"*"});
    Listen<qs_msg_CameraFrame> camera(p, all, topics::kCameraFrame);
    Listen<qs_msg_BodySensors> sensors(p, all, topics::kBodySensors);
    Listen<qs_msg_JointCommand> commands(p, all, topics::kJointCommand);
    Listen<qs_msg_GameState> game(p, all, topics::kGameState);
    Listen<qs_msg_RefereeEvent> events(p, all, topics::kRefereeEvent);
    Listen<qs_msg_GroundTruth> truth(p, all, topics::kGroundTruth);
    Listen<qs_msg_RobotStatus> status(p, all, topics::kRobotStatus);
    // writers only to inject: the open match sees a listener and nothing more
    std::unique_ptr<Rogue> rogue = inject_ ? std::make_unique<Rogue>(p, camera, commands) : nullptr;
    while (!stop_) {
      received_ += camera.take() + sensors.take() + commands.take() + game.take() + events.take() +
                   truth.take() + status.take();
      if (rogue) inject(rogue->frames, rogue->commands);
      std::this_thread::sleep_for(100ms);
    }
  }

  struct Rogue {
    Rogue(const dds::Participant& p, const Listen<qs_msg_CameraFrame>& camera,
          const Listen<qs_msg_JointCommand>& command)
        : to_red2(p, {RobotKey{Team::kRed, 2}.partition()}),
          to_red1(p, {RobotKey{Team::kRed, 1}.partition()}),
          frames(to_red2, camera.topic, dds::Qos::sensor_stream(2, true)),
          commands(to_red1, command.topic, dds::Qos::command(16)) {}
    dds::Publisher to_red2, to_red1;
    dds::Writer<qs_msg_CameraFrame> frames;
    dds::Writer<qs_msg_JointCommand> commands;
  };

  void inject(const dds::Writer<qs_msg_CameraFrame>& frames,
              const dds::Writer<qs_msg_JointCommand>& commands) {
    std::vector<uint8_t> pixels(176 * 144 * 2, 128);
    frames.write(far_future_frame(RobotKey{Team::kRed, 2}, pixels));
    commands.write(far_future_command(RobotKey{Team::kRed, 1}));
    written_ += 2;
  }

  bool inject_;
  std::atomic<bool> stop_{false};
  std::atomic<long> received_{0}, written_{0};
  std::thread thread_;
};

struct Played {
  int rc = -1;
  std::string output, digest;
  long outsider_received = 0, outsider_written = 0;
  double wall_s = 0;
};

Played play(const std::string& secure_dir) {
  std::vector<std::string> argv = {bin("quadsoccer-launch"),
                                   "--config",
                                   source_path("deploy/matches/default.yaml"),
                                   "--red",
                                   "2",
                                   "--blue",
                                   "1",
                                   "--duration",
                                   "6",
                                   "--seed",
                                   "5",
                                   "--domain",
                                   std::to_string(test_support::test_domain()),
                                   "--no-log",
                                   "--weights-dir",
                                   ""};
  if (!secure_dir.empty()) argv.insert(argv.end(), {"--secure", secure_dir});
  Played out;
  const SummaryFile summary;
  const auto t0 = std::chrono::steady_clock::now();
  {
    ChildProcess launch(secure_dir.empty() ? "launch" : "launch-secure", summary.with(argv));
    Outsider outsider(!secure_dir.empty());
    out.rc = launch.wait(150s);
    out.output = launch.output();
    out.outsider_received = outsider.received();
    out.outsider_written = outsider.written();
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.digest = hash_trail(summary.read());
  return out;
}

TEST(SecureMatch, SameHashTrailAsWithoutSecurityAndAnOutsiderGetsNothingIn) {
  // the files of a 2 v 1 match, made by the fixture test security_files
  const std::string secure_dir = QS_SECURE_TEST_DIR;
  const Played plain = play("");
  ASSERT_EQ(plain.rc, 0) << plain.output;
  const Played secure = play(secure_dir);
  ASSERT_EQ(secure.rc, 0) << secure.output;
  ASSERT_NE(plain.digest, "") << plain.output;
  EXPECT_EQ(secure.digest, plain.digest) << secure.output;
  // the outsider hears an open match (the control) and nothing of a secure one
  EXPECT_GT(plain.outsider_received, 100);
  EXPECT_EQ(secure.outsider_received, 0);
  EXPECT_GT(secure.outsider_written, 20);
  // what it wrote never reached the simulator or red/2: nothing refused, nothing missing
  EXPECT_EQ(capture(secure.output,
                    "red/1: missed ticks [0-9]+, commands accepted [0-9]+, clamped "
                    "[0-9]+, rejected ([0-9]+)"),
            "0")
      << secure.output;
  EXPECT_EQ(capture(secure.output, "robot/red/2: sensor samples [^\\n]*frames refused ([0-9]+)"),
            "0")
      << secure.output;
  std::cout << "hash trail " << plain.digest << " without security, " << secure.digest
            << " with; the outsider received " << plain.outsider_received << " samples of the "
            << "open match and " << secure.outsider_received << " of the secure one, wrote "
            << secure.outsider_written << " samples into it; wall " << plain.wall_s << " s v "
            << secure.wall_s << " s\n";
}

}  // namespace
