#include "common/recording/log_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "common/recording/log_format.hpp"

namespace qs::recording {

namespace fs = std::filesystem;

namespace {

// An existing file may be replaced only if it is empty or a SQLite database.
bool replaceable(const fs::path& p) {
  std::error_code ec;
  if (fs::file_size(p, ec) == 0 && !ec) return true;
  char header[16] = {};
  std::ifstream in(p, std::ios::binary);
  in.read(header, sizeof header);
  return in.gcount() == sizeof header && std::memcmp(header, "SQLite format 3", 16) == 0;
}

void prepare_path(const std::string& path) {
  const fs::path p(path);
  std::error_code ec;
  if (fs::is_directory(p, ec)) throw LogError("log '" + path + "' is a directory");
  if (p.has_parent_path() && !fs::exists(p.parent_path(), ec)) {
    fs::create_directories(p.parent_path(), ec);
    if (ec) throw LogError("log '" + path + "' cannot be written: " + ec.message());
  }
  if (fs::exists(p, ec)) {
    if (!replaceable(p))
      throw LogError("log '" + path + "' exists and is not a recording; not replacing it");
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
      fs::remove(path + suffix, ec);
      if (ec) throw LogError("log '" + path + "' cannot be replaced: " + ec.message());
    }
  }
}

// An unlinked file of `bytes` in the log's directory: space only this process can give back.
int make_reserve(const std::string& path, long bytes) {
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  int fd = open(dir.c_str(), O_TMPFILE | O_RDWR, 0600);
  if (fd < 0) return -1;
  if (posix_fallocate(fd, 0, bytes) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

}  // namespace

struct LogWriter::BlockStatements {
  explicit BlockStatements(const sql::Db& db)
      : add_block(db,
                  "INSERT INTO sample_blocks(stream, first_seq, last_seq, count, min_ns, "
                  "max_ns, raw_bytes, codec, seqs, data) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"),
        add_tail(db,
                 "INSERT INTO sample_tail(seq, stream, source_ns, reception_ns, cdr) "
                 "VALUES (?, ?, ?, ?, ?)"),
        drop_tail(db, "DELETE FROM sample_tail WHERE stream = ?") {}
  sql::Stmt add_block, add_tail, drop_tail;
  double compress_s = 0;
};

LogWriter::LogWriter(const std::string& path,
                     const std::vector<std::pair<std::string, std::string>>& match, Options options)
    : path_(path), options_(options) {
  prepare_path(path);
  try {
    db_.emplace(path, sql::Db::Mode::kCreate);
    db_->exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
    db_->exec("BEGIN;" + log_format::schema_sql());
    sql::Stmt put(*db_, "INSERT OR REPLACE INTO match(key, value) VALUES (?, ?)");
    put.bind(1, std::string(log_format::kKeySchemaVersion))
        .bind(2, std::to_string(log_format::kSchemaVersion))
        .run();
    for (const auto& [k, v] : match) put.bind(1, k).bind(2, v).run();
    put.bind(1, std::string(log_format::kKeyComplete)).bind(2, std::string("0")).run();
    db_->exec("COMMIT;");
  } catch (const sql::Error& e) {
    db_.reset();
    throw LogError("log '" + path + "' cannot be written: " + e.what());
  }
  reserve_fd_ = make_reserve(path, kReserveBytes);
  thread_ = std::thread([this] { run(); });
}

LogWriter::~LogWriter() {
  close();
  if (reserve_fd_ >= 0) ::close(reserve_fd_);
}

void LogWriter::on_failure(std::function<void()> fn) {
  std::lock_guard lock(mutex_);
  on_failure_ = std::move(fn);
}

// with mutex_ held
void LogWriter::count_lost(const Record& r, const char* cause) {
  const Stream& s = *r.stream;
  const bool disk = std::strcmp(cause, loss_cause::kDisk) == 0;
  TopicCount& t = stats_.topics[s.topic];
  ++(disk ? t.disk : t.dropped);
  ++(disk ? stats_.disk : stats_.dropped);
  losses_.add_count(
      s.topic, s.partition, s.writer, cause, 1,
      r.seq >= 0 ? std::optional<uint64_t>(static_cast<uint64_t>(r.seq)) : std::nullopt);
}

bool LogWriter::push(Record&& record) {
  std::lock_guard lock(mutex_);
  const size_t size = record.cdr.size();
  if (!stats_.error.empty()) {
    count_lost(record, loss_cause::kDisk);
    return false;
  }
  if (closed_ || stopping_ || queued_bytes_ + size > options_.max_queued_bytes) {
    count_lost(record, loss_cause::kQueueFull);
    return false;
  }
  queued_bytes_ += size;
  queue_.emplace_back(std::move(record));
  return true;
}

void LogWriter::set_match(const std::string& key, const std::string& value) {
  std::lock_guard lock(mutex_);
  if (closed_ || stopping_) return;
  queue_.emplace_back(MatchEntry{key, value});
}

void LogWriter::close() {
  {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (db_ && !failed()) {
    try {
      db_->exec("BEGIN;");
      BlockStatements st(*db_);
      std::map<std::string, TopicCount> counts;
      for (auto& [id, p] : pending_)
        if (p.samples.size() > 0) flush_block(id, p, st, counts);
      write_state(true);
      db_->exec("COMMIT;");
      add_stored(counts, st.compress_s);
      // a clean recording is one self-contained file, readable from read-only places
      db_->exec("PRAGMA journal_mode=DELETE;");
    } catch (const sql::Error& e) {
      fail(e.what(), {});
    }
  }
  db_.reset();
  std::lock_guard lock(mutex_);
  closed_ = true;
}

LogWriter::Stats LogWriter::stats() const {
  std::lock_guard lock(mutex_);
  Stats s = stats_;
  s.queued_bytes = queued_bytes_;
  return s;
}

bool LogWriter::failed() const {
  std::lock_guard lock(mutex_);
  return !stats_.error.empty();
}

void LogWriter::run() {
  std::deque<Item> batch;
  std::vector<int64_t> streams_written;  // sorted ids already in `streams`
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      // one commit per period: batches grow with the load, transactions stay few
      wake_.wait_for(lock, options_.commit_period, [this] { return stopping_; });
      batch.swap(queue_);
      queued_bytes_ = 0;
      if (batch.empty() && stopping_) return;
    }
    if (!batch.empty()) write_batch(batch, streams_written);
    batch.clear();
  }
}

void LogWriter::write_state(bool complete, int64_t first, int64_t last) {
  sql::Stmt put_match(*db_, "INSERT OR REPLACE INTO match(key, value) VALUES (?, ?)");
  if (first < 0) {
    std::lock_guard lock(mutex_);
    first = stats_.first_tick;
    last = stats_.last_tick;
  }
  if (first >= 0) {
    put_match.bind(1, std::string(log_format::kKeyFirstTick)).bind(2, std::to_string(first)).run();
    put_match.bind(1, std::string(log_format::kKeyLastTick)).bind(2, std::to_string(last)).run();
  }
  const uint64_t version = losses_.version();
  if (version != losses_written_ || complete) {
    db_->exec("DELETE FROM losses;");
    sql::Stmt add(*db_,
                  "INSERT INTO losses(topic, partition, writer, cause, first, last, count) "
                  "VALUES (?, ?, ?, ?, ?, ?, ?)");
    for (const LossRow& r : losses_.snapshot()) {
      add.bind(1, r.topic).bind(2, r.partition).bind(3, r.writer).bind(4, r.cause);
      if (r.range) {
        add.bind(5, static_cast<int64_t>(r.range->first))
            .bind(6, static_cast<int64_t>(r.range->last));
      } else {
        add.bind_null(5).bind_null(6);
      }
      add.bind(7, static_cast<int64_t>(r.count)).run();
    }
    put_match.bind(1, std::string(log_format::kKeyDropped))
        .bind(2, std::to_string(losses_.total()))
        .run();
    losses_written_ = version;
  }
  if (complete)
    put_match.bind(1, std::string(log_format::kKeyComplete)).bind(2, std::string("1")).run();
}

void LogWriter::fail(const std::string& error, const std::deque<Item>& batch) {
  try {
    db_->exec("ROLLBACK;");
  } catch (const sql::Error&) {
  }
  std::function<void()> callback;
  {
    std::lock_guard lock(mutex_);
    if (stats_.error.empty()) stats_.error = error;
    for (const Item& item : batch)
      if (const auto* r = std::get_if<Record>(&item)) count_lost(*r, loss_cause::kDisk);
    // what waits in the queue will never be written either
    for (const Item& item : queue_)
      if (const auto* r = std::get_if<Record>(&item)) count_lost(*r, loss_cause::kDisk);
    queue_.clear();
    queued_bytes_ = 0;
    callback = on_failure_;
  }
  // the reserve's space lets the losses and the error reach the file
  if (reserve_fd_ >= 0) {
    ::close(reserve_fd_);
    reserve_fd_ = -1;
  }
  try {
    db_->exec("BEGIN;");
    sql::Stmt put_match(*db_, "INSERT OR REPLACE INTO match(key, value) VALUES (?, ?)");
    put_match.bind(1, std::string(log_format::kKeyError)).bind(2, error).run();
    write_state(false);
    db_->exec("COMMIT;");
  } catch (const sql::Error&) {
    try {
      db_->exec("ROLLBACK;");
    } catch (const sql::Error&) {
    }
  }
  if (callback) callback();
}

void LogWriter::flush_block(int64_t stream, Pending& p, BlockStatements& st,
                            std::map<std::string, TopicCount>& counts) {
  const block::Samples& b = p.samples;
  const auto t0 = std::chrono::steady_clock::now();
  const block::Encoded e = block::encode_smallest(b, p.topic);
  st.compress_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  st.add_block.bind(1, stream)
      .bind(2, b.seq.front())
      .bind(3, b.seq.back())
      .bind(4, static_cast<int64_t>(b.size()))
      .bind(5, *std::min_element(b.source_ns.begin(), b.source_ns.end()))
      .bind(6, *std::max_element(b.source_ns.begin(), b.source_ns.end()))
      .bind(7, static_cast<int64_t>(b.bytes.size()))
      .bind(8, int64_t{e.codec})
      .bind_blob(9, e.seqs.data(), e.seqs.size())
      .bind_blob(10, e.data.data(), e.data.size())
      .run();
  if (p.in_tail > 0) st.drop_tail.bind(1, stream).run();
  TopicCount& c = counts[p.topic];
  c.stored += e.data.size() + e.seqs.size();
  ++c.blocks;
  p.samples.clear();
  p.in_tail = 0;
}

void LogWriter::write_tail(BlockStatements& st) {
  for (auto& [id, p] : pending_) {
    const block::Samples& b = p.samples;
    for (; p.in_tail < b.size(); ++p.in_tail) {
      const size_t i = p.in_tail;
      st.add_tail.bind(1, b.seq[i])
          .bind(2, id)
          .bind(3, b.source_ns[i])
          .bind(4, b.reception_ns[i])
          .bind_blob(5, b.cdr(i), b.cdr_size(i))
          .run();
    }
  }
}

void LogWriter::add_stored(const std::map<std::string, TopicCount>& counts, double compress_s) {
  std::lock_guard lock(mutex_);
  for (const auto& [topic, c] : counts) {
    TopicCount& t = stats_.topics[topic];
    t.stored += c.stored;
    t.blocks += c.blocks;
  }
  stats_.compress_s += compress_s;
}

// Inside the open transaction: the stream's row the first time one of its samples comes.
void LogWriter::add_stream_once(const Stream& s, std::vector<int64_t>& streams_written,
                                std::vector<int64_t>& added) {
  if (std::binary_search(streams_written.begin(), streams_written.end(), s.id) ||
      std::find(added.begin(), added.end(), s.id) != added.end())
    return;
  sql::Stmt add_stream(*db_,
                       "INSERT INTO streams(id, topic, type_name, partition, writer, robot_team, "
                       "robot_number) VALUES (?, ?, ?, ?, ?, ?, ?)");
  add_stream.bind(1, s.id)
      .bind(2, s.topic)
      .bind(3, s.type_name)
      .bind(4, s.partition)
      .bind(5, s.writer);
  if (s.robot) {
    add_stream.bind(6, std::string(team_name(s.robot->team))).bind(7, int64_t{s.robot->number});
  } else {
    add_stream.bind_null(6).bind_null(7);
  }
  add_stream.run();
  added.push_back(s.id);
}

void LogWriter::write_batch(std::deque<Item>& batch, std::vector<int64_t>& streams_written) {
  if (failed()) {
    std::lock_guard lock(mutex_);
    for (const Item& item : batch)
      if (const auto* r = std::get_if<Record>(&item)) count_lost(*r, loss_cause::kDisk);
    return;
  }
  std::map<std::string, TopicCount> counts;
  uint64_t rows = 0;
  int64_t first_tick = -1, last_tick = -1;
  double compress_s = 0;
  try {
    BlockStatements st(*db_);
    sql::Stmt put_match(*db_, "INSERT OR REPLACE INTO match(key, value) VALUES (?, ?)");
    db_->exec("BEGIN;");
    std::vector<int64_t> added;
    for (const Item& item : batch) {
      if (const auto* m = std::get_if<MatchEntry>(&item)) {
        put_match.bind(1, m->key).bind(2, m->value).run();
        continue;
      }
      const Record& r = std::get<Record>(item);
      const Stream& s = *r.stream;
      add_stream_once(s, streams_written, added);
      Pending& p = pending_[s.id];
      if (p.topic.empty()) p.topic = s.topic;
      p.samples.add(++next_seq_, r.source_ns, r.reception_ns, r.cdr.data(), r.cdr.size());
      if (p.samples.size() >= log_format::kBlockSamples ||
          p.samples.bytes.size() >= log_format::kBlockBytes)
        flush_block(s.id, p, st, counts);
      TopicCount& c = counts[s.topic];
      ++c.written;
      c.bytes += r.cdr.size();
      ++rows;
      if (r.tick >= 0) {
        if (first_tick < 0 || r.tick < first_tick) first_tick = r.tick;
        last_tick = std::max(last_tick, r.tick);
      }
    }
    write_tail(st);
    compress_s = st.compress_s;
    {
      std::lock_guard lock(mutex_);
      if (stats_.first_tick >= 0 && (first_tick < 0 || stats_.first_tick < first_tick))
        first_tick = stats_.first_tick;
      last_tick = std::max(stats_.last_tick, last_tick);
    }
    write_state(false, first_tick, last_tick);
    db_->exec("COMMIT;");
    streams_written.insert(streams_written.end(), added.begin(), added.end());
    std::sort(streams_written.begin(), streams_written.end());
  } catch (const sql::Error& e) {
    // a failed log (disk full, file removed) keeps what was committed and records no more
    fail(e.what(), batch);
    return;
  }
  add_stored(counts, compress_s);
  std::lock_guard lock(mutex_);
  stats_.first_tick = first_tick;
  stats_.last_tick = last_tick;
  for (const auto& [topic, c] : counts) {
    TopicCount& t = stats_.topics[topic];
    t.written += c.written;
    t.bytes += c.bytes;
  }
  stats_.written += rows;
}

}  // namespace qs::recording
