// What a recording lost, by stream and cause: the monitor's own account of its losses
// (docs/recording.md, "Losses").
//
// Reads: sequence numbers of received samples (SequenceGaps), DDS loss statuses, queue and
// disk drops, reported by the recorder's thread and the log writer's thread.
// Writes: nothing itself; the log writer stores snapshot() in the `losses` table.
// Cost: O(1) per sample in order; one small vector of ranges per stream and cause.
// Threads: LossBook is safe to use from any thread; SequenceGaps is not (one owner).
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace qs::recording {

// Why samples are missing from a recording (the `cause` column of `losses`).
namespace loss_cause {
inline constexpr const char* kGap = "gap";                 // numbers the stream skipped
inline constexpr const char* kSuperseded = "superseded";   // state topic: a newer state replaced it
inline constexpr const char* kSampleLost = "sample_lost";  // DDS sample-lost status of a reader
// DDS sample-rejected status: a reliable reader's full history (flow control; the writer
// resends, and a sample it no longer holds shows as a gap), so not counted as lost
inline constexpr const char* kSampleRejected = "sample_rejected";
inline constexpr const char* kQueueFull = "queue_full";  // the log writer's queue was full
inline constexpr const char* kDisk = "disk";             // never written: the log failed
}  // namespace loss_cause

// A run of missing numbers [first, last].
struct Range {
  uint64_t first = 0;
  uint64_t last = 0;
  uint64_t size() const { return last - first + 1; }
};

// The numbers of one writer's stream as they arrive (ticks, frames, event seqs).
// Numbers that go back or repeat (a republished state, a late joiner's history) are not
// gaps; the next gap is measured from the highest number seen.
class SequenceGaps {
 public:
  // The gap that `n` closes, if it skips numbers after the highest one seen.
  std::optional<Range> observe(uint64_t n) {
    std::optional<Range> gap;
    if (seen_ && n > highest_ + 1) gap = Range{highest_ + 1, n - 1};
    if (!seen_ || n > highest_) highest_ = n;
    seen_ = true;
    return gap;
  }
  bool seen() const { return seen_; }
  uint64_t highest() const { return highest_; }

 private:
  bool seen_ = false;
  uint64_t highest_ = 0;
};

// One row of the `losses` table.
struct LossRow {
  std::string topic;
  std::string partition;       // "" when the loss is the reader's, not one writer's
  std::string writer;          // participant name; "" as above
  std::string cause;           // loss_cause
  std::optional<Range> range;  // the numbers missing (ticks, frames, seqs), when known
  uint64_t count = 0;          // samples missing; for a merged tail row, less than its span
};

// The losses of a recording, accumulated from every thread.
class LossBook {
 public:
  // At most this many ranges are kept per (stream, cause); later ones merge into the last
  // row (its count stays exact, its range then spans numbers that did arrive).
  static constexpr size_t kMaxRanges = 256;

  // Numbers [first, last] missing from a stream: all of them, or `count` of them when the
  // stream's numbers step by more than one (the recorded camera frames 1, 16, 31, ...).
  void add_range(const std::string& topic, const std::string& partition, const std::string& writer,
                 const std::string& cause, Range range, std::optional<uint64_t> count = {});
  // `count` samples lost; `number` is the lost sample's number when known.
  void add_count(const std::string& topic, const std::string& partition, const std::string& writer,
                 const std::string& cause, uint64_t count, std::optional<uint64_t> number = {});

  std::vector<LossRow> snapshot() const;
  // Samples lost, all causes but `superseded` and `sample_rejected` (not losses).
  uint64_t total() const;
  // Per cause, every cause with a loss.
  std::map<std::string, uint64_t> by_cause() const;
  // Bumped on every change; lets a writer rewrite the table only when it changed.
  uint64_t version() const;

 private:
  using Key = std::tuple<std::string, std::string, std::string, std::string>;
  struct Entry {
    std::vector<Range> ranges;
    std::vector<uint64_t> counts;  // per range
    uint64_t unranged = 0;         // lost samples without a number
  };
  mutable std::mutex mutex_;
  std::map<Key, Entry> entries_;
  uint64_t version_ = 0;
};

// "1234 lost (gap 1200, queue_full 34)", or "0 lost" (the stats and summary lines).
std::string format_losses(const std::map<std::string, uint64_t>& by_cause);

}  // namespace qs::recording
