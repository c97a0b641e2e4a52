// quadsoccer-replay as a process: round trip through a second recorder, --info, errors.
#include <gtest/gtest.h>

#include <regex>
#include <set>

#include "common/dds/convert.hpp"
#include "common/recording/log_reader.hpp"
#include "services/monitor/recorder.hpp"
#include "services/monitor/test/samples.hpp"
#include "services/monitor/test/test_util.hpp"

using namespace qs;
using namespace qs::monitor;
using namespace qs::recording;
using namespace qs::monitor::test;
using namespace std::chrono_literals;

namespace {

const RobotKey kRed1{Team::kRed, 1}, kBlue2{Team::kBlue, 2};

// Records a small match in this process: sensors and frames of two robots, a robot's
// commands, game state, an event and ground truth. Every DDS entity is gone on return.
void make_recording(const std::string& path) {
  dds::Participant sim(domain(), "sim");
  dds::Participant robot(domain(), "robot/red/1");
  dds::Topic<qs_msg_BodySensors> sensors_t(sim, topics::kBodySensors);
  dds::Topic<qs_msg_CameraFrame> camera_t(sim, topics::kCameraFrame);
  dds::Topic<qs_msg_GameState> game_t(sim, topics::kGameState);
  dds::Topic<qs_msg_RefereeEvent> event_t(sim, topics::kRefereeEvent);
  dds::Topic<qs_msg_GroundTruth> truth_t(sim, topics::kGroundTruth);
  dds::Topic<qs_msg_JointCommand> command_t(robot, topics::kJointCommand);
  dds::Publisher red(sim, {kRed1.partition()}), blue(sim, {kBlue2.partition()});
  dds::Publisher game(sim, {topics::kGamePartition}), truth(sim, {topics::kTruthPartition});
  dds::Publisher own(robot, {kRed1.partition()});
  dds::Writer<qs_msg_BodySensors> red_sensors(red, sensors_t, dds::Qos::sensor_stream(4, true));
  dds::Writer<qs_msg_BodySensors> blue_sensors(blue, sensors_t, dds::Qos::sensor_stream(4, true));
  dds::Writer<qs_msg_CameraFrame> red_camera(red, camera_t, dds::Qos::sensor_stream(2, true));
  dds::Writer<qs_msg_GameState> game_w(game, game_t, dds::Qos::state(1));
  dds::Writer<qs_msg_RefereeEvent> event_w(game, event_t, dds::Qos::events(64));
  dds::Writer<qs_msg_GroundTruth> truth_w(truth, truth_t, dds::Qos::sensor_stream(4, true));
  dds::Writer<qs_msg_JointCommand> commands(own, command_t, dds::Qos::command(16));

  LogWriter log(path);
  RecorderOptions o;
  o.domain = domain();
  o.camera_every = 1;
  o.seed_from_game_state = true;
  Recorder recorder(o, log);
  for (const dds::Entity* w : std::initializer_list<const dds::Entity*>{
           &red_sensors, &blue_sensors, &red_camera, &game_w, &event_w, &truth_w, &commands}) {
    dds_publication_matched_status_t st{};
    ASSERT_TRUE(eventually([&] {
      dds_get_publication_matched_status(w->handle(), &st);
      return st.current_count >= 1;
    }));
  }
  std::vector<uint8_t> pixels;
  game_w.write(game_state(1, 11));
  for (uint32_t t = 1; t <= 5; ++t) {
    red_sensors.write(body_sensors(kRed1, t));
    blue_sensors.write(body_sensors(kBlue2, t));
    commands.write(joint_command(kRed1, t));
    auto gt = zeroed<qs_msg_GroundTruth>();
    gt.tick = t;
    truth_w.write(gt);
    if (t % 2 == 1) red_camera.write(camera_frame(kRed1, t, pixels));
    std::this_thread::sleep_for(20ms);  // some timing to replay
  }
  event_w.write(referee_event(1));
  ASSERT_TRUE(eventually([&] {
    recorder.run_until(std::chrono::steady_clock::now() + 20ms);
    uint64_t n = 0;
    for (const auto& [topic, st] : recorder.stats()) n += st.received;
    return n >= 1 + 5 * 4 + 3 + 1;  // 25 samples in 7 topic-partition pairs
  }));
  recorder.drain();
}

// topic and partition -> (source_ns, cdr) in recording order; writers seen
struct Content {
  std::map<std::pair<std::string, std::string>,
           std::vector<std::pair<int64_t, std::vector<uint8_t>>>>
      samples;
  std::set<std::string> writers;
};

Content content_of(const std::string& path) {
  LogReader log(path);
  std::map<int64_t, Stream> streams;
  for (auto& s : log.streams()) streams[s.id] = s;
  Content c;
  log.for_each([&](const LoggedSample& s) {
    const Stream& st = streams.at(s.stream);
    c.samples[{st.topic, st.partition}].emplace_back(s.source_ns,
                                                     std::vector<uint8_t>(s.cdr, s.cdr + s.size));
    c.writers.insert(st.writer);
    return true;
  });
  return c;
}

std::vector<std::string> replay_args(const std::string& log) {
  return {bin("quadsoccer-replay"), log, "--domain", std::to_string(domain().domain_id)};
}

}  // namespace

