#include "sim/referee/match_clock.hpp"

#include <algorithm>

#include "common/util/check.hpp"
#include "sim/referee/time_limit.hpp"

namespace qs::referee {

MatchClock::MatchClock(double duration_s, int halves) : duration_(duration_s), halves_(halves) {
  QS_CHECK(duration_s > 0 && halves >= 1);
}

void MatchClock::run(double time) {
  if (running_) return;
  running_ = true;
  since_ = time;
}

void MatchClock::stop(double time) {
  if (!running_) return;
  banked_ = std::min(unclamped(time), half_end());
  running_ = false;
}

double MatchClock::unclamped(double time) const {
  return banked_ + (running_ ? time - since_ : 0.0);
}

double MatchClock::match_time(double time) const { return std::min(unclamped(time), half_end()); }

bool MatchClock::half_over(double time) const { return reached(unclamped(time), half_end()); }

bool MatchClock::end_half() {
  running_ = false;
  banked_ = half_end();
  return half_ >= halves_;
}

void MatchClock::next_half() {
  QS_CHECK(half_ < halves_);
  running_ = false;
  banked_ = half_end();
  ++half_;
}

}  // namespace qs::referee
