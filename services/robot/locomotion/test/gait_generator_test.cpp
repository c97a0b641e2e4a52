#include "services/robot/locomotion/gait_generator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "services/robot/locomotion/test/gait_fixture.hpp"

namespace qs::locomotion {
namespace {

using testing::GaitWorld;

constexpr double kDt = 0.01;

// Largest paw displacement in one tick while running `seconds`.
double run_tracking_jumps(GaitGenerator& g, double seconds) {
  double worst = 0.0;
  auto prev = g.paws();
  testing::run(g, seconds, kDt, [&] {
    for (int leg = 0; leg < 4; ++leg) worst = std::max(worst, (g.paws()[leg] - prev[leg]).norm());
    prev = g.paws();
  });
  return worst;
}

// The next phase at or after `phase` (exclusive of `phase` itself) among `allowed` quarters.
double next_allowed(double phase, std::initializer_list<double> allowed) {
  double best = 10.0;
  for (double a : allowed) {
    double wait = a - phase;
    while (wait <= 1e-9) wait += 1.0;
    best = std::min(best, wait);
  }
  return best;
}

struct Case {
  const char* name;
  GaitSpec from, to;
  std::initializer_list<double> allowed;  // phases at which the switch may happen
};

TEST(GaitGenerator, TransitionWaitsForTheNextSharedFootholdInstant) {
  const GaitWorld w;
  const double v = w.params.default_speed();
  const GaitSpec fwd{GaitKind::kForward, v, 0, 0};
  const Case cases[] = {
      {"forward->turn-right", fwd, {GaitKind::kTurnRight, v, 0.3, 0}, {0.25}},
      {"turn-right->forward", {GaitKind::kTurnRight, v, 0.3, 0}, fwd, {0.25}},
      {"turn-right->turn-right",
       {GaitKind::kTurnRight, v, 0.3, 0},
       {GaitKind::kTurnRight, v, 0.6, 0},
       {0.25}},
      {"forward->turn-left", fwd, {GaitKind::kTurnLeft, v, 0.2, 0}, {0.75}},
      {"turn-left->forward", {GaitKind::kTurnLeft, v, 0.2, 0}, fwd, {0.75}},
      {"forward->backward", fwd, {GaitKind::kBackward, v, 0, 0}, {0.0, 0.5}},
      {"backward->forward", {GaitKind::kBackward, v, 0, 0}, fwd, {0.0, 0.5}},
      {"forward->faster", fwd, {GaitKind::kForward, 1.5 * v, 0, 0}, {0.0, 0.5}},
      {"forward->rotate", fwd, {GaitKind::kRotateCcw, 0, 0, 0.5}, {0.25, 0.75}},
      {"rotate->forward", {GaitKind::kRotateCw, 0, 0, 0.5}, fwd, {0.25, 0.75}},
      {"rotate->turn-left",
       {GaitKind::kRotateCcw, 0, 0, 0.5},
       {GaitKind::kTurnLeft, v, 0.3, 0},
       {0.75}},
      {"turn-right->rotate",
       {GaitKind::kTurnRight, v, 0.3, 0},
       {GaitKind::kRotateCw, 0, 0, 0.4},
       {0.25}},
      {"forward->orbit", fwd, {GaitKind::kRotateCcw, 0, 0, 0.25, 0.2}, {0.25, 0.75}},
      {"orbit->forward", {GaitKind::kRotateCw, 0, 0, 0.25, 0.2}, fwd, {0.25, 0.75}},
      {"rotate->orbit",
       {GaitKind::kRotateCcw, 0, 0, 0.5},
       {GaitKind::kRotateCcw, 0, 0, 0.25, 0.2},
       {0.0, 0.25, 0.5, 0.75}},
      {"orbit->wider orbit",
       {GaitKind::kRotateCw, 0, 0, 0.25, 0.15},
       {GaitKind::kRotateCw, 0, 0, 0.2, 0.3},
       {0.0, 0.25, 0.5, 0.75}},
  };
  for (const Case& c : cases) {
    for (double request_phase : {0.03, 0.2, 0.37, 0.5, 0.61, 0.88}) {
      GaitGenerator g(w.geo, w.params);
      g.request(c.from);
      testing::run(g, 2.0 + request_phase, kDt, [] {});
      ASSERT_NEAR(g.phase(), request_phase, 1e-9);
      const int before = g.transitions();
      g.request(c.to);
      ASSERT_TRUE(g.pending()) << c.name;
      const double expected = next_allowed(request_phase, c.allowed) * w.params.cycle_period;
      const double jump = run_tracking_jumps(g, 1.2);
      ASSERT_FALSE(g.pending()) << c.name;
      ASSERT_EQ(g.transitions(), before + 1) << c.name;
      const GaitSwitch& s = g.switches().back();
      EXPECT_NEAR(g.last_transition_delay(), expected, 1e-6) << c.name << " at " << request_phase;
      EXPECT_LE(g.last_transition_delay(), w.params.cycle_period + 1e-9) << c.name;
      EXPECT_NEAR(s.phase, std::fmod(request_phase + expected, 1.0), 1e-6) << c.name;
      // paws move continuously: no more than a fast swing covers in one tick
      EXPECT_LT(jump, 0.01) << c.name;
    }
  }
}

TEST(GaitGenerator, TurnToOppositeTurnPassesThroughForward) {
  const GaitWorld w;
  const double v = w.params.default_speed();
  for (double request_phase : {0.1, 0.5, 0.8}) {
    GaitGenerator g(w.geo, w.params);
    g.request({GaitKind::kTurnLeft, v, 0.3, 0});
    testing::run(g, 2.0 + request_phase, kDt, [] {});
    g.request({GaitKind::kTurnRight, v, 0.3, 0});
    run_tracking_jumps(g, 2.0);
    ASSERT_FALSE(g.pending());
    const auto& sw = g.switches();
    ASSERT_GE(sw.size(), 2u);
    EXPECT_EQ(sw[sw.size() - 2].to.kind, GaitKind::kForward);
    EXPECT_NEAR(sw[sw.size() - 2].phase, 0.75, 1e-9);
    EXPECT_NEAR(sw.back().phase, 0.25, 1e-9);
    EXPECT_LE(g.last_switch_delay(), w.params.cycle_period + 1e-9);
    EXPECT_LE(g.last_transition_delay(), 1.5 * w.params.cycle_period + 1e-9);
  }
}

TEST(GaitGenerator, RotationReversesAtOnceAndSmoothly) {
  const GaitWorld w;
  for (double request_phase : {0.1, 0.25, 0.4, 0.9})
    for (double pivot : {0.0, 0.2}) {  // in place, and an orbit round a ball ahead
      GaitGenerator g(w.geo, w.params);
      const double rate = pivot > 0 ? 0.25 : 0.5;
      g.request({GaitKind::kRotateCcw, 0, 0, rate, pivot});
      testing::run(g, 2.0 + request_phase, kDt, [] {});
      const auto before = g.paws();
      g.request({GaitKind::kRotateCw, 0, 0, rate, pivot});
      EXPECT_FALSE(g.pending());
      EXPECT_EQ(g.last_transition_delay(), 0.0);
      for (int leg = 0; leg < 4; ++leg) EXPECT_LT((g.paws()[leg] - before[leg]).norm(), 1e-12);
      EXPECT_LT(run_tracking_jumps(g, 2.0), 0.01);
      // after a cycle the clockwise steady state
      const GaitPattern p(w.geo, w.params, g.requested());
      for (int leg = 0; leg < 4; ++leg)
        EXPECT_LT((g.paws()[leg] - p.paw(leg, g.phase())).norm(), 1e-9);
    }
}

TEST(GaitGenerator, StopsOntoTheStandFootholds) {
  const GaitWorld w;
  GaitParameters stepping = w.params;
  stepping.quick_stand_within = 0.0;  // every stop steps in place onto the stand footholds
  for (const auto& gait : testing::all_gaits(w.params, w.geo, w.kin)) {
    GaitGenerator g(w.geo, stepping);
    g.request(gait.spec);
    testing::run(g, 2.3, kDt, [] {});
    g.request({});
    const double jump = run_tracking_jumps(g, 2.0);
    ASSERT_EQ(g.pattern().kind(), GaitKind::kStand) << gait.name;
    EXPECT_LE(g.last_switch_delay(), 0.5 + 1e-9) << gait.name;      // body stops
    EXPECT_LE(g.last_transition_delay(), 1.5 + 1e-9) << gait.name;  // paws home
    EXPECT_LT(jump, 0.01) << gait.name;
    for (int leg = 0; leg < 4; ++leg) {
      EXPECT_FALSE(g.in_swing(leg));
      EXPECT_LT((g.paws()[leg].head<2>() - w.geo.neutral[leg]).norm(), 1e-9) << gait.name;
      EXPECT_NEAR(g.paws()[leg].z(), w.geo.ground_z, 1e-12);
    }
  }
}

TEST(GaitGenerator, AHaltedCreepStandsAtOnceWhereItsPawsAre) {
  // the approach to a kick: no cycle of stepping in place, the paws stay where they landed
  const GaitWorld w;
  GaitGenerator g(w.geo, w.params);
  g.request({GaitKind::kForward, 0.035, 0, 0});
  testing::run(g, 2.3, kDt, [] {});
  g.request({}, true);
  const double jump = run_tracking_jumps(g, 1.0);
  ASSERT_EQ(g.pattern().kind(), GaitKind::kStand);
  EXPECT_EQ(g.quick_stands(), 1);
  EXPECT_LE(g.last_transition_delay(), 0.5 + 1e-9);
  EXPECT_LT(jump, 0.01);
  double off = 0.0;
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_FALSE(g.in_swing(leg));
    EXPECT_NEAR(g.paws()[leg].z(), w.geo.ground_z, 1e-12);
    const double d = (g.paws()[leg].head<2>() - w.geo.neutral[leg]).norm();
    EXPECT_LE(d, w.params.quick_stand_within + 1e-9);
    off = std::max(off, d);
  }
  EXPECT_GT(off, 0.005);  // on the creep's footholds, not moved home
}

TEST(GaitGenerator, APlainStopOfACreepStillStepsInPlace) {
  // only a stop for a kick stands at once: a plain stop steps onto the stand footholds
  const GaitWorld w;
  GaitGenerator g(w.geo, w.params);
  g.request({GaitKind::kForward, 0.035, 0, 0});
  testing::run(g, 2.3, kDt, [] {});
  g.request({});
  testing::run(g, 2.0, kDt, [] {});
  ASSERT_EQ(g.pattern().kind(), GaitKind::kStand);
  EXPECT_EQ(g.quick_stands(), 0);
  for (int leg = 0; leg < 4; ++leg)
    EXPECT_LT((g.paws()[leg].head<2>() - w.geo.neutral[leg]).norm(), 1e-9);
}

TEST(GaitGenerator, AWalkAtSpeedStillStepsInPlaceBeforeItStands) {
  const GaitWorld w;
  GaitGenerator g(w.geo, w.params);
  g.request({GaitKind::kForward, 0.09, 0, 0});
  testing::run(g, 2.3, kDt, [] {});
  g.request({}, true);
  testing::run(g, 2.0, kDt, [] {});
  ASSERT_EQ(g.pattern().kind(), GaitKind::kStand);
  EXPECT_EQ(g.quick_stands(), 0);
  EXPECT_GT(g.last_transition_delay(), 0.9);
  for (int leg = 0; leg < 4; ++leg)
    EXPECT_LT((g.paws()[leg].head<2>() - w.geo.neutral[leg]).norm(), 1e-9);
}

TEST(GaitGenerator, StartsFromTheStandAtOnce) {
  const GaitWorld w;
  GaitGenerator g(w.geo, w.params);
  testing::run(g, 0.37, kDt, [] {});
  g.request({GaitKind::kTurnLeft, 0.05, 0.4, 0});
  EXPECT_FALSE(g.pending());
  EXPECT_EQ(g.last_transition_delay(), 0.0);
  EXPECT_EQ(g.phase(), 0.0);
  EXPECT_TRUE(g.in_swing(model::kHindLeft));
}

TEST(GaitGenerator, RequestsAreClamped) {
  const GaitWorld w;
  GaitGenerator g(w.geo, w.params);
  g.request({GaitKind::kForward, 1.0, 0, 0});
  EXPECT_DOUBLE_EQ(g.requested().speed, w.params.max_speed());
  g.request({GaitKind::kTurnRight, 1.0, 0.01, 0});
  EXPECT_DOUBLE_EQ(g.requested().turn_radius, w.params.min_turn_radius);
  // the outer paws' stance arcs stay within the longest stroke
  const GaitPattern p(w.geo, w.params, g.requested());
  for (int leg = 0; leg < 4; ++leg)
    EXPECT_LE((p.touchdown(leg) - p.liftoff(leg)).norm(), w.params.max_stride + 1e-9);
  EXPECT_LT(g.requested().speed, w.params.max_speed());
  g.request({GaitKind::kRotateCw, 0, 0, 9.0});
  EXPECT_DOUBLE_EQ(g.requested().rotation_rate, w.params.max_rotation_rate);
}

TEST(GaitGenerator, RequestsAreSlowedToTheJointSpeedLimits) {
  const GaitWorld w;
  for (const auto& gait : testing::all_gaits(w.params, w.geo, w.kin))
    EXPECT_LE(peak_joint_speed_ratio(w.pattern(gait.spec), w.kin), w.params.joint_speed_fraction)
        << gait.name;
  GaitGenerator g(w.geo, w.params, &w.kin);
  g.request({GaitKind::kForward, w.params.max_speed(), 0, 0});
  const double fastest = g.requested().speed;
  EXPECT_LT(fastest, w.params.max_speed());
  EXPECT_GT(fastest, 0.07);  // at least the paper's 7 cm/s
  // the default speed is within the limits and kept as asked
  g.request({GaitKind::kForward, w.params.default_speed(), 0, 0});
  EXPECT_DOUBLE_EQ(g.requested().speed, w.params.default_speed());
}

TEST(GaitGenerator, ATurnsJointLimitHoldsAtEveryRadiusOfItsGridCell) {
  // The limit of a grid radius is used for every radius up to the next one: it must never
  // fall as the radius grows, and a turn made feasible at any radius must stay within it.
  const GaitWorld w;
  JointSpeedLimits limits;
  for (GaitKind kind : {GaitKind::kTurnLeft, GaitKind::kTurnRight}) {
    double previous = 0.0;
    for (double r = w.params.min_turn_radius; r < 3.0; r *= 1.13) {
      // searched afresh (a shared cache brackets each search by its neighbours)
      JointSpeedLimits fresh;
      const double m = fresh.limit(kind, r, w.geo, w.params, w.kin);
      EXPECT_GE(m, previous - 1e-12) << "radius " << r;
      previous = m;
      // just below the next grid radius: the slowest point of the cell's spread
      const double upper = r * kTurnRadiusStep * 0.999;
      const GaitSpec s = normalise_spec({kind, 1.0, upper, 0}, w.geo, w.params, &w.kin, &limits);
      EXPECT_LE(peak_joint_speed_ratio(w.pattern(s), w.kin), w.params.joint_speed_fraction)
          << "radius " << upper;
    }
  }
}

TEST(GaitGenerator, EachJointLimitIsSearchedOnce) {
  const GaitWorld w;
  JointSpeedLimits limits;
  const GaitSpec first =
      normalise_spec({GaitKind::kTurnLeft, 0.09, 0.40, 0}, w.geo, w.params, &w.kin, &limits);
  EXPECT_EQ(limits.searches(), 1);
  // radii within the same grid cell (0.398-0.418 m), speeds above and below the limit: no
  // new search
  for (double r : {0.399, 0.405, 0.417}) {
    const GaitSpec s =
        normalise_spec({GaitKind::kTurnLeft, 0.09, r, 0}, w.geo, w.params, &w.kin, &limits);
    EXPECT_DOUBLE_EQ(s.speed, first.speed);
    EXPECT_DOUBLE_EQ(s.turn_radius, r);
  }
  const GaitSpec slow =
      normalise_spec({GaitKind::kTurnLeft, 0.01, 0.40, 0}, w.geo, w.params, &w.kin, &limits);
  EXPECT_DOUBLE_EQ(slow.speed, 0.01);
  EXPECT_EQ(limits.searches(), 1);
  // the same as without a cache
  const GaitSpec fresh =
      normalise_spec({GaitKind::kTurnLeft, 0.09, 0.40, 0}, w.geo, w.params, &w.kin);
  EXPECT_DOUBLE_EQ(fresh.speed, first.speed);
  // each kind has its own
  normalise_spec({GaitKind::kForward, 0.2, 0, 0}, w.geo, w.params, &w.kin, &limits);
  normalise_spec({GaitKind::kForward, 0.05, 0, 0}, w.geo, w.params, &w.kin, &limits);
  normalise_spec({GaitKind::kRotateCw, 0, 0, 0.8}, w.geo, w.params, &w.kin, &limits);
  EXPECT_EQ(limits.searches(), 3);
}

TEST(GaitGenerator, AnOrbitsPivotIsClampedToItsGridAndAFartherPivotTurnsSlower) {
  const GaitWorld w;
  const auto norm = [&](double pivot) {
    return normalise_spec({GaitKind::kRotateCcw, 0, 0, 9.0, pivot}, w.geo, w.params, &w.kin);
  };
  EXPECT_DOUBLE_EQ(norm(0.55).pivot, w.params.max_pivot);
  EXPECT_NEAR(norm(0.123).pivot, 0.12, 1e-12);
  EXPECT_EQ(norm(-0.1).pivot, 0.0);
  EXPECT_EQ(norm(std::nan("")).pivot, 0.0);
  double last = w.params.max_rotation_rate + 1;
  for (double pivot : {0.0, 0.1, 0.2, 0.3, 0.4}) {
    const GaitSpec s = norm(pivot);
    EXPECT_GT(s.rotation_rate, 0.0) << pivot;
    EXPECT_LE(s.rotation_rate, last) << pivot;
    last = s.rotation_rate;
    // no stance arc longer than max_stride, no joint beyond its speed limit
    const GaitPattern p = w.pattern(s);
    for (int leg = 0; leg < 4; ++leg)
      EXPECT_LE((p.liftoff(leg) - p.touchdown(leg)).norm(), w.params.max_stride + 1e-9) << pivot;
    EXPECT_LE(peak_joint_speed_ratio(p, w.kin), w.params.joint_speed_fraction + 1e-3) << pivot;
  }
  EXPECT_LT(norm(0.4).rotation_rate, norm(0.0).rotation_rate);
}

TEST(GaitGenerator, OdometryIntegratesTheNominalMotion) {
  const GaitWorld w;
  const double v = 0.06, r = 0.4;
  {
    GaitGenerator g(w.geo, w.params);
    g.request({GaitKind::kForward, v, 0, 0});
    testing::run(g, 10.0, kDt, [] {});
    const Eigen::Isometry2d d = g.take_odometry();
    EXPECT_NEAR(d.translation().x(), v * 10.0, 1e-9);
    EXPECT_NEAR(d.translation().y(), 0.0, 1e-12);
    EXPECT_TRUE(g.take_odometry().isApprox(Eigen::Isometry2d::Identity()));
  }
  {
    GaitGenerator g(w.geo, w.params);
    g.request({GaitKind::kTurnLeft, v, r, 0});
    testing::run(g, 5.0, kDt, [] {});
    const Eigen::Isometry2d d = g.take_odometry();
    const double theta = std::atan2(d.linear()(1, 0), d.linear()(0, 0));
    EXPECT_NEAR(theta, v / r * 5.0, 1e-9);
    // G travelled along the circle: it is still r from the centre
    const Eigen::Vector2d centre = w.geo.com + Eigen::Vector2d(0, r);
    EXPECT_NEAR((d * w.geo.com - centre).norm(), r, 1e-9);
  }
  {
    // an orbit: the point it turns about is where it was
    GaitGenerator g(w.geo, w.params);
    const double rate = 0.2, pivot = 0.25;
    g.request({GaitKind::kRotateCw, 0, 0, rate, pivot});
    testing::run(g, 5.0, kDt, [] {});
    const Eigen::Isometry2d d = g.take_odometry();
    const Eigen::Vector2d centre = w.geo.com + Eigen::Vector2d(pivot, 0);
    EXPECT_NEAR(std::atan2(d.linear()(1, 0), d.linear()(0, 0)), -rate * 5.0, 1e-9);
    EXPECT_LT((d * centre - centre).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace qs::locomotion
