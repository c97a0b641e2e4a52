#include "services/robot/locomotion/gait_pattern.hpp"

#include <algorithm>
#include <cmath>

#include "common/util/check.hpp"

namespace qs::locomotion {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

double wrap01(double phase) {
  const double p = phase - std::floor(phase);
  return p >= 1.0 ? 0.0 : p;
}

int quarter_of(double phase) {
  return std::min(3, static_cast<int>(std::floor(4.0 * wrap01(phase))));
}

bool diagonal(int a, int b) { return a != b && (a + b) % 2 == 0; }

// Lift-off quarter per leg (0 FL, 1 HL, 2 HR, 3 FR).
std::array<int, model::kLegs> phase_order(GaitKind kind) {
  switch (kind) {
    case GaitKind::kForward:
    case GaitKind::kTurnLeft:
    case GaitKind::kTurnRight:
      return {1, 0, 2, 3};  // HL, FL, HR, FR at 0, T/4, T/2, 3T/4
    case GaitKind::kBackward:
      return {2, 3, 1, 0};  // FR, HR, FL, HL: the forward order run backwards in time
    case GaitKind::kRotateCcw:
      return {0, 1, 2, 3};  // FL, HL, HR, FR: counter-clockwise round the body
    case GaitKind::kRotateCw:
      return {3, 2, 1, 0};  // FR, HR, HL, FL: clockwise
    case GaitKind::kStand:
      break;
  }
  return {-1, -1, -1, -1};
}

}  // namespace

double swing_horizontal(double s) { return s * s * (3.0 - 2.0 * s); }
double swing_height(double s) { return 0.5 * (1.0 - std::cos(kTwoPi * s)); }

double sway_amplitude_formula(double period, double gravity, double d0, double tan_rho,
                              double com_height, double speed) {
  const double lateral = d0 * tan_rho;
  const double root = gravity * lateral * lateral / com_height - speed * speed;
  return root > 0.0 ? period / kTwoPi * std::sqrt(root) : 0.0;
}

double sway_deviation_for(double a0, double period, double gravity, double tan_rho,
                          double com_height, double speed) {
  const double a_omega = a0 * kTwoPi / period;
  return std::sqrt(com_height * (a_omega * a_omega + speed * speed) / gravity) / tan_rho;
}

double sway_period_factor(double period, double full_period, double com_height, double gravity) {
  const double cutoff = kTwoPi * std::sqrt(com_height / gravity);
  if (period >= full_period) return 1.0;
  if (period <= cutoff || full_period <= cutoff) return 0.0;
  return (period - cutoff) / (full_period - cutoff);
}

GaitGeometry make_gait_geometry(const LegKinematics& kinematics, const GaitParameters& params) {
  const model::RobotModel& m = kinematics.model();
  GaitGeometry g;
  g.ground_z = -(params.body_height - m.paw_radius);
  // G depends on where the paws are and the paws are placed under G: a few rounds settle it
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (int round = 0; round < 6; ++round) {
    LegJoints q{};
    for (int leg = 0; leg < model::kLegs; ++leg) {
      const Eigen::Vector3d hip = m.hip(leg);
      const double side = model::is_left(leg) ? 1.0 : -1.0;
      g.neutral[leg] = {hip.x() + com.x() + params.foot_shift, hip.y() + side * params.foot_spread};
      const LegSolution s =
          kinematics.solve(leg, {g.neutral[leg].x(), g.neutral[leg].y(), g.ground_z});
      for (int j = 0; j < model::kJointsPerLeg; ++j) q[3 * leg + j] = s.q[j];
    }
    com = kinematics.centre_of_mass(q);
  }
  g.com = com.head<2>();
  g.com_height = params.body_height + com.z();
  return g;
}

