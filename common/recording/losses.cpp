#include "common/recording/losses.hpp"

namespace qs::recording {

namespace {
// superseded game states are expected; a sample a full reliable reader rejected is resent by
// its writer (one the writer no longer holds shows as a gap)
bool counts_as_lost(const std::string& cause) {
  return cause != loss_cause::kSuperseded && cause != loss_cause::kSampleRejected;
}
}  // namespace

void LossBook::add_range(const std::string& topic, const std::string& partition,
                         const std::string& writer, const std::string& cause, Range range,
                         std::optional<uint64_t> count) {
  const uint64_t n = count ? *count : range.size();
  std::lock_guard lock(mutex_);
  Entry& e = entries_[{topic, partition, writer, cause}];
  if (!e.ranges.empty() &&
      (e.ranges.size() >= kMaxRanges || range.first == e.ranges.back().last + 1)) {
    Range& last = e.ranges.back();
    if (range.first < last.first) last.first = range.first;
    if (range.last > last.last) last.last = range.last;
    e.counts.back() += n;
  } else {
    e.ranges.push_back(range);
    e.counts.push_back(n);
  }
  ++version_;
}

void LossBook::add_count(const std::string& topic, const std::string& partition,
                         const std::string& writer, const std::string& cause, uint64_t count,
                         std::optional<uint64_t> number) {
  if (count == 0) return;
  if (!number) {
    std::lock_guard lock(mutex_);
    entries_[{topic, partition, writer, cause}].unranged += count;
    ++version_;
    return;
  }
  {
    // a sample of a number already in the last range (another instance of the same tick)
    std::lock_guard lock(mutex_);
    Entry& e = entries_[{topic, partition, writer, cause}];
    if (!e.ranges.empty() && *number >= e.ranges.back().first && *number <= e.ranges.back().last) {
      e.counts.back() += count;
      ++version_;
      return;
    }
  }
  add_range(topic, partition, writer, cause, Range{*number, *number});
  if (count > 1) {
    std::lock_guard lock(mutex_);
    entries_[{topic, partition, writer, cause}].counts.back() += count - 1;
  }
}

std::vector<LossRow> LossBook::snapshot() const {
  std::lock_guard lock(mutex_);
  std::vector<LossRow> out;
  for (const auto& [key, e] : entries_) {
    const auto& [topic, partition, writer, cause] = key;
    for (size_t i = 0; i < e.ranges.size(); ++i)
      out.push_back(LossRow{topic, partition, writer, cause, e.ranges[i], e.counts[i]});
    if (e.unranged)
      out.push_back(LossRow{topic, partition, writer, cause, std::nullopt, e.unranged});
  }
  return out;
}

std::map<std::string, uint64_t> LossBook::by_cause() const {
  std::map<std::string, uint64_t> out;
  for (const LossRow& r : snapshot()) out[r.cause] += r.count;
  return out;
}

uint64_t LossBook::total() const {
  uint64_t n = 0;
  for (const auto& [cause, count] : by_cause())
    if (counts_as_lost(cause)) n += count;
  return n;
}

uint64_t LossBook::version() const {
  std::lock_guard lock(mutex_);
  return version_;
}

std::string format_losses(const std::map<std::string, uint64_t>& by_cause) {
  uint64_t total = 0;
  std::string lost, superseded;
  for (const auto& [cause, count] : by_cause) {
    if (!counts_as_lost(cause)) {
      superseded += ", " + std::to_string(count) +
                    (cause == loss_cause::kSuperseded ? " game states superseded"
                                                      : " rejected by a full reader (resent)");
      continue;
    }
    total += count;
    lost += (lost.empty() ? "" : ", ") + cause + " " + std::to_string(count);
  }
  return std::to_string(total) + " lost" + (lost.empty() ? "" : " (" + lost + ")") + superseded;
}

}  // namespace qs::recording
