// The strategy of one robot: world model, self-localisation, the predicates, the rules and
// their learning (or the blue team's fixed model), the role behaviours. No DDS, no threads:
// the robot program calls update() from its locomotion loop (the paper: the strategy runs
// from the locomotion thread's 200 ms timer) and maps the output to a MotionRequest.
//
// Reads:    StrategyInput per call (percepts of the newest frame, odometry, head pan,
//           ball touch and goal events).
// Provides: StrategyOutput per call; for RobotStatus: role(), selected_rule(),
//           rule_weights(), pose_estimate(), pose_sigma(); for the match report: role
//           times, rule selections, touches, goals.
// Timing: a decision (predicates, rule selection, learning cycle) when the simulated time
//           reaches the next multiple of decision_period after the first call; the chosen
//           role's behaviour steers on every call in between.
// Learning: weights start at the rule file's initial weight (500); load_weights() at the
//           start of a match and save_weights() at its end carry them through a series
//           (weights_dir/red_2.yaml for red robot 2).
// Deterministic: the same inputs and seed give the same outputs.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/config/match_config.hpp"
#include "common/model/field_model.hpp"
#include "common/util/robot_id.hpp"
#include "services/robot/strategy/behaviours.hpp"
#include "services/robot/strategy/fixed_model.hpp"
#include "services/robot/strategy/predicates.hpp"
#include "services/robot/strategy/rule_learning.hpp"
#include "services/robot/strategy/rule_set.hpp"
#include "services/robot/strategy/team_api.hpp"
#include "services/robot/strategy/world_model.hpp"

namespace qs::strategy {

enum class ProgramKind {
  kLearning,  // the paper's weighted rules, learning during play
  kFixed,     // the four-point model (fixed_model.hpp)
  kStand,     // stands still, head ahead (for tests of other parts)
};
// TeamConfig.program: "learning", "fixed", "stand"; "default" is the paper's set-up:
// learning for red, fixed for blue. Throws std::invalid_argument for another text.
ProgramKind parse_program_kind(const std::string& text, Team team);
const char* program_kind_name(ProgramKind kind);
// Where a learning robot keeps its weights: <weights_dir>/<team>_<number>.yaml ("" when
// weights_dir is empty).
std::string weights_file(const std::string& weights_dir, const RobotKey& robot);
// The rule names of each learning team of a match, in the order of its weights
// (RobotStatus.rule_weights by index), read from the team's rule file. A team whose rule
// file is missing here is left out when `lenient` (a recording made elsewhere); otherwise,
// and for a bad rule file, throws config::ConfigError naming the file.
std::map<Team, std::vector<std::string>> team_rule_names(const config::MatchConfig& m,
                                                         bool lenient);
// The role names of each team that plays a team library (teams.<colour>.library): every
// role value in order, the built-in ones first, then the library's (TeamRegistry::
// role_names), so a role index in RobotStatus reads by its name. A library that cannot be
// loaded here is left out with a warning when `lenient` (a recording made elsewhere);
// otherwise throws config::ConfigError naming it.
std::map<Team, std::vector<std::string>> team_role_names(const config::MatchConfig& m,
                                                         bool lenient);

struct StrategyParams {
  WorldModelParams world;
  LocalisationParams localisation;
  PredicateParams predicates;
  BehaviourParams behaviour;
  FixedModelParams fixed;
  double decision_period = 0.2;      // s, simulated (the paper: every 200 ms)
  std::optional<Pose2> X_FieldHome;  // kick-off pose (withdraw goes there); default_home() if unset
  uint64_t seed = 1;                 // mixed with the robot's identity
  // the head's glance for localisation: when the pose sigma exceeds glance_sigma or no goal
  // or beacon was seen for glance_blind, and the ball is not close, the head sweeps for
  // glance_duration every glance_interval
  double glance_sigma = 0.2;           // m
  double glance_blind = 4.0;           // s
  double glance_interval = 4.0;        // s
  double glance_duration = 3.0;        // s (one sweep: the pan moves at up to 3 rad/s)
  double glance_ball_distance = 0.25;  // m, no glance while the ball is closer
  // kick-off: the pose prior is the own half with headings this close to the attacked goal's
  double kickoff_heading_spread = 0.8;  // rad
  // a ball the referee dropped back is believed at its neutral spot this certainly
  double reset_ball_certainty = 0.9;
  // collision avoidance (the paper's collision alert): stop walking while a player is too close,
  // unless the ball is closer than this
  double collision_ball_distance = 0.3;  // m
  // the stop before a kick is marked MotionIntent::for_kick, so that a creeping robot stands
  // at once where its paws are and kicks 1 s sooner (docs/gait.md). Off: in 20 matches
  // (seeds 11-30) it doubled the falls, 16 in 8 games against 4 without it
  bool quick_kick_stop = false;
  // a ball touch counts (and earns C) once per touch episode, as the referee's BALL_TOUCHED
  // events do: a contact starts an episode when the previous contact is at least this old
  // (the referee's touch_debounce_s, docs/referee.md); contacts closer together extend it
  double touch_debounce = 0.2;  // s
  // a team library (team_api.hpp, team_loader.hpp): its roles and predicates are names the
  // rule file may use; nullptr: the built-in ones only
  std::shared_ptr<const TeamRegistry> team;
};

// The kick-off pose this strategy assumes for a robot (field frame), after the referee's
// formation (docs/referee.md): 1 goalie 0.15 m in front of its goal line, 2 forward at
// 0.5 m from the centre spot, others spread over the own half; facing the attacked goal.
Pose2 default_home(const RobotKey& robot, const model::FieldModel& field);

class Strategy {
 public:
  // `rule_file` is read for kLearning (ignored otherwise); throws config::ConfigError for a
  // bad rule file, std::invalid_argument for bad parameters.
  Strategy(const RobotKey& robot, const model::FieldModel& field, ProgramKind program,
           const std::string& rule_file, const config::LearningConfig& learning,
           const StrategyParams& params = {});

