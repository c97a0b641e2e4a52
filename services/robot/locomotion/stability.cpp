#include "services/robot/locomotion/stability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/util/check.hpp"

namespace qs::locomotion {
namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Convex hull, counter-clockwise (monotone chain).
std::vector<Eigen::Vector2d> hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k > 1 ? k - 1 : k);
  return h;
}

double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-18), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace

double support_margin(const std::vector<Eigen::Vector2d>& support, const Eigen::Vector2d& point) {
  const std::vector<Eigen::Vector2d> h = hull(support);
  if (h.size() < 3) {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& s : support) d = std::min(d, (s - point).norm());
    return -d;
  }
  double inside = std::numeric_limits<double>::infinity();
  double outside = std::numeric_limits<double>::infinity();
  bool is_inside = true;
  for (size_t i = 0; i < h.size(); ++i) {
    const Eigen::Vector2d& a = h[i];
    const Eigen::Vector2d& b = h[(i + 1) % h.size()];
    const double signed_dist = cross(b - a, point - a) / (b - a).norm();  // > 0 left of a->b
    if (signed_dist < 0.0) is_inside = false;
    inside = std::min(inside, signed_dist);
    outside = std::min(outside, segment_distance(a, b, point));
  }
  return is_inside ? inside : -outside;
}

StabilitySample stability_at(const GaitPattern& pattern, const LegKinematics& kinematics,
                             double phase) {
  StabilitySample s;
  s.phase = phase;
  for (int sway = 0; sway < 2; ++sway) {
    // G from the joint angles the paw targets need; the support from the paws down
    LegJoints q{};
    std::vector<Eigen::Vector2d> support;
    for (int leg = 0; leg < model::kLegs; ++leg) {
      const Eigen::Vector3d paw = pattern.paw(leg, phase, sway == 1);
      const LegSolution sol = kinematics.solve(leg, paw);
      for (int j = 0; j < model::kJointsPerLeg; ++j) q[3 * leg + j] = sol.q[j];
      if (!pattern.in_swing(leg, phase)) support.push_back(paw.head<2>());
    }
    const Eigen::Vector2d com = kinematics.centre_of_mass(q).head<2>();
    const double m = support_margin(support, com);
    if (sway == 1) {
      s.margin = m;
      s.com = com + Eigen::Vector2d(0.0, pattern.sway_offset(phase));
      s.paws_down = static_cast<int>(support.size());
    } else {
      s.margin_no_sway = m;
    }
  }
  return s;
}

StabilityProfile analyse_stability(const GaitPattern& pattern, const LegKinematics& kinematics,
                                   int samples) {
  QS_CHECK(samples >= 4);
  StabilityProfile p;
  p.min_margin = p.min_margin_no_sway = std::numeric_limits<double>::infinity();
  for (int i = 0; i < samples; ++i) {
    const double phase = static_cast<double>(i) / samples;
    p.samples.push_back(stability_at(pattern, kinematics, phase));
    p.min_margin = std::min(p.min_margin, p.samples.back().margin);
    p.min_margin_no_sway = std::min(p.min_margin_no_sway, p.samples.back().margin_no_sway);
    for (int leg = 0; leg < model::kLegs; ++leg)
      p.unreachable_error =
          std::max(p.unreachable_error, kinematics.solve(leg, pattern.paw(leg, phase)).error);
  }
  for (int k = 0; k < 4; ++k) {
    const StabilitySample s = stability_at(pattern, kinematics, 0.25 * k);
    p.at_quarter[k] = s.margin;
    p.at_quarter_no_sway[k] = s.margin_no_sway;
  }
  return p;
}

}  // namespace qs::locomotion
