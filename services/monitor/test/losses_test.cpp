// Loss accounting: gap counting per stream, the loss book's rows, and what a LogWriter
// puts in the `losses` table and the match table (queue full, tick range, complete).
#include "common/recording/losses.hpp"

#include <gtest/gtest.h>

#include "common/recording/log_format.hpp"
#include "common/recording/log_reader.hpp"
#include "common/recording/log_writer.hpp"
#include "services/monitor/test/test_util.hpp"

using namespace qs::monitor;
using namespace qs::recording;
using qs::monitor::test::TempDir;

namespace {

std::vector<std::pair<uint64_t, uint64_t>> gaps_of(const std::vector<uint64_t>& numbers) {
  SequenceGaps g;
  std::vector<std::pair<uint64_t, uint64_t>> out;
  for (uint64_t n : numbers)
    if (const auto r = g.observe(n)) out.emplace_back(r->first, r->last);
  return out;
}

using Gaps = std::vector<std::pair<uint64_t, uint64_t>>;

}  // namespace

TEST(SequenceGaps, ReportsEachRunOfSkippedNumbers) {
  EXPECT_EQ(gaps_of({1, 2, 3, 4}), Gaps{});
  EXPECT_EQ(gaps_of({1, 2, 5, 6, 9}), (Gaps{{3, 4}, {7, 8}}));
  // the first number is where the stream starts for us (a monitor that joined late)
  EXPECT_EQ(gaps_of({500, 501, 503}), (Gaps{{502, 502}}));
  EXPECT_EQ(gaps_of({0, 1, 2}), Gaps{});
}

TEST(SequenceGaps, RepeatsAndLateOldNumbersAreNoGaps) {
  // a republished state repeats its tick; an old sample arriving late fills nothing twice
  EXPECT_EQ(gaps_of({7, 7, 7, 8}), Gaps{});
  EXPECT_EQ(gaps_of({1, 2, 4, 3, 5, 7}), (Gaps{{3, 3}, {6, 6}}));
  EXPECT_EQ(gaps_of({10, 4, 11, 13}), (Gaps{{12, 12}}));
}

TEST(LossBook, KeepsRangesPerStreamAndCauseAndMergesAdjacentOnes) {
  LossBook b;
  b.add_range("qs_body_sensors", "robot/red/1", "sim", loss_cause::kGap, {10, 12});
  b.add_range("qs_body_sensors", "robot/red/1", "sim", loss_cause::kGap, {13, 13});  // adjacent
  b.add_range("qs_body_sensors", "robot/red/1", "sim", loss_cause::kGap, {20, 20});
  b.add_range("qs_body_sensors", "robot/blue/1", "sim", loss_cause::kGap, {5, 5});
  b.add_count("qs_body_sensors", "", "", loss_cause::kSampleLost, 3);
  b.add_range("qs_game_state", "game", "sim", loss_cause::kSuperseded, {100, 101});
  const auto rows = b.snapshot();
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].partition, "");  // the reader's own loss first (sorted by stream)
  EXPECT_EQ(rows[0].count, 3u);
  EXPECT_FALSE(rows[0].range);
  EXPECT_EQ(rows[1].partition, "robot/blue/1");
  EXPECT_EQ(rows[2].range->first, 10u);
  EXPECT_EQ(rows[2].range->last, 13u);
  EXPECT_EQ(rows[2].count, 4u);
  EXPECT_EQ(rows[3].range->first, 20u);
  EXPECT_EQ(rows[4].cause, loss_cause::kSuperseded);
  // superseded game states are expected, not losses
  EXPECT_EQ(b.total(), 3u + 4u + 1u + 1u);
  b.add_count("qs_body_sensors", "", "", loss_cause::kSampleRejected, 5);  // resent: flow control
  EXPECT_EQ(b.total(), 9u);
  EXPECT_EQ(format_losses(b.by_cause()),
            "9 lost (gap 6, sample_lost 3), 5 rejected by a full reader (resent), 2 game states "
            "superseded");
  EXPECT_EQ(format_losses({}), "0 lost");
}

TEST(LossBook, NumberedCountsGrowRangesAndSeveralSamplesOfOneNumberCountOnce) {
  LossBook b;
  for (uint64_t tick : {40, 41, 41, 42, 50})
    b.add_count("qs_joint_command", "robot/red/1", "robot/red/1", loss_cause::kQueueFull, 1, tick);
  const auto rows = b.snapshot();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].range->first, 40u);
  EXPECT_EQ(rows[0].range->last, 42u);
  EXPECT_EQ(rows[0].count, 4u);
  EXPECT_EQ(rows[1].range->first, 50u);
  EXPECT_EQ(rows[1].count, 1u);
}

