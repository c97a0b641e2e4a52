// Static stability of the crawl: how far G's ground projection lies inside the support
// polygon of the paws on the ground (the paper's static stability).
//
// Reads: a GaitPattern (its steady cycle), LegKinematics (G from the joint angles the paw
// targets need, so the legs' own masses count).
// Provides: the signed margin (m): distance from G's projection to the nearest edge of the
// support polygon, positive inside, negative outside; over a cycle with and without sway.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "services/robot/locomotion/gait_pattern.hpp"
#include "services/robot/locomotion/leg_kinematics.hpp"

namespace qs::locomotion {

// Signed distance from `point` to the boundary of the convex hull of `support` (m,
// positive inside). Fewer than three points: minus the distance to them.
double support_margin(const std::vector<Eigen::Vector2d>& support, const Eigen::Vector2d& point);

struct StabilitySample {
  double phase = 0.0;
  double margin = 0.0;                            // m, with the gait's sway
  double margin_no_sway = 0.0;                    // m, same footholds, body not swaying
  Eigen::Vector2d com = Eigen::Vector2d::Zero();  // m, G with sway, relative to the unswayed trunk
  int paws_down = 0;
};

struct StabilityProfile {
  std::vector<StabilitySample> samples;  // phase = i / n, i = 0 .. n - 1
  // margins at the quarter instants (lift-offs) 0, T/4, T/2, 3T/4
  std::array<double, 4> at_quarter{};
  std::array<double, 4> at_quarter_no_sway{};
  double min_margin = 0.0;
  double min_margin_no_sway = 0.0;
  double unreachable_error = 0.0;  // m, worst IK residual over the cycle
};

// Margin of one instant of the pattern's steady cycle.
StabilitySample stability_at(const GaitPattern& pattern, const LegKinematics& kinematics,
                             double phase);

// n samples per cycle (n divisible by 4 puts samples on the quarter instants).
StabilityProfile analyse_stability(const GaitPattern& pattern, const LegKinematics& kinematics,
                                   int samples = 200);

}  // namespace qs::locomotion
