// The robot's DDS edge in lockstep: act() for tick k must see exactly the simulator's game
// state and referee events for tick k, however the samples of the different topics race.
// A real Cyclone participant plays the simulator on this test's own domain.
#include "services/robot/app/robot_node.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <thread>
#include <vector>

#include "common/dds/convert.hpp"
#include "common/dds/types.hpp"
#include "common/testing/test_domain.hpp"
#include "services/robot/app/onboard_program.hpp"
#include "services/robot/app/robot_scheduler.hpp"

using namespace qs;
using namespace std::chrono_literals;

namespace {

dds::DomainConfig cfg() {
  dds::DomainConfig c;
  c.domain_id = test_support::test_domain();
  return c;
}

// The simulator's side of one robot: game state, events and the robot's sensors.
struct FakeSim {
  explicit FakeSim(const RobotKey& key)
      : p(cfg(), "sim"),
        game_topic(p, topics::kGameState),
        event_topic(p, topics::kRefereeEvent),
        sensors_topic(p, topics::kBodySensors),
        game_pub(p, {topics::kGamePartition}),
        robot_pub(p, {key.partition()}),
        game(game_pub, game_topic, dds::Qos::state(1)),
        events(game_pub, event_topic, dds::Qos::events(64)),
        sensors(robot_pub, sensors_topic, dds::Qos::sensor_stream(4, true)),
        key_(key) {}

  void state(uint32_t tick, qs_msg_GamePhase phase, uint64_t event_seq) {
    qs_msg_GameState g;
    std::memset(&g, 0, sizeof g);
    g.tick = tick;
    g.phase = phase;
    g.clock = qs_msg_CLOCK_MODE_LOCKSTEP;
    g.event_seq = event_seq;
    game.write(g);
  }
  void event(uint64_t seq, uint32_t tick) {
    qs_msg_RefereeEvent e;
    std::memset(&e, 0, sizeof e);
    e.seq = seq;
    e.tick = tick;
    e.kind = qs_msg_EVENT_BALL_TOUCHED;
    events.write(e);
  }
  void sense(uint32_t tick) {
    qs_msg_BodySensors s;
    std::memset(&s, 0, sizeof s);
    s.robot = dds::to_msg(key_);
    s.tick = tick;
    sensors.write(s);
  }

  dds::Participant p;
  dds::Topic<qs_msg_GameState> game_topic;
  dds::Topic<qs_msg_RefereeEvent> event_topic;
  dds::Topic<qs_msg_BodySensors> sensors_topic;
  dds::Publisher game_pub, robot_pub;
  dds::Writer<qs_msg_GameState> game;
  dds::Writer<qs_msg_RefereeEvent> events;
  dds::Writer<qs_msg_BodySensors> sensors;
  RobotKey key_;
};

// The robot's node joined through the fake simulator's INITIAL state, its lockstep
// streams open and matched.
void join(FakeSim& sim, robot::RobotNode& node) {
  sim.state(0, qs_msg_PHASE_INITIAL, 0);
  ASSERT_TRUE(node.wait_for_game().has_value());
  node.open_streams(true);
  ASSERT_TRUE(sim.sensors.wait_for_readers(1, 5s));
}

}  // namespace

TEST(RobotNodeLockstep, ActsOnTheStateOfItsTickAndEveryEventItCountsInSeqOrder) {
  const RobotKey key{Team::kRed, 1};
  FakeSim sim(key);
  robot::RobotNode node(cfg(), key);
  ASSERT_NO_FATAL_FAILURE(join(sim, node));

  std::vector<uint64_t> delivered;
  auto on_event = [&](const qs_msg_RefereeEvent& e) { delivered.push_back(e.seq); };
  // tick 0: the INITIAL state is the state of tick 0
  sim.sense(0);
  qs_msg_BodySensors s;
  ASSERT_TRUE(node.next_sensors(s, 2s));
  ASSERT_TRUE(node.sync_game(s.tick, 2s, on_event));
  EXPECT_EQ(node.game().phase, qs_msg_PHASE_INITIAL);
  EXPECT_TRUE(delivered.empty());

  // tick 1: its sensors come first, the state later, and the last event it counts later still
  sim.sense(1);
  sim.event(2, 0);
  sim.event(1, 0);
  std::thread late([&] {
    std::this_thread::sleep_for(200ms);
    sim.state(1, qs_msg_PHASE_PLAYING, 3);
    std::this_thread::sleep_for(200ms);
    sim.event(3, 0);
  });
  ASSERT_TRUE(node.next_sensors(s, 2s));
  EXPECT_EQ(s.tick, 1u);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(node.sync_game(s.tick, 5s, on_event));
  late.join();
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 350ms)
      << "acted before the last event of the tick arrived";
  EXPECT_EQ(node.game().phase, qs_msg_PHASE_PLAYING);
  EXPECT_EQ(node.game().tick, 1u);
  EXPECT_EQ(delivered, (std::vector<uint64_t>{1, 2, 3}));

  // an event of a later tick (not yet counted by the state) waits for its tick
  sim.event(4, 1);
  std::this_thread::sleep_for(100ms);
  sim.sense(2);
  ASSERT_TRUE(node.next_sensors(s, 2s));
  EXPECT_FALSE(node.sync_game(s.tick, 300ms, on_event));  // the state of tick 2 never came
  EXPECT_EQ(node.late_game_states(), 1u);
  EXPECT_EQ(delivered.size(), 3u) << "an event was delivered before the state counting it";
  sim.state(3, qs_msg_PHASE_PLAYING, 4);
  sim.sense(3);
  ASSERT_TRUE(node.next_sensors(s, 2s));
  EXPECT_TRUE(node.sync_game(s.tick, 2s, on_event));
  EXPECT_EQ(delivered, (std::vector<uint64_t>{1, 2, 3, 4}));
}

