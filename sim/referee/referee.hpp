// Referee: the game-state machine of a match, applying the rule classes each tick.
//
// Reads: one WorldSnapshot per physics tick (world_snapshot.hpp; field frame, SI units).
// Writes: RefereeActions (referee_actions.hpp): events to publish, the ball and robots to
// move, robots to make limp or revive; state() holds the referee's part of GameState.
// Parameters: RefereeConfig (rules and times), the FieldModel (length, width, goal mouth,
// ball radius), FormationParams (kick-off positions).
// Plain C++: no DDS, no physics, no clock, no randomness; the same snapshots give the
// same actions.
//
// Phases (GamePhase):
//   INITIAL  -> KICKOFF   when every robot in the snapshot is live (sends commands), or
//                         at the first step after request_start();
//   KICKOFF  -> PLAYING   after kickoff_pause_s (and at least one tick);
//   PLAYING  -> KICKOFF   goal_reset_pause_s after a goal; the conceding team kicks off;
//   PLAYING  -> HALFTIME  when the half's playing time is used up, if halves remain;
//   HALFTIME -> KICKOFF   after halftime_s; halves alternate the kicking team, starting
//                         with first_kickoff;
//   PLAYING  -> FINISHED  when the last half is over. FINISHED is final: step() then
//                         returns no actions.
// Entering KICKOFF raises KICKOFF, puts the ball at the centre spot and every robot of the
// snapshot in formation (KickoffFormation), forgets the last toucher and arms the goal
// rule. The clock (MatchClock) runs in PLAYING only.
//
// Rules and when they run, in this order within a tick:
//   LostRobotRule    every phase but FINISHED: ROBOT_LOST + make_limp, ROBOT_JOINED + revive
//   BallTouchRule    every phase but FINISHED: BALL_TOUCHED, last toucher, sensor flags
//   FallenRobotRule  every phase but FINISHED, robots not lost: ROBOT_FALLEN, ROBOT_RESET
//   ball sanity      every phase but FINISHED: a non-finite ball position is BALL_RESET
//   GoalRule         PLAYING, armed: GOAL (team scoring; robot the last toucher; own goals
//                    named in the detail), then the kick-off reset after the pause
//   MatchClock       PLAYING: HALFTIME or MATCH_END (a goal in the same tick counts)
//   BallStuckRule    PLAYING, no goal pending, half not over: BALL_RESET, ball at
//                    free_ball_spot()
// Placements made later in a tick replace earlier ones for the same robot.
//
// @throws std::invalid_argument from step() if the field cannot hold a team's kick-off
// formation (KickoffFormation). A snapshot whose time goes backwards or that lists a robot
// twice aborts (QS_CHECK).
#pragma once

#include <optional>

#include "common/config/referee_config.hpp"
#include "common/model/field_model.hpp"
#include "sim/referee/ball_stuck_rule.hpp"
#include "sim/referee/ball_touch_rule.hpp"
#include "sim/referee/fallen_robot_rule.hpp"
#include "sim/referee/goal_rule.hpp"
#include "sim/referee/kickoff_formation.hpp"
#include "sim/referee/lost_robot_rule.hpp"
#include "sim/referee/match_clock.hpp"
#include "sim/referee/referee_actions.hpp"
#include "sim/referee/world_snapshot.hpp"

namespace qs::referee {

using config::RefereeConfig;  // the referee's parameters are part of the match's schema

// The referee's part of qs_msg_GameState (clock mode, real-time factor, world hash and
// seed are the bridge's).
struct RefereeState {
  GamePhase phase = GamePhase::kInitial;
  uint32_t tick = 0;        // of the last step
  double match_time = 0.0;  // s, playing time (MatchClock)
  double duration = 0.0;    // s, whole match
  int half = 1;             // 1..halves
  int score_red = 0;
  int score_blue = 0;
  // kicking off now (KICKOFF), next (INITIAL, HALFTIME, after a goal), else the last
  Team kickoff = Team::kRed;
  int robots_alive = 0;  // observed and sending commands
  int robots_total = 0;  // observed
};

class Referee {
 public:
  // Throws std::invalid_argument if config.validate() does.
  Referee(const RefereeConfig& config, const model::FieldModel& field,
          FormationParams formation = {});

  // One tick: apply the rules to the world after the physics step.
  RefereeActions step(const WorldSnapshot& world);
  // Leave INITIAL at the next step even if some robots are silent (they can join later).
  void request_start() { start_requested_ = true; }

  const RefereeState& state() const { return state_; }
  const RefereeConfig& config() const { return config_; }
  std::optional<RobotKey> last_toucher() const { return touch_.last_toucher(); }
  // True if `robot` touched the ball since the previous call for it (its touch sensor).
  bool take_ball_touch(const RobotKey& robot) { return touch_.take_touched(robot); }

 private:
  void apply_robot_rules(const WorldSnapshot& world, RefereeActions& out);
  void apply_ball_sanity(const WorldSnapshot& world, RefereeActions& out);
  void step_phase(const WorldSnapshot& world, RefereeActions& out);
  void on_goal(Team scorer, RefereeActions& out);
  void end_half(RefereeActions& out);
  void enter_kickoff(const WorldSnapshot& world, Team team, const std::string& why,
                     RefereeActions& out);
  // Drops the ball and restarts the stuck rule; returns the spot. With `near` (a ball
  // nobody played, where it lay) at drop_spot() among the field's neutral spots, else (a
  // ball whose state is lost) at free_ball_spot().
  Eigen::Vector2d place_ball_free(const WorldSnapshot& world, RefereeActions& out,
                                  const Eigen::Vector2d* near = nullptr);
  void emit(RefereeActions& out, EventKind kind, Team team, std::optional<RobotKey> robot,
            std::string detail);
  Team kickoff_of_half(int half) const;
  std::string score_text() const;

  RefereeConfig config_;
  double length_;
  double width_;
  double ball_radius_;
  std::vector<Eigen::Vector2d> drop_spots_;  // m, the field's neutral spots, centre first
  KickoffFormation formation_;
  GoalRule goal_;
  BallTouchRule touch_;
  BallStuckRule stuck_;
  FallenRobotRule fallen_;
  LostRobotRule lost_;
  MatchClock clock_;

  GamePhase phase_ = GamePhase::kInitial;
  double phase_since_ = 0.0;         // s, simulated time the phase began
  std::optional<double> goal_time_;  // s, a goal awaits its kick-off reset
  Team kickoff_team_;
  int score_red_ = 0;
  int score_blue_ = 0;
  bool start_requested_ = false;
  uint64_t seq_ = 0;
  std::optional<double> last_time_;  // s, of the previous step
  uint32_t tick_ = 0;                // of the step running
  double time_ = 0.0;                // s, of the step running
  RefereeState state_;
};

}  // namespace qs::referee
