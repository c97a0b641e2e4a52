#include "services/robot/strategy/predicates.hpp"

#include <gtest/gtest.h>

#include "services/robot/strategy/test/synthetic_world.hpp"

namespace qs::strategy {
namespace {

ObjectModel object(double x, double y, double certainty, bool seen) {
  ObjectModel o;
  o.known = true;
  o.seen = seen;
  o.p_Body = {x, y};
  o.certainty = certainty;
  return o;
}

PlayerModel player(double x, double y, double certainty = 1.0, bool seen = true) {
  PlayerModel p;
  static_cast<ObjectModel&>(p) = object(x, y, certainty, seen);
  return p;
}

WorldModel localised_at(double x, double y, Team team = Team::kRed) {
  WorldModel w;
  w.team = team;
  w.self.X_FieldBody = Pose2{x, y, 0};
  w.self.sigma = 0.05;
  return w;
}

TEST(PredicatesTest, SeeingCountsTheNewestFrameOnlyDistancesUseMemoryWhileCertain) {
  WorldModel w = localised_at(0, 0);
  w.ball = object(0.5, 0.1, 0.8, /*seen=*/false);  // out of view now, remembered
  Situation s = assess(w, {});
  EXPECT_FALSE(s.holds(Predicate::kSeeBall));
  ASSERT_TRUE(s.ball_distance.has_value());
  EXPECT_NEAR(*s.ball_distance, std::hypot(0.5, 0.1), 1e-12);
  EXPECT_TRUE(s.distance_in(DistanceTo::kBall, 0.4, 0.6));

  w.ball.seen = true;
  EXPECT_TRUE(assess(w, {}).holds(Predicate::kSeeBall));

  // stale: below the certainty threshold the remembered position no longer counts
  w.ball = object(0.5, 0.1, 0.29, false);
  s = assess(w, {});
  EXPECT_FALSE(s.ball_distance.has_value());
  EXPECT_FALSE(s.distance_in(DistanceTo::kBall, 0, 100));
  EXPECT_FALSE(s.holds(Predicate::kClosestToBall));
  EXPECT_FALSE(s.holds(Predicate::kPartnerClosest));
  EXPECT_FALSE(s.holds(Predicate::kOpponentClosest));
  PredicateParams lenient;
  lenient.min_certainty = 0.2;
  EXPECT_TRUE(assess(w, lenient).ball_distance.has_value());
}

TEST(PredicatesTest, GoalsAndPlayersSeenOnlyInTheNewestFrame) {
  WorldModel w = localised_at(0, 0);
  w.opponent_goal = object(1.4, 0, 0.9, false);
  w.own_goal = object(-1.4, 0, 1.0, true);
  w.partners.push_back(player(0.5, 0.5, 0.9, false));
  w.opponents.push_back(player(0.8, 0, 1.0, true));
  const Situation s = assess(w, {});
  EXPECT_FALSE(s.holds(Predicate::kSeeOpponentGoal));
  EXPECT_TRUE(s.holds(Predicate::kSeeOwnGoal));
  EXPECT_FALSE(s.holds(Predicate::kSeePartner));
  EXPECT_TRUE(s.holds(Predicate::kSeeOpponent));
  EXPECT_TRUE(s.distance_in(DistanceTo::kPartner, 0.7, 0.71));  // remembered partner counts
}

TEST(PredicatesTest, DistanceIntervalsHoldForAnyPlayerAndIncludeTheirEnds) {
  WorldModel w = localised_at(0, 0);
  w.partners = {player(0.3, 0), player(1.0, 0), player(0.2, 0, 0.1)};  // the last one is stale
  w.opponents = {player(0.6, 0)};
  const Situation s = assess(w, {});
  EXPECT_EQ(s.partner_distances.size(), 2u);
  EXPECT_TRUE(s.distance_in(DistanceTo::kPartner, 0.3, 0.3));
  EXPECT_TRUE(s.distance_in(DistanceTo::kPartner, 0.9, 1.1));
  EXPECT_FALSE(s.distance_in(DistanceTo::kPartner, 0.1, 0.25));  // only the stale one
  EXPECT_FALSE(s.distance_in(DistanceTo::kPartner, 0.4, 0.9));
  EXPECT_TRUE(s.distance_in(DistanceTo::kOpponent, 0.6, 0.6));
  EXPECT_FALSE(s.distance_in(DistanceTo::kBall, 0, 10));  // ball never seen
}

TEST(PredicatesTest, HalvesFromThePoseInTheTeamFrameAndFalseWhenLost) {
  Situation s = assess(localised_at(-0.5, 0.3), {});
  EXPECT_TRUE(s.holds(Predicate::kInOwnHalf));
  EXPECT_FALSE(s.holds(Predicate::kInOpponentHalf));
  s = assess(localised_at(0.2, 0), {});
  EXPECT_TRUE(s.holds(Predicate::kInOpponentHalf));
  // blue defends the blue goal at +x: x = -0.5 is blue's opponent half
  s = assess(localised_at(-0.5, 0.3, Team::kBlue), {});
  EXPECT_FALSE(s.holds(Predicate::kInOwnHalf));
  EXPECT_TRUE(s.holds(Predicate::kInOpponentHalf));
  WorldModel lost = localised_at(-0.5, 0);
  lost.self.sigma = 0.6;
  s = assess(lost, {});
  EXPECT_FALSE(s.holds(Predicate::kInOwnHalf));
  EXPECT_FALSE(s.holds(Predicate::kInOpponentHalf));
}

TEST(PredicatesTest, ClosestToTheBallAmongWhatIsKnown) {
  WorldModel w = localised_at(0, 0);
  w.ball = object(1.0, 0, 1.0, true);
  Situation s = assess(w, {});
  EXPECT_TRUE(s.holds(Predicate::kClosestToBall)) << "seeing nobody, I am the closest";

  w.partners = {player(0.8, 0.1)};  // 0.22 m from the ball
  s = assess(w, {});
  EXPECT_FALSE(s.holds(Predicate::kClosestToBall));
  EXPECT_TRUE(s.holds(Predicate::kPartnerClosest));
  EXPECT_FALSE(s.holds(Predicate::kOpponentClosest));

  w.opponents = {player(1.1, 0)};  // 0.1 m from the ball
  s = assess(w, {});
  EXPECT_FALSE(s.holds(Predicate::kPartnerClosest));
  EXPECT_TRUE(s.holds(Predicate::kOpponentClosest));

  w.opponents[0].certainty = 0.1;  // forgotten for the predicates
  s = assess(w, {});
  EXPECT_TRUE(s.holds(Predicate::kPartnerClosest));
  EXPECT_FALSE(s.holds(Predicate::kOpponentClosest));

  // exactly one of the three holds; the robot wins a tie
  w.partners = {player(2.0, 0)};  // 1.0 m from the ball, as I am
  s = assess(w, {});
  EXPECT_TRUE(s.holds(Predicate::kClosestToBall));
  EXPECT_FALSE(s.holds(Predicate::kPartnerClosest));
  EXPECT_NE(s.text().find("closest_to_ball"), std::string::npos);
}

TEST(PredicatesTest, WhoIsClosestKeepsTheLastAnswerUntilAnotherIsNearerByTheMargin) {
  WorldModel w = localised_at(0, 0);
  w.ball = object(1.0, 0, 1.0, true);     // 1.0 m from me
  w.partners = {player(1.95, 0)};         // 0.95 m from the ball
  const Situation fresh = assess(w, {});  // no previous answer: the nearer one
  EXPECT_TRUE(fresh.holds(Predicate::kPartnerClosest));

  Situation mine;
  mine.set(Predicate::kClosestToBall, true);
  Situation s = assess(w, {}, &mine);  // I was the closest: 5 cm do not take it from me
  EXPECT_TRUE(s.holds(Predicate::kClosestToBall));
  EXPECT_FALSE(s.holds(Predicate::kPartnerClosest));

  w.partners = {player(1.85, 0)};  // 0.85 m: nearer by more than the margin (0.1 m)
  s = assess(w, {}, &mine);
  EXPECT_FALSE(s.holds(Predicate::kClosestToBall));
  EXPECT_TRUE(s.holds(Predicate::kPartnerClosest));

  // the same the other way: a partner that was the closest stays so while I am 5 cm nearer
  w.partners = {player(2.05, 0)};  // 1.05 m from the ball
  s = assess(w, {}, &fresh);
  EXPECT_TRUE(s.holds(Predicate::kPartnerClosest));
  PredicateParams none;
  none.closest_keep = 0;
  EXPECT_TRUE(assess(w, none, &fresh).holds(Predicate::kClosestToBall));

  // an opponent kept the closest, and exactly one of the three holds
  Situation theirs;
  theirs.set(Predicate::kOpponentClosest, true);
  w.partners.clear();
  w.opponents = {player(1.95, 0)};  // 0.95 m from the ball, I am at 1.0
  s = assess(w, {}, &theirs);
  EXPECT_TRUE(s.holds(Predicate::kOpponentClosest));
  EXPECT_FALSE(s.holds(Predicate::kClosestToBall));
}

TEST(PredicatesTest, FromPerceptsSeeingIsFalseOutsideTheFieldOfView) {
  const model::FieldModel field = model::default_field_model();
  WorldModeller modeller(Team::kRed, field, {}, {}, 3);
  testing::SyntheticCameraParams cp;
  cp.bearing_noise = 0;
  cp.range_noise = 0;
  testing::SyntheticCamera camera(field, cp, 1);
  testing::Scene scene;
  scene.has_ball = true;
  scene.p_FieldBall = {0.6, 0.0};
  const Pose2 me{0, 0, 0};
  PerceptFrame f = camera.see(me, 0.0, 0.0, scene);
  modeller.update(0.0, &f, {}, 0.0);
  Situation s = assess(modeller.model(), {});
  EXPECT_TRUE(s.holds(Predicate::kSeeBall));
  EXPECT_TRUE(s.holds(Predicate::kSeeOpponentGoal));
  EXPECT_FALSE(s.holds(Predicate::kSeeOwnGoal));  // behind the robot

  // the head turns 90 degrees left: ball and goal leave the field of view
  f = camera.see(me, 1.57, 0.1, scene);
  modeller.update(0.1, &f, {}, 1.57);
  s = assess(modeller.model(), {});
  EXPECT_FALSE(s.holds(Predicate::kSeeBall));
  EXPECT_FALSE(s.holds(Predicate::kSeeOpponentGoal));
  EXPECT_TRUE(s.distance_in(DistanceTo::kBall, 0.55, 0.65)) << s.text();  // remembered

  // long after: the remembered ball is too stale to count
  modeller.update(5.0, nullptr, {}, 1.57);
  s = assess(modeller.model(), {});
  EXPECT_FALSE(s.ball_distance.has_value()) << s.text();
}

}  // namespace
}  // namespace qs::strategy