TEST(RobotNodeLockstep, ATickIsAnsweredOnceEvenWhenItsSensorsArriveTwice) {
  const RobotKey key{Team::kBlue, 2};
  FakeSim sim(key);
  robot::RobotNode node(cfg(), key);
  ASSERT_NO_FATAL_FAILURE(join(sim, node));
  sim.sense(5);
  sim.sense(5);  // written again for a reader that matched late
  sim.sense(6);
  qs_msg_BodySensors s;
  ASSERT_TRUE(node.next_sensors(s, 2s));
  EXPECT_EQ(s.tick, 5u);
  ASSERT_TRUE(node.next_sensors(s, 2s));
  EXPECT_EQ(s.tick, 6u);
  EXPECT_FALSE(node.next_sensors(s, 200ms));
  EXPECT_EQ(node.repeated_sensors(), 1u);
}

// A restarted robot: the events before it joined (kept for late joiners) are history.
TEST(RobotNodeLockstep, ARobotJoiningMidMatchDoesNotReplayEarlierEvents) {
  const RobotKey key{Team::kRed, 3};
  FakeSim sim(key);
  sim.event(1, 0);
  sim.event(2, 10);
  sim.state(11, qs_msg_PHASE_PLAYING, 2);
  robot::RobotNode node(cfg(), key);
  ASSERT_TRUE(node.wait_for_game().has_value());
  node.open_streams(true);
  ASSERT_TRUE(sim.sensors.wait_for_readers(1, 5s));
  std::vector<uint64_t> delivered;
  auto on_event = [&](const qs_msg_RefereeEvent& e) { delivered.push_back(e.seq); };
  sim.event(3, 11);
  sim.state(12, qs_msg_PHASE_PLAYING, 3);
  sim.sense(12);
  qs_msg_BodySensors s;
  ASSERT_TRUE(node.next_sensors(s, 2s));
  EXPECT_TRUE(node.sync_game(s.tick, 2s, on_event));
  EXPECT_EQ(delivered, (std::vector<uint64_t>{3}));
}

// A camera frame is handed out with the head angles of the sensors that announced it (the
// tick it was taken at), so see() reads it with the head's pose of that tick.
TEST(RobotNodeLockstep, AFrameCarriesTheHeadAnglesOfTheSensorsThatAnnouncedIt) {
  const RobotKey key{Team::kRed, 4};
  FakeSim sim(key);
  dds::Topic<qs_msg_CameraFrame> camera_topic(sim.p, topics::kCameraFrame);
  dds::Writer<qs_msg_CameraFrame> camera(sim.robot_pub, camera_topic,
                                         dds::Qos::sensor_stream(2, true));
  robot::RobotNode node(cfg(), key);
  ASSERT_NO_FATAL_FAILURE(join(sim, node));
  ASSERT_TRUE(camera.wait_for_readers(1, 5s));
  qs_msg_CameraFrame f;
  std::memset(&f, 0, sizeof f);
  f.robot = dds::to_msg(key);
  f.frame = 1;
  f.tick = 7;
  camera.write(f);
  qs_msg_BodySensors s;
  std::memset(&s, 0, sizeof s);
  s.robot = dds::to_msg(key);
  s.tick = 7;
  s.head_pan = 0.25f;
  s.head_tilt = -0.5f;
  s.camera_frame = 1;
  sim.sensors.write(s);
  qs_msg_BodySensors got;
  ASSERT_TRUE(node.next_sensors(got, 2s));
  robot::CameraImage image;
  ASSERT_TRUE(node.wait_frame(got.camera_frame, image, 2s));
  EXPECT_TRUE(image.head_known);
  EXPECT_FLOAT_EQ(static_cast<float>(image.head_pan), 0.25f);
  EXPECT_FLOAT_EQ(static_cast<float>(image.head_tilt), -0.5f);
}

