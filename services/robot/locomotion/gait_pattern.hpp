// One gait's steady cycle (the paper's crawl): phase order, stance motion, footholds and sway.
//
// Reads: GaitGeometry (stand footholds and G, from the RobotModel and GaitParameters), the
// GaitParameters and a GaitSpec (which gait, at what speed, radius or rate).
// Provides: per leg the quarter of the cycle at which it lifts off (duty factor 3/4: one
// paw in the air at a time, the swing lasting a quarter cycle), the touchdown and lift-off
// footholds (trunk frame, m), the body's nominal motion (a twist at G), the signed sway
// amplitude, and the steady-state paw position at any phase. The gait generator is the
// stateful user; tests and the stability analysis use the steady state directly.
//
// Phase 0 is a class-1 instant of the forward gait: the hind-left paw lifts as the
// front-right one lands. Footholds:
//  - straight: stance strokes of length L = v beta T centred on the stand footholds;
//  - turns: the centre lies on the transverse axis through G at the radius; stance paws
//    move along arcs about it; the footholds are those the forward gait at the same speed
//    has at T/4 (right turns) or 3T/4 (left turns), so that the two gaits share all four
//    footholds at that instant and G's tangential speed is the same;
//  - rotation in place: arcs about G centred on the stand footholds; lift-offs propagate
//    around the body in the direction of rotation;
//  - orbits (a rotation with a pivot): arcs about a point on the body axis `pivot` ahead of
//    G, centred on the stand footholds, in the rotation's lift-off order. The body yaws and
//    G moves sideways round that point, so a ball there stays in front (docs/gait.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "services/robot/locomotion/gait_parameters.hpp"
#include "services/robot/locomotion/leg_kinematics.hpp"
#include "services/robot/locomotion/motion_request.hpp"

namespace qs::locomotion {

struct GaitGeometry {
  std::array<Eigen::Vector2d, model::kLegs> neutral;  // m, stand footholds (paw centres)
  Eigen::Vector2d com = Eigen::Vector2d::Zero();      // m, G's ground projection, stand pose
  double ground_z = 0.0;    // m, paw-centre z in the trunk frame when the paw is down
  double com_height = 0.0;  // m, h: G above flat ground
};

// Stand footholds under the hips, spread sideways, shifted forward onto G (the head moves
// G ahead of the trunk centre; docs/gait.md), G from the stand pose's joint angles.
GaitGeometry make_gait_geometry(const LegKinematics& kinematics, const GaitParameters& params);

struct GaitSpec {
  GaitKind kind = GaitKind::kStand;
  double speed = 0.0;          // m/s, >= 0, speed of G along its path (straight and turns)
  double turn_radius = 0.0;    // m, > 0, G to the turning centre (turns)
  double rotation_rate = 0.0;  // rad/s, >= 0 (rotations)
  double pivot = 0.0;          // m, >= 0 (rotations): the centre lies this far ahead of G on
                               //    the body axis; 0 rotates in place, > 0 orbits a point ahead
  bool operator==(const GaitSpec&) const = default;
  // true when the body moves (false: the stand, or stepping in place)
  bool moving() const { return speed > 0.0 || rotation_rate > 0.0; }
};

// Nominal body motion: G moves along the body x axis at v while the body yaws at omega.
struct Twist {
  double v = 0.0;      // m/s, signed
  double omega = 0.0;  // rad/s, positive counter-clockwise
};

// Swing profile in the swing's progress s in [0, 1]: horizontal fraction (smoothstep: zero
// velocity at both ends, peak 1.5 x the mean) and height fraction (raised cosine).
double swing_horizontal(double s);
double swing_height(double s);

// The paper's stability relation: a = (T / 2 pi) sqrt(g (d0 tan rho)^2 / h - v^2),
// m; zero when the root is imaginary.
double sway_amplitude_formula(double period, double gravity, double d0, double tan_rho,
                              double com_height, double speed);
// d0 (m) for which the relation gives a0 at the period, diagonal angle and speed.
double sway_deviation_for(double a0, double period, double gravity, double tan_rho,
                          double com_height, double speed);
// 1 for T >= full_period, falling linearly to 0 at T = 2 pi sqrt(h / g), below which a
// sinusoidal sway no longer shifts the zero-moment point (docs/gait.md).
double sway_period_factor(double period, double full_period, double com_height, double gravity);

class GaitPattern {
 public:
  GaitPattern(const GaitGeometry& geometry, const GaitParameters& params, const GaitSpec& spec);

  const GaitSpec& spec() const { return spec_; }
  GaitKind kind() const { return spec_.kind; }
  double period() const { return period_; }
  const GaitGeometry& geometry() const { return geometry_; }

  // Quarter (0..3) at whose start `leg` lifts off; -1 for the stand.
  int lift_quarter(int leg) const { return lift_quarter_[leg]; }
  // The leg in the air during quarter q (0..3); -1 for the stand.
  int swing_leg(int quarter) const;
  // The paw is in the air at `phase` (a lifting paw is in the air, a landing one is down).
  bool in_swing(int leg, double phase) const;
  // Progress of the swing in [0, 1) at `phase` (meaningful while in_swing).
  double swing_progress(int leg, double phase) const;

  const Eigen::Vector2d& touchdown(int leg) const { return touchdown_[leg]; }
  Eigen::Vector2d liftoff(int leg) const;
  const Twist& twist() const { return twist_; }
  // Displacement of the trunk frame over t s of nominal motion, in the frame at the start.
  Eigen::Isometry2d body_motion(double t) const;
  // A support paw's position after t s, given its position at the start (trunk frame).
  Eigen::Vector2d stance_motion(const Eigen::Vector2d& paw, double t) const;

  // Signed sway amplitude A (m): the body's lateral offset is A sin(2 pi phase).
  double sway_amplitude() const { return sway_amplitude_; }
  double sway_offset(double phase) const;
  // tan rho of the diagonal support line at the class-1 instants (the larger one); 0 if the
  // gait has none (stand, rotation).
  double tan_rho() const { return tan_rho_; }

  // Steady-state paw centre (trunk frame, m) at `phase`; with_sway includes the body's
  // lateral sway (paws shift by -A sin(2 pi phase) in y).
  Eigen::Vector3d paw(int leg, double phase, bool with_sway = true) const;

 private:
  void make_footholds(const GaitParameters& params);
  double class1_tan_rho() const;

  GaitGeometry geometry_;
  GaitSpec spec_;
  double period_ = 1.0;
  double lift_height_ = 0.02;
  std::array<int, model::kLegs> lift_quarter_{{-1, -1, -1, -1}};
  std::array<Eigen::Vector2d, model::kLegs> touchdown_;
  Twist twist_;
  Eigen::Vector2d centre_ = Eigen::Vector2d::Zero();  // turning centre, trunk frame
  double sway_amplitude_ = 0.0;
  double tan_rho_ = 0.0;
};

}  // namespace qs::locomotion
