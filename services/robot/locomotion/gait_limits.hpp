// What the legs can do: makes gait requests feasible before the generator runs them.
//
// Reads: a GaitSpec as asked, the GaitGeometry and GaitParameters, and (optionally) the
// LegKinematics with the model's servo speed limits.
// Provides: the spec clamped to the parameters' speed, radius and rate ranges, a turn's
// speed limited so that no stance arc is longer than max_stride, and, with kinematics, the
// speed (or rotation rate) lowered until no joint needs more than
// joint_speed_fraction x its max_speed over the steady cycle.
//
// The joints' limit is a speed (or rate) per gait kind and, for turns, per radius; finding
// it costs a bisection of thousands of inverse-kinematics solutions, so a JointSpeedLimits
// keeps each limit it has found (the gait generator holds one: the strategy asks for a new
// turning radius nearly every tick). A turn's limit is taken at the radius of a geometric
// grid (steps of kTurnRadiusStep from min_turn_radius to kTurnRadiusGridEnd) at or below
// the one asked for: a tighter turn is never faster, so the limit found there holds for the
// radius asked, and the limits already found below and above bracket a new one's search.
#pragma once

#include <map>
#include <utility>

#include "services/robot/locomotion/gait_pattern.hpp"
#include "services/robot/locomotion/leg_kinematics.hpp"

namespace qs::locomotion {

// Fastest G may go (m/s) on a turn of `radius` (m) with no stance arc longer than
// max_stride: the outermost stand foothold's arc sets it.
double max_turn_speed(const GaitGeometry& geometry, const GaitParameters& params, double radius);

// Fastest yaw rate (rad/s) of a rotation about a centre `pivot` (m) ahead of G with no
// stance arc longer than max_stride, at most max_rotation_rate: the farthest stand
// foothold's arc sets it (in place, about G, the default model reaches max_rotation_rate).
double max_orbit_rate(const GaitGeometry& geometry, const GaitParameters& params, double pivot);

// Orbits' pivots are taken on a grid of this step (m): normalise_spec rounds to it, and a
// rotation's joint-speed limit is found once per grid point.
inline constexpr double kPivotStep = 0.01;

// Highest joint speed (rad/s) of the steady cycle, relative to each joint's max_speed
// (1 = at the limit), from `samples` inverse-kinematics solutions per cycle.
double peak_joint_speed_ratio(const GaitPattern& pattern, const LegKinematics& kinematics,
                              int samples = 400);

// Ratio between neighbouring radii of the grid turns' joint-speed limits are taken on, and
// the grid's last radius (m): wider turns take its limit.
inline constexpr double kTurnRadiusStep = 1.05;
inline constexpr double kTurnRadiusGridEnd = 30.0;

// The joints' speed limits found so far, per gait kind and turn-radius grid point.
class JointSpeedLimits {
 public:
  // Fastest speed (straight gaits and turns, m/s) or rate (rotations, rad/s) of `kind` at
  // which no joint of the steady cycle needs more than joint_speed_fraction x its max_speed,
  // at most the parameters' cap (max_speed(), max_turn_speed(), max_orbit_rate()); a
  // turn's at its grid radius at or below `turn_radius` (>= min_turn_radius), a rotation's
  // at its pivot (a multiple of kPivotStep).
  double limit(GaitKind kind, double turn_radius, const GaitGeometry& geometry,
               const GaitParameters& params, const LegKinematics& kinematics, double pivot = 0.0);
  // How many limits were searched for (each a bisection), for tests and benchmarks.
  int searches() const { return searches_; }

 private:
  std::map<std::pair<int, long>, double> found_;  // (kind, grid index) -> limit
  int searches_ = 0;
};

// The request made feasible: speed clamped to [0, max_speed()] (turns also to
// max_turn_speed), radius to at least min_turn_radius, a rotation's pivot to
// [0, max_pivot] on the kPivotStep grid and its rate to [0, max_orbit_rate];
// fields the gait does not use are zero; NaN counts as zero (a NaN radius as straight).
// With kinematics the speed or rate is then lowered to at most the joints' limit
// (JointSpeedLimits::limit; `limits`, when given, keeps what was found for the next call).
GaitSpec normalise_spec(const GaitSpec& spec, const GaitGeometry& geometry,
                        const GaitParameters& params, const LegKinematics* kinematics = nullptr,
                        JointSpeedLimits* limits = nullptr);

}  // namespace qs::locomotion
