// Reading a recording (schema in log_format.hpp) for replay and summaries.
// Opens the file read-only and never changes it, unless opened writable for the one writer of
// derived tables (decoded_tables.hpp), which adds them through db().
// Schema 4 (compressed blocks): the visits decompress each block once and merge the streams
// back into recording order, holding about one block per stream; cdr_of() finds a sample's
// block through an index of every sequence number (8 bytes per sample, filled by the visits
// and completed from the blocks' seqs on first need) and keeps the 64 blocks used last decoded.
// Schema 1-3 logs are read row by row as before. A damaged block is a LogError naming the file, the
// block's row and its topic.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/recording/log_writer.hpp"
#include "common/recording/losses.hpp"
#include "common/recording/sample_block.hpp"
#include "common/recording/sqlite.hpp"

namespace qs::recording {

// What the log holds for one topic in one partition (all writers together).
struct PartitionSummary {
  std::string topic;
  std::string partition;
  std::string writers;  // participant names, comma separated
  uint64_t samples = 0;
  uint64_t bytes = 0;    // CDR bytes
  uint64_t stored = 0;   // bytes on disk for them (compressed blocks and tail; schema < 4: CDR)
  int64_t first_ns = 0;  // source timestamps, ns since the epoch
  int64_t last_ns = 0;
};

// One recorded sample; `cdr` points into the reader, valid during the visit only.
struct LoggedSample {
  int64_t rowid = 0;  // its place in the recording order: fetch it again with LogReader::cdr_of
  int64_t stream = 0;
  int64_t source_ns = 0;
  int64_t reception_ns = 0;
  const uint8_t* cdr = nullptr;
  size_t size = 0;
};

class LogReader {
 public:
  // Throws LogError naming the path: missing file, not a recording, newer schema.
  explicit LogReader(const std::string& path, bool writable = false);
  const std::string& path() const { return path_; }
  std::map<std::string, std::string> match() const;
  // Every row of `streams`, by id (Stream::robot is not filled in).
  std::vector<Stream> streams() const;
  // The rows of `losses`, by topic, partition, writer, cause, first; none in a schema 1 log.
  std::vector<LossRow> losses() const;
  // Per topic and partition, sorted by both.
  std::vector<PartitionSummary> summary() const;
  // Visits every sample in the order the monitor took them; fn returns false to stop.
  void for_each(const std::function<bool(const LoggedSample&)>& fn) const;
  // The same, for the samples of the named topics only (the others are not read at all).
  void for_each_of(const std::vector<std::string>& topics,
                   const std::function<bool(const LoggedSample&)>& fn) const;
  // The serialized sample visited with that rowid; false if there is no such sample.
  bool cdr_of(int64_t rowid, std::vector<uint8_t>& cdr) const;
  // The connection (read-only unless opened writable).
  const sql::Db& db() const { return db_; }
  int schema() const { return schema_; }

 private:
  using Visitor = std::function<bool(const LoggedSample&)>;
  void visit_rows(const std::string& where, const Visitor& fn) const;
  void visit_blocks(const std::string& where, const Visitor& fn) const;
  // A decoded block (cached); throws LogError if it is damaged.
  std::shared_ptr<const block::Samples> load_block(int64_t id) const;
  std::string stream_ids(const std::vector<std::string>& topics) const;
  // The rowid -> block index: filled by every visit for the blocks it reads, and for all
  // blocks (their seqs only) the first time cdr_of() meets a rowid no visit gave.
  void index_block(int64_t id, const block::Samples& samples) const;
  bool known_block(int64_t rowid) const;
  void index_all_blocks() const;

  std::string path_;
  sql::Db db_;
  int schema_ = 0;
  mutable std::vector<std::pair<int64_t, std::shared_ptr<const block::Samples>>> cache_;
  mutable std::vector<int64_t> block_of_seq_;  // schema 4: block id by seq - 1, 0 if none
  mutable bool index_complete_ = false;
};

}  // namespace qs::recording
