#include "common/recording/log_writer.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "common/recording/log_format.hpp"
#include "common/recording/log_reader.hpp"
#include "services/monitor/recorder.hpp"
#include "services/monitor/test/test_util.hpp"

using namespace qs;
using namespace qs::monitor;
using namespace qs::recording;
using qs::monitor::test::TempDir;

namespace {

std::shared_ptr<Stream> stream(int64_t id, const std::string& topic, const std::string& partition,
                               const std::string& writer) {
  auto s = std::make_shared<Stream>();
  s->id = id;
  s->topic = topic;
  s->type_name = "qs::msg::Test";
  s->partition = partition;
  s->writer = writer;
  RobotKey k;
  if (parse_robot_partition(partition, k)) s->robot = k;
  return s;
}

Record record(std::shared_ptr<const Stream> s, int64_t t, std::vector<uint8_t> cdr) {
  return Record{std::move(s), t, t + 5, std::move(cdr)};
}

}  // namespace

TEST(LogWriter, WritesMatchStreamsAndSamplesInOrder) {
  TempDir dir;
  const std::string path = dir.file("sub/dir/log.db");  // parent directories are created
  {
    LogWriter log(path, {{"config", "seed: 3"}, {"seed", "3"}});
    const auto red = stream(1, "qs_body_sensors", "robot/red/2", "sim");
    const auto game = stream(2, "qs_game_state", "game", "sim");
    EXPECT_TRUE(log.push(record(red, 100, {0, 1, 0, 0, 9})));
    EXPECT_TRUE(log.push(record(game, 50, {0, 1, 0, 0, 7, 7})));
    EXPECT_TRUE(log.push(record(red, 200, {0, 1, 0, 0, 10})));
    log.set_match("end_time", "later");
    log.close();
    const auto s = log.stats();
    EXPECT_EQ(s.written, 3u);
    EXPECT_EQ(s.topics.at("qs_body_sensors").written, 2u);
    EXPECT_EQ(s.topics.at("qs_body_sensors").bytes, 10u);
    EXPECT_EQ(s.dropped, 0u);
    EXPECT_TRUE(s.error.empty());
  }
  // a clean close leaves one self-contained file
  EXPECT_FALSE(std::filesystem::exists(path + "-wal"));

  LogReader reader(path);
  const auto match = reader.match();
  EXPECT_EQ(match.at(log_format::kKeySchemaVersion), std::to_string(log_format::kSchemaVersion));
  EXPECT_EQ(match.at("config"), "seed: 3");
  EXPECT_EQ(match.at("end_time"), "later");
  const auto streams = reader.streams();
  ASSERT_EQ(streams.size(), 2u);
  EXPECT_EQ(streams[0].partition, "robot/red/2");
  EXPECT_EQ(streams[1].topic, "qs_game_state");
  std::vector<std::pair<int64_t, std::vector<uint8_t>>> rows;
  reader.for_each([&](const LoggedSample& s) {
    EXPECT_EQ(s.reception_ns, s.source_ns + 5);
    rows.emplace_back(s.source_ns, std::vector<uint8_t>(s.cdr, s.cdr + s.size));
    return true;
  });
  ASSERT_EQ(rows.size(), 3u);  // the order they were pushed in, not by time
  EXPECT_EQ(rows[0].first, 100);
  EXPECT_EQ(rows[1].first, 50);
  EXPECT_EQ(rows[2].second, (std::vector<uint8_t>{0, 1, 0, 0, 10}));

  // the samples view carries every column, robot ones NULL outside robot partitions
  sql::Db db(path, sql::Db::Mode::kReadOnly);
  sql::Stmt q(db,
              "SELECT topic, type_name, partition, writer, robot_team, robot_number, source_ns, "
              "reception_ns, LENGTH(cdr) FROM samples ORDER BY id");
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.text_at(0), "qs_body_sensors");
  EXPECT_EQ(q.text_at(1), "qs::msg::Test");
  EXPECT_EQ(q.text_at(2), "robot/red/2");
  EXPECT_EQ(q.text_at(3), "sim");
  EXPECT_EQ(q.text_at(4), "red");
  EXPECT_EQ(q.int_at(5), 2);
  EXPECT_EQ(q.int_at(6), 100);
  EXPECT_EQ(q.int_at(7), 105);
  EXPECT_EQ(q.int_at(8), 5);
  ASSERT_TRUE(q.step());
  EXPECT_TRUE(q.is_null(4));
  EXPECT_TRUE(q.is_null(5));

  const auto summary = reader.summary();
  ASSERT_EQ(summary.size(), 2u);
  EXPECT_EQ(summary[0].topic, "qs_body_sensors");
  EXPECT_EQ(summary[0].samples, 2u);
  EXPECT_EQ(summary[0].first_ns, 100);
  EXPECT_EQ(summary[0].last_ns, 200);
  EXPECT_EQ(summary[0].writers, "sim");
}

