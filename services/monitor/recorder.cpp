#include "services/monitor/recorder.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstring>
#include <thread>

#include "common/recording/log_format.hpp"

namespace qs::monitor {

using namespace qs::recording;

struct Recorder::TopicReader {
  // `best_effort` makes the twin that keeps only the samples of best-effort writers
  TopicReader(const dds::Subscriber& sub, const RecordedTopic& t, const dds::RawTopic& raw,
              bool best_effort, dds::WriterDirectory& directory)
      : topic(&t),
        raw_topic(&raw),
        reader(sub, raw, recording_qos(t, !best_effort), directory),
        best_effort_twin(best_effort),
        is_camera(std::strcmp(t.name, topics::kCameraFrame) == 0),
        is_game_state(std::strcmp(t.name, topics::kGameState) == 0),
        is_vision(std::strcmp(t.name, topics::kVisionReport) == 0) {}
  const RecordedTopic* topic;
  const dds::RawTopic* raw_topic;
  dds::RawReader reader;
  bool best_effort_twin;
  bool is_camera, is_game_state, is_vision;
  TopicStats stats;
  dds::RawReader::LossStatus reported;  // DDS loss statuses already in the loss book
};

namespace {
constexpr intptr_t kShutdownTag = -1;
constexpr intptr_t kSeedTag = -2;
constexpr auto kStatusPeriod = std::chrono::milliseconds(100);

// The partitions as a stream names them; a record partition as the robot's own.
std::string join(const std::vector<std::string>& parts) {
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : ",") + topics::recorded_from(p);
  return out;
}

bool in_record_partition(const dds::WriterInfo& w) {
  for (const auto& p : w.partitions)
    if (topics::is_record_partition(p)) return true;
  return false;
}
}  // namespace

bool parse_camera_source(const std::string& text, CameraSource& out) {
  if (text == "robots")
    out = CameraSource::kRobots;
  else if (text == "record")
    out = CameraSource::kRecord;
  else
    return false;
  return true;
}

Recorder::Recorder(const RecorderOptions& options, LogWriter& log)
    : options_(options),
      log_(log),
      participant_(options.domain, options.participant_name),
      directory_(participant_),
      subscriber_(participant_, {"*"}),
      record_subscriber_(participant_, {std::string(topics::kRecordPrefix) + "*"}),
      shutdown_(participant_),
      interrupt_(participant_),
      waitset_(participant_),
      guard_waitset_(participant_),
      camera_(options.camera_every) {
  for (const auto& t : recorded_topics()) {
    raw_topics_.push_back(std::make_unique<dds::RawTopic>(participant_, t.name, t.descriptor));
    for (bool best_effort : {false, true}) {
      if (best_effort && t.kind != TopicKind::kStream) continue;
      const bool from_record = options.camera_from == CameraSource::kRecord &&
                               std::strcmp(t.name, topics::kCameraFrame) == 0;
      readers_.push_back(
          std::make_unique<TopicReader>(from_record ? record_subscriber_ : subscriber_, t,
                                        *raw_topics_.back(), best_effort, directory_));
      readers_.back()->reader.attach(waitset_, static_cast<intptr_t>(readers_.size() - 1));
    }
  }
  waitset_.attach(shutdown_, kShutdownTag);
  waitset_.attach(interrupt_, kShutdownTag);
  guard_waitset_.attach(shutdown_, kShutdownTag);
  guard_waitset_.attach(interrupt_, kShutdownTag);
  dds::Shutdown::watch(shutdown_);
  if (options.seed_from_game_state) {
    seed_topic_ = std::make_unique<dds::Topic<qs_msg_GameState>>(participant_, topics::kGameState);
    seed_reader_ = std::make_unique<dds::Reader<qs_msg_GameState>>(subscriber_, *seed_topic_,
                                                                   dds::Qos::state(1));
    seed_ready_ = std::make_unique<dds::ReadCondition>(seed_reader_->handle());
    waitset_.attach(*seed_ready_, kSeedTag);
  }
}

Recorder::~Recorder() { dds::Shutdown::unwatch(shutdown_); }

void Recorder::interrupt() { interrupt_.trigger(); }

bool Recorder::run_until(std::chrono::steady_clock::time_point deadline) {
  for (;;) {
    if (dds::Shutdown::requested() || interrupt_.triggered()) return true;
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_status_) {
      poll_loss_status();
      next_status_ = now + kStatusPeriod;
    }
    if (now >= deadline) return false;
    // bounded wait: a far deadline would overflow the nanosecond count
    const auto wait =
        std::min<std::chrono::steady_clock::duration>(deadline - now, std::chrono::seconds(1));
    bool took = false;
    for (intptr_t tag : waitset_.wait(wait)) {
      if (tag == kShutdownTag) return true;
      if (tag == kSeedTag) {
        poll_seed();
        continue;
      }
      take(*readers_[static_cast<size_t>(tag)]);
      took = true;
    }
    batches_ += took;
    // the samples that follow gather meanwhile and are taken on the next wake-up
    if (took && options_.batch_window.count() > 0) {
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left > std::chrono::steady_clock::duration::zero())
        for (intptr_t tag : guard_waitset_.wait(
                 std::min<std::chrono::steady_clock::duration>(left, options_.batch_window)))
          if (tag == kShutdownTag) return true;
    }
  }
}

void Recorder::drain() {
  for (auto& t : readers_) take(*t);
  poll_loss_status();
  // a game state was recorded: its seed is on the way to the seed reader too
  bool have_state = false;
  for (auto& t : readers_)
    have_state |= std::strcmp(t->topic->name, topics::kGameState) == 0 && t->stats.received > 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  poll_seed();
  while (seed_reader_ && have_state && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    poll_seed();
  }
}

