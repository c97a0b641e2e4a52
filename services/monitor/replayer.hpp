// Replay: republishes a recording on a domain with its original topics and partitions.
//
// Reads: a LogReader. Writes: every recorded sample, with its recorded source timestamp,
// from a participant named "replay" with one publisher per recorded partition and one
// writer per (topic, partition), all created up front (writers created on the fly lose
// samples to discovery). Timing: the gaps between samples as the monitor took
// them, divided by `rate`; rate 0 publishes as fast as possible. Writers are reliable
// keep-all (recorded_topics.hpp): at any rate a write waits while the reliable readers lag,
// and the end waits for their acknowledgements, so every sample reaches every reliable
// reader or is counted as undelivered (best-effort readers get no such promise). Samples the
// topic's type refuses (a corrupt blob) are counted and skipped, as are topics the project no
// longer has.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/dds/raw.hpp"
#include "common/recording/log_reader.hpp"
#include "services/monitor/recorded_topics.hpp"

namespace qs::monitor {

// Replay could not start (readers missing); the message says which writers.
class ReplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ReplayOptions {
  dds::DomainConfig domain;
  double rate = 1.0;        // speed factor; 0 = as fast as possible
  size_t wait_readers = 1;  // readers every writer must have before the start
  std::chrono::milliseconds wait_timeout{10000};
  std::string participant_name = "replay";
};

struct ReplayStats {
  uint64_t published = 0;    // written and kept by the writer until acknowledged
  uint64_t undelivered = 0;  // a write waited kReplayMaxBlocking for acknowledgements in vain
  // writers whose reliable readers had not acknowledged everything at the end (kAckTimeout)
  std::vector<std::string> unacknowledged;
  uint64_t refused = 0;  // not a valid sample of its topic's type
  uint64_t skipped = 0;  // topic unknown to this build
  bool interrupted = false;
  double seconds = 0;  // wall time of the run
};

class Replayer {
 public:
  // How long the end waits, for all writers together, for the readers' acknowledgements.
  static constexpr std::chrono::milliseconds kAckTimeout{10000};

  // Creates the participant, publishers and writers; throws dds::Error.
  Replayer(const recording::LogReader& log, const ReplayOptions& options);
  ~Replayer();
  Replayer(const Replayer&) = delete;
  Replayer& operator=(const Replayer&) = delete;

  // Topics of the log this build does not know (their samples are skipped).
  const std::vector<std::string>& unknown_topics() const { return unknown_; }
  size_t writer_count() const { return writers_.size(); }
  // Waits until every writer has options.wait_readers matched readers. Throws ReplayError
  // naming the writers still short of readers after the timeout, or on shutdown.
  void wait_for_readers() const;
  // Publishes the whole log (stops early on shutdown), then waits for reliable readers to
  // acknowledge. Warnings (first refused sample per stream) go to `warnings`.
  ReplayStats run(std::ostream& warnings);

 private:
  struct Output {
    std::string topic, partition;
    std::unique_ptr<dds::RawWriter> writer;
  };
  // false if shutdown was requested during the wait
  bool sleep_until(std::chrono::steady_clock::time_point t) const;

  const recording::LogReader& log_;
  ReplayOptions options_;
  dds::Participant participant_;
  std::map<std::string, std::unique_ptr<dds::RawTopic>> topics_;
  std::map<std::string, std::unique_ptr<dds::Publisher>> publishers_;
  std::vector<Output> writers_;
  std::map<int64_t, dds::RawWriter*> by_stream_;  // null: skipped
  std::vector<std::string> unknown_;
  dds::GuardCondition shutdown_;
  dds::WaitSet sleeper_;
};

}  // namespace qs::monitor