GaitPattern::GaitPattern(const GaitGeometry& geometry, const GaitParameters& params,
                         const GaitSpec& spec)
    : geometry_(geometry),
      spec_(spec),
      period_(params.cycle_period),
      lift_height_(params.lift_height),
      lift_quarter_(phase_order(spec.kind)) {
  QS_CHECK(spec.speed >= 0.0 && spec.rotation_rate >= 0.0 && spec.pivot >= 0.0);
  switch (spec.kind) {
    case GaitKind::kForward:
      twist_ = {spec.speed, 0.0};
      break;
    case GaitKind::kBackward:
      twist_ = {-spec.speed, 0.0};
      break;
    case GaitKind::kTurnLeft:
      QS_CHECK(spec.turn_radius > 0.0);
      twist_ = {spec.speed, spec.speed / spec.turn_radius};
      break;
    case GaitKind::kTurnRight:
      QS_CHECK(spec.turn_radius > 0.0);
      twist_ = {spec.speed, -spec.speed / spec.turn_radius};
      break;
    case GaitKind::kRotateCcw:
      twist_ = {0.0, spec.rotation_rate};
      break;
    case GaitKind::kRotateCw:
      twist_ = {0.0, -spec.rotation_rate};
      break;
    case GaitKind::kStand:
      break;
  }
  centre_ = geometry_.com;
  if (twist_.omega != 0.0) centre_.y() += twist_.v / twist_.omega;
  if (spec.kind == GaitKind::kRotateCcw || spec.kind == GaitKind::kRotateCw)
    centre_.x() += spec.pivot;
  make_footholds(params);
  tan_rho_ = class1_tan_rho();

  // sway: the paper's relation, tuned by a0 on the straight gait at the default stride
  const bool swaying = params.sway && tan_rho_ > 0.0 && spec.kind != GaitKind::kRotateCcw &&
                       spec.kind != GaitKind::kRotateCw;
  if (swaying) {
    GaitParameters ref_params = params;
    ref_params.sway = false;
    ref_params.cycle_period = params.sway_full_period;
    const double v0 = ref_params.default_speed();
    const GaitPattern ref(geometry_, ref_params, {GaitKind::kForward, v0, 0.0, 0.0});
    const double h = geometry_.com_height;
    const double d0 = sway_deviation_for(params.sway_amplitude, ref_params.cycle_period,
                                         params.gravity, ref.tan_rho(), h, v0);
    double a = sway_amplitude_formula(period_, params.gravity, d0, tan_rho_, h, std::abs(twist_.v));
    a *= sway_period_factor(period_, params.sway_full_period, h, params.gravity);
    a = std::clamp(a, 0.0, params.sway_max);
    // G moves toward the side whose legs stay down in the first half cycle
    const int first = swing_leg(0), second = swing_leg(1);
    if (model::is_left(first) && model::is_left(second))
      sway_amplitude_ = -a;
    else if (!model::is_left(first) && !model::is_left(second))
      sway_amplitude_ = a;
  }
}

int GaitPattern::swing_leg(int quarter) const {
  for (int leg = 0; leg < model::kLegs; ++leg)
    if (lift_quarter_[leg] == quarter) return leg;
  return -1;
}

bool GaitPattern::in_swing(int leg, double phase) const {
  return lift_quarter_[leg] >= 0 && lift_quarter_[leg] == quarter_of(phase);
}

double GaitPattern::swing_progress(int leg, double phase) const {
  const double u = wrap01(phase - 0.25 * lift_quarter_[leg]);
  return std::clamp(4.0 * u, 0.0, 1.0);
}

Eigen::Vector2d GaitPattern::liftoff(int leg) const {
  return stance_motion(touchdown_[leg], kDutyFactor * period_);
}

Eigen::Isometry2d GaitPattern::body_motion(double t) const {
  Eigen::Isometry2d d = Eigen::Isometry2d::Identity();
  if (twist_.omega == 0.0) {
    d.translate(Eigen::Vector2d(twist_.v * t, 0.0));
  } else {
    d.translate(centre_);
    d.rotate(twist_.omega * t);
    d.translate(-centre_);
  }
  return d;
}