TEST(ReplayProcess, RoundTripRepublishesIdenticalBytesInTheOriginalPartitions) {
  TempDir dir;
  const std::string original = dir.file("original.db"), again = dir.file("again.db");
  make_recording(original);

  dds::Participant check(domain(), "check");
  dds::Topic<qs_msg_BodySensors> sensors_t(check, topics::kBodySensors);
  dds::Subscriber red_sub(check, {kRed1.partition()});
  dds::Reader<qs_msg_BodySensors> typed(red_sub, sensors_t, dds::Qos::command(64));
  std::vector<uint32_t> typed_ticks;
  RunResult r;
  {
    LogWriter log(again);
    RecorderOptions o;
    o.domain = domain();
    o.camera_every = 1;
    o.participant_name = "monitor2";
    Recorder recorder(o, log);
    auto args = replay_args(original);
    args.insert(args.end(), {"--rate", "0", "--wait-readers", "1"});
    ChildProcess replay("replay", args, ChildOptions::stderr_apart());
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (replay.running() && std::chrono::steady_clock::now() < deadline) {
      recorder.run_until(std::chrono::steady_clock::now() + 20ms);
      typed.take_each([&](const qs_msg_BodySensors& s, const dds_sample_info_t&) {
        EXPECT_EQ(dds::from_msg(s.robot), kRed1);
        EXPECT_FLOAT_EQ(s.accelerometer[2], 9.81f);
        typed_ticks.push_back(s.tick);
      });
    }
    r = replay.finish(1s);
    recorder.run_until(std::chrono::steady_clock::now() + 300ms);
    recorder.drain();
    typed.take_each([&](const qs_msg_BodySensors& s, const dds_sample_info_t&) {
      typed_ticks.push_back(s.tick);
    });
  }
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("published 25 samples"), std::string::npos) << r.out;

  const Content a = content_of(original), b = content_of(again);
  EXPECT_EQ(a.writers, (std::set<std::string>{"sim", "robot/red/1"}));
  EXPECT_EQ(b.writers, std::set<std::string>{"replay"});
  ASSERT_EQ(a.samples.size(), 7u);  // topic-partition pairs
  for (const auto& [key, list] : a.samples) {
    ASSERT_TRUE(b.samples.count(key)) << key.first << " " << key.second;
    EXPECT_EQ(b.samples.at(key), list) << key.first << " " << key.second;  // bytes and source times
  }
  EXPECT_EQ(b.samples.size(), a.samples.size());
  EXPECT_EQ(typed_ticks, (std::vector<uint32_t>{1, 2, 3, 4, 5}));
}

TEST(ReplayProcess, InfoPrintsCountsAndTimeSpansPerTopicAndPartition) {
  TempDir dir;
  const std::string log = dir.file("info.db");
  make_recording(log);
  const RunResult r = run_tool({bin("quadsoccer-replay"), "--info", log});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("seed 11"), std::string::npos) << r.out;  // from the game state
  const std::string n = "\\s+([0-9.]+)";
  for (const auto& [topic, partition, writer, count] :
       std::vector<std::tuple<std::string, std::string, std::string, int>>{
           {"qs_body_sensors", "robot/red/1", "sim", 5},
           {"qs_body_sensors", "robot/blue/2", "sim", 5},
           {"qs_camera_frame", "robot/red/1", "sim", 3},
           {"qs_joint_command", "robot/red/1", "robot/red/1", 5},
           {"qs_game_state", "game", "sim", 1},
           {"qs_referee_event", "game", "sim", 1},
           {"qs_ground_truth", "truth", "sim", 5}}) {
    std::smatch m;
    const std::regex row(topic + "\\s+" + partition + "\\s+" + writer + "\\s+" +
                         std::to_string(count) + n + n + n + "\n");
    ASSERT_TRUE(std::regex_search(r.out, m, row)) << topic << " " << partition << "\n" << r.out;
    const double first = std::stod(m[1]), last = std::stod(m[2]), span = std::stod(m[3]);
    EXPECT_NEAR(last - first, span, 0.002);
    if (count > 1) {
      EXPECT_GT(span, 0.05);  // written 20 ms apart
    }
    EXPECT_LT(last, 5.0);
  }
}

