#include "services/robot/locomotion/gait_pattern.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "services/robot/locomotion/stability.hpp"
#include "services/robot/locomotion/test/gait_fixture.hpp"

namespace qs::locomotion {
namespace {

using testing::GaitWorld;

constexpr double kDt = 0.01;

// Lift-off times (phase) and air fraction per leg, read from the generator's leg states.
struct Observed {
  std::array<double, 4> lift_phase{{-1, -1, -1, -1}};
  std::array<double, 4> air_fraction{};
};

Observed observe(const GaitWorld& w, const GaitSpec& spec) {
  GaitGenerator g(w.geo, w.params);
  g.request(spec);
  std::array<bool, 4> was{};
  for (int leg = 0; leg < 4; ++leg) was[leg] = g.in_swing(leg);
  testing::run(g, 2.0, kDt, [] {});  // settle into the steady cycle
  for (int leg = 0; leg < 4; ++leg) was[leg] = g.in_swing(leg);
  Observed o;
  const int ticks = static_cast<int>(std::lround(w.params.cycle_period / kDt));
  for (int i = 0; i < ticks; ++i) {
    g.step(kDt);
    for (int leg = 0; leg < 4; ++leg) {
      if (g.in_swing(leg)) o.air_fraction[leg] += 1.0 / ticks;
      if (g.in_swing(leg) && !was[leg]) o.lift_phase[leg] = g.phase();
      was[leg] = g.in_swing(leg);
    }
  }
  return o;
}

TEST(GaitPattern, CrawlPhaseOrderAndDutyFactorFromLegStates) {
  const GaitWorld w;
  const Observed o = observe(w, {GaitKind::kForward, w.params.default_speed(), 0, 0});
  // hind-left, front-left, hind-right, front-right lift at 0, T/4, T/2, 3T/4
  EXPECT_NEAR(o.lift_phase[model::kHindLeft], 0.0, 1e-9);
  EXPECT_NEAR(o.lift_phase[model::kFrontLeft], 0.25, 1e-9);
  EXPECT_NEAR(o.lift_phase[model::kHindRight], 0.5, 1e-9);
  EXPECT_NEAR(o.lift_phase[model::kFrontRight], 0.75, 1e-9);
  for (int leg = 0; leg < 4; ++leg) EXPECT_NEAR(1.0 - o.air_fraction[leg], kDutyFactor, 1e-9);
  // the left and right legs of each pair are half a cycle apart
  EXPECT_NEAR(o.lift_phase[model::kFrontRight] - o.lift_phase[model::kFrontLeft], 0.5, 1e-9);
  EXPECT_NEAR(o.lift_phase[model::kHindRight] - o.lift_phase[model::kHindLeft], 0.5, 1e-9);
}

TEST(GaitPattern, RotationPhaseOrderPropagatesAroundTheBody) {
  const GaitWorld w;
  const Observed ccw = observe(w, {GaitKind::kRotateCcw, 0, 0, 0.5});
  const Observed cw = observe(w, {GaitKind::kRotateCw, 0, 0, 0.5});
  // counter-clockwise: 0 FL, 1 HL, 2 HR, 3 FR; clockwise: the reverse
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_NEAR(ccw.lift_phase[leg], 0.25 * leg, 1e-9) << "leg " << leg;
    EXPECT_NEAR(cw.lift_phase[leg], 0.25 * (3 - leg), 1e-9) << "leg " << leg;
    EXPECT_NEAR(1.0 - ccw.air_fraction[leg], kDutyFactor, 1e-9);
  }
  EXPECT_EQ(w.pattern({GaitKind::kRotateCcw, 0, 0, 0.5}).sway_amplitude(), 0.0);
}

TEST(GaitPattern, ExactlyThreePawsDownAtEveryInstant) {
  const GaitWorld w;
  for (const auto& gait : testing::all_gaits(w.params, w.geo, w.kin)) {
    GaitGenerator g(w.geo, w.params);
    g.request(gait.spec);
    int ticks = 0;
    testing::run(g, 3.0, 0.004, [&] {
      int down = 0;
      for (int leg = 0; leg < 4; ++leg) down += g.in_swing(leg) ? 0 : 1;
      ASSERT_EQ(down, 3) << gait.name << " at phase " << g.phase();
      ++ticks;
    });
    EXPECT_EQ(ticks, 750);
  }
}

TEST(GaitPattern, EveryFootTargetIsReachable) {
  const GaitWorld w;
  for (const auto& gait : testing::all_gaits(w.params, w.geo, w.kin)) {
    const GaitPattern p = w.pattern(gait.spec);
    for (int i = 0; i < 400; ++i) {
      for (int leg = 0; leg < 4; ++leg) {
        const Eigen::Vector3d paw = p.paw(leg, i / 400.0);
        const LegSolution s = w.kin.solve(leg, paw);
        ASSERT_TRUE(s.reachable) << gait.name << " leg " << leg << " phase " << i / 400.0;
        ASSERT_LT((w.model.paw_position(leg, s.q) - paw).norm(), 1e-4) << gait.name;
      }
    }
  }
}

TEST(GaitPattern, GeneratorSettlesOnTheSteadyCycle) {
  const GaitWorld w;
  for (const auto& gait : testing::all_gaits(w.params, w.geo, w.kin)) {
    GaitGenerator g(w.geo, w.params);
    g.request(gait.spec);
    const GaitPattern p = w.pattern(g.requested());
    testing::run(g, 2.0, kDt, [] {});
    testing::run(g, 1.0, kDt, [&] {
      for (int leg = 0; leg < 4; ++leg)
        ASSERT_LT((g.paws()[leg] - p.paw(leg, g.phase())).norm(), 1e-9) << gait.name;
    });
  }
}

TEST(GaitPattern, SwayFormula) {
  // a = (T / 2 pi) sqrt(g (d0 tan rho)^2 / h - v^2)
  const double a = sway_amplitude_formula(1.0, 9.81, 0.01, 1.3, 0.11, 0.07);
  EXPECT_NEAR(a, std::sqrt(9.81 * 0.013 * 0.013 / 0.11 - 0.0049) / (2 * M_PI), 1e-12);
  EXPECT_EQ(sway_amplitude_formula(1.0, 9.81, 0.001, 1.0, 0.11, 0.2), 0.0);  // imaginary root
  // d0 for a tuned a0 gives a0 back
  const double d0 = sway_deviation_for(0.015, 1.0, 9.81, 1.3, 0.11, 0.07);
  EXPECT_NEAR(sway_amplitude_formula(1.0, 9.81, d0, 1.3, 0.11, 0.07), 0.015, 1e-12);
  // no sway near and below T = 2 pi sqrt(h / g)
  EXPECT_EQ(sway_period_factor(0.6, 1.0, 0.11, 9.81), 0.0);
  EXPECT_EQ(sway_period_factor(1.2, 1.0, 0.11, 9.81), 1.0);
  EXPECT_GT(sway_period_factor(0.85, 1.0, 0.11, 9.81), 0.0);
}

TEST(GaitPattern, SwayAmplitudeIsTheTunedOneAndScalesWithTanRho) {
  const GaitWorld w;
  const double v0 = w.params.default_speed();
  const GaitPattern fwd = w.pattern({GaitKind::kForward, v0, 0, 0});
  EXPECT_NEAR(std::abs(fwd.sway_amplitude()), w.params.sway_amplitude, 1e-12);
  const double omega = 2 * M_PI / w.params.cycle_period;
  const double a0 = fwd.sway_amplitude();
  for (const auto& gait : testing::all_gaits(w.params, w.geo, w.kin)) {
    const GaitPattern p = w.pattern(gait.spec);
    if (p.tan_rho() == 0.0 || std::abs(p.sway_amplitude()) >= w.params.sway_max) continue;
    const double a = p.sway_amplitude(), v = p.twist().v;
    if (a == 0.0) continue;  // the root went imaginary: too fast for any sway
    // ((a omega)^2 + v^2) / ((a0 omega)^2 + v0^2) = tan^2 rho / tan^2 rho0
    EXPECT_NEAR(((a * omega) * (a * omega) + v * v) / ((a0 * omega) * (a0 * omega) + v0 * v0),
                std::pow(p.tan_rho() / fwd.tan_rho(), 2), 1e-9)
        << gait.name;
  }
}

TEST(GaitPattern, SwayMovesTowardThePawsThatStayDown) {
  const GaitWorld w;
  for (const auto& gait : testing::all_gaits(w.params, w.geo, w.kin)) {
    const GaitPattern p = w.pattern(gait.spec);
    if (p.sway_amplitude() == 0.0) continue;
    for (int k = 0; k < 4; ++k) {
      // mid-swing of quarter k the body's offset points away from the side of the swinging leg
      const double offset = p.sway_offset(0.25 * k + 0.125);
      const bool left_in_air = model::is_left(p.swing_leg(k));
      EXPECT_LT(left_in_air ? offset : -offset, 0.0) << gait.name << " quarter " << k;
    }
    // zero at the class-1 instants, extreme at T/4 and 3T/4
    EXPECT_NEAR(p.sway_offset(0.0), 0.0, 1e-15);
    EXPECT_NEAR(p.sway_offset(0.5), 0.0, 1e-15);
    EXPECT_NEAR(std::abs(p.sway_offset(0.25)), std::abs(p.sway_amplitude()), 1e-15);
  }
  // forward: both left legs swing in the first half, so G moves to the right (-y) then
  EXPECT_LT(w.pattern({GaitKind::kForward, 0.06, 0, 0}).sway_offset(0.25), 0.0);
}

TEST(GaitPattern, ClassOneInstantsPutGOnTheDiagonalAndSwayWidensTheOthers) {
  const GaitWorld w;
  for (const char* name : {"forward", "backward", "in-place"}) {
    for (const auto& gait : testing::all_gaits(w.params, w.geo, w.kin)) {
      if (gait.name != name) continue;
      const StabilityProfile s = analyse_stability(w.pattern(gait.spec), w.kin, 200);
      for (int k : {0, 2}) {
        EXPECT_NEAR(s.at_quarter[k], 0.0, 0.002) << name << " quarter " << k;
        EXPECT_NEAR(s.at_quarter_no_sway[k], 0.0, 0.002) << name;
      }
      for (int k : {1, 3}) EXPECT_GT(s.at_quarter[k], s.at_quarter_no_sway[k] + 0.005) << name;
    }
  }
}

TEST(GaitPattern, TurnsShareAllFourFootholdsWithTheForwardGait) {
  const GaitWorld w;
  const double v = w.params.default_speed();
  const GaitPattern fwd = w.pattern({GaitKind::kForward, v, 0, 0});
  for (double r : {0.15, 0.3, 1.0}) {
    const GaitPattern right = w.pattern({GaitKind::kTurnRight, v, r, 0});
    const GaitPattern left = w.pattern({GaitKind::kTurnLeft, v, r, 0});
    for (int leg = 0; leg < 4; ++leg) {
      EXPECT_LT((right.paw(leg, 0.25, false) - fwd.paw(leg, 0.25, false)).norm(), 1e-12);
      EXPECT_LT((left.paw(leg, 0.75, false) - fwd.paw(leg, 0.75, false)).norm(), 1e-12);
    }
    // G keeps its tangential speed; the yaw rate is v / r
    EXPECT_DOUBLE_EQ(right.twist().v, v);
    EXPECT_NEAR(right.twist().omega, -v / r, 1e-12);
    EXPECT_NEAR(left.twist().omega, v / r, 1e-12);
  }
  // a very wide turn is the forward gait
  const GaitPattern wide = w.pattern({GaitKind::kTurnLeft, v, 1e6, 0});
  for (int i = 0; i < 40; ++i)
    for (int leg = 0; leg < 4; ++leg)
      EXPECT_LT((wide.paw(leg, i / 40.0) - fwd.paw(leg, i / 40.0)).norm(), 1e-6);
}

TEST(GaitPattern, StanceFeetFollowArcsAboutTheTurningCentre) {
  const GaitWorld w;
  const double r = 0.2;
  const GaitPattern p = w.pattern({GaitKind::kTurnLeft, w.params.default_speed(), r, 0});
  const Eigen::Vector2d centre = w.geo.com + Eigen::Vector2d(0.0, r);
  for (int leg = 0; leg < 4; ++leg) {
    const double radius = (p.touchdown(leg) - centre).norm();
    for (int i = 0; i < 100; ++i) {
      const double phase = i / 100.0;
      if (p.in_swing(leg, phase)) continue;
      EXPECT_NEAR((p.paw(leg, phase, false).head<2>() - centre).norm(), radius, 1e-12);
    }
  }
}

TEST(GaitPattern, AnOrbitTurnsAboutThePointAheadAndG_WalksSidewaysRoundIt) {
  const GaitWorld w;
  const double pivot = 0.2, rate = 0.25;
  const Eigen::Vector2d centre = w.geo.com + Eigen::Vector2d(pivot, 0.0);
  for (GaitKind kind : {GaitKind::kRotateCcw, GaitKind::kRotateCw}) {
    const GaitPattern p = w.pattern({kind, 0, 0, rate, pivot});
    const double sign = kind == GaitKind::kRotateCcw ? 1.0 : -1.0;
    EXPECT_DOUBLE_EQ(p.twist().omega, sign * rate);
    EXPECT_EQ(p.sway_amplitude(), 0.0);
    // the point ahead stays where it is; G moves sideways (to the right for ccw) at rate x pivot
    const Eigen::Isometry2d d = p.body_motion(0.1);
    EXPECT_LT((d * centre - centre).norm(), 1e-12);
    const Eigen::Vector2d g = d * w.geo.com - w.geo.com;
    EXPECT_NEAR(g.y(), -sign * pivot * std::sin(0.1 * rate), 1e-12);
    // the stance paws keep their distance to it
    for (int leg = 0; leg < 4; ++leg) {
      const double radius = (p.touchdown(leg) - centre).norm();
      for (int i = 0; i < 100; ++i) {
        if (p.in_swing(leg, i / 100.0)) continue;
        EXPECT_NEAR((p.paw(leg, i / 100.0, false).head<2>() - centre).norm(), radius, 1e-12);
      }
    }
  }
  // no pivot: the rotation in place about G, as before
  EXPECT_LT(
      (w.pattern({GaitKind::kRotateCcw, 0, 0, rate, 0}).body_motion(1.0) * w.geo.com - w.geo.com)
          .norm(),
      1e-12);
}

}  // namespace
}  // namespace qs::locomotion
