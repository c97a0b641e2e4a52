// The paper's thirteen predicates, computed from a WorldModel once per decision.
//
// Reads:    WorldModel (this robot's own perception), the team.
// Provides: Situation: the ten yes/no predicates and the distances the three interval
//           predicates test ("my distance to the ball / to a partner / to an opponent lies
//           in I").
// Readings:
//   see_*            only the newest frame counts (false outside the field of view, and
//                    false once the newest frame is older than the frame timeout);
//   *_distance in I  the last known position counts while its certainty >= min_certainty;
//                    "to a partner" / "to an opponent" holds if any one of them qualifies;
//   in_own_half / in_opponent_half   from the pose estimate (team frame x < 0 / >= 0), both
//                    false while the pose sigma exceeds max_pose_sigma;
//   closest_to_ball / partner_closest / opponent_closest   among the ball's known position
//                    and the players known (certain enough), by distance to the ball; the
//                    robot wins ties, then partners; all three false when the ball is not
//                    known. With no player known the robot is the closest.
// Parameters: PredicateParams.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "services/robot/strategy/world_model.hpp"

namespace qs::strategy {

// The yes/no predicates, with their rule-file names in predicate_name().
enum class Predicate {
  kSeeBall,          // see_ball
  kSeeOpponent,      // see_opponent
  kSeePartner,       // see_partner
  kSeeOpponentGoal,  // see_opponent_goal
  kSeeOwnGoal,       // see_own_goal
  kInOwnHalf,        // in_own_half
  kInOpponentHalf,   // in_opponent_half
  kClosestToBall,    // closest_to_ball: I am the closest to the ball
  kPartnerClosest,   // partner_closest: a partner is the closest
  kOpponentClosest,  // opponent_closest: an opponent is the closest
};
constexpr int kPredicateCount = 10;

// The interval predicates, named ball_distance, partner_distance, opponent_distance.
enum class DistanceTo { kBall, kPartner, kOpponent };
constexpr int kDistanceCount = 3;

const char* predicate_name(Predicate p);
const char* distance_name(DistanceTo d);
std::optional<Predicate> parse_predicate(const std::string& name);
std::optional<DistanceTo> parse_distance(const std::string& name);

struct PredicateParams {
  double min_certainty = 0.3;   // a remembered position counts while at least this certain
  double max_pose_sigma = 0.5;  // m, the half predicates need a pose at least this good
  // who is the closest to the ball keeps its answer of the last decision until another player
  // is nearer by this margin: the distances of other players come from vision and jump by
  // 0.1 m and more from frame to frame, and each flip of the answer switched the robot's role
  // and its target (recorded: a kicker 0.6 m from the ball went through six roles in 12 s)
  double closest_keep = 0.1;  // m
};

struct Situation {
  std::array<bool, kPredicateCount> flags{};  // by Predicate
  std::optional<double> ball_distance;        // m, while known
  std::vector<double> partner_distances;      // m, of each partner known
  std::vector<double> opponent_distances;     // m, of each opponent known
  std::vector<bool> team_flags;               // a team library's predicates, by its index

  bool holds(Predicate p) const { return flags[static_cast<size_t>(p)]; }
  void set(Predicate p, bool value) { flags[static_cast<size_t>(p)] = value; }
  // True if the distance to the ball / some partner / some opponent lies in [lo, hi] (m).
  bool distance_in(DistanceTo d, double lo, double hi) const;
  // "see_ball closest_to_ball ball=0.42 partners=[0.80] opponents=[]": for logs and tests.
  std::string text() const;
};

// previous: the situation of the last decision (for closest_keep), if any.
Situation assess(const WorldModel& world, const PredicateParams& params,
                 const Situation* previous = nullptr);

}  // namespace qs::strategy
