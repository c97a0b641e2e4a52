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
CREATE TABLE sample_data (
  stream INTEGER NOT NULL REFERENCES streams(id),
  source_ns INTEGER NOT NULL,
  reception_ns INTEGER NOT NULL,
  cdr BLOB NOT NULL);
CREATE INDEX sample_data_by_time ON sample_data(source_ns);
CREATE INDEX sample_data_by_stream ON sample_data(stream, source_ns);
CREATE VIEW samples AS
  SELECT d.rowid AS id, s.topic, s.type_name, s.partition, s.writer, s.robot_team,
         s.robot_number, d.source_ns, d.reception_ns, d.cdr
  FROM sample_data d JOIN streams s ON s.id = d.stream;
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
