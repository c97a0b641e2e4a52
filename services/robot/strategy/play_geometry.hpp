// The geometry of attacking and defending play, as pure functions (tested on their own):
// where to stand behind the ball, whether a shot's line is blocked and which point of the
// goal mouth is open, the way round an obstacle, and the goalie's spot between ball and goal.
//
// Reads: points in one planar frame (any: the callers use the body frame), m.
// Provides: points and directions in that frame. No state, no allocation beyond the
// obstacle lists passed in; each call costs O(obstacles x candidate aims).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace qs::strategy {

// The point `standoff` behind the ball on the line from `aim` through the ball: where to
// stand to play the ball toward the aim.
Eigen::Vector2d behind_ball_point(const Eigen::Vector2d& ball, const Eigen::Vector2d& aim,
                                  double standoff);

// Distance of p from the segment a-b.
double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b);

// An obstacle blocks the way from `from` to `to` when it lies within `corridor` of the
// segment, beyond `from` by more than `skip` (an obstacle at the start is no block) and not
// beyond `to`. Returns the nearest blocking obstacle.
std::optional<Eigen::Vector2d> first_blocker(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                             const std::vector<Eigen::Vector2d>& obstacles,
                                             double corridor, double skip = 0.0);

// The point of the goal mouth to shoot at: candidates from the centre outward, `samples`
// per side, each at most `half_mouth_usable` from the centre along the mouth (`mouth_dir`,
// unit, any sign), the first whose line from the ball no obstacle blocks (corridor as in
// first_blocker). None when every line is blocked.
std::optional<Eigen::Vector2d> open_shot(const Eigen::Vector2d& ball,
                                         const Eigen::Vector2d& goal_centre,
                                         const Eigen::Vector2d& mouth_dir, double half_mouth_usable,
                                         const std::vector<Eigen::Vector2d>& obstacles,
                                         double corridor, int samples = 3);

// The way past `blocker` for a ball whose shot at `goal` it blocks: a point `lead` ahead of the
// ball on the line that passes the blocker `clearance` off its side, turned no more than
// `max_angle` (rad) from the ball-to-goal line. The side (+1 left of that line, -1 right) is
// away from the blocker; a blocker within `hysteresis` of the line keeps `previous_side`
// (0: none yet, then left), since noise flips the side it is believed on.
struct PassAim {
  Eigen::Vector2d point;
  double side;
};
PassAim pass_blocker(const Eigen::Vector2d& ball, const Eigen::Vector2d& goal,
                     const Eigen::Vector2d& blocker, double clearance, double max_angle,
                     double lead, double previous_side, double hysteresis);

// The way from `from` to `to` round the first obstacle within `clearance` of it: a waypoint
// `clearance` beside that obstacle, on the side where the segment passes it (the target's
// side when it passes through); `to` itself when nothing is in the way.
Eigen::Vector2d detour(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                       const std::vector<Eigen::Vector2d>& obstacles, double clearance);

// The goalie's spot: on the line from the goal centre to the ball, `depth` out from the goal
// line (measured along the goal's normal `out`, unit, pointing into the field), then kept
// within `half_span` of the centre along the goal line. A ball behind that depth gives the
// spot at the ball's lateral position, clamped.
Eigen::Vector2d goalie_spot(const Eigen::Vector2d& ball, const Eigen::Vector2d& goal_centre,
                            const Eigen::Vector2d& out, double depth, double half_span);

}  // namespace qs::strategy
