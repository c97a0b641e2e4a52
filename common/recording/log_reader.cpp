#include "common/recording/log_reader.hpp"

#include <algorithm>
#include <filesystem>

#include "common/recording/log_format.hpp"

namespace qs::recording {

namespace {
sql::Db open_existing(const std::string& path, bool writable) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw LogError("'" + path + "': no such file");
  if (std::filesystem::is_directory(path, ec)) throw LogError("'" + path + "' is a directory");
  try {
    return sql::Db(path, writable ? sql::Db::Mode::kReadWrite : sql::Db::Mode::kReadOnly);
  } catch (const sql::Error& e) {
    throw LogError("'" + path + "' cannot be opened: " + e.what());
  }
}
}  // namespace

LogReader::LogReader(const std::string& path, bool writable)
    : path_(path), db_(open_existing(path, writable)) {
  std::string version;
  try {
    sql::Stmt q(db_, "SELECT value FROM match WHERE key = ?");
    q.bind(1, std::string(log_format::kKeySchemaVersion));
    if (q.step()) version = q.text_at(0);
    sql::Stmt tables(db_,
                     "SELECT COUNT(*) FROM sqlite_master WHERE name IN ('streams', 'sample_data')");
    tables.step();
    if (tables.int_at(0) != 2) version.clear();
  } catch (const sql::Error& e) {
    throw LogError("'" + path + "' is not a quadsoccer recording (" + e.what() + ")");
  }
  if (version.empty() || version.find_first_not_of("0123456789") != std::string::npos)
    throw LogError("'" + path + "' is not a quadsoccer recording");
  if (std::stoi(version) > log_format::kSchemaVersion)
    throw LogError("'" + path + "' has schema version " + version + "; this tool reads up to " +
                   std::to_string(log_format::kSchemaVersion));
}

std::map<std::string, std::string> LogReader::match() const {
  std::map<std::string, std::string> out;
  sql::Stmt q(db_, "SELECT key, value FROM match");
  while (q.step()) out[q.text_at(0)] = q.text_at(1);
  return out;
}

std::vector<Stream> LogReader::streams() const {
  std::vector<Stream> out;
  sql::Stmt q(db_, "SELECT id, topic, type_name, partition, writer FROM streams ORDER BY id");
  while (q.step()) {
    Stream s;
    s.id = q.int_at(0);
    s.topic = q.text_at(1);
    s.type_name = q.text_at(2);
    s.partition = q.text_at(3);
    s.writer = q.text_at(4);
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<LossRow> LogReader::losses() const {
  std::vector<LossRow> out;
  sql::Stmt has(db_, "SELECT COUNT(*) FROM sqlite_master WHERE name = 'losses'");
  has.step();
  if (has.int_at(0) == 0) return out;
  sql::Stmt q(db_,
              "SELECT topic, partition, writer, cause, first, last, count FROM losses "
              "ORDER BY topic, partition, writer, cause, first");
  while (q.step()) {
    LossRow r{q.text_at(0), q.text_at(1), q.text_at(2),
              q.text_at(3), std::nullopt, static_cast<uint64_t>(q.int_at(6))};
    if (!q.is_null(4))
      r.range = Range{static_cast<uint64_t>(q.int_at(4)), static_cast<uint64_t>(q.int_at(5))};
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<PartitionSummary> LogReader::summary() const {
  std::vector<PartitionSummary> out;
  // per stream first (served by the (stream, source_ns) index), then merged per partition
  sql::Stmt q(db_,
              "SELECT s.topic, s.partition, GROUP_CONCAT(DISTINCT s.writer), SUM(n), SUM(b), "
              "MIN(t0), MAX(t1) FROM streams s JOIN "
              "(SELECT stream, COUNT(*) AS n, SUM(LENGTH(cdr)) AS b, MIN(source_ns) AS t0, "
              "MAX(source_ns) AS t1 FROM sample_data GROUP BY stream) d ON d.stream = s.id "
              "GROUP BY s.topic, s.partition ORDER BY s.topic, s.partition");
  while (q.step()) {
    PartitionSummary p;
    p.topic = q.text_at(0);
    p.partition = q.text_at(1);
    p.writers = q.text_at(2);
    p.samples = static_cast<uint64_t>(q.int_at(3));
    p.bytes = static_cast<uint64_t>(q.int_at(4));
    p.first_ns = q.int_at(5);
    p.last_ns = q.int_at(6);
    out.push_back(std::move(p));
  }
  return out;
}

namespace {
void visit(sql::Stmt& q, const std::function<bool(const LoggedSample&)>& fn) {
  while (q.step()) {
    LoggedSample s;
    s.rowid = q.int_at(0);
    s.stream = q.int_at(1);
    s.source_ns = q.int_at(2);
    s.reception_ns = q.int_at(3);
    s.cdr = q.blob_at(4, s.size);
    if (!fn(s)) return;
  }
}
}  // namespace

void LogReader::for_each(const std::function<bool(const LoggedSample&)>& fn) const {
  sql::Stmt q(db_,
              "SELECT rowid, stream, source_ns, reception_ns, cdr FROM sample_data ORDER BY rowid");
  visit(q, fn);
}

void LogReader::for_each_of(const std::vector<std::string>& topics,
                            const std::function<bool(const LoggedSample&)>& fn) const {
  std::string ids;
  for (const auto& s : streams())
    if (std::find(topics.begin(), topics.end(), s.topic) != topics.end()) {
      if (!ids.empty()) ids += ',';
      ids += std::to_string(s.id);
    }
  if (ids.empty()) return;
  sql::Stmt q(
      db_, "SELECT rowid, stream, source_ns, reception_ns, cdr FROM sample_data WHERE stream IN (" +
               ids + ") ORDER BY rowid");
  visit(q, fn);
}

bool LogReader::cdr_of(int64_t rowid, std::vector<uint8_t>& cdr) const {
  sql::Stmt q(db_, "SELECT cdr FROM sample_data WHERE rowid = ?");
  q.bind(1, rowid);
  if (!q.step()) return false;
  size_t size = 0;
  const uint8_t* p = q.blob_at(0, size);
  cdr.assign(p, p + size);
  return true;
}

}  // namespace qs::recording