// The lockstep loop of a whole robot (RobotScheduler with the standing program): the command
// of a tick whose sensors announce a frame goes out before that frame has come; the frame is
// then seen and reported before the next tick's command.
TEST(RobotSchedulerLockstep, ATicksCommandDoesNotWaitForTheFrameItAnnounces) {
  const RobotKey key{Team::kRed, 5};
  FakeSim sim(key);
  dds::Topic<qs_msg_CameraFrame> camera_topic(sim.p, topics::kCameraFrame);
  dds::Topic<qs_msg_JointCommand> command_topic(sim.p, topics::kJointCommand);
  dds::Topic<qs_msg_VisionReport> vision_topic(sim.p, topics::kVisionReport);
  dds::Subscriber robot_sub(sim.p, {key.partition()});
  dds::Writer<qs_msg_CameraFrame> camera(sim.robot_pub, camera_topic,
                                         dds::Qos::sensor_stream(2, true));
  dds::Reader<qs_msg_JointCommand> commands(robot_sub, command_topic, dds::Qos::command(16));
  dds::Reader<qs_msg_VisionReport> reports(robot_sub, vision_topic,
                                           dds::Qos::sensor_stream(4, true));
  config::MatchConfig match;
  match.field = test_support::source_dir() + "/deploy/fields/default.yaml";
  match.robot_model = test_support::source_dir() + "/deploy/robots/quadruped.yaml";
  match.red.program = "stand";
  match.tick_deadline = 10;  // a frame waited for would hold the command 10 s
  robot::RobotNode node(cfg(), key);
  robot::OnboardProgram program(key, match);
  robot::RobotScheduler scheduler(node, program, match.tick_deadline);
  sim.state(0, qs_msg_PHASE_INITIAL, 0);
  ASSERT_TRUE(scheduler.join());
  std::atomic<bool> finished{false};
  std::thread robot([&] {
    scheduler.run();
    finished = true;
  });
  ASSERT_TRUE(sim.sensors.wait_for_readers(1, 5s));
  ASSERT_TRUE(camera.wait_for_readers(1, 5s));

  // the newest command's tick, waiting up to `timeout` for one of tick `tick`
  const auto command_of = [&](uint32_t tick, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    int64_t newest = -1;
    while (newest < tick && std::chrono::steady_clock::now() < end) {
      commands.take_each([&](const qs_msg_JointCommand& c, const dds_sample_info_t&) {
        newest = std::max<int64_t>(newest, c.tick);
      });
      std::this_thread::sleep_for(5ms);
    }
    return newest;
  };
  const auto send_sensors = [&](uint32_t tick, uint32_t frame,
                                qs_msg_GamePhase phase = qs_msg_PHASE_PLAYING) {
    qs_msg_BodySensors s;
    std::memset(&s, 0, sizeof s);
    s.robot = dds::to_msg(key);
    s.tick = tick;
    s.accelerometer[2] = 9.81f;
    s.camera_frame = frame;
    sim.state(tick, phase, 0);
    sim.sensors.write(s);
  };

  send_sensors(1, 0);
  EXPECT_EQ(command_of(1, 3000ms), 1);
  // tick 2 announces frame 1, which is not sent yet: the command comes all the same
  send_sensors(2, 1);
  EXPECT_EQ(command_of(2, 3000ms), 2) << "the command waited for the frame of its tick";
  uint32_t reported = 0;
  reports.take_each(
      [&](const qs_msg_VisionReport& r, const dds_sample_info_t&) { reported = r.frame; });
  EXPECT_EQ(reported, 0u) << "a report of a frame that never came";
  // the frame comes: it is seen and reported, then tick 3 is answered
  qs_msg_CameraFrame f;
  std::memset(&f, 0, sizeof f);
  f.robot = dds::to_msg(key);
  f.frame = 1;
  f.tick = 2;
  f.width = 176;
  f.height = 144;
  f.layout = qs_msg_PIXEL_YUYV;
  std::vector<uint8_t> pixels(176 * 144 * 2, 0x80);
  qs_borrow(f.data, pixels.data(), static_cast<uint32_t>(pixels.size()));
  camera.write(f);
  for (int i = 0; i < 300 && reported == 0; ++i) {
    reports.take_each(
        [&](const qs_msg_VisionReport& r, const dds_sample_info_t&) { reported = r.frame; });
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(reported, 1u);
  send_sensors(3, 0);
  EXPECT_EQ(command_of(3, 3000ms), 3);

  send_sensors(4, 0, qs_msg_PHASE_FINISHED);
  for (int i = 0; i < 1000 && !finished; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_TRUE(finished) << "the robot did not stop at the end of the match";
  if (!finished) dds::Shutdown::request();  // the last test of this program
  robot.join();
  EXPECT_EQ(scheduler.counts().frames_seen, 1u);
  EXPECT_FALSE(scheduler.counts().deadline_hit);
}
