// The recording's disk side: a SQLite file (schema in log_format.hpp) written by a thread
// of its own from a queue, in one transaction per commit period. The samples of each
// stream are gathered into blocks of log_format::kBlockSamples and compressed together
// (sample_block.hpp); until its block is full a sample waits, uncompressed, in
// sample_tail, so every commit holds every sample pushed before it. Cost per sample on the
// writer thread: a copy into its block, one row insert into the tail and its share of the
// block's compression and insert (docs/recording.md has the measured figures).
//
// Reads: Records pushed by the recorder (any thread). Writes: the log file, WAL journal
// with synchronous=NORMAL while recording (survives kill -9 up to the last commit; see
// measured in docs/recording.md), switched back to a single self-contained file at a clean close.
// push() never waits for the disk: when more than `max_queued_bytes` wait, the sample is
// dropped and counted instead (loss cause queue_full), so a slow disk never stalls the DDS
// side. Every commit also writes the recording's state into the match table: the tick
// range recorded so far, `complete` 0 (1 only after a clean close) and, when they changed,
// the losses (LossBook) into the `losses` table; so a log cut by kill -9 says what it is.
// Disk errors: the first failed commit stops the recording. The samples of that batch and
// every later one are lost to the disk (cause disk, never queue_full); the writer frees a
// space reserve it holds on the log's file system (an unlinked file of kReserveBytes) so
// that the losses and the error still reach the file, then calls the failure callback.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <variant>
#include <vector>

#include "common/recording/losses.hpp"
#include "common/recording/sample_block.hpp"
#include "common/recording/sqlite.hpp"
#include "common/util/robot_id.hpp"

namespace qs::recording {

// A log that cannot be created or read; the message names the path.
class LogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One (topic, partition, writing participant) of a recording: a row of `streams`.
struct Stream {
  int64_t id = 0;                 // > 0, unique in the recording
  std::string topic;              // "qs_camera_frame"
  std::string type_name;          // "qs::msg::CameraFrame"
  std::string partition;          // the writer's partitions, comma separated; "" = default
  std::string writer;             // the writing participant's entity name
  std::optional<RobotKey> robot;  // from a robot/<team>/<n> partition
};

// One sample to record: a row of `sample_data`.
struct Record {
  std::shared_ptr<const Stream> stream;
  int64_t source_ns = 0;     // ns since the epoch, writer's stamp
  int64_t reception_ns = 0;  // ns since the epoch, when the monitor took it
  std::vector<uint8_t> cdr;  // serialized sample, encapsulation header first
  int64_t tick = -1;         // the simulator tick it belongs to, -1 if it names none
  int64_t seq = -1;          // its stream number (tick, frame, seq) for loss ranges, -1 if none
};

class LogWriter {
 public:
  struct Options {
    size_t max_queued_bytes = size_t{256} << 20;
    std::chrono::milliseconds commit_period{100};
  };
  // Space held back on the log's file system for the last words of a full disk.
  static constexpr long kReserveBytes = 256 * 1024;
  struct TopicCount {
    uint64_t written = 0;  // rows committed
    uint64_t dropped = 0;  // lost to a full queue
    uint64_t disk = 0;     // lost to a failed log (disk full, I/O error)
    uint64_t bytes = 0;    // CDR bytes committed
    uint64_t stored = 0;   // bytes of the compressed blocks written (data and seqs)
    uint64_t blocks = 0;   // blocks written
  };
  struct Stats {
    std::map<std::string, TopicCount> topics;
    uint64_t written = 0;
    uint64_t dropped = 0;  // queue full
    uint64_t disk = 0;     // failed log
    size_t queued_bytes = 0;
    int64_t first_tick = -1;  // tick range of the committed samples, -1: none yet
    int64_t last_tick = -1;
    std::string error;      // the first write error; recording stopped there
    double compress_s = 0;  // writer thread time spent compressing blocks
  };

  // Creates the recording at `path`: parent directories as needed, replacing an earlier
  // recording or an empty file (never another kind of file), then writes the schema and
  // the `match` entries. Throws LogError naming the path.
  LogWriter(const std::string& path, const std::vector<std::pair<std::string, std::string>>& match,
            Options options);
  explicit LogWriter(const std::string& path,
                     const std::vector<std::pair<std::string, std::string>>& match = {})
      : LogWriter(path, match, Options{}) {}
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  const std::string& path() const { return path_; }
  // Queues a sample; false if it was dropped (queue full, log failed or closed).
  bool push(Record&& record);
  // Sets a match-table entry, in order with the samples queued before it.
  void set_match(const std::string& key, const std::string& value);
  // Writes everything queued, stops the writer thread and closes the file; the recording
  // is marked complete unless the log failed.
  void close();
  Stats stats() const;
  bool failed() const;
  // The losses of the recording: the recorder adds its own, the writer adds queue and disk.
  LossBook& losses() { return losses_; }
  // Called once, on the writer's thread, right after the first write error.
  void on_failure(std::function<void()> fn);

 private:
  struct MatchEntry {
    std::string key, value;
  };
  using Item = std::variant<Record, MatchEntry>;

  void run();
  void write_batch(std::deque<Item>& batch, std::vector<int64_t>& streams_written);
  // The recording's state rows (tick range, losses) inside the open transaction; the tick
  // range is the committed one unless `first` >= 0 gives the one being committed.
  void write_state(bool complete, int64_t first = -1, int64_t last = -1);
  // After the first write error: counts the batch as lost, frees the reserve, writes what it can.
  void fail(const std::string& error, const std::deque<Item>& batch);
  void count_lost(const Record& r, const char* cause);
  // The samples of one stream not in a block yet; the first `in_tail` are in sample_tail.
  struct Pending {
    std::string topic;
    block::Samples samples;
    size_t in_tail = 0;
  };
  struct BlockStatements;
  // Compresses a stream's pending samples into a block (inside the open transaction).
  void flush_block(int64_t stream, Pending& p, BlockStatements& st,
                   std::map<std::string, TopicCount>& counts);
  // The pending samples not in sample_tail yet go there, so a commit holds every sample.
  void write_tail(BlockStatements& st);
  void add_stored(const std::map<std::string, TopicCount>& counts, double compress_s);
  void add_stream_once(const Stream& s, std::vector<int64_t>& streams_written,
                       std::vector<int64_t>& added);

  std::string path_;
  Options options_;
  std::optional<sql::Db> db_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Item> queue_;
  size_t queued_bytes_ = 0;
  bool stopping_ = false;
  bool closed_ = false;
  Stats stats_;
  LossBook losses_;
  uint64_t losses_written_ = UINT64_MAX;  // LossBook version in the file (writer thread)
  std::map<int64_t, Pending> pending_;    // by stream id (writer thread, then close())
  int64_t next_seq_ = 0;                  // the last sample's seq (writer thread)
  int reserve_fd_ = -1;
  std::function<void()> on_failure_;
  std::thread thread_;
};

}  // namespace qs::recording