TEST(LossBook, BeyondTheRangeCapTheCountStaysExact) {
  LossBook b;
  const uint64_t n = LossBook::kMaxRanges + 10;
  for (uint64_t i = 0; i < n; ++i) b.add_range("t", "p", "w", loss_cause::kGap, {i * 10, i * 10});
  const auto rows = b.snapshot();
  EXPECT_EQ(rows.size(), LossBook::kMaxRanges);
  EXPECT_EQ(b.total(), n);
  EXPECT_EQ(rows.back().range->last, (n - 1) * 10);
}

TEST(LogWriterLosses, QueueLossesTickRangeAndCleanEndReachTheFile) {
  TempDir dir;
  const std::string path = dir.file("log.db");
  LogWriter::Options o;
  o.max_queued_bytes = 100;
  o.commit_period = std::chrono::milliseconds(400);  // nothing leaves the queue meanwhile
  {
    LogWriter log(path, {}, o);
    auto s = std::make_shared<Stream>();
    s->id = 1;
    s->topic = "qs_body_sensors";
    s->type_name = "qs::msg::BodySensors";
    s->partition = "robot/red/1";
    s->writer = "sim";
    int accepted = 0;
    for (int64_t tick = 7; tick < 17; ++tick)
      accepted += log.push(Record{s, tick, tick, std::vector<uint8_t>(30, 1), tick, tick});
    EXPECT_EQ(accepted, 3);  // 3 x 30 bytes fit
    log.losses().add_range("qs_body_sensors", "robot/red/1", "sim", loss_cause::kGap, {3, 4});
    // while recording the file already says: not complete, ticks so far
    ASSERT_TRUE(qs::monitor::test::eventually([&] { return log.stats().written == 3; },
                                              std::chrono::seconds(5)));
    {
      LogReader live(path);
      EXPECT_EQ(live.match().at(log_format::kKeyComplete), "0");
      EXPECT_EQ(live.match().at(log_format::kKeyLastTick), "9");
      EXPECT_EQ(live.losses().size(), 2u);
    }
    log.close();
  }
  LogReader r(path);
  const auto m = r.match();
  EXPECT_EQ(m.at(log_format::kKeySchemaVersion), std::to_string(log_format::kSchemaVersion));
  EXPECT_EQ(m.at(log_format::kKeyComplete), "1");
  EXPECT_EQ(m.at(log_format::kKeyFirstTick), "7");
  EXPECT_EQ(m.at(log_format::kKeyLastTick), "9");
  EXPECT_EQ(m.at(log_format::kKeyDropped), "9");  // 7 queue full + 2 gap: never "0"
  const auto rows = r.losses();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].cause, loss_cause::kGap);
  EXPECT_EQ(rows[1].cause, loss_cause::kQueueFull);
  EXPECT_EQ(rows[1].range->first, 10u);
  EXPECT_EQ(rows[1].range->last, 16u);
  EXPECT_EQ(rows[1].count, 7u);
}

TEST(LogReaderLosses, ASchemaOneLogStaysReadableWithoutALossAccount) {
  TempDir dir;
  const std::string path = dir.file("v1.db");
  {
    // what a schema 1 monitor wrote: no losses table, no complete key
    qs::recording::sql::Db db(path, qs::recording::sql::Db::Mode::kCreate);
    db.exec(
        "CREATE TABLE match (key TEXT PRIMARY KEY, value TEXT NOT NULL);"
        "CREATE TABLE streams (id INTEGER PRIMARY KEY, topic TEXT NOT NULL, type_name TEXT NOT "
        "NULL, partition TEXT NOT NULL, writer TEXT NOT NULL, robot_team TEXT, robot_number "
        "INTEGER, UNIQUE (topic, partition, writer));"
        "CREATE TABLE sample_data (stream INTEGER NOT NULL, source_ns INTEGER NOT NULL, "
        "reception_ns INTEGER NOT NULL, cdr BLOB NOT NULL);"
        "INSERT INTO streams VALUES (1, 'qs_game_state', 'qs::msg::GameState', 'game', 'sim', "
        "NULL, NULL);"
        "INSERT INTO sample_data VALUES (1, 10, 11, X'00010000'), (1, 20, 21, X'0001000007');"
        "INSERT INTO match VALUES ('schema_version', '1'), ('dropped', '0');");
  }
  LogReader r(path);
  EXPECT_TRUE(r.losses().empty());
  EXPECT_EQ(r.match().count(log_format::kKeyComplete), 0u);
  // its samples read as they were written, by visit and by rowid
  std::vector<std::vector<uint8_t>> cdr;
  r.for_each([&](const LoggedSample& s) {
    cdr.emplace_back(s.cdr, s.cdr + s.size);
    return true;
  });
  ASSERT_EQ(cdr.size(), 2u);
  EXPECT_EQ(cdr[1], (std::vector<uint8_t>{0, 1, 0, 0, 7}));
  std::vector<uint8_t> again;
  ASSERT_TRUE(r.cdr_of(2, again));
  EXPECT_EQ(again, cdr[1]);
  ASSERT_EQ(r.summary().size(), 1u);
  EXPECT_EQ(r.summary()[0].samples, 2u);
}