Eigen::Vector2d GaitPattern::stance_motion(const Eigen::Vector2d& paw, double t) const {
  return body_motion(t).inverse() * paw;
}

double GaitPattern::sway_offset(double phase) const {
  return sway_amplitude_ * std::sin(kTwoPi * phase);
}

void GaitPattern::make_footholds(const GaitParameters& params) {
  const double support = kDutyFactor * period_;
  switch (spec_.kind) {
    case GaitKind::kStand:
      touchdown_ = geometry_.neutral;
      break;
    case GaitKind::kForward:
    case GaitKind::kBackward:
      // strokes centred on the stand footholds
      for (int leg = 0; leg < model::kLegs; ++leg)
        touchdown_[leg] = geometry_.neutral[leg] + Eigen::Vector2d(0.5 * twist_.v * support, 0.0);
      break;
    case GaitKind::kTurnLeft:
    case GaitKind::kTurnRight: {
      // share the forward gait's footholds at the anchor quarter: a paw that has been down
      // for e s at that instant touched down where e s of this gait's motion brings it there
      const int anchor = spec_.kind == GaitKind::kTurnRight ? 1 : 3;
      GaitParameters straight = params;
      straight.sway = false;
      const GaitPattern forward(geometry_, straight, {GaitKind::kForward, spec_.speed, 0.0, 0.0});
      for (int leg = 0; leg < model::kLegs; ++leg) {
        const int m = (anchor - lift_quarter_[leg] + 4) % 4;
        const double elapsed = m == 0 ? support : 0.25 * period_ * (m - 1);
        const Eigen::Vector3d at_anchor = forward.paw(leg, 0.25 * anchor, false);
        touchdown_[leg] = body_motion(elapsed) * Eigen::Vector2d(at_anchor.head<2>());
      }
      break;
    }
    case GaitKind::kRotateCcw:
    case GaitKind::kRotateCw:
      // arcs about the centre (G, or the pivot ahead) centred on the stand footholds
      for (int leg = 0; leg < model::kLegs; ++leg)
        touchdown_[leg] = body_motion(0.5 * support) * geometry_.neutral[leg];
      break;
  }
}

double GaitPattern::class1_tan_rho() const {
  double worst = 0.0;
  for (int k = 0; k < 4; ++k) {
    const int lifting = swing_leg(k), landing = swing_leg((k + 3) % 4);
    if (lifting < 0 || !diagonal(lifting, landing)) continue;
    // the two other paws form the diagonal support line at this instant
    Eigen::Vector2d ends[2];
    int n = 0;
    for (int leg = 0; leg < model::kLegs; ++leg)
      if (leg != lifting && leg != landing) ends[n++] = paw(leg, 0.25 * k, false).head<2>();
    const Eigen::Vector2d d = ends[1] - ends[0];
    worst = std::max(worst, std::abs(d.y()) / std::max(std::abs(d.x()), 1e-9));
  }
  return worst;
}

Eigen::Vector3d GaitPattern::paw(int leg, double phase, bool with_sway) const {
  phase = wrap01(phase);
  Eigen::Vector2d p;
  double z = geometry_.ground_z;
  if (lift_quarter_[leg] < 0) {
    p = touchdown_[leg];
  } else if (in_swing(leg, phase)) {
    const double s = 4.0 * phase - quarter_of(phase);
    const Eigen::Vector2d lo = liftoff(leg);
    p = lo + (touchdown_[leg] - lo) * swing_horizontal(s);
    z += lift_height_ * swing_height(s);
  } else {
    const double u = wrap01(phase - 0.25 * lift_quarter_[leg]);
    p = stance_motion(touchdown_[leg], std::max(0.0, u - 0.25) * period_);
  }
  if (with_sway) p.y() -= sway_offset(phase);
  return {p.x(), p.y(), z};
}

}  // namespace qs::locomotion
