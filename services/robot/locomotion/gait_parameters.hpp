// Parameters of the crawl gait generator (docs/paper.md), with the defaults used in docs/gait.md.
// validate() throws config::ConfigError naming the field, its value and the broken rule.
//
// Frames: trunk frame (x forward, y left, z up). SI units: m, s, rad.
#pragma once

namespace qs::locomotion {

// Support fraction of the cycle. The phase orders, the quarter-cycle transition instants
// and the "three paws always down" property are built on beta = 3/4.
constexpr double kDutyFactor = 0.75;

struct GaitParameters {
  double cycle_period = 1.0;   // s, T
  double body_height = 0.125;  // m, trunk-frame origin above flat ground while walking
  double foot_spread = 0.01;   // m, paws this much outside the hips (|y| = hip_y + spread)
  double foot_shift = 0.0;     // m, extra forward shift of the foot pattern beyond G's x
  double stride = 0.05;        // m, default stance stroke (paw travel along the trunk during
                               //    support); body speed v = stride / (beta T)
  double max_stride = 0.09;    // m, longest stroke (12 cm/s at T = 1 s)
  double lift_height = 0.015;  // m, swing apex above the ground
  // sway: a0 is tuned for straight walking at `stride` and T = sway_full_period; other
  // gaits and speeds follow the paper's relation
  // ((a omega)^2 + v^2) / ((a0 omega0)^2 + v0^2) = tan^2 rho / tan^2 rho0
  double sway_amplitude = 0.015;      // m, a0
  double sway_max = 0.025;            // m, upper clamp of any gait's amplitude
  double sway_full_period = 1.0;      // s, cycles at least this long get the full sway; shorter
                                      //    ones are scaled linearly to zero at 2 pi sqrt(h / g)
  bool sway = true;                   // false: the plain crawl (for comparisons)
  double min_turn_radius = 0.15;      // m, turning radius floor (about the body length)
  double max_rotation_rate = 0.8;     // rad/s, rotation in place
  double max_pivot = 0.4;             // m, farthest centre ahead of G an orbit may turn about
  double joint_speed_fraction = 1.0;  // requests are slowed until no joint of the steady cycle
                                      // needs more than this fraction of its max_speed
  // a stop for a kick (GaitGenerator::request's quick_stand) whose halt leaves every paw
  // within this of its stand foothold stands at once, on the footholds where the paws are,
  // without the cycle of stepping in place (a creep: the approach to a kick); 0: always
  // step in place first
  double quick_stand_within = 0.02;  // m
  double gravity = 9.81;             // m/s^2

  // Body speed for a stance stroke and the reverse, m/s.
  double speed_for_stride(double s) const { return s / (kDutyFactor * cycle_period); }
  double stride_for_speed(double v) const { return v * kDutyFactor * cycle_period; }
  double max_speed() const { return speed_for_stride(max_stride); }
  double default_speed() const { return speed_for_stride(stride); }

  void validate() const;
};

// Head pan/tilt control: P control toward the target with a rate limit.
struct HeadParameters {
  double gain = 12.0;     // 1/s, pan/tilt rate per rad of error
  double max_rate = 3.0;  // rad/s
  void validate() const;
};

// Fall detection from the 3-axis accelerometer (trunk frame, gravity included).
struct FallDetectorParameters {
  double filter_time_constant = 0.15;  // s, first-order low-pass on the acceleration vector
  double fall_tilt = 0.9;              // rad, tilt of the filtered vector from +z for a fall
  double upright_tilt = 0.45;          // rad, below this again the robot counts as upright
  double persistence = 0.4;            // s, tilt must stay beyond fall_tilt this long
  double min_norm = 3.0;               // m/s^2, weaker filtered vectors (free fall) are ignored
  void validate() const;
};

}  // namespace qs::locomotion
