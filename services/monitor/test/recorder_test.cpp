#include "services/monitor/recorder.hpp"

#include <gtest/gtest.h>

#include <map>
#include <tuple>

#include "common/recording/log_reader.hpp"
#include "services/monitor/test/samples.hpp"
#include "services/monitor/test/test_util.hpp"

using namespace qs;
using namespace qs::monitor;
using namespace qs::recording;
using namespace qs::monitor::test;
using namespace std::chrono_literals;

namespace {

// Runs the recorder until `topic` has `n` samples received (or 5 s pass).
bool record_until(Recorder& r, const std::map<std::string, uint64_t>& want) {
  return eventually([&] {
    r.run_until(std::chrono::steady_clock::now() + 20ms);
    for (const auto& [topic, st] : r.stats()) {
      const auto it = want.find(topic);
      if (it != want.end() && st.received < it->second) return false;
    }
    return true;
  });
}

using Row = std::tuple<std::string, std::string, std::string, std::string, int64_t>;

// (topic, partition, writer, team, number) -> samples, from the stream_samples view
std::map<Row, int64_t> rows_of(const std::string& path) {
  sql::Db db(path, sql::Db::Mode::kReadOnly);
  sql::Stmt q(db,
              "SELECT topic, partition, writer, IFNULL(robot_team, '-'), IFNULL(robot_number, 0), "
              "SUM(samples) FROM stream_samples GROUP BY 1, 2, 3, 4, 5");
  std::map<Row, int64_t> out;
  while (q.step())
    out[{q.text_at(0), q.text_at(1), q.text_at(2), q.text_at(3), q.int_at(4)}] = q.int_at(5);
  return out;
}

}  // namespace

TEST(Recorder, RecordsEveryTopicWithPartitionWriterAndRobotColumns) {
  TempDir dir;
  const std::string path = dir.file("log.db");
  const RobotKey red1{Team::kRed, 1}, blue2{Team::kBlue, 2};

  dds::Participant sim(domain(), "sim");
  dds::Participant robot(domain(), "robot/red/1");
  dds::Topic<qs_msg_BodySensors> sensors_t(sim, topics::kBodySensors);
  dds::Topic<qs_msg_GameState> game_t(sim, topics::kGameState);
  dds::Topic<qs_msg_RefereeEvent> event_t(sim, topics::kRefereeEvent);
  dds::Topic<qs_msg_JointCommand> command_t(robot, topics::kJointCommand);
  dds::Publisher red_pub(sim, {red1.partition()}), blue_pub(sim, {blue2.partition()});
  dds::Publisher game_pub(sim, {topics::kGamePartition});
  dds::Publisher own_pub(robot, {red1.partition()});
  dds::Writer<qs_msg_BodySensors> red_sensors(red_pub, sensors_t, dds::Qos::sensor_stream(4, true));
  dds::Writer<qs_msg_BodySensors> blue_sensors(blue_pub, sensors_t, dds::Qos::sensor_stream(4));
  dds::Writer<qs_msg_GameState> game(game_pub, game_t, dds::Qos::state(1));
  dds::Writer<qs_msg_RefereeEvent> events(game_pub, event_t, dds::Qos::events(64));
  dds::Writer<qs_msg_JointCommand> commands(own_pub, command_t, dds::Qos::command(16));

  {
    LogWriter log(path);
    RecorderOptions o;
    o.domain = domain();
    Recorder recorder(o, log);
    ASSERT_TRUE(red_sensors.wait_for_readers(1, 5s));
    ASSERT_TRUE(blue_sensors.wait_for_readers(1, 5s));
    ASSERT_TRUE(game.wait_for_readers(1, 5s));
    ASSERT_TRUE(events.wait_for_readers(1, 5s));
    ASSERT_TRUE(commands.wait_for_readers(1, 5s));
    for (uint32_t t = 1; t <= 3; ++t) red_sensors.write(body_sensors(red1, t));
    for (uint32_t t = 1; t <= 2; ++t) blue_sensors.write(body_sensors(blue2, t));
    for (uint32_t t = 1; t <= 4; ++t) commands.write(joint_command(red1, t));
    game.write(game_state(7));
    events.write(referee_event(1));
    ASSERT_TRUE(record_until(recorder, {{topics::kBodySensors, 5},
                                        {topics::kJointCommand, 4},
                                        {topics::kGameState, 1},
                                        {topics::kRefereeEvent, 1}}));
    recorder.drain();
    log.close();
    EXPECT_EQ(log.stats().written, 11u);
  }

  const std::map<Row, int64_t> want = {
      {{"qs_body_sensors", "robot/red/1", "sim", "red", 1}, 3},
      {{"qs_body_sensors", "robot/blue/2", "sim", "blue", 2}, 2},
      {{"qs_joint_command", "robot/red/1", "robot/red/1", "red", 1}, 4},
      {{"qs_game_state", "game", "sim", "-", 0}, 1},
      {{"qs_referee_event", "game", "sim", "-", 0}, 1},
  };
  EXPECT_EQ(rows_of(path), want);

  // bytes and order: the red sensors' ticks as written, type names from the IDL
  LogReader reader(path);
  std::map<int64_t, Stream> streams;
  for (auto& s : reader.streams()) streams[s.id] = s;
  std::vector<uint32_t> red_ticks;
  reader.for_each([&](const LoggedSample& s) {
    const Stream& st = streams.at(s.stream);
    if (st.topic == topics::kBodySensors && st.partition == "robot/red/1") {
      EXPECT_EQ(st.type_name, "qs::msg::BodySensors");
      red_ticks.push_back(u32_at_12(s.cdr, s.size));
      EXPECT_GT(s.source_ns, 0);
      EXPECT_GE(s.reception_ns, s.source_ns);
    }
    return true;
  });
  EXPECT_EQ(red_ticks, (std::vector<uint32_t>{1, 2, 3}));
}

