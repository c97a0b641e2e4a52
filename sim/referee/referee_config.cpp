#include "sim/referee/referee_config.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/util/robot_id.hpp"

namespace qs::referee {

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

RefereeConfig load_referee_config(const config::MapReader& map) {
  map.allow_only({"duration", "halves", "halftime_s", "kickoff_pause_s", "goal_reset_pause_s",
                  "ball_stuck_s", "fallen_reset_s", "lost_after_s", "touch_debounce_s",
                  "first_kickoff"});
  RefereeConfig c;
  // positive durations: the smallest representable step above zero is accepted
  const double tiny = 1e-9;
  c.duration = map.number_in("duration", c.duration, tiny, kMaxSeconds);
  c.halves = map.integer_in("halves", c.halves, 1, kMaxHalves);
  c.halftime_s = map.number_in("halftime_s", c.halftime_s, 0.0, kMaxSeconds);
  c.kickoff_pause_s = map.number_in("kickoff_pause_s", c.kickoff_pause_s, 0.0, kMaxSeconds);
  c.goal_reset_pause_s =
      map.number_in("goal_reset_pause_s", c.goal_reset_pause_s, 0.0, kMaxSeconds);
  c.ball_stuck_s = map.number_in("ball_stuck_s", c.ball_stuck_s, 0.0, kMaxSeconds);
  c.fallen_reset_s = map.number_in("fallen_reset_s", c.fallen_reset_s, 0.0, kMaxSeconds);
  c.lost_after_s = map.number_in("lost_after_s", c.lost_after_s, tiny, kMaxSeconds);
  c.touch_debounce_s = map.number_in("touch_debounce_s", c.touch_debounce_s, 0.0, kMaxSeconds);
  const std::string team = map.text("first_kickoff", team_name(c.first_kickoff));
  try {
    c.first_kickoff = parse_team(team);
  } catch (const std::invalid_argument&) {
    map.fail("first_kickoff", "must be red or blue");
  }
  c.validate();
  return c;
}

}  // namespace qs::referee
