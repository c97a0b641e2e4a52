// MatchClock: playing time, halves and the end of the match.
//
// Reads: when play runs and when it stops (simulated s). Parameters: duration (s, all
// halves together) and the number of halves. Provides: match time (GameState.match_time),
// the current half, and when a half is over.
//
// The clock counts playing time only: it runs from the end of each kick-off pause until
// the next kick-off reset or the end of the half (the pause after a goal counts, as in
// soccer); it stands still before the first kick-off, in kick-off pauses and at half-time.
// Half h (1-based) ends when match time reaches h * duration / halves; match time is then
// set to exactly that, so lateness of the last tick does not carry into the next half.
#pragma once

namespace qs::referee {

class MatchClock {
 public:
  MatchClock(double duration_s, int halves);

  // Play (re)starts at `time` (s); no effect if already running.
  void run(double time);
  // Play stops at `time` (s): the time run so far is kept; no effect if stopped.
  void stop(double time);
  bool running() const { return running_; }

  // s, playing time at `time`, never beyond the end of the current half
  double match_time(double time) const;
  // The current half's playing time is used up at `time`.
  bool half_over(double time) const;
  // Stops the clock at exactly the end of the current half; true if it was the last.
  bool end_half();
  // After half-time: the next half begins (clock stopped until run()).
  void next_half();

  int half() const { return half_; }  // 1..halves
  int halves() const { return halves_; }
  double duration() const { return duration_; }               // s
  double half_length() const { return duration_ / halves_; }  // s
  double half_end() const { return half_ * half_length(); }   // s of match time

 private:
  double unclamped(double time) const;

  double duration_;
  int halves_;
  int half_ = 1;
  bool running_ = false;
  double banked_ = 0.0;  // s, match time before the running stretch
  double since_ = 0.0;   // s, simulated time the running stretch began
};

}  // namespace qs::referee
