#include "sim/referee/kickoff_formation.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace qs::referee {

namespace {

// red's view: own goal at x = -length/2, attacking +x
struct Spot {
  Eigen::Vector2d p;
  double boundary;  // m, distance to the region's edge
};

}  // namespace

KickoffFormation::KickoffFormation(double length, double width, FormationParams params)
    : length_(length), width_(width), params_(params) {
  if (!(length > 0 && width > 0 && params.grid_step > 0 && params.min_spacing > 0))
    throw std::invalid_argument(
        "KickoffFormation: field size, grid_step and min_spacing must be > 0");
}

KickoffFormation::KickoffFormation(const model::FieldModel& field, FormationParams params)
    : KickoffFormation(field.length, field.width, params) {}

std::vector<Pose2> KickoffFormation::team_poses(Team team, int count, bool kicking) const {
  if (count < 1 || count > kMaxRobotNumber)
    throw std::invalid_argument("KickoffFormation: team size " + std::to_string(count) +
                                " must lie in [1, " + std::to_string(kMaxRobotNumber) + "]");
  const FormationParams& f = params_;
  const double half_length = 0.5 * length_;
  const double max_y = 0.5 * width_ - f.wall_margin;
  const double min_x = -half_length + f.wall_margin;
  // the own half, kept min_spacing / 2 from the halfway line so teams stay apart
  const double max_x = -std::max(f.robot_radius, 0.5 * f.min_spacing);
  const double forward_distance =
      f.centre_circle_radius + f.robot_radius + (kicking ? 0.0 : f.defender_gap);
  const Eigen::Vector2d goalie(min_x, 0.0);
  const Eigen::Vector2d forward(-forward_distance, 0.0);
  auto too_small = [&](const std::string& what) {
    std::ostringstream m;
    m << "KickoffFormation: a " << length_ << " m x " << width_ << " m field cannot hold " << count
      << " robots per team " << f.min_spacing << " m apart (" << what << ")";
    return std::invalid_argument(m.str());
  };
  if (max_y < 0 || forward.x() < min_x + f.min_spacing || forward.x() > max_x)
    throw too_small("no room for goalie and forward");

  std::vector<Eigen::Vector2d> placed;
  if (count == 1) {
    placed.push_back(kicking ? forward : goalie);
  } else {
    placed = {goalie, forward};
    // candidate spots: a grid over the own half, from the halfway line back, y symmetric
    std::vector<Spot> spots;
    const int nx = static_cast<int>(std::floor((max_x - min_x) / f.grid_step + 1e-9));
    const int ny = static_cast<int>(std::floor(max_y / f.grid_step + 1e-9));
    const double min_centre_distance = forward_distance + 0.5 * f.min_spacing;
    for (int i = 0; i <= nx; ++i) {
      const double x = max_x - i * f.grid_step;
      for (int j = -ny; j <= ny; ++j) {
        const Eigen::Vector2d p(x, j * f.grid_step);
        if (p.norm() < min_centre_distance) continue;
        const double boundary = std::min({x - min_x, max_x - x, max_y - std::abs(p.y())});
        spots.push_back({p, boundary});
      }
    }
    // greedy farthest-point spreading; walls act as mirrors min_spacing / 2 beyond them
    std::vector<double> clearance(spots.size());
    for (std::size_t s = 0; s < spots.size(); ++s) {
      clearance[s] = 2 * spots[s].boundary + f.min_spacing;
      for (const auto& q : placed) clearance[s] = std::min(clearance[s], (spots[s].p - q).norm());
    }
    while (static_cast<int>(placed.size()) < count) {
      std::size_t best = spots.size();
      double best_clearance = -std::numeric_limits<double>::infinity();
      for (std::size_t s = 0; s < spots.size(); ++s)
        if (clearance[s] > best_clearance) best = s, best_clearance = clearance[s];
      if (best == spots.size() || best_clearance < f.min_spacing - 1e-9)
        throw too_small("robot " + std::to_string(placed.size() + 1) + " has no free spot");
      const Eigen::Vector2d q = spots[best].p;
      placed.push_back(q);
      for (std::size_t s = 0; s < spots.size(); ++s)
        clearance[s] = std::min(clearance[s], (spots[s].p - q).norm());
    }
  }

  // face the attacked goal's centre; blue is red turned by half a turn
  std::vector<Pose2> poses;
  for (const auto& p : placed) {
    Pose2 pose{p.x(), p.y(), std::atan2(0.0 - p.y(), half_length - p.x())};  // no -0
    if (team == Team::kBlue) {
      pose.x = -pose.x;
      pose.y = -pose.y;
      pose.theta = pose.theta > 0 ? pose.theta - std::numbers::pi : pose.theta + std::numbers::pi;
    }
    poses.push_back(pose);
  }
  return poses;
}

std::map<RobotKey, Pose2> KickoffFormation::place(const std::vector<RobotKey>& robots,
                                                  Team kicking) const {
  std::map<RobotKey, Pose2> out;
  for (const Team team : {Team::kRed, Team::kBlue}) {
    std::vector<RobotKey> members;
    for (const auto& r : robots)
      if (r.team == team) members.push_back(r);
    if (members.empty()) continue;
    std::sort(members.begin(), members.end());
    members.erase(std::unique(members.begin(), members.end()), members.end());
    const auto poses = team_poses(team, static_cast<int>(members.size()), team == kicking);
    for (std::size_t i = 0; i < members.size(); ++i) out[members[i]] = poses[i];
  }
  return out;
}

}  // namespace qs::referee
