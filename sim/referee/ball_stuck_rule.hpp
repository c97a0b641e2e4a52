// BallStuckRule: drops a ball nobody plays back at a neutral spot.
//
// Reads: the time of each touch, and when the ball is put in play. Parameter: stuck_s
// (s; 0 switches the rule off). Provides: true at the first tick at which no robot has
// touched the ball for stuck_s since the later of its last touch and its last placement;
// the referee then raises BALL_RESET and drops the ball at drop_spot().
//
// "Stuck" is deliberately only "untouched": a ball trapped still against a wall and a
// ball rolling slowly between idle robots are both out of play.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace qs::referee {

class BallStuckRule {
 public:
  explicit BallStuckRule(double stuck_s);

  // The ball was put in play or placed at `time` (s): the untouched time starts at zero.
  void restart(double time);
  void touched(double time) { restart(time); }
  // True when the ball has been untouched for stuck_s at `time`; the rule then restarts
  // itself at `time` (the caller places the ball).
  bool update(double time);
  double untouched_for(double time) const { return time - since_; }  // s

 private:
  double stuck_s_;
  double since_ = 0.0;  // s
};

// Where to drop the ball: the centre spot if no robot's trunk centre is within
// `clearance` (m) of it, else the nearest such spot on rings around the centre
// (0.05 m apart, searched counter-clockwise from +x) that keeps `margin` (m) from the
// walls of a field of `length` x `width` (m). The centre if the field has no free spot.
// Ball centre height is the caller's (ball radius).
Eigen::Vector2d free_ball_spot(const std::vector<Eigen::Vector2d>& robots, double clearance,
                               double length, double width, double margin);

// Where to drop a ball nobody played, lying at `ball`: the spot of `spots` (the field's
// neutral spots) nearest it that no robot's trunk centre is within `clearance` of (the
// first listed among equally near ones); free_ball_spot() when every spot is taken. A
// ball whose position is not finite counts as lying at the centre spot.
Eigen::Vector2d drop_spot(const Eigen::Vector2d& ball, const std::vector<Eigen::Vector2d>& spots,
                          const std::vector<Eigen::Vector2d>& robots, double clearance,
                          double length, double width, double margin);

}  // namespace qs::referee
