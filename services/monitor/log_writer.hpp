// The recording's disk side: a SQLite file (schema in log_format.hpp) written by a thread
// of its own from a queue, in one transaction per commit period.
//
// Reads: Records pushed by the recorder (any thread). Writes: the log file, WAL journal
// with synchronous=NORMAL while recording (survives kill -9 up to the last commit; see
// DDS-NOTES), switched back to a single self-contained file at a clean close.
// push() never waits for the disk: when more than `max_queued_bytes` wait, the sample is
// dropped and counted instead, so a slow disk never stalls the DDS side.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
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

#include "common/util/robot_id.hpp"
#include "services/monitor/sqlite.hpp"

namespace qs::monitor {

// A log that cannot be created or read; the message names the path.
class LogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One (topic, partition, writing participant) of a recording: a row of `streams`.
struct Stream {
  int64_t id = 0;               // > 0, unique in the recording
  std::string topic;            // "qs_camera_frame"
  std::string type_name;        // "qs::msg::CameraFrame"
  std::string partition;        // the writer's partitions, comma separated; "" = default
  std::string writer;           // the writing participant's entity name
  std::optional<RobotKey> robot;  // from a robot/<team>/<n> partition
};

// One sample to record: a row of `sample_data`.
struct Record {
  std::shared_ptr<const Stream> stream;
  int64_t source_ns = 0;     // ns since the epoch, writer's stamp
  int64_t reception_ns = 0;  // ns since the epoch, when the monitor took it
  std::vector<uint8_t> cdr;  // serialized sample, encapsulation header first
};

class LogWriter {
 public:
  struct Options {
    size_t max_queued_bytes = size_t{256} << 20;
    std::chrono::milliseconds commit_period{100};
  };
  struct TopicCount {
    uint64_t written = 0;  // rows committed
    uint64_t dropped = 0;  // lost to a full queue or a failed log
    uint64_t bytes = 0;    // CDR bytes committed
  };
  struct Stats {
    std::map<std::string, TopicCount> topics;
    uint64_t written = 0;
    uint64_t dropped = 0;
    size_t queued_bytes = 0;
    std::string error;  // the first write error; recording stopped there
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
  // Writes everything queued, stops the writer thread and closes the file.
  void close();
  Stats stats() const;
  bool failed() const;

 private:
  struct MatchEntry {
    std::string key, value;
  };
  using Item = std::variant<Record, MatchEntry>;

  void run();
  void write_batch(std::deque<Item>& batch, std::vector<int64_t>& streams_written);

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
  std::thread thread_;
};

}  // namespace qs::monitor
