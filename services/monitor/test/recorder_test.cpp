#include "services/monitor/recorder.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <thread>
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

namespace {

// A "sim" writing red/1's camera frames into its partition (`all`) and the frames due into
// its record partition (`due`), both reliable as in lockstep.
struct RedCamera {
  RobotKey red1{Team::kRed, 1};
  dds::Participant sim{domain(), "sim"};
  dds::Topic<qs_msg_CameraFrame> topic{sim, topics::kCameraFrame};
  dds::Publisher robot_pub{sim, {red1.partition()}};
  dds::Publisher record_pub{sim, {topics::record_partition(red1.partition())}};
  dds::Writer<qs_msg_CameraFrame> all{robot_pub, topic, dds::Qos::sensor_stream(2, true)};
  dds::Writer<qs_msg_CameraFrame> due{record_pub, topic, dds::Qos::sensor_stream(2, true)};
  std::vector<uint8_t> pixels;
  void write(uint32_t f, bool to_record) {
    all.write(camera_frame(red1, f, pixels));
    if (to_record) due.write(camera_frame(red1, f, pixels));
  }
};

RecorderOptions camera_options(CameraSource from) {
  RecorderOptions o;
  o.domain = domain();
  o.camera_every = 3;
  o.camera_from = from;
  return o;
}

// Takes what came, then the camera's counts.
Recorder::TopicStats camera_stats_after_drain(Recorder& recorder) {
  recorder.run_until(std::chrono::steady_clock::now() + 200ms);
  recorder.drain();
  for (const auto& [topic, st] : recorder.stats())
    if (topic == topics::kCameraFrame) return st;
  return {};
}

}  // namespace

// CameraSource::kRecord (the launcher's monitor): the recorder's camera readers match the
// record partitions alone, so a robot's own frames never reach it; the due frames are stored
// under the robot's partition, the frames between them count as skipped and a due frame that
// never came as a gap of one frame.
TEST(Recorder, FromTheRecordPartitionReceivesOnlyTheFramesDue) {
  TempDir dir;
  const std::string path = dir.file("log.db");
  RedCamera cam;
  EXPECT_EQ(topics::record_partition(cam.red1.partition()), "record/robot/red/1");
  std::vector<LossRow> losses;
  {
    LogWriter log(path);
    Recorder recorder(camera_options(CameraSource::kRecord), log);
    ASSERT_TRUE(cam.due.wait_for_readers(1, 5s));
    recorder.run_until(std::chrono::steady_clock::now() + 200ms);
    EXPECT_EQ(cam.all.matched_readers(), 0u) << "the recorder reads the robot's own frames";
    std::vector<uint32_t> sent;
    for (uint32_t f = 1; f <= 13; ++f) {
      // frames 1, 4, 7, 10, 13 are due; 7 is lost on the way
      const bool to_record = topics::frame_due_for_recording(f, 3) && f != 7;
      cam.write(f, to_record);
      if (to_record) sent.push_back(f);
    }
    EXPECT_EQ(sent, (std::vector<uint32_t>{1, 4, 10, 13}));
    ASSERT_TRUE(record_until(recorder, {{topics::kCameraFrame, 4}}));
    const Recorder::TopicStats st = camera_stats_after_drain(recorder);
    EXPECT_EQ(st.received, 4u);
    EXPECT_EQ(st.skipped, 8u);  // 2, 3, 5, 6, 8, 9, 11, 12
    log.close();
    losses = log.losses().snapshot();
  }
  ASSERT_EQ(losses.size(), 1u);
  EXPECT_EQ(losses[0].topic, topics::kCameraFrame);
  EXPECT_EQ(losses[0].partition, "robot/red/1");
  EXPECT_EQ(losses[0].cause, loss_cause::kGap);
  ASSERT_TRUE(losses[0].range.has_value());
  EXPECT_EQ(losses[0].range->first, 7u);
  EXPECT_EQ(losses[0].range->last, 7u);
  EXPECT_EQ(losses[0].count, 1u);
  const std::map<Row, int64_t> want = {{{"qs_camera_frame", "robot/red/1", "sim", "red", 1}, 4}};
  EXPECT_EQ(rows_of(path), want);
  LogReader reader(path);
  std::vector<uint32_t> frames;
  reader.for_each([&](const LoggedSample& s) {
    frames.push_back(u32_at_12(s.cdr, s.size));
    return true;
  });
  EXPECT_EQ(frames, (std::vector<uint32_t>{1, 4, 10, 13}));
}

// CameraSource::kRobots (the default): every frame of the robots' partitions, decimated here;
// the simulator's copies in the record partitions are not recorded a second time.
TEST(Recorder, FromTheRobotsPartitionsLeavesTheRecordCopiesOut) {
  TempDir dir;
  const std::string path = dir.file("log.db");
  RedCamera cam;
  {
    LogWriter log(path);
    Recorder recorder(camera_options(CameraSource::kRobots), log);
    ASSERT_TRUE(cam.all.wait_for_readers(1, 5s));
    ASSERT_TRUE(cam.due.wait_for_readers(1, 5s));
    for (uint32_t f = 1; f <= 10; ++f) cam.write(f, topics::frame_due_for_recording(f, 3));
    ASSERT_TRUE(record_until(recorder, {{topics::kCameraFrame, 10}}));
    const Recorder::TopicStats st = camera_stats_after_drain(recorder);
    EXPECT_EQ(st.received, 10u);
    EXPECT_EQ(st.skipped, 6u);
    log.close();
    EXPECT_EQ(log.losses().total(), 0u);
  }
  const std::map<Row, int64_t> want = {{{"qs_camera_frame", "robot/red/1", "sim", "red", 1}, 4}};
  EXPECT_EQ(rows_of(path), want);
}

// The batch window: samples that come one after another are taken a window's worth at a
// time, not one wake-up each, and none is lost by it.
TEST(Recorder, TakesSamplesInBatchesOfItsWindow) {
  TempDir dir;
  const RobotKey red1{Team::kRed, 1};
  dds::Participant sim(domain(), "sim");
  dds::Topic<qs_msg_BodySensors> sensors_t(sim, topics::kBodySensors);
  dds::Publisher pub(sim, {red1.partition()});
  dds::Writer<qs_msg_BodySensors> sensors(pub, sensors_t, dds::Qos::sensor_stream(4, true));
  LogWriter log(dir.file("log.db"));
  RecorderOptions o;
  o.domain = domain();
  o.batch_window = 40ms;
  Recorder recorder(o, log);
  ASSERT_TRUE(sensors.wait_for_readers(1, 5s));
  std::atomic<bool> done{false};
  std::thread writer([&] {
    // 60 samples 2 ms apart: 120 ms, three windows and a bit
    for (uint32_t t = 1; t <= 60; ++t) {
      sensors.write(body_sensors(red1, t));
      std::this_thread::sleep_for(2ms);
    }
    done = true;
  });
  ASSERT_TRUE(record_until(recorder, {{topics::kBodySensors, 60}}));
  writer.join();
  EXPECT_TRUE(done);
  EXPECT_LE(recorder.batches(), 12u) << "one wake-up per sample";
  EXPECT_GE(recorder.batches(), 2u);
  log.close();
  EXPECT_EQ(log.losses().total(), 0u);
  EXPECT_EQ(log.stats().written, 60u);
}