void Recorder::poll_loss_status() {
  for (auto& t : readers_) {
    const dds::RawReader::LossStatus now = t->reader.loss_status();
    log_.losses().add_count(t->topic->name, "", "", loss_cause::kSampleLost,
                            now.lost - t->reported.lost);
    log_.losses().add_count(t->topic->name, "", "", loss_cause::kSampleRejected,
                            now.rejected - t->reported.rejected);
    t->reported = now;
  }
}

void Recorder::take(TopicReader& t) {
  t.reader.take([&](dds::RawSample&& s) {
    // a reliable writer's samples are the reliable twin's
    if (t.best_effort_twin && s.writer->reliable) return;
    const bool recorded_frame = t.is_camera && options_.camera_from == CameraSource::kRecord;
    // reading the robots' frames: the simulator's copies of some of them are not news
    if (t.is_camera && !recorded_frame && in_record_partition(*s.writer)) return;
    ++t.stats.received;
    std::shared_ptr<const Stream> stream = stream_for(t, s);
    const SampleNumbers n = sample_numbers(*t.topic, s.cdr.data(), s.cdr.size());
    if (recorded_frame && !keep_recorded_frame(t, *stream, s, n)) return;
    if (t.is_game_state && n.seq) lockstep_ = n.lockstep;
    // real-time vision skips frames by design; in lockstep every frame gets its report
    if (n.seq && !recorded_frame && (!t.is_vision || lockstep_)) {
      SequenceGaps& gaps = sequences_[{s.publication, s.instance}];
      if (const auto gap = gaps.observe(*n.seq))
        log_.losses().add_range(stream->topic, stream->partition, stream->writer,
                                t.is_game_state ? loss_cause::kSuperseded : loss_cause::kGap, *gap);
    }
    if (t.is_camera && !recorded_frame && !camera_.keep(stream->id)) {
      ++t.stats.skipped;
      return;
    }
    log_.push(Record{std::move(stream), s.source_time, s.reception_time, std::move(s.cdr),
                     n.tick ? static_cast<int64_t>(*n.tick) : -1,
                     n.seq ? static_cast<int64_t>(*n.seq) : -1});
  });
}

// A frame from a record partition: the simulator sent frames 1, 1 + N, ... there (N its
// monitor.camera_every). Gaps are counted over those due frames alone, the frames between
// two of them as skipped; a frame not due under our N (the simulator records another rate)
// is skipped too, with one warning.
bool Recorder::keep_recorded_frame(TopicReader& t, const Stream& stream, const dds::RawSample& s,
                                   const SampleNumbers& n) {
  if (!n.seq) return true;  // not decodable: recorded as it came
  const uint64_t every = static_cast<uint64_t>(std::max(options_.camera_every, 1));
  const uint64_t frame = *n.seq;
  if (!topics::frame_due_for_recording(frame, options_.camera_every)) {
    if (!warned_not_due_)
      spdlog::warn(
          "monitor: camera frame {} of {} is not one of 1 in {}: the simulator records another "
          "rate (monitor.camera_every); keeping 1 in {} of the frames it sends",
          frame, stream.partition, every, every);
    warned_not_due_ = true;
    ++t.stats.skipped;
    return false;
  }
  // the due frames numbered 1, 2, ...
  const uint64_t index = (frame - 1) / every + 1;
  SequenceGaps& gaps = sequences_[{s.publication, s.instance}];
  const bool seen = gaps.seen();
  const uint64_t highest = gaps.highest();
  if (const auto gap = gaps.observe(index))
    log_.losses().add_range(stream.topic, stream.partition, stream.writer, loss_cause::kGap,
                            Range{(gap->first - 1) * every + 1, (gap->last - 1) * every + 1},
                            gap->size());
  // the frames between the due ones were not sent: skipped, as the decimation would have
  if (seen && index > highest) t.stats.skipped += (index - highest) * (every - 1);
  return true;
}

std::shared_ptr<const Stream> Recorder::stream_for(const TopicReader& t, const dds::RawSample& s) {
  auto& by_writer = by_writer_[{&t, s.publication}];
  if (by_writer) return by_writer;
  const std::string partition = join(s.writer->partitions);
  auto& by_name = by_name_[{t.topic->name, partition, s.writer->participant}];
  if (!by_name) {
    auto stream = std::make_shared<Stream>();
    stream->id = next_stream_id_++;
    stream->topic = t.topic->name;
    stream->type_name = t.raw_topic->type_name();
    stream->partition = partition;
    stream->writer = s.writer->participant;
    RobotKey robot;
    if (parse_robot_partition(partition, robot)) stream->robot = robot;
    by_name = std::move(stream);
  }
  by_writer = by_name;
  return by_writer;
}

void Recorder::poll_seed() {
  if (!seed_reader_) return;
  bool found = false;
  seed_reader_->take_each([&](const qs_msg_GameState& g, const dds_sample_info_t&) {
    if (found) return;
    log_.set_match(log_format::kKeySeed, std::to_string(g.seed));
    found = true;
  });
  if (found) {
    waitset_.detach(*seed_ready_);
    seed_ready_.reset();
    seed_reader_.reset();
    seed_topic_.reset();
  }
}

std::vector<std::pair<std::string, Recorder::TopicStats>> Recorder::stats() const {
  std::vector<std::pair<std::string, TopicStats>> out;
  for (const auto& t : readers_) {
    // the twins of a topic are next to each other
    if (!out.empty() && out.back().first == t->topic->name) {
      out.back().second.received += t->stats.received;
      out.back().second.skipped += t->stats.skipped;
    } else {
      out.emplace_back(t->topic->name, t->stats);
    }
  }
  return out;
}

}  // namespace qs::monitor
