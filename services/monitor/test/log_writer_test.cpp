#include "common/recording/log_writer.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <thread>

#include "common/recording/log_format.hpp"
#include "common/recording/log_reader.hpp"
#include "services/monitor/recorder.hpp"
#include "services/monitor/test/test_util.hpp"

using namespace qs;
using namespace qs::monitor;
using namespace qs::recording;
using qs::monitor::test::TempDir;
using namespace std::chrono_literals;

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

  // the stream_samples view: one row per stream, robot columns NULL outside robot partitions
  sql::Db db(path, sql::Db::Mode::kReadOnly);
  sql::Stmt q(db,
              "SELECT topic, type_name, partition, writer, robot_team, robot_number, first_ns, "
              "last_ns, samples, cdr_bytes FROM stream_samples ORDER BY stream");
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.text_at(0), "qs_body_sensors");
  EXPECT_EQ(q.text_at(1), "qs::msg::Test");
  EXPECT_EQ(q.text_at(2), "robot/red/2");
  EXPECT_EQ(q.text_at(3), "sim");
  EXPECT_EQ(q.text_at(4), "red");
  EXPECT_EQ(q.int_at(5), 2);
  EXPECT_EQ(q.int_at(6), 100);
  EXPECT_EQ(q.int_at(7), 200);
  EXPECT_EQ(q.int_at(8), 2);
  EXPECT_EQ(q.int_at(9), 10);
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

namespace {

// Samples of three kinds, interleaved as a monitor takes them: fixed-size sensors (column
// blocks), variable-size reports (row blocks) and camera-sized frames (pixel blocks).
struct Pushed {
  int64_t stream, source_ns, reception_ns;
  std::vector<uint8_t> cdr;
};

std::vector<Pushed> mixed_samples(size_t n) {
  std::vector<Pushed> out;
  uint64_t x = 88172645463325252ull;
  auto rnd = [&] { return x ^= x << 13, x ^= x >> 7, x ^= x << 17; };
  for (size_t i = 0; i < n; ++i) {
    const int64_t kind = static_cast<int64_t>(rnd() % 10);
    std::vector<uint8_t> cdr;
    if (kind < 6) {  // a slowly changing sensor sample of 164 bytes
      cdr.assign(164, 0);
      for (size_t j = 0; j < cdr.size(); ++j)
        cdr[j] = static_cast<uint8_t>((i / 7 + j) ^ (rnd() & 3));
    } else if (kind < 9) {  // a report of varying length
      cdr.resize(8 + rnd() % 300);
      for (auto& b : cdr) b = static_cast<uint8_t>(rnd());
    } else {  // a frame: smooth rows and noise
      cdr.resize(50736);
      for (size_t j = 0; j < cdr.size(); ++j)
        cdr[j] = static_cast<uint8_t>(j / 352 + (j % 352) / 8 + (rnd() % 5));
    }
    const int64_t stream = kind < 6 ? 1 : (kind < 9 ? 2 : 3);
    const int64_t t = 1'800'000'000'000'000'000 + static_cast<int64_t>(i) * 10'000'000;
    out.push_back({stream, t, t + static_cast<int64_t>(rnd() % 100000), std::move(cdr)});
  }
  return out;
}

void push_all(LogWriter& log, const std::vector<Pushed>& samples) {
  const std::shared_ptr<const Stream> streams[] = {
      stream(1, "qs_body_sensors", "robot/red/1", "sim"),
      stream(2, "qs_vision_report", "robot/red/1", "r"),
      stream(3, "qs_camera_frame", "robot/red/1", "sim")};
  for (const auto& p : samples)
    ASSERT_TRUE(log.push(Record{streams[p.stream - 1], p.source_ns, p.reception_ns, p.cdr}));
}

// Every sample read back in recording order with its stream, stamps and bytes.
void expect_read_back(const std::string& path, const std::vector<Pushed>& samples) {
  LogReader reader(path);
  size_t i = 0;
  std::vector<int64_t> rowids;
  reader.for_each([&](const LoggedSample& s) {
    EXPECT_LT(i, samples.size());
    if (i >= samples.size()) return false;
    const Pushed& p = samples[i++];
    EXPECT_EQ(s.stream, p.stream) << "sample " << i;
    EXPECT_EQ(s.source_ns, p.source_ns) << "sample " << i;
    EXPECT_EQ(s.reception_ns, p.reception_ns) << "sample " << i;
    EXPECT_TRUE(std::vector<uint8_t>(s.cdr, s.cdr + s.size) == p.cdr) << "sample " << i;
    rowids.push_back(s.rowid);
    return true;
  });
  EXPECT_EQ(i, samples.size());
  // random access by rowid, backwards so that the block cache does not help
  std::vector<uint8_t> cdr;
  for (size_t k = rowids.size(); k-- > 0;)
    if (k % 37 == 0 || k + 1 == rowids.size()) {
      ASSERT_TRUE(reader.cdr_of(rowids[k], cdr)) << k;
      EXPECT_TRUE(cdr == samples[k].cdr) << k;
    }
  EXPECT_FALSE(reader.cdr_of(rowids.back() + 1000, cdr));
  // only the camera stream, in order
  size_t frames = 0;
  reader.for_each_of({"qs_camera_frame"}, [&](const LoggedSample& s) {
    EXPECT_EQ(s.stream, 3);
    return ++frames, true;
  });
  EXPECT_EQ(frames,
            static_cast<size_t>(std::count_if(samples.begin(), samples.end(),
                                              [](const Pushed& p) { return p.stream == 3; })));
}

}  // namespace