TEST(Recorder, KeepsEveryNthCameraFramePerRobot) {
  TempDir dir;
  const std::string path = dir.file("log.db");
  const RobotKey red1{Team::kRed, 1}, blue3{Team::kBlue, 3};
  dds::Participant sim(domain(), "sim");
  dds::Topic<qs_msg_CameraFrame> camera_t(sim, topics::kCameraFrame);
  dds::Publisher red_pub(sim, {red1.partition()}), blue_pub(sim, {blue3.partition()});
  dds::Writer<qs_msg_CameraFrame> red(red_pub, camera_t, dds::Qos::sensor_stream(2));
  dds::Writer<qs_msg_CameraFrame> blue(blue_pub, camera_t, dds::Qos::sensor_stream(2));
  {
    LogWriter log(path);
    RecorderOptions o;
    o.domain = domain();
    o.camera_every = 3;
    Recorder recorder(o, log);
    ASSERT_TRUE(red.wait_for_readers(1, 5s));
    ASSERT_TRUE(blue.wait_for_readers(1, 5s));
    std::vector<uint8_t> pixels;
    for (uint32_t f = 1; f <= 10; ++f) {
      red.write(camera_frame(red1, f, pixels));
      blue.write(camera_frame(blue3, f, pixels));
      // the recorder's reader keeps 32 frames per robot; in-process delivery is immediate
    }
    ASSERT_TRUE(record_until(recorder, {{topics::kCameraFrame, 20}}));
    recorder.drain();
    for (const auto& [topic, st] : recorder.stats())
      if (topic == topics::kCameraFrame) {
        EXPECT_EQ(st.skipped, 12u);
      }
  }
  LogReader reader(path);
  std::map<int64_t, std::string> partition;
  for (auto& s : reader.streams()) partition[s.id] = s.partition;
  std::map<std::string, std::vector<uint32_t>> frames;
  reader.for_each([&](const LoggedSample& s) {
    frames[partition.at(s.stream)].push_back(u32_at_12(s.cdr, s.size));
    EXPECT_GT(s.size, 176u * 144u * 2u);
    return true;
  });
  const std::vector<uint32_t> kept = {1, 4, 7, 10};
  EXPECT_EQ(frames["robot/red/1"], kept);
  EXPECT_EQ(frames["robot/blue/3"], kept);
}
