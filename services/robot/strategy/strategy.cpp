#include "services/robot/strategy/strategy.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "services/robot/strategy/team_loader.hpp"

namespace qs::strategy {

namespace {

// the first call's time is a decision; a call up to this late still counts as on time
constexpr double kTimeSlack = 1e-9;  // s

const std::vector<double> kNoWeights;

bool finite(const Percept& p) {
  return std::isfinite(p.azimuth) && std::isfinite(p.elevation) && std::isfinite(p.distance) &&
         std::isfinite(p.area);
}

uint64_t mix_seed(uint64_t seed, const RobotKey& robot) {
  Rng r(seed ^ (0x9e3779b97f4a7c15ULL *
                static_cast<uint64_t>(static_cast<int>(robot.team) * 16 + robot.number + 1)));
  return r.next();
}

}  // namespace

ProgramKind parse_program_kind(const std::string& text, Team team) {
  if (text == "learning") return ProgramKind::kLearning;
  if (text == "fixed") return ProgramKind::kFixed;
  if (text == "stand") return ProgramKind::kStand;
  if (text == "default") return team == Team::kBlue ? ProgramKind::kFixed : ProgramKind::kLearning;
  throw std::invalid_argument("unknown program '" + text +
                              "' (expected learning, fixed, stand or default)");
}

std::map<Team, std::vector<std::string>> team_rule_names(const config::MatchConfig& m,
                                                         bool lenient) {
  std::map<Team, std::vector<std::string>> out;
  for (const Team team : {Team::kRed, Team::kBlue}) {
    const config::TeamConfig& t = team == Team::kRed ? m.red : m.blue;
    if (parse_program_kind(t.program, team) != ProgramKind::kLearning || t.rules.empty()) continue;
    if (lenient && !std::filesystem::exists(t.rules)) continue;
    // a team library's predicates and roles may appear in the rules: load them with it
    const std::shared_ptr<const TeamRegistry> library = load_team_library(t.library);
    for (const Rule& r : load_rule_set(t.rules, library.get()).rules) out[team].push_back(r.name);
  }
  return out;
}

std::map<Team, std::vector<std::string>> team_role_names(const config::MatchConfig& m,
                                                         bool lenient) {
  std::map<Team, std::vector<std::string>> out;
  for (const Team team : {Team::kRed, Team::kBlue}) {
    const std::string& library = (team == Team::kRed ? m.red : m.blue).library;
    if (library.empty()) continue;
    try {
      if (const auto registry = load_team_library(library)) out[team] = registry->role_names();
    } catch (const config::ConfigError& e) {
      if (!lenient) throw;
      spdlog::warn("{} team's roles left unnamed: {}", team_name(team), e.what());
    }
  }
  return out;
}

const char* program_kind_name(ProgramKind kind) {
  switch (kind) {
    case ProgramKind::kLearning:
      return "learning";
    case ProgramKind::kFixed:
      return "fixed";
    case ProgramKind::kStand:
      return "stand";
  }
  return "?";
}

Pose2 default_home(const RobotKey& robot, const model::FieldModel& field) {
  const double l = field.length, w = field.width;
  Eigen::Vector2d team;
  switch (robot.number) {
    case 1:
      team = {-0.5 * l + 0.15, 0};
      break;
    case 2:
      team = {-0.5, 0};
      break;
    case 3:
      team = {-0.25 * l, 0.25 * w};
      break;
    case 4:
      team = {-0.25 * l, -0.25 * w};
      break;
    default:  // more robots: alternate sides near the own goal area
      team = {-0.5 * l + 0.4, (robot.number % 2 == 0 ? -0.25 : 0.25) * w};
      break;
  }
  return TeamFrame(robot.team).to_field(Pose2{team.x(), team.y(), 0});
}

Strategy::Strategy(const RobotKey& robot, const model::FieldModel& field, ProgramKind program,
                   const std::string& rule_file, const config::LearningConfig& learning,
                   const StrategyParams& params)
    : robot_(robot),
      program_(program),
      learning_config_(learning),
      params_(params),
      field_length_(field.length),
      field_width_(field.width),
      drop_spots_(field.drop_spots()),
      X_FieldHome_(params.X_FieldHome ? *params.X_FieldHome : default_home(robot, field)),
      modeller_(robot.team, field, params.world, params.localisation, mix_seed(params.seed, robot)),
      behaviours_(robot.team, field, X_FieldHome_, params.behaviour),
      wing_(wing_of(robot.number)) {
  if (!(params_.decision_period > 0))
    throw std::invalid_argument("StrategyParams.decision_period = " +
                                std::to_string(params_.decision_period) + ": must be > 0");
  if (!(params_.reset_ball_certainty > 0 && params_.reset_ball_certainty <= 1))
    throw std::invalid_argument(
        "StrategyParams.reset_ball_certainty = " + std::to_string(params_.reset_ball_certainty) +
        ": must lie in (0, 1]");
  role_times_.assign(kRoleCount + (params_.team ? params_.team->role_count() : 0), 0.0);
  if (program_ == ProgramKind::kLearning) {
    rules_ = load_rule_set(rule_file, params_.team.get());
    LearningParams lp = LearningParams::from(learning, *rules_);
    // the proportional selection's draws: one stream per robot and seed, apart from the
    // localiser's
    lp.seed = mix_seed(params.seed, robot) ^ 0x5e1ec7ed5e1ec7edULL;
    learner_.emplace(rules_->rules.size(), lp);
    rule_selections_.assign(rules_->rules.size(), 0);
  }
  on_kickoff();
}

void Strategy::on_kickoff() {
  // the formation puts every robot in its own half, facing the goal it attacks; what it
  // remembered of the ball and the players no longer holds
  const double x_own = robot_.team == Team::kBlue ? 0.5 * field_length_ : -0.5 * field_length_;
  const double facing = robot_.team == Team::kBlue ? std::numbers::pi : 0.0;
  modeller_.localiser().reset_uniform(std::min(x_own, 0.0), std::max(x_own, 0.0),
                                      -0.5 * field_width_, 0.5 * field_width_, facing,
                                      params_.kickoff_heading_spread);
  modeller_.forget_objects();
}

void Strategy::on_ball_reset(std::optional<Eigen::Vector2d> announced) {
  // the referee drops it at the free neutral spot nearest where it lay: without the spot
  // announced, the one nearest the belief (wrong if a robot stood on it, until the first
  // sight of the ball corrects it)
  const WorldModel& w = modeller_.model();
  Eigen::Vector2d spot = drop_spots_.front();
  if (announced && announced->allFinite()) {
    spot = *announced;
  } else if (w.ball.known) {
    const Eigen::Vector2d believed = w.to_field(w.ball.p_Body);
    for (const auto& s : drop_spots_)
      if ((s - believed).squaredNorm() < (spot - believed).squaredNorm()) spot = s;
  }
  modeller_.place_ball(spot, params_.reset_ball_certainty, w.time);
}

const WorldModel& Strategy::world() const { return modeller_.model(); }
Pose2 Strategy::pose_estimate() const { return modeller_.model().self.X_FieldBody; }
double Strategy::pose_sigma() const { return modeller_.model().self.sigma; }
int Strategy::selected_rule() const { return learner_ ? learner_->selected() : -1; }
const std::vector<double>& Strategy::rule_weights() const {
  return learner_ ? learner_->weights() : kNoWeights;
}

double Strategy::played_time() const {
  double t = 0;
  for (double r : role_times_) t += r;
  return t;
}

StrategyOutput Strategy::update(const StrategyInput& raw) {
  // anomalies are counted and survived: a non-finite value is dropped, a clock that runs
  // backwards restarts the decision clock
  StrategyInput in = raw;
  if (!std::isfinite(in.time)) {
    ++rejected_inputs_;
    in.time = last_time_;
  }
  const Odometry& o = in.odometry;
  if (!std::isfinite(o.dx) || !std::isfinite(o.dy) || !std::isfinite(o.dtheta)) {
    ++rejected_inputs_;
    in.odometry = Odometry{};
  }
  if (!std::isfinite(in.head_pan)) {
    ++rejected_inputs_;
    in.head_pan = 0;
  }
  if (in.frame && (!std::isfinite(in.frame->capture_time) ||
                   !std::all_of(in.frame->objects.begin(), in.frame->objects.end(), finite))) {
    clean_frame_.capture_time = in.frame->capture_time;
    if (!std::isfinite(clean_frame_.capture_time)) {
      ++rejected_inputs_;
      clean_frame_.capture_time = in.time;
    }
    clean_frame_.objects.clear();
    for (const Percept& p : in.frame->objects)
      if (finite(p))
        clean_frame_.objects.push_back(p);
      else
        ++rejected_inputs_;
    in.frame = &clean_frame_;
  }
  if (!started_ || in.time < last_time_) {
    if (started_) ++clock_restarts_;
    started_ = true;
    last_time_ = next_decision_ = in.time;
  }
  // the time since the last call was played in the role chosen before it, with the ball
  // as the world model held it then
  const double dt = in.time - last_time_;
  role_times_[static_cast<size_t>(role_)] += dt;
  if (modeller_.model().ball.seen) ball_seen_time_ += dt;
  if (behaviours_.ball_usable(modeller_.model())) ball_usable_time_ += dt;
  last_time_ = in.time;

  if (!std::isnan(in.head_tilt) && !std::isfinite(in.head_tilt)) {
    ++rejected_inputs_;
    in.head_tilt = std::numeric_limits<double>::quiet_NaN();
  }
  modeller_.update(in.time, in.frame, in.odometry, in.head_pan, in.head_tilt);
  // events reward the rule that was selected while they happened; a touch once per episode
  if (in.touched) {
    if (in.time - last_contact_ >= params_.touch_debounce - kTimeSlack) {
      ++touches_;
      if (learner_) learner_->on_touch();
    }
    last_contact_ = in.time;
  }
  if (in.scored) {
    ++goals_;
    if (learner_) learner_->on_goal();
  }
  if (in.time + kTimeSlack >= next_decision_) {
    uint64_t periods = 0;
    while (in.time + kTimeSlack >= next_decision_) {
      next_decision_ += params_.decision_period;
      ++periods;
    }
    missed_decisions_ += periods - 1;
    decide();
  }

  StrategyOutput out;
  if (program_ == ProgramKind::kStand) return out;
  const WorldModel& w = modeller_.model();
  if (fixed_case_) {
    switch (*fixed_case_) {
      case FixedCase::kDefend:
        out = behaviours_.guard(w);
        break;
      case FixedCase::kAttack:
        out = behaviours_.kicker(w);
        break;
      case FixedCase::kSearch:
        out = behaviours_.search(w);
        break;
      case FixedCase::kWait:
        out = behaviours_.wait(w);
        break;
    }
  } else {
    out = run_role(w);
  }
  // a kick asked for is carried through while the gait stops, unless the ball leaves the
  // zone by more than the margin (BehaviourParams::kick_commit_*)
  const BehaviourParams& bp = behaviours_.params();
  if (in.kick_busy) {
    kick_commit_until_ = kick_out_since_ = -1;
  } else if (out.kick) {
    kick_out_since_ = -1;
    if (kick_commit_until_ < 0) kick_commit_until_ = w.time + bp.kick_commit_time;
  } else if (w.time < kick_commit_until_ && behaviours_.ball_usable(w)) {
    if (behaviours_.kickable(w.ball.p_Body, bp.kick_commit_margin)) {
      out = behaviours_.kick_again(w);
      kick_out_since_ = -1;
      ++committed_kick_calls_;
    } else {
      // out of reach now: a jump of the belief holds the robot still for a moment; a ball
      // out for longer has gone, and the role plays on
      if (kick_out_since_ < 0) kick_out_since_ = w.time;
      if (w.time - kick_out_since_ <= bp.kick_commit_grace + kTimeSlack) {
        out.motion = MotionIntent{};
        out.motion.for_kick = params_.quick_kick_stop;
        out.head = behaviours_.look_at(w.ball.p_Body);
      } else {
        kick_commit_until_ = kick_out_since_ = -1;
      }
    }
  } else {
    kick_commit_until_ = kick_out_since_ = -1;
  }
  // a kick is asked for from the stand only (locomotion latches it and plays it once the
  // gait has stopped): a walking robot first stops, then kicks the ball where it then lies
  if (out.kick && (in.kick_busy || !in.standing)) {
    out.kick = false;
    out.motion = MotionIntent{};
    out.motion.for_kick = params_.quick_kick_stop && !in.kick_busy;
  } else if (out.kick) {
    out.kick_ball_y = w.ball.p_Body.y();
    out.kick_ball_x = w.ball.p_Body.x();
  }
  if (!out.kick) {
    // a trapped ball is walked out, and the walk goes on for free_ball_time once begun unless
    // the ball shows in front of the feet (BehaviourParams::free_ball_time): a ball under the
    // trunk shows at the picture's lower edge, believed 0.11-0.14 m ahead (recorded)
    if (const std::optional<StrategyOutput> freeing = behaviours_.free_trapped_ball(w)) {
      out = *freeing;
      ++trapped_ball_calls_;
      if (!(w.time < freeing_until_)) freeing_until_ = w.time + bp.free_ball_time;
      freeing_speed_ = out.motion.speed;
    } else if (w.time < freeing_until_ && !(w.ball.seen && w.ball.p_Body.x() > bp.unseen_front)) {
      out = StrategyOutput{};
      out.head = HeadRequest{0, bp.tilt_min};
      out.motion.kind = MotionIntent::Kind::kWalk;
      out.motion.speed = freeing_speed_;
      ++trapped_ball_calls_;
    } else {
      freeing_until_ = -1;
    }
  }
  avoid_collisions(out);
  apply_head_policy(out);
  last_output_ = out;
  return out;
}

std::string Strategy::trace_line() const {
  const WorldModel& w = modeller_.model();
  const MotionIntent& m = last_output_.motion;
  static const char* kinds[] = {"stop", "walk", "turn", "rotate"};
  char buf[320];
  std::snprintf(
      buf, sizeof buf,
      "%.2f %s %d %d %d %.2f %.3f %.3f %.3f %.3f %.3f %.3f %s %.3f %.3f %d %.2f %.2f", w.time,
      role_text(role_).c_str(), selected_rule(), w.ball.known ? 1 : 0, w.ball.seen ? 1 : 0,
      w.ball.certainty, w.ball.p_Body.x(), w.ball.p_Body.y(), w.self.X_FieldBody.x,
      w.self.X_FieldBody.y, w.self.X_FieldBody.theta, w.self.sigma,
      last_output_.kick ? "kick" : kinds[static_cast<int>(m.kind)],
      m.kind == MotionIntent::Kind::kRotate
          ? (m.rotation == MotionIntent::Rotation::kCcw ? m.rotation_rate : -m.rotation_rate)
          : m.speed,
      m.kind == MotionIntent::Kind::kRotate ? m.rotation_pivot : m.turn_radius,
      fixed_case_ ? static_cast<int>(*fixed_case_) : -1, last_output_.head.pan,
      last_output_.head.tilt);
  return std::string(buf) + " | " + situation_.text();
}

void Strategy::decide() {
  const WorldModel& w = modeller_.model();
  {
    const bool had = situation_.ball_distance.has_value();
    situation_ = assess(w, params_.predicates, had ? &situation_ : nullptr);
  }
  if (params_.team) situation_.team_flags = params_.team->assess(team_context(w));
  ++decisions_;
  Role next = Role::kNone;
  bool restart = false;
  switch (program_) {
    case ProgramKind::kLearning: {
      std::vector<bool> triggered(rules_->rules.size());
      for (size_t i = 0; i < triggered.size(); ++i)
        triggered[i] = rules_->rules[i].condition.holds(situation_);
      const int selected = learner_->cycle(triggered);
      if (selected >= 0) ++rule_selections_[selected];
      next = selected >= 0 ? rules_->rules[selected].role : rules_->default_role;
      break;
    }
    case ProgramKind::kFixed: {
      const FixedCase c = choose_fixed_case(w, wing_, params_.fixed, fixed_case_);
      restart = !fixed_case_ || *fixed_case_ != c;
      fixed_case_ = c;
      next = role_of(c);
      break;
    }
    case ProgramKind::kStand:
      break;
  }
  if (restart || next != role_) {
    behaviours_.start(next, w.time);
    role_since_ = w.time;
  }
  role_ = next;
}

StrategyOutput Strategy::run_role(const WorldModel& w) {
  if (!is_team_role(role_) || !params_.team) return behaviours_.run(role_, w);
  return params_.team->run(role_, team_context(w));
}

TeamContext Strategy::team_context(const WorldModel& w) {
  return TeamContext{
      w, situation_, behaviours_, robot_, field_length_, field_width_, w.time - role_since_};
}

std::string Strategy::role_text(Role r) const {
  return params_.team ? params_.team->role_name(r) : std::string(role_name(r));
}

void Strategy::avoid_collisions(StrategyOutput& out) {
  const MotionIntent& m = out.motion;
  const bool forward =
      (m.kind == MotionIntent::Kind::kWalk && m.speed > 0) || m.kind == MotionIntent::Kind::kTurn;
  if (out.kick || !forward) return;
  const WorldModel& w = modeller_.model();
  bool alert = false;
  for (const auto* players : {&w.partners, &w.opponents})
    for (const PlayerModel& p : *players) alert = alert || (p.seen && p.too_close);
  if (!alert) return;
  if (behaviours_.ball_usable(w) && w.ball.distance() < params_.collision_ball_distance) return;
  out.motion = MotionIntent{};
  ++collision_stops_;
}

void Strategy::apply_head_policy(StrategyOutput& out) {
  if (role_ == Role::kSearch) return;  // the search sweeps anyway
  const WorldModel& w = modeller_.model();
  const double t = w.time;
  if (t < glance_end_) {
    out.head = behaviours_.sweep((t - glance_start_) / params_.glance_duration);
    return;
  }
  const bool ball_close = w.ball.known && w.ball.distance() < params_.glance_ball_distance;
  // landmarks unseen for long: the pose lives on odometry alone, which a robot pushing or
  // pushed turns wrong (its sigma does not know that)
  double landmark_seen = std::max(w.own_goal.last_seen, w.opponent_goal.last_seen);
  for (const ObjectModel& b : w.beacons) landmark_seen = std::max(landmark_seen, b.last_seen);
  const bool blind = t - landmark_seen > params_.glance_blind;
  if ((w.self.sigma > params_.glance_sigma || blind) && !ball_close &&
      t - glance_end_ >= params_.glance_interval) {
    glance_start_ = t;
    glance_end_ = t + params_.glance_duration;
    out.head = behaviours_.sweep(0);
  }
}

std::string weights_file(const std::string& weights_dir, const RobotKey& robot) {
  if (weights_dir.empty()) return "";
  return (std::filesystem::path(weights_dir) /
          (std::string(team_name(robot.team)) + "_" + std::to_string(robot.number) + ".yaml"))
      .string();
}

std::string Strategy::weights_path() const {
  return weights_file(learning_config_.weights_dir, robot_);
}

bool Strategy::load_weights() {
  const std::string path = weights_path();
  if (!learner_ || path.empty() || !std::filesystem::exists(path)) return false;
  LearnedWeights loaded = strategy::load_weights(path, *rules_);
  learner_->set_weights(std::move(loaded.weights));
  matches_learned_ = loaded.matches;
  return true;
}

void Strategy::save_weights() const {
  const std::string path = weights_path();
  if (!learner_ || path.empty()) return;
  strategy::save_weights(path, *rules_, learner_->weights(), robot_.name(), matches_learned_ + 1);
}

}  // namespace qs::strategy
