// The paper's role behaviours (and the fixed model's "guard" and "wait"): each turns
// the world model into a StrategyOutput, a motion intent plus a head target, on every call.
//
// Reads:    WorldModel (body-frame positions; the pose estimate for field targets).
// Provides: StrategyOutput.
// Frames: targets are computed in the body frame; field targets (home, goalie line, guard
// spots) go through the pose estimate, goals seen recently are used directly.
// Parameters: BehaviourParams (speeds of the paper's crawl: 7 cm/s at most).
// State: the search's phase clock, restarted by start().
#pragma once

#include <optional>
#include <utility>

#include "common/model/field_model.hpp"
#include "common/util/game.hpp"
#include "services/robot/strategy/geometry.hpp"
#include "services/robot/strategy/strategy_io.hpp"
#include "services/robot/strategy/world_model.hpp"

namespace qs::strategy {

struct BehaviourParams {
  // walking
  double walk_speed = 0.09;            // m/s (the crawl walks stably up to 9.7 cm/s: docs/gait.md)
  double approach_speed = 0.05;        // m/s, within slow_within of the target
  double kick_approach_speed = 0.035;  // m/s, the last of the way to a ball to kick
  double slow_within = 0.25;           // m
  double rotation_rate = 0.6;          // rad/s, rotation in place
  double min_turn_radius = 0.15;       // m, the turning gait's smallest radius (the paper)
  double rotate_above = 0.6;      // rad: a target further off the body axis is faced by rotating
  double straight_below = 0.12;   // rad: a target nearer the axis is walked to straight
  double arrive_distance = 0.06;  // m, a target this close is reached
  double face_tolerance = 0.2;    // rad, a heading this close is faced
  // the ball
  double ball_min_certainty = 0.2;  // a remembered ball is used while at least this certain
  // the kick zone: the whip kick (docs/gait.md) drives the ball straight ahead, 1.6-2 m for
  // a ball 0.15-0.18 m ahead of the trunk centre, 0.35 m at 0.19-0.21 m, 0.94 m at
  // 0.13-0.15 m. The paw moves onto the ball's line by up to 2.5 cm from its own line
  // (y = +-kick_paw_y); a ball beyond that is met off centre and goes off by
  // asin(miss / 5 cm): 15-30 degrees for 1-2 cm, as measured in matches. A ball straight
  // ahead passes between the front legs and under the trunk (its underside is 9.5 cm high,
  // the ball 8 cm); standing, the knee stops a ball on the paw's line at 0.145 m
  // (believed; a ball this near is believed 1-2 cm short, median 1.4 cm in matches)
  double kick_min_x = 0.125;  // m, kick when the ball lies this far ahead of the body centre ...
  double kick_max_x = 0.165;  // m, ... and not further ...
  double kick_paw_y = 0.06;   // m, ... and this close ...
  double kick_max_dy = 0.03;  // m, ... to the kicking paw's line, y = +-kick_paw_y
  // a kick once asked for is carried through while the gait stops (up to a cycle), as long as
  // the ball stays within kick_commit_margin of the zone: the belief of so near a ball
  // flickers across the zone's edges with the vision's noise, and every flicker back to
  // walking restarted the stop, so that a robot could stand at the ball for 15 s unkicking
  // A belief outside that grown zone for up to kick_commit_grace holds the robot still rather
  // than ending the commitment: from frame to frame the belief of a ball at the feet jumps
  // by 2-3 cm (recorded), and one such jump used to end the kick and send the robot walking
  double kick_commit_time = 2.0;     // s
  double kick_commit_margin = 0.01;  // m
  double kick_commit_grace = 0.3;    // s
  double too_close_x = 0.095;        // m, a ball nearer than this in front of the legs: back off
  // angled kicks: the paw meets the ball off its centre so that it leaves up to
  // kick_max_angle off the body axis (docs/gait.md: 2.2 m, within 1-2 degrees at 20 degrees
  // from the stand); the paw's sideways reach counted on is kick_angle_reach (the kick's
  // max_aim_offset, 2.5 cm, less a margin for the belief's noise), kick_contact_gap the
  // distance of the paw's centre from the ball's at the contact. 0: straight kicks only
  double kick_max_angle = 0.35;    // rad
  double kick_angle_reach = 0.02;  // m
  double kick_contact_gap = 0.05;  // m
  double back_off_speed = 0.03;    // m/s, walking back from a ball too close
  // m/s, walking a ball trapped under the trunk out. It comes out in front after a median
  // 5.6 s (at most 6.7) at 3 cm/s, 2.9 s (at most 4.2) at 6 cm/s; rotating at 0.6 rad/s freed
  // 6 of 20 (`gait-test --gait backward --ball-under`, docs/strategy.md)
  double free_ball_speed = 0.06;
  double aim_tolerance = 0.15;  // rad, ball-to-target direction vs body axis for a kick
  double loose_aim = 1.0;       // rad, go_to_ball kicks when the kick goes this near the aim
  // a robot within patience_distance of the ball for patience_delay without a kick widens
  // its aim's tolerance by patience_rate, up to loose_aim
  double patience_distance = 0.3;  // m
  double patience_delay = 2.0;     // s
  double patience_rate = 0.2;      // rad/s
  double behind_angle = 0.6;  // rad: a robot this close to the line behind the ball goes for it
  double dribble_lead = 0.3;  // m: from behind, the robot walks to this point beyond the ball
  // a ball in reach but between the paws: turn on the spot to bring it before one, if the
  // kick then still goes within the aim's tolerance
  double paw_turn_reach = 0.02;   // m, beyond the kick zone's farthest point
  double paw_turn_rate = 0.4;     // rad/s
  double paw_turn_bearing = 0.6;  // rad: only for a ball this near the body axis
  double paw_turn_keep = 0.04;    // m: a paw turn begun goes on this much beyond the reach
  double straight_on_margin =
      0.15;                    // rad: straight on from behind_angle to the tolerance less this
  double orbit_radius = 0.22;  // m, the way round the ball keeps this far from it
  double orbit_step = 0.8;     // rad, how far round the ball each waypoint leads
  double orbit_keep = 1.2;     // rad: this near straight in front of the ball, keep going
                               // round the way taken before
  // the orbit gait (a rotation about a point ahead, docs/gait.md): with the ball between
  // orbit_min and orbit_max from the body centre, the robot faces it (rotating in place
  // until its bearing is within orbit_face) and turns about the ball itself, the ball
  // staying in front, instead of walking waypoints round it; not while an opponent stands
  // within orbit_clearance of the arc the body would sweep. G lies about orbit_g_x ahead
  // of the body centre
  bool orbit_gait = true;
  double orbit_face = 0.3;        // rad
  double orbit_min = 0.15;        // m
  double orbit_max = 0.32;        // m
  double orbit_g_x = 0.02;        // m
  double orbit_clearance = 0.25;  // m
  double orbit_rate = 0.8;        // rad/s asked for; the legs give less round a far pivot
  // attacking: shots go at the first open point of the mouth (centre, then outward), the
  // mouth less a ball and a margin either side; a line an opponent stands within
  // shot_corridor of is blocked; with every line blocked the ball is dribbled (walked on,
  // not kicked) dribble_lead ahead, turned dribble_angle away from the blocker
  double shot_margin = 0.03;      // m
  double shot_corridor = 0.16;    // m: a robot's half width with its legs (0.1), a ball's radius
                                  // and the kick's spread over half a metre
  double dribble_angle = 0.9;     // rad, at most
  double pass_clearance = 0.2;    // m: a kick past a blocker passes its centre this far aside
  double pass_hysteresis = 0.06;  // m: a blocker this near the line keeps the side chosen before
  // far from the goal a shot seldom goes in, and walking round the ball to aim one is slow
  // (a half turn round it at the crawl's speed takes about 10 s): a ball farther than
  // shoot_range from the goal's centre is kicked on toward the goal within advance_aim
  double shoot_range = 1.2;  // m
  double advance_aim = 0.8;  // rad
  double aim_hold = 3.0;     // s: the kicker keeps the aim it chose this long (a shot or the way
                             // past a blocker), so that a blocker seen now and then does not
                             // turn it back and forth round the ball
  double detour_clearance = 0.25;  // m, the way to the ball passes an opponent this far off
  // places
  double wall_clearance = 0.08;       // m, targets stay this far inside the carpet
  double goalie_margin = 0.15;        // m, goalie in front of its goal line
  double goalie_clear = 0.35;         // m, the goalie goes for a ball this close in our half
  double defender_x = -0.7;           // m, team frame, the defender's spot when the ball is away
  double guard_distance = 0.6;        // m, guard point from the ball toward the own goal
  double interceptor_distance = 0.4;  // m, interceptor from the ball toward the own goal
  double carrier_distance = 0.35;     // m, an opponent this close to the ball carries it
  double block_offset = 0.1;          // m, intercept aims this far from the ball toward the carrier
  // head
  double camera_height = 0.14;  // m, above the carpet while standing
  double neck_x = 0.075;        // m, pan axis ahead of the trunk centre
  double pan_limit = 1.5;       // rad
  double tilt_min = -1.1;       // rad
  double tilt_max = 0.3;        // rad
  double scan_tilt = -0.3;      // rad, while sweeping (sees the ball beyond about 0.3 m)
  double near_tilt = -0.85;     // rad, every other search sweep (the ball 0.15-0.4 m away)
  double sweep_period = 3.0;    // s, one left-right-left sweep of the head
  // the kicker looks toward the opponent goal for goal_glance_time of every
  // goal_glance_period while it has not seen it for goal_glance_after and the ball is
  // farther than goal_glance_min_ball
  double goal_glance_after = 2.0;     // s
  double goal_glance_period = 3.0;    // s
  double goal_glance_time = 0.8;      // s
  double goal_glance_min_ball = 0.3;  // m
  // search
  double search_rotate_time = 11;  // s, rotate in place (about one turn) ...
  double search_walk_time = 5;     // s, ... then walk toward the centre, and again
  double near_ball = 0.35;         // m, a ball lost this close is near the feet: back off first
  double back_off_time = 1.5;      // s
  // a ball under the trunk (between the legs, where the camera cannot see it) is trapped:
  // turning keeps it there, walking straight lets it out between two legs
  double under_front = 0.08;   // m, body x: the front paws' line and a little more
  double under_back = 0.12;    // m, behind the body centre
  double under_side = 0.07;    // m, |body y|
  double unseen_front = 0.16;  // m, body x: an unseen ball believed nearer than this is at the feet
  double under_memory = 8.0;   // s, a ball seen this long ago may still be there
  // once begun, walking a trapped ball out goes on this long (the slowest of 20 trials at
  // free_ball_speed, with a margin), unless the ball is seen beyond unseen_front (a ball under the
  // trunk shows at the picture's lower edge, believed 0.11-0.14 m ahead: recorded): a caged ball
  // moves with the robot, while its belief moves with the odometry and left the trunk's footprint
  // after 1 s of walking (recorded: a robot then rotated in place with the ball under it for 12 s)
  double free_ball_time = 4.5;  // s

