#include "services/robot/strategy/behaviours.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "services/robot/strategy/param_check.hpp"
#include "services/robot/strategy/play_geometry.hpp"

namespace qs::strategy {

namespace {

Eigen::Vector2d unit_or(const Eigen::Vector2d& v, const Eigen::Vector2d& fallback) {
  const double n = v.norm();
  return n > 1e-9 ? Eigen::Vector2d(v / n) : fallback;
}

double bearing_of(const Eigen::Vector2d& p) { return std::atan2(p.y(), p.x()); }

MotionIntent stop() { return MotionIntent{}; }

// rotation in place, to the left for a positive direction
MotionIntent rotate(double direction, double rate) {
  MotionIntent m;
  m.kind = MotionIntent::Kind::kRotate;
  m.rotation = direction > 0 ? MotionIntent::Rotation::kCcw : MotionIntent::Rotation::kCw;
  m.rotation_rate = rate;
  return m;
}

}  // namespace

void BehaviourParams::validate() const {
  const ParamCheck require("BehaviourParams");
  require(walk_speed > 0, "walk_speed", walk_speed, "must be > 0");
  require(approach_speed > 0 && approach_speed <= walk_speed, "approach_speed", approach_speed,
          "must lie in (0, walk_speed]");
  require(rotation_rate > 0, "rotation_rate", rotation_rate, "must be > 0");
  require(min_turn_radius > 0, "min_turn_radius", min_turn_radius, "must be > 0");
  require(straight_below > 0 && straight_below < rotate_above, "straight_below", straight_below,
          "must lie in (0, rotate_above)");
  require(rotate_above < std::numbers::pi / 2, "rotate_above", rotate_above, "must be < pi/2");
  require(arrive_distance > 0, "arrive_distance", arrive_distance, "must be > 0");
  require(aim_tolerance > 0, "aim_tolerance", aim_tolerance, "must be > 0");
  require(face_tolerance > 0, "face_tolerance", face_tolerance, "must be > 0");
  require(kick_min_x < kick_max_x, "kick_min_x", kick_min_x, "must be < kick_max_x");
  require(kick_paw_y >= 0, "kick_paw_y", kick_paw_y, "must be >= 0");
  require(kick_max_dy > 0, "kick_max_dy", kick_max_dy, "must be > 0");
  require(kick_commit_time >= 0, "kick_commit_time", kick_commit_time, "must be >= 0");
  require(kick_commit_grace >= 0, "kick_commit_grace", kick_commit_grace, "must be >= 0");
  require(kick_commit_margin >= 0, "kick_commit_margin", kick_commit_margin, "must be >= 0");
  require(too_close_x <= kick_min_x, "too_close_x", too_close_x, "must be <= kick_min_x");
  require(kick_max_angle >= 0 && kick_max_angle < 0.8, "kick_max_angle", kick_max_angle,
          "must lie in [0, 0.8)");
  require(kick_angle_reach >= 0, "kick_angle_reach", kick_angle_reach, "must be >= 0");
  require(kick_contact_gap > 0, "kick_contact_gap", kick_contact_gap, "must be > 0");
  require(back_off_speed > 0 && back_off_speed <= walk_speed, "back_off_speed", back_off_speed,
          "must lie in (0, walk_speed]");
  require(kick_approach_speed > 0 && kick_approach_speed <= walk_speed, "kick_approach_speed",
          kick_approach_speed, "must lie in (0, walk_speed]");
  require(loose_aim >= aim_tolerance, "loose_aim", loose_aim, "must be >= aim_tolerance");
  require(behind_angle > 0, "behind_angle", behind_angle, "must be > 0");
  require(dribble_lead > 0, "dribble_lead", dribble_lead, "must be > 0");
  require(orbit_radius > 0, "orbit_radius", orbit_radius, "must be > 0");
  require(orbit_keep >= 0 && orbit_keep < std::numbers::pi, "orbit_keep", orbit_keep,
          "must lie in [0, pi)");
  require(orbit_step > 0 && orbit_step < std::numbers::pi, "orbit_step", orbit_step,
          "must lie in (0, pi)");
  require(orbit_face > 0 && orbit_face < std::numbers::pi / 2, "orbit_face", orbit_face,
          "must lie in (0, pi/2)");
  require(orbit_min > orbit_g_x && orbit_min < orbit_max, "orbit_min", orbit_min,
          "must lie in (orbit_g_x, orbit_max)");
  require(orbit_g_x >= 0, "orbit_g_x", orbit_g_x, "must be >= 0");
  require(orbit_clearance >= 0, "orbit_clearance", orbit_clearance, "must be >= 0");
  require(orbit_rate > 0, "orbit_rate", orbit_rate, "must be > 0");
  require(shot_margin >= 0, "shot_margin", shot_margin, "must be >= 0");
  require(shot_corridor > 0, "shot_corridor", shot_corridor, "must be > 0");
  require(aim_hold >= 0, "aim_hold", aim_hold, "must be >= 0");
  require(shoot_range > 0, "shoot_range", shoot_range, "must be > 0");
  require(advance_aim >= aim_tolerance && advance_aim < std::numbers::pi / 2, "advance_aim",
          advance_aim, "must lie in [aim_tolerance, pi/2)");
  require(dribble_angle >= 0 && dribble_angle < std::numbers::pi / 2, "dribble_angle",
          dribble_angle, "must lie in [0, pi/2)");
  require(patience_distance > 0, "patience_distance", patience_distance, "must be > 0");
  require(patience_delay >= 0, "patience_delay", patience_delay, "must be >= 0");
  require(patience_rate >= 0, "patience_rate", patience_rate, "must be >= 0");
  require(straight_on_margin >= 0, "straight_on_margin", straight_on_margin, "must be >= 0");
  require(pass_clearance > 0, "pass_clearance", pass_clearance, "must be > 0");
  require(pass_hysteresis >= 0, "pass_hysteresis", pass_hysteresis, "must be >= 0");
  require(paw_turn_keep >= 0, "paw_turn_keep", paw_turn_keep, "must be >= 0");
  require(detour_clearance > 0, "detour_clearance", detour_clearance, "must be > 0");
  require(near_ball >= 0, "near_ball", near_ball, "must be >= 0");
  require(back_off_time >= 0, "back_off_time", back_off_time, "must be >= 0");
  require(under_front >= 0 && under_back >= 0 && under_side >= 0, "under_side", under_side,
          "the trunk's footprint (under_front, under_back, under_side) must be >= 0");
  require(under_memory >= 0, "under_memory", under_memory, "must be >= 0");
  require(free_ball_time >= 0, "free_ball_time", free_ball_time, "must be >= 0");
  require(free_ball_speed > 0 && free_ball_speed <= walk_speed, "free_ball_speed", free_ball_speed,
          "must lie in (0, walk_speed]");
  require(sweep_period > 0, "sweep_period", sweep_period, "must be > 0");
  require(search_rotate_time > 0, "search_rotate_time", search_rotate_time, "must be > 0");
  require(search_walk_time >= 0, "search_walk_time", search_walk_time, "must be >= 0");
  require(tilt_min < tilt_max, "tilt_min", tilt_min, "must be < tilt_max");
  require(pan_limit > 0, "pan_limit", pan_limit, "must be > 0");
}

Behaviours::Behaviours(Team team, const model::FieldModel& field, const Pose2& X_FieldHome,
                       const BehaviourParams& params)
    : team_(team),
      half_length_(0.5 * field.length),
      half_width_(0.5 * field.width),
      goal_width_(field.goal_width),
      ball_radius_(field.ball.radius),
      X_FieldHome_(X_FieldHome),
      params_(params) {
  params_.validate();
}

void Behaviours::start(Role role, double time) {
  role_start_ = time;
  // a new role chooses its aim afresh, but the roles that play the ball share the kicker's:
  // the rules switch among them within seconds, and each switch to another aim turned the
  // robot back round the ball (recorded: one way and back for 15 s, the ball untouched)
  if (role != Role::kKicker && role != Role::kGoToBall && role != Role::kIntercept)
    held_until_ = -1;
}

StrategyOutput Behaviours::run(Role role, const WorldModel& world) {
  switch (role) {
    case Role::kGoToBall:
      return go_to_ball(world);
    case Role::kKicker:
      return kicker(world);
    case Role::kDefender:
      return defender(world);
    case Role::kIntercept:
      return intercept(world);
    case Role::kSearch:
      return search(world);
    case Role::kWithdraw:
      return withdraw(world);
    case Role::kInterceptor:
      return interceptor(world);
    case Role::kGoalie:
      return goalie(world);
    case Role::kNone:
      break;
  }
  StrategyOutput out;
  out.head = default_head(world);
  return out;
}

MotionIntent Behaviours::walk_to(const Eigen::Vector2d& p_BodyTarget, double arrive) const {
  const double d = p_BodyTarget.norm();
  if (d < (arrive < 0 ? params_.arrive_distance : arrive)) return stop();
  const double b = bearing_of(p_BodyTarget);
  if (std::abs(b) > params_.rotate_above) return rotate(b, params_.rotation_rate);
  MotionIntent m;
  m.speed = d < params_.slow_within ? params_.approach_speed : params_.walk_speed;
  if (std::abs(b) < params_.straight_below) {
    m.kind = MotionIntent::Kind::kWalk;
    return m;
  }
  // the circle tangent to the body axis through the target: r = d / (2 sin b)
  const double r = std::max(d / (2 * std::sin(std::abs(b))), params_.min_turn_radius);
  m.kind = MotionIntent::Kind::kTurn;
  m.turn_radius = b > 0 ? r : -r;
  return m;
}

MotionIntent Behaviours::face(double bearing, double tolerance) const {
  bearing = wrap_angle(bearing);
  if (std::abs(bearing) <= (tolerance < 0 ? params_.face_tolerance : tolerance)) return stop();
  return rotate(bearing, params_.rotation_rate);
}

bool Behaviours::kickable(const Eigen::Vector2d& p_BodyBall, double margin) const {
  return p_BodyBall.x() >= params_.kick_min_x - margin &&
         p_BodyBall.x() <= params_.kick_max_x + margin &&
         std::abs(std::abs(p_BodyBall.y()) - params_.kick_paw_y) <= params_.kick_max_dy + margin;
}

std::pair<double, double> Behaviours::kick_angles(const Eigen::Vector2d& p_BodyBall) const {
  // the paw's centre meets the ball kick_contact_gap behind its centre along the direction
  // it is to leave in, so it moves off the ball's line by gap sin(angle); it reaches
  // kick_angle_reach beyond the ball's offset from its own line
  const double paw_y = p_BodyBall.y() > 0 ? params_.kick_paw_y : -params_.kick_paw_y;
  const double dy = p_BodyBall.y() - paw_y, g = params_.kick_contact_gap;
  const double s_lo = std::clamp((dy - params_.kick_angle_reach) / g, -1.0, 1.0);
  const double s_hi = std::clamp((dy + params_.kick_angle_reach) / g, -1.0, 1.0);
  const double lo = std::max(std::asin(s_lo), -params_.kick_max_angle);
  const double hi = std::min(std::asin(s_hi), params_.kick_max_angle);
  return lo <= hi ? std::pair{lo, hi} : std::pair{0.0, 0.0};
}

StrategyOutput Behaviours::kick_ball(const WorldModel& world,
                                     std::optional<Eigen::Vector2d> p_FieldAim) const {
  const Eigen::Vector2d ball = world.ball.p_Body;
  StrategyOutput out;
  out.head = look_at(ball);
  out.kick = true;
  out.kick_left = ball.y() > 0;
  if (p_FieldAim) {
    const auto [lo, hi] = kick_angles(ball);
    out.kick_angle = std::clamp(bearing_of(world.to_body(*p_FieldAim) - ball), lo, hi);
  }
  return out;
}

bool Behaviours::too_close(const Eigen::Vector2d& p_BodyBall) const {
  return p_BodyBall.x() > 0 && p_BodyBall.x() < params_.too_close_x &&
         std::abs(p_BodyBall.y()) < params_.kick_paw_y - params_.kick_max_dy;
}

HeadRequest Behaviours::look_at(const Eigen::Vector2d& p_Body) const {
  const Eigen::Vector2d from_neck = p_Body - Eigen::Vector2d(params_.neck_x, 0);
  const double horizontal = std::max(from_neck.norm(), 0.05);
  HeadRequest h;
  h.pan = std::clamp(bearing_of(from_neck), -params_.pan_limit, params_.pan_limit);
  h.tilt = std::clamp(-std::atan2(params_.camera_height - ball_radius_, horizontal),
                      params_.tilt_min, params_.tilt_max);
  return h;
}

HeadRequest Behaviours::sweep(double phase) const {
  return HeadRequest{params_.pan_limit * std::sin(2 * std::numbers::pi * phase), params_.scan_tilt};
}

HeadRequest Behaviours::search_sweep(double phase) const {
  HeadRequest h = sweep(phase);
  if (static_cast<int64_t>(std::floor(phase)) % 2 != 0) h.tilt = params_.near_tilt;
  return h;
}

bool Behaviours::ball_usable(const WorldModel& world) const {
  return world.ball.known && world.ball.certainty >= params_.ball_min_certainty;
}

HeadRequest Behaviours::default_head(const WorldModel& world) const {
  if (ball_usable(world)) return look_at(world.ball.p_Body);
  return sweep((world.time - role_start_) / params_.sweep_period);
}

Eigen::Vector2d Behaviours::on_field(const WorldModel& world, const Eigen::Vector2d& p_Body) const {
  const Eigen::Vector2d p = world.to_field(p_Body);
  const double xm = half_length_ - params_.wall_clearance,
               ym = half_width_ - params_.wall_clearance;
  return world.to_body({std::clamp(p.x(), -xm, xm), std::clamp(p.y(), -ym, ym)});
}

Eigen::Vector2d Behaviours::field_point_body(const WorldModel& world, double x_team,
                                             double y_team) const {
  return world.to_body(team_.to_field(Eigen::Vector2d(x_team, y_team)));
}

Eigen::Vector2d Behaviours::goal_body(const WorldModel& world, bool own) const {
  // a goal seen lately beats the pose estimate
  const ObjectModel& g = own ? world.own_goal : world.opponent_goal;
  if (g.known && g.certainty >= 0.5) return g.p_Body;
  return field_point_body(world, own ? -half_length_ : half_length_, 0);
}

const PlayerModel* Behaviours::carrier(const WorldModel& world) const {
  const PlayerModel* best = nullptr;
  double best_d = params_.carrier_distance;
  for (const PlayerModel& p : world.opponents) {
    if (p.certainty < params_.ball_min_certainty) continue;
    const double d = (p.p_Body - world.ball.p_Body).norm();
    if (d <= best_d) {
      best = &p;
      best_d = d;
    }
  }
  return best;
}

StrategyOutput Behaviours::go_to(const WorldModel& world, const Eigen::Vector2d& p_BodyTarget,
                                 std::optional<double> facing_body) const {
  StrategyOutput out;
  out.head = default_head(world);
  const Eigen::Vector2d t = on_field(world, p_BodyTarget);
  if (t.norm() >= params_.arrive_distance)
    out.motion = walk_to(t);
  else if (facing_body)
    out.motion = face(*facing_body);
  return out;
}

StrategyOutput Behaviours::approach_and_kick(const WorldModel& world,
                                             const Eigen::Vector2d& p_BodyAim, double tolerance,
                                             bool may_kick) const {
  const Eigen::Vector2d ball = world.ball.p_Body;
  StrategyOutput out;
  out.head = look_at(ball);
  // u: from the ball toward the aim; n: its left normal
  const Eigen::Vector2d u = unit_or(p_BodyAim - ball, unit_or(ball, {1, 0}));
  const Eigen::Vector2d n{-u.y(), u.x()};
  const double misaim = bearing_of(u);  // the aim direction against the body axis
  // patience: a robot at the ball that has not kicked within patience_delay takes a looser
  // aim, growing to loose_aim. At the crawl's pace the way round a ball to a precise aim
  // takes many seconds, a ball nobody kicks for 15 s is dropped back at a neutral spot (most
  // of its progress lost), and a looser kick still goes on toward the aim
  if (ball.norm() > params_.patience_distance || world.time - patience_seen_ > 0.5)
    near_ball_since_ = world.time;
  patience_seen_ = world.time;
  const double base = tolerance < 0 ? params_.aim_tolerance : tolerance;
  const double waited = world.time - near_ball_since_ - params_.patience_delay;
  const double tol =
      waited > 0
          ? std::max(base, std::min(base + params_.patience_rate * waited, params_.loose_aim))
          : base;
  // an angled kick sends the ball up to kick_max_angle off the body axis
  const auto [angle_lo, angle_hi] = kick_angles(ball);
  const bool aligned = std::abs(misaim - std::clamp(misaim, angle_lo, angle_hi)) <= tol;
  // the way to the ball counts on half of it (where the ball will lie is not known yet)
  const double approach_tol = tol + 0.5 * params_.kick_max_angle;

  if (kickable(ball) && aligned && may_kick) {
    near_ball_since_ = world.time;
    kick_aim_ = world.to_field(p_BodyAim);
    return kick_ball(world, kick_aim_);
  }
  if (too_close(ball)) {  // between the front legs: back off so that a paw can reach it
    out.motion.kind = MotionIntent::Kind::kWalk;
    out.motion.speed = -params_.back_off_speed;
    return out;
  }
  // once begun, a paw turn goes on while the ball stays a little beyond the reach that began
  // it: the ball's belief at the feet jitters by a centimetre or two, and each flicker out of
  // reach sent the robot the other way round the ball (recorded: 6 s at the ball, no kick)
  const double reach = std::hypot(params_.kick_max_x, params_.kick_paw_y) + params_.paw_turn_reach +
                       (paw_turning_ ? params_.paw_turn_keep : 0.0);
  paw_turning_ = false;
  if (std::abs(bearing_of(ball)) < params_.paw_turn_bearing && ball.norm() >= params_.kick_min_x &&
      ball.norm() <= reach) {
    // in reach but not in front of a paw: turning on the spot by phi moves the ball's
    // bearing by -phi; do it if the kick still goes within the tolerance of the aim
    double best = std::numeric_limits<double>::infinity();
    for (double side : {1.0, -1.0}) {
      const double phi = bearing_of(ball) - side * std::atan2(params_.kick_paw_y, ball.x());
      if (std::abs(misaim - phi) <= approach_tol && std::abs(phi) < std::abs(best)) best = phi;
    }
    if (std::isfinite(best) &&
        !(std::abs(std::abs(ball.y()) - params_.kick_paw_y) <= params_.kick_max_dy)) {
      out.motion = rotate(best, params_.paw_turn_rate);
      paw_turning_ = true;
      return out;
    }
  }
  // the line the body centre follows: beside the ball by the paw's offset, on the side
  // where the ball lies now (the left paw plays a ball on the left)
  const double paw = ball.y() >= 0 ? 1.0 : -1.0;
  // the robot (origin) relative to the ball, as an angle round it: pi is straight behind
  const Eigen::Vector2d r = -ball;
  const double around = std::atan2(r.dot(n), r.dot(u));
  double to_go = wrap_angle(std::numbers::pi - around);
  if (std::abs(to_go) > std::numbers::pi - params_.orbit_keep && orbit_sign_ * to_go < 0)
    to_go -= std::copysign(2 * std::numbers::pi, to_go);  // the same way round as before
  // near enough behind: a kick along the way from here to the ball goes within the aim's
  // tolerance (the angle round the ball is the angle between the two), so go straight on
  // rather than round (a loose aim let the robot walk round a ball it could kick at once)
  const bool straight_on = std::abs(to_go) > params_.behind_angle &&
                           std::abs(to_go) <= approach_tol - params_.straight_on_margin;
  const bool behind = std::abs(to_go) <= params_.behind_angle || straight_on;
  orbit_sign_ = behind ? 0.0 : (to_go > 0 ? 1.0 : -1.0);
  if (behind) {
    // behind the ball: walk through it along the paw's line toward the aim (from straight
    // on, the line from here through the ball); the paw pushes it on (a dribble) until it
    // lies in the kick zone with the aim in tolerance
    const Eigen::Vector2d w = straight_on ? unit_or(ball, u) : u;
    const Eigen::Vector2d wn{-w.y(), w.x()};
    out.motion = walk_to(ball - paw * params_.kick_paw_y * wn + params_.dribble_lead * w);
    // near the ball, creep: the gait stops at worst a cycle after a kick is asked for, and
    // walking on meanwhile pushes the ball out of the paw's reach
    if (out.motion.kind != MotionIntent::Kind::kRotate)
      out.motion.speed = ball.norm() < params_.slow_within
                             ? (aligned ? params_.kick_approach_speed : params_.approach_speed)
                             : params_.walk_speed;
  } else if (const auto orbit = orbit_round(world, ball, to_go)) {
    out.motion = *orbit;
  } else {
    // round the ball: the next waypoint on a circle about it, a step further toward behind
    const double next = around + std::clamp(to_go, -params_.orbit_step, params_.orbit_step);
    const Eigen::Vector2d waypoint =
        on_field(world, ball + params_.orbit_radius * (std::cos(next) * u + std::sin(next) * n));
    // round an opponent in the way
    out.motion = walk_to(detour(Eigen::Vector2d::Zero(), waypoint, opponent_points(world),
                                params_.detour_clearance));
    if (out.motion.kind != MotionIntent::Kind::kRotate) out.motion.speed = params_.walk_speed;
  }
  return out;
}

std::optional<MotionIntent> Behaviours::orbit_round(const WorldModel& world,
                                                    const Eigen::Vector2d& p_BodyBall,
                                                    double to_go) const {
  const double d = p_BodyBall.norm();
  if (!params_.orbit_gait || d < params_.orbit_min || d > params_.orbit_max) return std::nullopt;
  // the arc the body centre sweeps round the ball, from here to behind it: free of opponents
  const Eigen::Vector2d r = -p_BodyBall;  // the body centre from the ball
  const std::vector<Eigen::Vector2d> opponents = opponent_points(world);
  const int steps = static_cast<int>(std::ceil(std::abs(to_go) / 0.2));
  for (int i = 1; i <= steps; ++i) {
    const double a = to_go * i / steps;  // turned this far round the ball from here
    const Eigen::Vector2d p = p_BodyBall + Eigen::Rotation2Dd(a) * r;
    for (const Eigen::Vector2d& o : opponents)
      if ((o - p).norm() < params_.orbit_clearance) return std::nullopt;
  }
  // face the ball first (in place), then turn about it
  const double b = bearing_of(p_BodyBall);
  if (std::abs(b) > params_.orbit_face) return rotate(b, params_.rotation_rate);
  MotionIntent m = rotate(to_go, params_.orbit_rate);
  m.rotation_pivot = d - params_.orbit_g_x;
  return m;
}

std::optional<StrategyOutput> Behaviours::free_trapped_ball(const WorldModel& world) const {
  const ObjectModel& ball = world.ball;
  const Eigen::Vector2d& p = ball.p_Body;
  // a ball believed just in front but not seen (the camera cannot look that low) lies
  // closer: between the front legs or under the trunk
  const double front = ball.seen ? params_.under_front : params_.unseen_front;
  if (!(world.time - ball.last_seen <= params_.under_memory) || p.x() > front ||
      p.x() < -params_.under_back || std::abs(p.y()) > params_.under_side)
    return std::nullopt;
  StrategyOutput out;
  out.head = HeadRequest{0, params_.tilt_min};
  out.motion.kind = MotionIntent::Kind::kWalk;
  out.motion.speed = p.x() >= -0.02 ? -params_.free_ball_speed : params_.free_ball_speed;
  return out;
}

StrategyOutput Behaviours::go_to_ball(const WorldModel& world) {
  if (!ball_usable(world)) return search(world);
  // kick it on toward the opponent goal, loosely aimed: never back toward our own; toward
  // the kicker's aim while it holds (the rules switch between the two)
  if (world.time < held_until_)
    return approach_and_kick(world, world.to_body(held_aim_Field_),
                             std::max(held_tolerance_, params_.loose_aim));
  return approach_and_kick(world, goal_body(world, false), params_.loose_aim);
}

std::vector<Eigen::Vector2d> Behaviours::opponent_points(const WorldModel& world) const {
  std::vector<Eigen::Vector2d> out;
  for (const PlayerModel& p : world.opponents)
    if (p.certainty >= params_.ball_min_certainty) out.push_back(p.p_Body);
  return out;
}

StrategyOutput Behaviours::kicker(const WorldModel& world) {
  if (!ball_usable(world)) return search(world);
  const Eigen::Vector2d goal = goal_body(world, false);
  const Eigen::Vector2d ball = world.ball.p_Body;
  // the mouth's direction from the pose estimate; the shot at its first open point
  const Eigen::Vector2d mouth =
      field_point_body(world, half_length_, 0.5) - field_point_body(world, half_length_, 0);
  const double usable = 0.5 * goal_width_ - ball_radius_ - params_.shot_margin;
  const std::vector<Eigen::Vector2d> opponents = opponent_points(world);
  const std::optional<Eigen::Vector2d> shot =
      open_shot(ball, goal, mouth, usable, opponents, params_.shot_corridor);
  if (!(world.time < held_until_)) {
    Eigen::Vector2d aim;
    double tolerance;
    const bool far = (goal - ball).norm() > params_.shoot_range;
    if (far && !first_blocker(ball, goal, opponents, params_.shot_corridor)) {
      aim = goal;
      tolerance = params_.advance_aim;
    } else if (shot && !far) {
      // a miss within the mouth still goes in: the tolerance is the angle to the nearer edge
      const double to_goal = (*shot - ball).norm();
      const double room = usable - std::abs((*shot - goal).dot(mouth.normalized())) + 0.02;
      aim = *shot;
      tolerance =
          std::max(params_.aim_tolerance, std::atan2(std::max(room, 0.0), std::max(to_goal, 0.1)));
    } else {
      // every line blocked: kick the ball past the blocker's side, turned no more than
      // needed (it carries on, off the walls if need be; a dribble is too slow to get round
      // a goal-side defender). The side is kept while the blocker stands near the line: at
      // a kick-off the opponent's forward stands on it, and a side flipping with the noise
      // of its position turned the kicker back and forth round the ball for 10 s
      const auto blocker = first_blocker(ball, goal, opponents, params_.shot_corridor);
      const Eigen::Vector2d goal_Field = world.to_field(goal), ball_Field = world.to_field(ball);
      const PassAim pass = pass_blocker(
          ball_Field, goal_Field, world.to_field(blocker.value_or(goal)), params_.pass_clearance,
          params_.dribble_angle, params_.dribble_lead + 0.2, pass_side_, params_.pass_hysteresis);
      pass_side_ = pass.side;
      aim = world.to_body(pass.point);
      tolerance = params_.loose_aim;
    }
    held_aim_Field_ = world.to_field(aim);
    held_tolerance_ = tolerance;
    held_until_ = world.time + params_.aim_hold;
  }
  StrategyOutput out = approach_and_kick(world, world.to_body(held_aim_Field_), held_tolerance_);
  if (out.kick) held_until_ = -1;  // the next ball gets an aim of its own
  // the aim comes from a goal seen lately, else from the pose estimate, whose heading drifts
  // while the head follows the ball: glance at the goal now and then, unless about to kick
  const ObjectModel& g = world.opponent_goal;
  const bool goal_fresh = g.known && world.time - g.last_seen < params_.goal_glance_after;
  const bool kicking_soon = world.ball.distance() < params_.goal_glance_min_ball;
  if (!out.kick && !goal_fresh && !kicking_soon &&
      std::fmod(world.time, params_.goal_glance_period) < params_.goal_glance_time) {
    out.head = look_at(goal);
    out.head.tilt = params_.scan_tilt + 0.2;
  }
  return out;
}

StrategyOutput Behaviours::defender(const WorldModel& world) {
  const Eigen::Vector2d opponent_goal = goal_body(world, false);
  if (!ball_usable(world))
    return go_to(world, field_point_body(world, params_.defender_x, 0), bearing_of(opponent_goal));
  const Eigen::Vector2d ball = world.ball.p_Body;
  const Eigen::Vector2d p_TeamBall = team_.to_team(world.to_field(ball));
  if (p_TeamBall.x() < 0) {  // in our half: clear it, away from our goal
    // any kick that goes away from our goal clears it: loosely aimed
    const Eigen::Vector2d own_goal = goal_body(world, true);
    return approach_and_kick(world, ball + (ball - own_goal), params_.loose_aim);
  }
  return go_to(world, field_point_body(world, params_.defender_x, 0.5 * p_TeamBall.y()),
               bearing_of(ball));
}

StrategyOutput Behaviours::intercept(const WorldModel& world) {
  if (!ball_usable(world)) return search(world);
  const PlayerModel* c = carrier(world);
  if (!c) return go_to_ball(world);
  const Eigen::Vector2d ball = world.ball.p_Body;
  StrategyOutput out;
  out.head = look_at(ball);
  if (kickable(ball)) return kick_ball(world);
  // between the ball and its carrier
  out.motion = walk_to(ball + params_.block_offset * unit_or(c->p_Body - ball, {1, 0}));
  return out;
}

StrategyOutput Behaviours::search(const WorldModel& world) {
  const double elapsed = std::max(0.0, world.time - role_start_);
  StrategyOutput out;
  out.head = search_sweep(elapsed / params_.sweep_period);
  if (ball_usable(world)) {  // found: face it
    out.head = look_at(world.ball.p_Body);
    out.motion = face(world.ball.bearing());
    return out;
  }
  const ObjectModel& ball = world.ball;
  if (ball.known && ball.distance() < params_.near_ball &&
      world.time - ball.last_seen < params_.back_off_time + 1.0 &&
      elapsed < params_.back_off_time) {
    // lost at the feet (under the trunk, or beside a leg): back off, looking down
    out.head = HeadRequest{0.8 * params_.pan_limit * std::sin(2 * std::numbers::pi * elapsed / 1.5),
                           params_.tilt_min};
    out.motion.kind = MotionIntent::Kind::kWalk;
    out.motion.speed = -params_.back_off_speed;
    return out;
  }
  if (ball.known && ball.distance() >= params_.near_ball) {
    // stale: go where it was, looking there
    out.head = look_at(ball.p_Body);
    out.motion = walk_to(ball.p_Body);
    return out;
  }
  // lost: turn about once, then walk toward the centre spot, and again
  const double t = std::fmod(elapsed, params_.search_rotate_time + params_.search_walk_time);
  const Eigen::Vector2d centre = world.to_body({0, 0});
  if (t < params_.search_rotate_time || centre.norm() < 0.3) {
    // toward the side where the ball was last, if it is still remembered
    out.motion = rotate(ball.known && ball.bearing() < 0 ? -1 : 1, params_.rotation_rate);
  } else {
    out.motion = walk_to(centre);
  }
  return out;
}

StrategyOutput Behaviours::withdraw(const WorldModel& world) {
  const double facing =
      ball_usable(world) ? world.ball.bearing() : bearing_of(goal_body(world, false));
  return go_to(world, world.to_body(X_FieldHome_.position()), facing);
}

StrategyOutput Behaviours::interceptor(const WorldModel& world) {
  if (!ball_usable(world)) return search(world);
  const Eigen::Vector2d ball = world.ball.p_Body;
  const Eigen::Vector2d own_goal = goal_body(world, true);
  // a likely receiver: another opponent, the one nearest our goal
  const PlayerModel* c = carrier(world);
  const PlayerModel* receiver = nullptr;
  for (const PlayerModel& p : world.opponents) {
    if (&p == c || p.certainty < params_.ball_min_certainty) continue;
    if (!receiver || (p.p_Body - own_goal).norm() < (receiver->p_Body - own_goal).norm())
      receiver = &p;
  }
  const Eigen::Vector2d target =
      receiver ? Eigen::Vector2d(0.5 * (ball + receiver->p_Body))
               : Eigen::Vector2d(ball +
                                 params_.interceptor_distance * unit_or(own_goal - ball, {-1, 0}));
  StrategyOutput out = go_to(world, target, bearing_of(ball));
  out.head = look_at(ball);
  return out;
}

StrategyOutput Behaviours::goalie(const WorldModel& world) {
  const double line_x = -half_length_ + params_.goalie_margin;
  const double y_max = 0.5 * goal_width_ - 0.05;
  if (!ball_usable(world))
    return go_to(world, field_point_body(world, line_x, 0), bearing_of(goal_body(world, false)));
  const Eigen::Vector2d ball = world.ball.p_Body;
  const Eigen::Vector2d p_TeamBall = team_.to_team(world.to_field(ball));
  if (p_TeamBall.x() < 0 && ball.norm() < params_.goalie_clear)
    return approach_and_kick(world, ball + (ball - goal_body(world, true)), params_.loose_aim);
  // between the ball and the goal: on the line from the goal's centre to the ball, in the
  // team frame (the pose estimate), then back to the body frame
  const Eigen::Vector2d spot_Team =
      goalie_spot(p_TeamBall, {-half_length_, 0}, {1, 0}, params_.goalie_margin, y_max);
  StrategyOutput out =
      go_to(world, field_point_body(world, line_x, spot_Team.y()), bearing_of(ball));
  out.head = look_at(ball);
  return out;
}

StrategyOutput Behaviours::guard(const WorldModel& world) {
  if (!ball_usable(world)) return search(world);
  const Eigen::Vector2d ball = world.ball.p_Body;
  const Eigen::Vector2d own_goal = goal_body(world, true);
  StrategyOutput out = go_to(
      world, ball + params_.guard_distance * unit_or(own_goal - ball, {-1, 0}), bearing_of(ball));
  out.head = look_at(ball);
  return out;
}

StrategyOutput Behaviours::wait(const WorldModel& world) {
  StrategyOutput out;
  out.head = default_head(world);
  if (ball_usable(world)) out.motion = face(world.ball.bearing());
  return out;
}

}  // namespace qs::strategy
