// The recording's DDS side: a participant named "monitor" with a subscriber on every
// partition ("*") and a raw reader on every topic of recorded_topics.hpp.
//
// Reads: every sample of every topic in the domain, with its writer's partition and
// participant name (common/dds/raw.hpp). Writes: one Record per kept sample into the
// LogWriter, which never blocks; camera frames are decimated to every Nth frame per
// stream (one stream per robot: its partition). When asked, the seed of the first
// game state goes into the match table.
// Camera frames come from one of two places (CameraSource): the robots' partitions, every
// frame, the first of every N received kept; or the simulator's record partitions
// (record/robot/<team>/<n>, types.hpp), which hold the frames due for recording alone
// (numbers 1, 1 + N, ...): those are kept and stored under the robot's partition, the
// frames between them count as skipped, a due one missing as a gap.
// Losses: every received sample's number (tick, frame, seq: recorded_topics.hpp) is checked
// per writer and instance before the decimation; skipped numbers go to the LogWriter's loss
// book as gaps (a game state's as `superseded`: keep-last 1, expected under load; a vision
// report's only in lockstep, as real-time vision skips frames by design), and so do the
// readers' DDS sample-lost and sample-rejected counts (polled every 100 ms).
// Cost: one decode of each sample's header fields (cdr.hpp) and one map lookup per sample.
// Threads: one; the caller's. Shutdown (dds::Shutdown) wakes run_until.
// Wake-ups: after taking what woke it, run_until lets `batch_window` pass before it waits
// again, so a match's ~1,500 samples per simulated second are taken in batches instead of
// one wake-up (two thread switches) each; the readers' histories hold seconds.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "common/dds/raw.hpp"
#include "common/dds/types.hpp"
#include "common/recording/log_writer.hpp"
#include "services/monitor/recorded_topics.hpp"

namespace qs::monitor {

using recording::SequenceGaps;
using recording::Stream;

// Keeps the first of every `every` samples of each stream.
class Decimator {
 public:
  explicit Decimator(int every) : every_(every < 1 ? 1 : static_cast<uint64_t>(every)) {}
  bool keep(int64_t stream) { return seen_[stream]++ % every_ == 0; }

 private:
  uint64_t every_;
  std::unordered_map<int64_t, uint64_t> seen_;
};

enum class CameraSource {
  kRobots,  // every frame in the robots' partitions (any publisher; a replay)
  kRecord,  // the simulator's copies of the due frames in record/robot/<team>/<n>
};
// "robots" | "record"; false for another text.
bool parse_camera_source(const std::string& text, CameraSource& out);

struct RecorderOptions {
  dds::DomainConfig domain;
  int camera_every = 15;  // record every Nth camera frame per robot; 1 = all
  CameraSource camera_from = CameraSource::kRobots;
  bool seed_from_game_state = false;  // put the first game state's seed into the match table
  std::string participant_name = "monitor";
  std::chrono::milliseconds batch_window{10};  // 0: take every sample as it comes
};

class Recorder {
 public:
  struct TopicStats {
    uint64_t received = 0;  // samples taken from DDS
    // left out by the camera decimation; from the record partitions also the frames the
    // simulator did not send there (not due), counted from the numbers of those it sent
    uint64_t skipped = 0;
  };

  // Creates every reader; throws dds::Error. `log` must outlive the recorder.
  Recorder(const RecorderOptions& options, recording::LogWriter& log);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Records until `deadline` or a shutdown request; true if shutdown was requested (or
  // interrupt() was called).
  bool run_until(std::chrono::steady_clock::time_point deadline);
  // Makes run_until return true at once; callable from any thread (a failed log).
  void interrupt();
  // Takes whatever the readers hold now (at the end, so nothing that arrived is lost).
  void drain();
  // Per topic name, in recorded_topics() order.
  std::vector<std::pair<std::string, TopicStats>> stats() const;
  const dds::Participant& participant() const { return participant_; }
  // Wake-ups that took samples (batches); with the batch window far fewer than samples.
  uint64_t batches() const { return batches_; }

 private:
  struct TopicReader;
  void take(TopicReader& t);
  bool keep_recorded_frame(TopicReader& t, const Stream& stream, const dds::RawSample& s,
                           const SampleNumbers& n);
  std::shared_ptr<const Stream> stream_for(const TopicReader& t, const dds::RawSample& s);
  void poll_seed();
  void poll_loss_status();

  RecorderOptions options_;
  recording::LogWriter& log_;
  dds::Participant participant_;
  dds::WriterDirectory directory_;
  dds::Subscriber subscriber_;
  dds::Subscriber record_subscriber_;  // record/*: the camera readers of CameraSource::kRecord
  std::vector<std::unique_ptr<dds::RawTopic>> raw_topics_;
  std::vector<std::unique_ptr<TopicReader>> readers_;
  dds::GuardCondition shutdown_;
  dds::GuardCondition interrupt_;
  dds::WaitSet waitset_;
  dds::WaitSet guard_waitset_;  // the shutdown and interrupt guards alone: the batch window
  Decimator camera_;
  int64_t next_stream_id_ = 1;
  std::map<std::pair<const TopicReader*, dds_instance_handle_t>, std::shared_ptr<const Stream>>
      by_writer_;
  std::map<std::tuple<std::string, std::string, std::string>, std::shared_ptr<const Stream>>
      by_name_;
  // per (writer, instance): the numbers seen
  std::map<std::pair<dds_instance_handle_t, dds_instance_handle_t>, SequenceGaps> sequences_;
  bool lockstep_ = false;  // the clock mode of the newest game state
  bool warned_not_due_ = false;
  uint64_t batches_ = 0;
  std::chrono::steady_clock::time_point next_status_{};
  // the seed's source, dropped once read
  std::unique_ptr<dds::Topic<qs_msg_GameState>> seed_topic_;
  std::unique_ptr<dds::Reader<qs_msg_GameState>> seed_reader_;
  std::unique_ptr<dds::ReadCondition> seed_ready_;
};

}  // namespace qs::monitor