  void validate() const;  // throws std::invalid_argument naming the field
};

class Behaviours {
 public:
  Behaviours(Team team, const model::FieldModel& field, const Pose2& X_FieldHome,
             const BehaviourParams& params);

  // A new role begins (restarts the search's clock).
  void start(Role role, double time);
  // One of the eight roles; kNone stands still looking ahead.
  StrategyOutput run(Role role, const WorldModel& world);

  // the roles
  StrategyOutput go_to_ball(const WorldModel& world);
  StrategyOutput kicker(const WorldModel& world);
  StrategyOutput defender(const WorldModel& world);
  StrategyOutput intercept(const WorldModel& world);
  StrategyOutput search(const WorldModel& world);
  StrategyOutput withdraw(const WorldModel& world);
  StrategyOutput interceptor(const WorldModel& world);
  StrategyOutput goalie(const WorldModel& world);
  // the fixed model's own: stand between the ball and the own goal; wait facing the ball
  StrategyOutput guard(const WorldModel& world);
  StrategyOutput wait(const WorldModel& world);

  // primitives, public for tests and for the facade's head policy
  // Stops within `arrive` of the target (arrive_distance if < 0).
  MotionIntent walk_to(const Eigen::Vector2d& p_BodyTarget, double arrive = -1) const;
  // Rotates toward a body-frame bearing; stops within `tolerance` (rad, face_tolerance if < 0).
  MotionIntent face(double bearing, double tolerance = -1) const;
  // Goes round the ball to the approach point behind it on the line from the aim through the
  // ball, offset so that one front paw meets the ball, turns along the line, walks into the
  // ball and kicks once the kick goes within `tolerance` of the aim (aim_tolerance if < 0).
  // With may_kick false the ball is only dribbled toward the aim. The way round the ball
  // passes known opponents (detour_clearance).
  StrategyOutput approach_and_kick(const WorldModel& world, const Eigen::Vector2d& p_BodyAim,
                                   double tolerance = -1, bool may_kick = true) const;
  // The opponents known with certainty (body frame), the obstacles of play.
  std::vector<Eigen::Vector2d> opponent_points(const WorldModel& world) const;
  // The ball lies in front of a front paw, in reach of its kick (the zone grown by `margin`).
  bool kickable(const Eigen::Vector2d& p_BodyBall, double margin = 0) const;
  // A kick of the ball where it lies now, with the paw on its side, looking at it; toward
  // `p_FieldAim` as far as an angled kick reaches (straight when none is given).
  StrategyOutput kick_ball(const WorldModel& world,
                           std::optional<Eigen::Vector2d> p_FieldAim = std::nullopt) const;
  // The kick asked for last by approach_and_kick again (a kick carried through while the gait
  // stops): toward the same aim.
  StrategyOutput kick_again(const WorldModel& world) const { return kick_ball(world, kick_aim_); }
  // The directions (rad off the body axis, + left) an angled kick of a ball there can give:
  // within kick_max_angle, and within the paw's sideways reach of the ball's line.
  std::pair<double, double> kick_angles(const Eigen::Vector2d& p_BodyBall) const;
  // The ball lies between the front legs, too close to kick: walk back.
  bool too_close(const Eigen::Vector2d& p_BodyBall) const;
  // The ball (seen lately, certain or not) lies under the trunk: walk straight out (back
  // if it lies under the front half, forward otherwise), looking down. Every role yields
  // to this (Strategy).
  std::optional<StrategyOutput> free_trapped_ball(const WorldModel& world) const;
  // The way round a ball in front by the orbit gait (BehaviourParams::orbit_*): a rotation
  // about the ball, `to_go` (rad, + counter-clockwise) from behind it; nullopt where the
  // orbit does not apply (the ball not in front in the band, an opponent on the arc)
  std::optional<MotionIntent> orbit_round(const WorldModel& world,
                                          const Eigen::Vector2d& p_BodyBall, double to_go) const;
  HeadRequest look_at(const Eigen::Vector2d& p_Body) const;
  HeadRequest sweep(double phase) const;  // phase in cycles: 0 ahead, 0.25 full left
  // the search's sweep: far (scan_tilt) and near (near_tilt) in alternate cycles
  HeadRequest search_sweep(double phase) const;
  bool ball_usable(const WorldModel& world) const;
  const BehaviourParams& params() const { return params_; }

