#include "sim/referee/referee.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

#include "common/util/check.hpp"
#include "sim/referee/time_limit.hpp"

namespace qs::referee {

namespace {

// printf into a std::string (event details; cut to kMaxEventDetail by emit())
__attribute__((format(printf, 1, 2))) std::string format(const char* fmt, ...) {
  char buf[2 * kMaxEventDetail];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

// every robot of the snapshot at most once
bool unique_robots(const WorldSnapshot& world) {
  std::vector<RobotKey> keys;
  for (const auto& r : world.robots) keys.push_back(r.robot);
  std::sort(keys.begin(), keys.end());
  return std::adjacent_find(keys.begin(), keys.end()) == keys.end();
}

const RefereeConfig& validated(const RefereeConfig& config) {
  config.validate();
  return config;
}

}  // namespace

Referee::Referee(const RefereeConfig& config, const model::FieldModel& field,
                 FormationParams formation)
    : config_(validated(config)),
      length_(field.length),
      width_(field.width),
      ball_radius_(field.ball.radius),
      drop_spots_(field.drop_spots()),
      formation_(field, formation),
      goal_(field),
      touch_(config.touch_debounce_s),
      stuck_(config.ball_stuck_s),
      fallen_(config.fallen_reset_s),
      lost_(config.lost_after_s),
      clock_(config.duration, config.halves),
      kickoff_team_(config.first_kickoff) {
  state_.duration = config.duration;
  state_.kickoff = kickoff_team_;
}

RefereeActions Referee::step(const WorldSnapshot& world) {
  QS_CHECK(!last_time_ || world.time >= *last_time_);
  QS_CHECK(unique_robots(world));
  last_time_ = world.time;
  tick_ = world.tick;
  time_ = world.time;
  RefereeActions out;
  if (phase_ != GamePhase::kFinished) {
    apply_robot_rules(world, out);
    apply_ball_sanity(world, out);
    step_phase(world, out);
  }
  state_.phase = phase_;
  state_.tick = world.tick;
  state_.match_time = clock_.match_time(world.time);
  state_.half = clock_.half();
  state_.score_red = score_red_;
  state_.score_blue = score_blue_;
  state_.kickoff = kickoff_team_;
  state_.robots_alive = lost_.robots_alive();
  state_.robots_total = lost_.robots_known();
  return out;
}

void Referee::apply_robot_rules(const WorldSnapshot& world, RefereeActions& out) {
  // lost and joined robots
  std::vector<CommandObservation> commands;
  for (const auto& r : world.robots) commands.push_back({r.robot, r.command_age_s});
  const LostUpdate lost = lost_.update(commands);
  for (const auto& key : lost.lost) {
    emit(out, EventKind::kRobotLost, key.team, key,
         format("%s: no valid command for %.2f s; limp", key.name().c_str(), config_.lost_after_s));
    out.make_limp.push_back(key);
    fallen_.forget(key);
  }
  for (const auto& key : lost.joined) {
    emit(out, EventKind::kRobotJoined, key.team, key,
         format("%s sends commands", key.name().c_str()));
    out.revive.push_back(key);
  }

  // touches: nearest to the ball first, so the nearest becomes the last toucher
  std::vector<std::pair<double, RobotKey>> touching;
  for (const auto& r : world.robots) {
    if (!r.touched_ball) continue;
    const double d = (r.trunk_position - world.ball_position).head<2>().norm();
    touching.push_back({std::isfinite(d) ? d : std::numeric_limits<double>::infinity(), r.robot});
  }
  std::sort(touching.begin(), touching.end());
  std::vector<RobotKey> touchers;
  for (const auto& [distance, key] : touching) touchers.push_back(key);
  for (const auto& key : touch_.update(world.time, touchers))
    emit(out, EventKind::kBallTouched, key.team, key,
         format("%s touched the ball", key.name().c_str()));
  if (!touchers.empty()) stuck_.touched(world.time);

  // falls of robots in play, and resets where they lie
  std::vector<FallenObservation> falls;
  for (const auto& r : world.robots)
    if (!lost_.is_lost(r.robot)) falls.push_back({r.robot, r.fallen});
  const FallenUpdate fallen = fallen_.update(world.time, falls);
  for (const auto& key : fallen.fell) {
    const auto it = std::find_if(world.robots.begin(), world.robots.end(),
                                 [&](const RobotSnapshot& r) { return r.robot == key; });
    emit(out, EventKind::kRobotFallen, key.team, key,
         format("%s fell at (%.2f, %.2f)", key.name().c_str(), it->trunk_position.x(),
                it->trunk_position.y()));
  }
  const double margin = formation_.params().robot_radius;
  for (const auto& reset : fallen.reset) {
    const auto it = std::find_if(world.robots.begin(), world.robots.end(),
                                 [&](const RobotSnapshot& r) { return r.robot == reset.robot; });
    Pose2 pose{it->trunk_position.x(), it->trunk_position.y(), it->yaw};
    if (!std::isfinite(pose.x) || !std::isfinite(pose.y)) pose.x = pose.y = 0.0;
    if (!std::isfinite(pose.theta)) pose.theta = 0.0;
    pose.x = std::clamp(pose.x, -0.5 * length_ + margin, 0.5 * length_ - margin);
    pose.y = std::clamp(pose.y, -0.5 * width_ + margin, 0.5 * width_ - margin);
    out.robot_placements[reset.robot] = pose;
    emit(out, EventKind::kRobotReset, reset.robot.team, reset.robot,
         format("%s lay fallen %.1f s; put back at (%.2f, %.2f)", reset.robot.name().c_str(),
                reset.lay_s, pose.x, pose.y));
  }
}

void Referee::apply_ball_sanity(const WorldSnapshot& world, RefereeActions& out) {
  if (world.ball_position.allFinite() && world.ball_velocity.allFinite()) return;
  const auto last = touch_.last_toucher();
  const Eigen::Vector2d spot = place_ball_free(world, out);
  emit(out, EventKind::kBallReset, last ? last->team : Team::kRed, std::nullopt,
       "ball state not finite; " + ball_drop_text({spot.x(), spot.y()}));
}

void Referee::step_phase(const WorldSnapshot& world, RefereeActions& out) {
  const double time = world.time;
  switch (phase_) {
    case GamePhase::kInitial: {
      const bool all_live =
          !world.robots.empty() &&
          std::none_of(world.robots.begin(), world.robots.end(),
                       [&](const RobotSnapshot& r) { return lost_.is_lost(r.robot); });
      if (start_requested_ || all_live)
        enter_kickoff(world, kickoff_of_half(1), format("half 1 of %d", clock_.halves()), out);
      break;
    }
    case GamePhase::kKickoff:
      if (reached(time - phase_since_, config_.kickoff_pause_s)) {
        phase_ = GamePhase::kPlaying;
        phase_since_ = time;
        clock_.run(time);
        stuck_.restart(time);
      }
      break;
    case GamePhase::kPlaying:
      // a goal counts even on the half's last tick
      if (!goal_time_) {
        if (const auto scorer = goal_.update(world.ball_position)) on_goal(*scorer, out);
      }
      // then the clock may end the half; else the kick-off reset after a goal, or a ball
      // nobody plays
      if (clock_.half_over(time)) {
        end_half(out);
      } else if (goal_time_) {
        if (reached(time - *goal_time_, config_.goal_reset_pause_s)) {
          clock_.stop(time);
          enter_kickoff(world, kickoff_team_, "after the goal", out);
        }
      } else if (stuck_.update(time)) {
        const auto last = touch_.last_toucher();
        const Eigen::Vector2d lay = world.ball_position.head<2>();
        const Eigen::Vector2d spot = place_ball_free(world, out, &lay);
        emit(out, EventKind::kBallReset, last ? last->team : Team::kRed, std::nullopt,
             format("ball untouched for %.1f s; ", config_.ball_stuck_s) +
                 ball_drop_text({spot.x(), spot.y()}));
      }
      break;
    case GamePhase::kHalftime:
      if (reached(time - phase_since_, config_.halftime_s)) {
        clock_.next_half();
        enter_kickoff(world, kickoff_of_half(clock_.half()),
                      format("half %d of %d", clock_.half(), clock_.halves()), out);
      }
      break;
    case GamePhase::kFinished:
      break;
  }
}

void Referee::on_goal(Team scorer, RefereeActions& out) {
  (scorer == Team::kRed ? score_red_ : score_blue_) += 1;
  goal_time_ = time_;
  kickoff_team_ = other_team(scorer);
  const auto last = touch_.last_toucher();
  const std::string by = !last                  ? ""
                         : last->team != scorer ? "; own goal by " + last->name()
                                                : "; by " + last->name();
  emit(out, EventKind::kGoal, scorer, last,
       format("%s scores, %s%s", team_name(scorer), score_text().c_str(), by.c_str()));
}

void Referee::end_half(RefereeActions& out) {
  const int half = clock_.half();
  const bool last = clock_.end_half();
  goal_time_.reset();
  phase_since_ = time_;
  if (!last) {
    phase_ = GamePhase::kHalftime;
    kickoff_team_ = kickoff_of_half(half + 1);
    emit(out, EventKind::kHalftime, kickoff_team_, std::nullopt,
         format("end of half %d, %s", half, score_text().c_str()));
    return;
  }
  phase_ = GamePhase::kFinished;
  const bool draw = score_red_ == score_blue_;
  const Team winner = score_blue_ > score_red_ ? Team::kBlue : Team::kRed;
  emit(out, EventKind::kMatchEnd, winner, std::nullopt,
       format("final score %s; %s%s", score_text().c_str(), draw ? "draw" : team_name(winner),
              draw ? "" : " wins"));
}

void Referee::enter_kickoff(const WorldSnapshot& world, Team team, const std::string& why,
                            RefereeActions& out) {
  phase_ = GamePhase::kKickoff;
  phase_since_ = time_;
  kickoff_team_ = team;
  goal_time_.reset();
  // robots in formation, ball on the centre spot
  std::vector<RobotKey> robots;
  for (const auto& r : world.robots) robots.push_back(r.robot);
  for (const auto& [key, pose] : formation_.place(robots, team)) {
    out.robot_placements[key] = pose;
    fallen_.forget(key);
  }
  out.ball = BallPlacement{Eigen::Vector3d(0.0, 0.0, ball_radius_)};
  goal_.arm();
  touch_.forget_last_toucher();
  stuck_.restart(time_);
  emit(out, EventKind::kKickoff, team, std::nullopt,
       format("%s: %s kicks off, %s", why.c_str(), team_name(team), score_text().c_str()));
}

Eigen::Vector2d Referee::place_ball_free(const WorldSnapshot& world, RefereeActions& out,
                                         const Eigen::Vector2d* near) {
  std::vector<Eigen::Vector2d> robots;
  for (const auto& r : world.robots) robots.push_back(r.trunk_position.head<2>());
  const double clearance = formation_.params().robot_radius + ball_radius_ + 0.01;
  const double margin = formation_.params().wall_margin;
  const Eigen::Vector2d spot =
      near ? drop_spot(*near, drop_spots_, robots, clearance, length_, width_, margin)
           : free_ball_spot(robots, clearance, length_, width_, margin);
  out.ball = BallPlacement{Eigen::Vector3d(spot.x(), spot.y(), ball_radius_)};
  stuck_.restart(time_);
  return spot;
}

void Referee::emit(RefereeActions& out, EventKind kind, Team team, std::optional<RobotKey> robot,
                   std::string detail) {
  RefereeEvent e;
  e.seq = ++seq_;
  e.kind = kind;
  e.tick = tick_;
  e.time = time_;
  e.match_time = clock_.match_time(time_);
  e.team = team;
  e.robot = robot;
  if (detail.size() > kMaxEventDetail) detail.resize(kMaxEventDetail);
  e.detail = std::move(detail);
  out.events.push_back(std::move(e));
}

Team Referee::kickoff_of_half(int half) const {
  return half % 2 == 1 ? config_.first_kickoff : other_team(config_.first_kickoff);
}

std::string Referee::score_text() const {
  return format("red %d - %d blue", score_red_, score_blue_);
}

}  // namespace qs::referee