  StrategyOutput update(const StrategyInput& input);
  // The robots were put in kick-off formation: the pose prior becomes the own half again,
  // facing the attacked goal (also done at construction), and the remembered ball, goals,
  // beacons and players are forgotten.
  void on_kickoff();
  // The referee dropped the ball at `spot` (m, field frame; from the event's detail,
  // parse_ball_drop()). Without it (an event that names none): a ball nobody played goes to
  // the free neutral spot nearest it (the field's drop_spots()), so the ball is believed at
  // the spot nearest its belief (the centre spot if none).
  void on_ball_reset(std::optional<Eigen::Vector2d> spot = std::nullopt);

  // the decision
  Role role() const { return role_; }
  int selected_rule() const;                        // index into rule_weights(), -1 if none
  const std::vector<double>& rule_weights() const;  // empty unless learning
  const RuleSet* rules() const { return rules_ ? &*rules_ : nullptr; }
  std::optional<FixedCase> fixed_case() const { return fixed_case_; }
  const Situation& situation() const { return situation_; }
  const Behaviours& behaviours() const { return behaviours_; }
  const WorldModel& world() const;
  Pose2 pose_estimate() const;  // field frame
  double pose_sigma() const;    // m
  ProgramKind program() const { return program_; }
  const RobotKey& robot() const { return robot_; }