 private:
  // Walks to a body-frame target (kept on the field), then faces a bearing if one is given.
  StrategyOutput go_to(const WorldModel& world, const Eigen::Vector2d& p_BodyTarget,
                       std::optional<double> facing_body) const;
  Eigen::Vector2d on_field(const WorldModel& world, const Eigen::Vector2d& p_Body) const;
  Eigen::Vector2d field_point_body(const WorldModel& world, double x_team, double y_team) const;
  Eigen::Vector2d goal_body(const WorldModel& world, bool own) const;
  HeadRequest default_head(const WorldModel& world) const;
  const PlayerModel* carrier(const WorldModel& world) const;

  TeamFrame team_;
  double half_length_, half_width_, goal_width_, ball_radius_;
  Pose2 X_FieldHome_;
  BehaviourParams params_;
  double role_start_ = 0;
  // the way round the ball taken last (+1 counter-clockwise, -1 clockwise, 0 none): from the
  // far side of the ball the shorter way flips with every bit of noise, so it is kept there
  mutable double orbit_sign_ = 0;
  // a paw turn was asked for last time (its reach is then kept a little longer)
  mutable bool paw_turning_ = false;
  // since when the ball has been near without a kick, and when that was last looked at
  mutable double near_ball_since_ = 0, patience_seen_ = -1;
  // the kicker's aim in the field frame, its tolerance and until when it holds
  Eigen::Vector2d held_aim_Field_ = Eigen::Vector2d::Zero();
  double held_tolerance_ = 0, held_until_ = -1;
  // the side (+1 left, -1 right of the line to the goal) of the last kick past a blocker
  double pass_side_ = 0;
  // the aim (field frame) of the kick approach_and_kick asked for last
  mutable std::optional<Eigen::Vector2d> kick_aim_;
};

}  // namespace qs::strategy