TEST(ReplayProcess, BadFilesAreOneLineErrors) {
  TempDir dir;
  const std::string text = dir.file("notes.txt");
  std::ofstream(text) << "not a recording\n";
  for (const auto& args : std::vector<std::vector<std::string>>{
           {bin("quadsoccer-replay"), "--info", dir.file("missing.db")},
           {bin("quadsoccer-replay"), dir.file("missing.db")},
           {bin("quadsoccer-replay"), "--info", text}}) {
    const RunResult r = run_tool(args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(count_lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find(args.back()), std::string::npos) << r.err;
  }
}

// Copies a recording sample by sample, the first body-sensor sample replaced by `cdr`.
void copy_with_first_sensors(const std::string& from, const std::string& to,
                             const std::vector<uint8_t>& cdr) {
  LogReader in(from);
  std::map<int64_t, std::shared_ptr<const Stream>> streams;
  for (const auto& s : in.streams()) streams[s.id] = std::make_shared<Stream>(s);
  const auto entries = in.match();
  const std::vector<std::pair<std::string, std::string>> match(entries.begin(), entries.end());
  LogWriter out(to, match);
  bool replaced = false;
  in.for_each([&](const LoggedSample& s) {
    Record r{streams.at(s.stream), s.source_ns, s.reception_ns,
             std::vector<uint8_t>(s.cdr, s.cdr + s.size)};
    if (!replaced && r.stream->topic == topics::kBodySensors) r.cdr = cdr, replaced = true;
    out.push(std::move(r));
    return true;
  });
  out.close();
}

TEST(ReplayProcess, CorruptSampleIsRefusedAndTheRestIsReplayed) {
  TempDir dir;
  const std::string original = dir.file("original.db"), log = dir.file("corrupt.db");
  make_recording(original);
  copy_with_first_sensors(original, log, {0x00, 0x01, 0x00, 0x00, 0xff, 0xff, 0xff, 0xff});
  auto args = replay_args(log);
  args.insert(args.end(), {"--rate", "0", "--wait-readers", "0"});
  const RunResult r = run_tool(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("published 24 samples"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("refused 1 corrupt"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("refused a sample"), std::string::npos) << r.err;
}

TEST(ReplayProcess, DamagedBlockIsAOneLineErrorNamingItsRowAndTopic) {
  TempDir dir;
  const std::string log = dir.file("damaged.db");
  make_recording(log);
  int64_t block = 0;
  {
    sql::Db db(log, sql::Db::Mode::kReadWrite);
    sql::Stmt q(db,
                "SELECT b.id, b.data FROM sample_blocks b JOIN streams s ON s.id = b.stream "
                "WHERE s.topic = 'qs_body_sensors' ORDER BY b.id LIMIT 1");
    ASSERT_TRUE(q.step());
    block = q.int_at(0);
    size_t size = 0;
    const uint8_t* p = q.blob_at(1, size);
    std::vector<uint8_t> data(p, p + size);
    ASSERT_GT(data.size(), 20u);
    data[data.size() / 2] ^= 0x5a;  // zstd's decoder or its checksum must see it
    sql::Stmt put(db, "UPDATE sample_blocks SET data = ? WHERE id = ?");
    put.bind_blob(1, data.data(), data.size()).bind(2, block).run();
  }
  for (const auto& extra : std::vector<std::vector<std::string>>{
           {"--rate", "0", "--wait-readers", "0"}, {"--export", "csv", dir.file("csv")}}) {
    std::vector<std::string> args = {bin("quadsoccer-replay")};
    if (extra[0] == "--rate") {
      args = replay_args(log);
      args.insert(args.end(), extra.begin(), extra.end());
    } else {
      args.insert(args.end(), extra.begin(), extra.end());
      args.push_back(log);
    }
    const RunResult r = run_tool(args);
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_EQ(count_lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find("sample_blocks row " + std::to_string(block) + " (qs_body_sensors)"),
              std::string::npos)
        << r.err;
  }
}

TEST(ReplayProcess, MissingReadersStopTheReplayWithAOneLineError) {
  TempDir dir;
  const std::string log = dir.file("lonely.db");
  make_recording(log);
  auto args = replay_args(log);
  args.insert(args.end(), {"--wait-readers", "1", "--wait-timeout", "0.5"});
  const RunResult r = run_tool(args);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(count_lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("writers lack the 1 reader(s)"), std::string::npos) << r.err;
}
