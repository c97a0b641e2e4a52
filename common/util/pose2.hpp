// The one planar pose type, and the small planar geometry that goes with it (SI: m, rad).
//
// Names follow the monogram notation: X_AB is the pose of frame B in frame A (X_FieldRobot:
// a robot's trunk in the field frame), p_AQ the position of point Q in frame A (p_BodyBall:
// the ball seen from the robot's body frame). The field frame (common/model/field_model.hpp)
// has its origin at the centre spot, x toward the blue goal, y to the left seen from the
// yellow goal, theta counter-clockwise from +x.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace qs {

// The angle brought into (-pi, pi].
inline double wrap_angle(double a) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  a = std::fmod(a, kTwoPi);
  if (a <= -std::numbers::pi) a += kTwoPi;
  if (a > std::numbers::pi) a -= kTwoPi;
  return a;
}

// The vector v turned counter-clockwise by angle a (rad).
inline Eigen::Vector2d rotated(const Eigen::Vector2d& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// A planar pose of a child frame in a parent frame (X_ParentChild).
struct Pose2 {
  double x = 0;      // m
  double y = 0;      // m
  double theta = 0;  // rad, child x axis counter-clockwise from the parent x axis

  Eigen::Vector2d position() const { return {x, y}; }
  // A point given in the child frame, expressed in the parent frame.
  Eigen::Vector2d to_parent(const Eigen::Vector2d& p_child) const {
    return position() + rotated(p_child, theta);
  }
  // A point given in the parent frame, expressed in the child frame.
  Eigen::Vector2d to_child(const Eigen::Vector2d& p_parent) const {
    return rotated(p_parent - position(), -theta);
  }
};

}  // namespace qs
