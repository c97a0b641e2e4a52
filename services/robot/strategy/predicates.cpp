#include "services/robot/strategy/predicates.hpp"

#include <algorithm>
#include <limits>
#include <sstream>

namespace qs::strategy {

namespace {

constexpr std::array<const char*, kPredicateCount> kPredicateNames = {
    "see_ball",    "see_opponent",     "see_partner",     "see_opponent_goal", "see_own_goal",
    "in_own_half", "in_opponent_half", "closest_to_ball", "partner_closest",   "opponent_closest"};
constexpr std::array<const char*, kDistanceCount> kDistanceNames = {
    "ball_distance", "partner_distance", "opponent_distance"};

bool any_seen(const std::vector<PlayerModel>& players) {
  return std::any_of(players.begin(), players.end(), [](const PlayerModel& p) { return p.seen; });
}

}  // namespace

const char* predicate_name(Predicate p) { return kPredicateNames.at(static_cast<size_t>(p)); }
const char* distance_name(DistanceTo d) { return kDistanceNames.at(static_cast<size_t>(d)); }

std::optional<Predicate> parse_predicate(const std::string& name) {
  for (int i = 0; i < kPredicateCount; ++i)
    if (name == kPredicateNames[i]) return static_cast<Predicate>(i);
  return std::nullopt;
}

std::optional<DistanceTo> parse_distance(const std::string& name) {
  for (int i = 0; i < kDistanceCount; ++i)
    if (name == kDistanceNames[i]) return static_cast<DistanceTo>(i);
  return std::nullopt;
}

bool Situation::distance_in(DistanceTo d, double lo, double hi) const {
  const auto in = [&](double v) { return v >= lo && v <= hi; };
  switch (d) {
    case DistanceTo::kBall:
      return ball_distance && in(*ball_distance);
    case DistanceTo::kPartner:
      return std::any_of(partner_distances.begin(), partner_distances.end(), in);
    case DistanceTo::kOpponent:
      return std::any_of(opponent_distances.begin(), opponent_distances.end(), in);
  }
  return false;
}

std::string Situation::text() const {
  std::ostringstream s;
  s.precision(3);
  for (int i = 0; i < kPredicateCount; ++i)
    if (flags[i]) s << kPredicateNames[i] << ' ';
  s << "ball=";
  if (ball_distance)
    s << *ball_distance;
  else
    s << '?';
  const auto list = [&](const char* name, const std::vector<double>& v) {
    s << ' ' << name << "=[";
    for (size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
    s << ']';
  };
  list("partners", partner_distances);
  list("opponents", opponent_distances);
  return s.str();
}

Situation assess(const WorldModel& world, const PredicateParams& params,
                 const Situation* previous) {
  Situation s;
  // seeing: the newest frame only
  s.set(Predicate::kSeeBall, world.ball.seen);
  s.set(Predicate::kSeeOpponent, any_seen(world.opponents));
  s.set(Predicate::kSeePartner, any_seen(world.partners));
  s.set(Predicate::kSeeOpponentGoal, world.opponent_goal.seen);
  s.set(Predicate::kSeeOwnGoal, world.own_goal.seen);

  // halves: from the pose estimate, while it is good enough
  if (world.self.sigma <= params.max_pose_sigma) {
    const double x_team = TeamFrame(world.team).to_team(world.self.X_FieldBody.position()).x();
    s.set(Predicate::kInOwnHalf, x_team < 0);
    s.set(Predicate::kInOpponentHalf, x_team >= 0);
  }

  // distances: remembered positions while certain enough
  const auto certain = [&](const ObjectModel& o) {
    return o.known && o.certainty >= params.min_certainty;
  };
  if (certain(world.ball)) s.ball_distance = world.ball.distance();
  for (const PlayerModel& p : world.partners)
    if (certain(p)) s.partner_distances.push_back(p.distance());
  for (const PlayerModel& p : world.opponents)
    if (certain(p)) s.opponent_distances.push_back(p.distance());

  // who is the closest to the ball
  if (s.ball_distance) {
    const Eigen::Vector2d ball = world.ball.p_Body;
    const auto nearest = [&](const std::vector<PlayerModel>& players) {
      double d = std::numeric_limits<double>::infinity();
      for (const PlayerModel& p : players)
        if (certain(p)) d = std::min(d, (p.p_Body - ball).norm());
      return d;
    };
    // the answer of the last decision is favoured by closest_keep: its distance counts less
    const auto kept = [&](Predicate p) {
      return previous && previous->holds(p) ? params.closest_keep : 0.0;
    };
    const double me = *s.ball_distance - kept(Predicate::kClosestToBall);
    const double partner = nearest(world.partners) - kept(Predicate::kPartnerClosest);
    const double opponent = nearest(world.opponents) - kept(Predicate::kOpponentClosest);
    s.set(Predicate::kClosestToBall, me <= partner && me <= opponent);
    s.set(Predicate::kPartnerClosest, partner < me && partner <= opponent);
    s.set(Predicate::kOpponentClosest, opponent < me && opponent < partner);
  }
  return s;
}

}  // namespace qs::strategy
