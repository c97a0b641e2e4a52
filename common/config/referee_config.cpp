#include "common/config/referee_config.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/util/robot_id.hpp"

namespace qs::config {

namespace {

constexpr int kMaxHalves = 9;
constexpr double kMaxSeconds = 1e7;  // about four months: catches unit mistakes (ms for s)

[[noreturn]] void broken(const char* field, double value, const std::string& constraint) {
  std::ostringstream m;
  m << "RefereeConfig." << field << " = " << value << ": " << constraint;
  throw std::invalid_argument(m.str());
}

void check_seconds(const char* field, double value, bool zero_allowed) {
  if (!std::isfinite(value)) broken(field, value, "must be finite");
  if (zero_allowed ? value < 0 : value <= 0)
    broken(field, value, zero_allowed ? "must be >= 0" : "must be > 0");
  if (value > kMaxSeconds) broken(field, value, "must be <= 1e7 s");
}

}  // namespace

void RefereeConfig::validate() const {
  check_seconds("duration", duration, false);
  if (halves < 1 || halves > kMaxHalves)
    broken("halves", halves, "must lie in [1, " + std::to_string(kMaxHalves) + "]");
  check_seconds("halftime_s", halftime_s, true);
  check_seconds("kickoff_pause_s", kickoff_pause_s, true);
  check_seconds("goal_reset_pause_s", goal_reset_pause_s, true);
  check_seconds("ball_stuck_s", ball_stuck_s, true);
  check_seconds("fallen_reset_s", fallen_reset_s, true);
  check_seconds("lost_after_s", lost_after_s, false);
  check_seconds("touch_debounce_s", touch_debounce_s, true);
  if (first_kickoff != Team::kRed && first_kickoff != Team::kBlue)
    broken("first_kickoff", static_cast<int>(first_kickoff), "must be red or blue");
}

const Schema<RefereeConfig>& referee_schema() {
  using R = RefereeConfig;
  static const Schema<R> schema = [] {
    constexpr double kHour = 3600;
    Schema<R> s("the referee's pauses and rule thresholds, simulated s");
    s.number("halftime_s", &R::halftime_s, "s", 0, kHour, "pause between two halves")
        .number("kickoff_pause_s", &R::kickoff_pause_s, "s", 0, kHour,
                "robots stand in formation before play starts")
        .number("goal_reset_pause_s", &R::goal_reset_pause_s, "s", 0, kHour,
                "after a goal, before the kick-off reset")
        .number("ball_stuck_s", &R::ball_stuck_s, "s", 0, kHour,
                "an untouched ball is dropped at the nearest free neutral spot after this; 0 = off")
        .number("fallen_reset_s", &R::fallen_reset_s, "s", 0, kHour,
                "a fallen robot is put back standing after this; 0 = off (robots get up)")
        .number("lost_after_s", &R::lost_after_s, "s", 0.1, kHour,
                "without commands a robot is lost after this: simulated s (ticks) in lockstep, "
                "wall s in real time")
        .number("touch_debounce_s", &R::touch_debounce_s, "s", 0, 60,
                "without contact before a robot's touch counts anew")
        .choice("first_kickoff", &R::first_kickoff,
                {{Team::kRed, team_name(Team::kRed)}, {Team::kBlue, team_name(Team::kBlue)}},
                "the team that kicks off the first half");
    return s;
  }();
  return schema;
}

}  // namespace qs::config