  // the report
  double role_time(Role r) const {  // s
    return static_cast<size_t>(r) < role_times_.size() ? role_times_[static_cast<size_t>(r)] : 0;
  }
  // by Role value: the built-in roles, then the team library's (if it has roles)
  const std::vector<double>& role_times() const { return role_times_; }
  // The rule-file name of a role: the team library's for its roles.
  std::string role_text(Role r) const;
  double played_time() const;  // s, the sum of the role times
  // cycles each rule was selected, by rule index
  const std::vector<uint64_t>& rule_selections() const { return rule_selections_; }
  uint64_t decisions() const { return decisions_; }
  uint64_t missed_decisions() const { return missed_decisions_; }  // periods skipped by late calls
  uint64_t touches() const { return touches_; }  // touch episodes (see touch_debounce)
  // s of play with the ball in the newest frame / seen or remembered usably (certainty at
  // least BehaviourParams.ball_min_certainty)
  double ball_seen_time() const { return ball_seen_time_; }
  double ball_usable_time() const { return ball_usable_time_; }
  // One line on the last call for a debug trace (docs/strategy.md, "Play in full
  // matches"): time, role, rule, ball belief, pose estimate, motion, head, predicates.
  std::string trace_line() const;
  uint64_t goals() const { return goals_; }
  uint64_t collision_stops() const { return collision_stops_; }  // calls that stopped for the alert
  // calls that walked straight to free a ball trapped under the trunk
  uint64_t trapped_ball_calls() const { return trapped_ball_calls_; }
  // calls in which a kick asked for earlier was carried through (kick_commit_time)
  uint64_t committed_kick_calls() const { return committed_kick_calls_; }
  // Anomalies survived: non-finite odometry, head pan or percept fields (dropped), and time
  // running backwards (the decision clock restarts).
  uint64_t rejected_inputs() const { return rejected_inputs_; }
  uint64_t clock_restarts() const { return clock_restarts_; }

  // Learned weights: weights_dir/<team>_<number>.yaml, "" when weights_dir is empty.
  std::string weights_path() const;
  // Loads the weights if learning and the file exists; true if it did. Throws
  // config::ConfigError for a bad file.
  bool load_weights();
  // Saves the weights if learning and weights_dir is set (matches learned + 1).
  void save_weights() const;
  int matches_learned() const { return matches_learned_; }

 private:
  void decide();
  void apply_head_policy(StrategyOutput& out);
  void avoid_collisions(StrategyOutput& out);
  StrategyOutput run_role(const WorldModel& w);
  TeamContext team_context(const WorldModel& w);

  RobotKey robot_;
  ProgramKind program_;
  config::LearningConfig learning_config_;
  StrategyParams params_;
  double field_length_, field_width_;        // m
  std::vector<Eigen::Vector2d> drop_spots_;  // m, where the referee drops a ball, centre first
  Pose2 X_FieldHome_;
  WorldModeller modeller_;
  std::optional<RuleSet> rules_;
  std::optional<RuleLearner> learner_;
  Behaviours behaviours_;
  Wing wing_;

  Role role_ = Role::kNone;
  std::optional<FixedCase> fixed_case_;
  Situation situation_;
  bool started_ = false;
  double last_time_ = 0;
  double next_decision_ = 0;
  uint64_t decisions_ = 0, missed_decisions_ = 0, touches_ = 0, goals_ = 0, collision_stops_ = 0;
  uint64_t rejected_inputs_ = 0, clock_restarts_ = 0;
  double last_contact_ = -1e9;  // s, the latest call with a ball contact
  uint64_t trapped_ball_calls_ = 0;
  double ball_seen_time_ = 0, ball_usable_time_ = 0;
  StrategyOutput last_output_;
  double kick_commit_until_ = -1;  // s: until then a kick asked for is carried through
  double freeing_until_ = -1;      // s: until then a trapped ball is walked out (free_ball_time)
  double freeing_speed_ = 0;       // m/s, signed, the walk that frees it
  double kick_out_since_ = -1;     // s: since then the committed kick's ball is out of reach
  uint64_t committed_kick_calls_ = 0;
  PerceptFrame clean_frame_;  // the newest frame without its non-finite percepts
  std::vector<double> role_times_;
  double role_since_ = 0;  // s, when role_ was chosen
  std::vector<uint64_t> rule_selections_;
  double glance_start_ = -1e9, glance_end_ = -1e9;
  int matches_learned_ = 0;
};

}  // namespace qs::strategy
