#include "services/robot/locomotion/leg_kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace qs::locomotion {

LegKinematics::LegKinematics(const model::RobotModel& model) : model_(model) {}

LegSolution LegKinematics::solve(int leg, const Eigen::Vector3d& paw) const {
  LegSolution s = angles(leg, paw);
  s.error = (model_.paw_position(leg, s.q) - paw).norm();
  return s;
}

LegSolution LegKinematics::angles(int leg, const Eigen::Vector3d& paw) const {
  LegSolution s;
  const double l1 = model_.thigh_length;
  const double l2 = model_.shin_length;
  const Eigen::Vector3d d = paw - model_.hip(leg);

  // knee from the law of cosines: |d|^2 = l1^2 + l2^2 + 2 l1 l2 cos q2, knee-forward branch
  double c2 = (d.squaredNorm() - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (c2 > 1.0 || c2 < -1.0) s.reachable = false;
  c2 = std::clamp(c2, -1.0, 1.0);
  const double q2 = -std::acos(c2);

  // in the rolled thigh frame the paw lies at (a, 0, -b); the roll moves it sideways by b sin q1
  const double a = l2 * std::sin(q2);
  const double b = l1 + l2 * std::cos(q2);
  double s1 = (model::is_left(leg) ? d.y() : -d.y()) / b;
  if (s1 > 1.0 || s1 < -1.0) s.reachable = false;
  s1 = std::clamp(s1, -1.0, 1.0);
  const double q1 = std::asin(s1);

  // the rotator turns (a, -b cos q1) in the x-z plane, angles measured from -z toward +x
  const double q0 = std::atan2(d.x(), -d.z()) - std::atan2(a, b * std::cos(q1));
  s.q = {std::remainder(q0, 2.0 * M_PI), q1, q2};

  for (int j = 0; j < model::kJointsPerLeg; ++j) {
    const auto& lim = model_.leg_limits[j];
    if (s.q[j] < lim.lower || s.q[j] > lim.upper) {
      s.reachable = false;
      s.q[j] = std::clamp(s.q[j], lim.lower, lim.upper);
    }
  }
  return s;
}

Eigen::Vector3d LegKinematics::centre_of_mass(const LegJoints& q, double head_pan,
                                              double head_tilt) const {
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // kg m; the trunk sits at the origin
  moment +=
      model_.head_mass * (model_.head_in_trunk(head_pan, head_tilt) * model_.head_box_centre());
  for (int leg = 0; leg < model::kLegs; ++leg) {
    const Eigen::Vector3d ql(q[3 * leg], q[3 * leg + 1], q[3 * leg + 2]);
    const Eigen::Vector3d hip = model_.hip(leg);
    const Eigen::Vector3d knee = model_.knee_position(leg, ql);
    const Eigen::Vector3d paw = model_.paw_position(leg, ql);
    moment += model_.thigh_mass * 0.5 * (hip + knee) + model_.shin_mass * 0.5 * (knee + paw);
  }
  return moment / model_.total_mass();
}

}  // namespace qs::locomotion