TEST(LogWriter, BlocksRoundTripEverySampleBitIdenticalAndSmaller) {
  TempDir dir;
  const std::string path = dir.file("blocks.db");
  const auto samples = mixed_samples(3000);
  {
    LogWriter log(path);
    push_all(log, samples);
    log.close();
    const auto st = log.stats();
    EXPECT_EQ(st.written, samples.size());
    const auto& sensors = st.topics.at("qs_body_sensors");
    EXPECT_GE(sensors.blocks, 6u);  // ~1800 samples in blocks of 256 and a last short one
    EXPECT_LT(sensors.stored * 2, sensors.bytes) << "column blocks of slowly changing samples";
    EXPECT_LT(st.topics.at("qs_camera_frame").stored, st.topics.at("qs_camera_frame").bytes);
  }
  expect_read_back(path, samples);
  sql::Db db(path, sql::Db::Mode::kReadOnly);
  sql::Stmt tail(db, "SELECT COUNT(*) FROM sample_tail");
  tail.step();
  EXPECT_EQ(tail.int_at(0), 0) << "a clean close leaves every sample in a block";
  sql::Stmt codecs(db, "SELECT COUNT(DISTINCT codec) FROM sample_blocks");
  codecs.step();
  EXPECT_EQ(codecs.int_at(0), 3);
}

TEST(LogWriter, KilledWriterLeavesEveryCommittedSampleInBlocksAndTail) {
  TempDir dir;
  const std::string path = dir.file("killed.db");
  const auto samples = mixed_samples(1000);
  const pid_t child = fork();
  if (child == 0) {
    LogWriter::Options o;
    o.commit_period = std::chrono::milliseconds(20);
    auto* log = new LogWriter(path, {}, o);  // never closed: the process ends as if killed
    push_all(*log, samples);
    while (log->stats().written < samples.size()) std::this_thread::sleep_for(10ms);
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  {
    sql::Db db(path, sql::Db::Mode::kReadOnly);
    sql::Stmt tail(db, "SELECT COUNT(*) FROM sample_tail");
    tail.step();
    EXPECT_GT(tail.int_at(0), 0) << "the samples of the blocks not yet full";
  }
  expect_read_back(path, samples);
}
