// What the legs can do: makes gait requests feasible before the generator runs them.
//
// Reads: a GaitSpec as asked, the GaitGeometry and GaitParameters, and (optionally) the
// LegKinematics with the model's servo speed limits.
// Provides: the spec clamped to the parameters' speed, radius and rate ranges, a turn's
// speed limited so that no stance arc is longer than max_stride, and, with kinematics, the
// speed (or rotation rate) lowered until no joint needs more than
// joint_speed_fraction x its max_speed over the steady cycle.
#pragma once

#include "services/robot/locomotion/gait_pattern.hpp"
#include "services/robot/locomotion/leg_kinematics.hpp"

namespace qs::locomotion {

// Fastest G may go (m/s) on a turn of `radius` (m) with no stance arc longer than
// max_stride: the outermost stand foothold's arc sets it.
double max_turn_speed(const GaitGeometry& geometry, const GaitParameters& params, double radius);

// Highest joint speed (rad/s) of the steady cycle, relative to each joint's max_speed
// (1 = at the limit), from `samples` inverse-kinematics solutions per cycle.
double peak_joint_speed_ratio(const GaitPattern& pattern, const LegKinematics& kinematics,
                              int samples = 400);

// The request made feasible: speed clamped to [0, max_speed()] (turns also to
// max_turn_speed), radius to at least min_turn_radius, rate to [0, max_rotation_rate];
// fields the gait does not use are zero; NaN counts as zero (a NaN radius as straight).
// With kinematics the speed or rate is then lowered to respect the joint speeds.
GaitSpec normalise_spec(const GaitSpec& spec, const GaitGeometry& geometry,
                        const GaitParameters& params, const LegKinematics* kinematics = nullptr);

}  // namespace qs::locomotion
