#include "common/recording/log_format.hpp"

#include <cstdint>
#include <cstdio>
#include <ctime>

namespace qs::recording::log_format {

const std::string& schema_sql() {
  static const std::string sql = R"sql(
CREATE TABLE match (
  key TEXT PRIMARY KEY,
  value TEXT NOT NULL);
CREATE TABLE streams (
  id INTEGER PRIMARY KEY,
  topic TEXT NOT NULL,
  type_name TEXT NOT NULL,
  partition TEXT NOT NULL,
  writer TEXT NOT NULL,
  robot_team TEXT,
  robot_number INTEGER,
  UNIQUE (topic, partition, writer));
CREATE TABLE sample_blocks (
  id INTEGER PRIMARY KEY,
  stream INTEGER NOT NULL REFERENCES streams(id),
  first_seq INTEGER NOT NULL,
  last_seq INTEGER NOT NULL,
  count INTEGER NOT NULL,
  min_ns INTEGER NOT NULL,
  max_ns INTEGER NOT NULL,
  raw_bytes INTEGER NOT NULL,
  codec INTEGER NOT NULL,
  seqs BLOB NOT NULL,
  data BLOB NOT NULL);
CREATE INDEX sample_blocks_by_seq ON sample_blocks(first_seq);
CREATE INDEX sample_blocks_by_stream ON sample_blocks(stream, first_seq);
CREATE TABLE sample_tail (
  seq INTEGER PRIMARY KEY,
  stream INTEGER NOT NULL REFERENCES streams(id),
  source_ns INTEGER NOT NULL,
  reception_ns INTEGER NOT NULL,
  cdr BLOB NOT NULL);
CREATE VIEW stream_samples AS
  SELECT s.id AS stream, s.topic, s.type_name, s.partition, s.writer, s.robot_team,
         s.robot_number, SUM(d.n) AS samples, SUM(d.b) AS cdr_bytes, SUM(d.z) AS stored_bytes,
         MIN(d.t0) AS first_ns, MAX(d.t1) AS last_ns
  FROM streams s JOIN (
    SELECT stream, SUM(count) AS n, SUM(raw_bytes) AS b, SUM(LENGTH(data) + LENGTH(seqs)) AS z,
           MIN(min_ns) AS t0, MAX(max_ns) AS t1 FROM sample_blocks GROUP BY stream
    UNION ALL
    SELECT stream, COUNT(*), SUM(LENGTH(cdr)), SUM(LENGTH(cdr)), MIN(source_ns), MAX(source_ns)
    FROM sample_tail GROUP BY stream) d ON d.stream = s.id
  GROUP BY s.id;
CREATE TABLE losses (
  topic TEXT NOT NULL,
  partition TEXT NOT NULL,
  writer TEXT NOT NULL,
  cause TEXT NOT NULL,
  first INTEGER,
  last INTEGER,
  count INTEGER NOT NULL);
)sql";
  return sql;
}

std::string iso_time(int64_t ns) {
  const time_t secs = static_cast<time_t>(ns / 1000000000);
  tm utc;
  gmtime_r(&secs, &utc);
  char buf[64];
  const size_t n = strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &utc);
  std::snprintf(buf + n, sizeof buf - n, ".%03dZ", static_cast<int>((ns / 1000000) % 1000));
  return buf;
}

}  // namespace qs::recording::log_format
