#include "services/monitor/replayer.hpp"

#include <algorithm>
#include <cstdio>
#include <ostream>
#include <set>
#include <thread>

namespace qs::monitor {

using namespace qs::recording;

namespace {
// "a,b" -> {"a", "b"}; "" -> {} (the default partition)
std::vector<std::string> split_partitions(const std::string& joined) {
  std::vector<std::string> out;
  size_t start = 0;
  while (!joined.empty()) {
    const size_t comma = joined.find(',', start);
    out.push_back(joined.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// A reader that matched the writer may not yet know the writer itself: a best-effort
// reader drops what comes before that. Discovery completes both ways within this.
constexpr auto kDiscoverySettle = std::chrono::milliseconds(300);
constexpr auto kSettleLimit = std::chrono::seconds(5);
}  // namespace

Replayer::Replayer(const LogReader& log, const ReplayOptions& options)
    : log_(log),
      options_(options),
      participant_(options.domain, options.participant_name),
      shutdown_(participant_),
      sleeper_(participant_) {
  sleeper_.attach(shutdown_, 0);
  dds::Shutdown::watch(shutdown_);
  std::map<std::pair<std::string, std::string>, dds::RawWriter*> by_name;
  for (const Stream& s : log.streams()) {
    const RecordedTopic* t = find_recorded_topic(s.topic);
    if (!t) {
      if (std::find(unknown_.begin(), unknown_.end(), s.topic) == unknown_.end())
        unknown_.push_back(s.topic);
      by_stream_[s.id] = nullptr;
      continue;
    }
    auto& w = by_name[{s.topic, s.partition}];
    if (!w) {
      auto& topic = topics_[s.topic];
      if (!topic) topic = std::make_unique<dds::RawTopic>(participant_, t->name, t->descriptor);
      auto& pub = publishers_[s.partition];
      if (!pub) pub = std::make_unique<dds::Publisher>(participant_, split_partitions(s.partition));
      writers_.push_back(
          {s.topic, s.partition, std::make_unique<dds::RawWriter>(*pub, *topic, replay_qos(*t))});
      w = writers_.back().writer.get();
    }
    by_stream_[s.id] = w;
  }
}

Replayer::~Replayer() { dds::Shutdown::unwatch(shutdown_); }

void Replayer::wait_for_readers() const {
  if (options_.wait_readers == 0) return;
  const auto deadline = std::chrono::steady_clock::now() + options_.wait_timeout;
  for (const Output& o : writers_) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    o.writer->wait_for_readers(options_.wait_readers, std::max(left, std::chrono::milliseconds(0)));
    if (dds::Shutdown::requested()) throw ReplayError("interrupted while waiting for readers");
  }
  std::string missing;
  size_t short_of = 0;
  for (const Output& o : writers_) {
    const size_t n = o.writer->matched_readers();
    if (n >= options_.wait_readers) continue;
    if (++short_of <= 3)
      missing += (missing.empty() ? "" : ", ") + o.topic + " [" + o.partition + "] has " +
                 std::to_string(n);
  }
  if (short_of > 0) {
    if (short_of > 3) missing += " and " + std::to_string(short_of - 3) + " more";
    char waited[32];
    std::snprintf(waited, sizeof waited, "%.1f",
                  static_cast<double>(options_.wait_timeout.count()) / 1000.0);
    throw ReplayError("after " + std::string(waited) + " s, " + std::to_string(short_of) + " of " +
                      std::to_string(writers_.size()) + " writers lack the " +
                      std::to_string(options_.wait_readers) +
                      " reader(s) asked for (--wait-readers): " + missing);
  }
  // a process may have several readers per topic (a monitor reads a stream with a reliable
  // and a best-effort reader), matched one after the other: start once the matches have
  // stopped changing for kDiscoverySettle (a volatile reader matched later misses the start)
  auto matched = [this] {
    size_t n = 0;
    for (const Output& o : writers_) n += o.writer->matched_readers();
    return n;
  };
  const auto settle_deadline = std::chrono::steady_clock::now() + kSettleLimit;
  size_t before = matched();
  for (;;) {
    std::this_thread::sleep_for(kDiscoverySettle);
    const size_t now = matched();
    if (now == before || std::chrono::steady_clock::now() >= settle_deadline) break;
    before = now;
  }
}

bool Replayer::sleep_until(std::chrono::steady_clock::time_point t) const {
  for (;;) {
    if (dds::Shutdown::requested()) return false;
    const auto now = std::chrono::steady_clock::now();
    if (now >= t) return true;
    sleeper_.wait(t - now);
  }
}

ReplayStats Replayer::run(std::ostream& warnings) {
  using clock = std::chrono::steady_clock;
  ReplayStats stats;
  const auto start = clock::now();
  int64_t first_reception = -1;
  std::set<int64_t> warned;
  log_.for_each([&](const LoggedSample& s) {
    const auto it = by_stream_.find(s.stream);
    dds::RawWriter* w = it == by_stream_.end() ? nullptr : it->second;
    if (!w) {
      ++stats.skipped;
      return true;
    }
    if (first_reception < 0) first_reception = s.reception_ns;
    if (options_.rate > 0) {
      const double offset = static_cast<double>(s.reception_ns - first_reception) / options_.rate;
      if (!sleep_until(start + std::chrono::nanoseconds(static_cast<int64_t>(offset)))) {
        stats.interrupted = true;
        return false;
      }
    } else if (dds::Shutdown::requested()) {
      stats.interrupted = true;
      return false;
    }
    try {
      w->write(s.cdr, s.size, s.source_ns);
      ++stats.published;
    } catch (const dds::Error& e) {
      if (e.code() == DDS_RETCODE_TIMEOUT) {
        // a reliable reader acknowledged nothing for kReplayMaxBlocking: it gets no more
        ++stats.undelivered;
        return true;
      }
      ++stats.refused;
      if (warned.insert(s.stream).second)
        warnings << "replay: refused a sample of stream " << s.stream << " (" << e.what() << ")\n";
    }
    return true;
  });
  // reliable readers get everything before the writers go
  const auto ack_deadline = clock::now() + kAckTimeout;
  for (const Output& o : writers_) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(ack_deadline - clock::now());
    if (!o.writer->wait_for_acks(std::max(left, std::chrono::milliseconds(0))))
      stats.unacknowledged.push_back(o.topic + " [" + o.partition + "]");
  }
  stats.seconds = std::chrono::duration<double>(clock::now() - start).count();
  return stats;
}

}  // namespace qs::monitor