TEST(LogWriter, ReplacesAnEarlierRecordingButNoOtherFile) {
  TempDir dir;
  const std::string path = dir.file("log.db");
  {
    LogWriter first(path);
    first.push(record(stream(1, "t", "", "w"), 1, {0, 1, 0, 0}));
  }
  {
    LogWriter second(path);  // replaces the recording
  }
  LogReader reader(path);
  size_t rows = 0;
  reader.for_each([&](const LoggedSample&) { return ++rows, true; });
  EXPECT_EQ(rows, 0u);

  const std::string notes = dir.file("notes.txt");
  std::ofstream(notes) << "precious\n";
  try {
    LogWriter refused(notes);
    FAIL() << "replaced a text file";
  } catch (const LogError& e) {
    EXPECT_NE(std::string(e.what()).find(notes), std::string::npos);
  }
  EXPECT_EQ(test::read_file(notes), "precious\n");
}

TEST(LogWriter, UnwritablePathIsAnErrorNamingIt) {
  TempDir dir;
  for (const std::string& path : {std::string("/proc/qs-no-such-dir/log.db"), dir.file("")}) {
    try {
      LogWriter log(path);
      FAIL() << "accepted " << path;
    } catch (const LogError& e) {
      EXPECT_NE(std::string(e.what()).find("'" + path + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(LogWriter, FullQueueDropsAndCountsInsteadOfBlocking) {
  TempDir dir;
  LogWriter::Options o;
  o.max_queued_bytes = 1000;
  o.commit_period = std::chrono::milliseconds(500);  // nothing leaves the queue meanwhile
  LogWriter log(dir.file("log.db"), {}, o);
  const auto s = stream(1, "qs_camera_frame", "robot/red/1", "sim");
  size_t accepted = 0;
  for (int i = 0; i < 10; ++i) accepted += log.push(record(s, i, std::vector<uint8_t>(300, 1)));
  EXPECT_EQ(accepted, 3u);
  log.close();
  const auto st = log.stats();
  EXPECT_EQ(st.written, 3u);
  EXPECT_EQ(st.dropped, 7u);
  EXPECT_EQ(st.topics.at("qs_camera_frame").dropped, 7u);
}

TEST(LogReader, RefusesWhatIsNotARecording) {
  TempDir dir;
  auto message = [](const std::string& path) {
    try {
      LogReader r(path);
    } catch (const LogError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message(dir.file("missing.db")), "'" + dir.file("missing.db") + "': no such file");
  const std::string text = dir.file("text.db");
  std::ofstream(text) << "hello, this is not SQLite\n";
  EXPECT_NE(message(text).find("is not a quadsoccer recording"), std::string::npos)
      << message(text);
  const std::string other = dir.file("other.db");
  {
    sql::Db db(other, sql::Db::Mode::kCreate);
    db.exec("CREATE TABLE t (x);");
  }
  EXPECT_NE(message(other).find("is not a quadsoccer recording"), std::string::npos)
      << message(other);
}

TEST(Decimator, KeepsTheFirstOfEveryNPerStream) {
  Decimator d(3);
  std::vector<int> kept_a, kept_b;
  for (int i = 0; i < 10; ++i) {
    if (d.keep(1)) kept_a.push_back(i);
    if (i % 2 == 0 && d.keep(2)) kept_b.push_back(i);
  }
  EXPECT_EQ(kept_a, (std::vector<int>{0, 3, 6, 9}));
  EXPECT_EQ(kept_b, (std::vector<int>{0, 6}));
  Decimator all(1);
  EXPECT_TRUE(all.keep(5) && all.keep(5) && all.keep(5));
}
