#include "services/robot/locomotion/gait_parameters.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "common/config/yaml_config.hpp"

namespace qs::locomotion {
namespace {

void require(bool ok, const char* owner, const char* field, double value, const char* rule) {
  if (ok && std::isfinite(value)) return;
  std::ostringstream m;
  m << owner << "." << field << " = " << value << ": " << rule;
  throw config::ConfigError(m.str());
}

}  // namespace

void GaitParameters::validate() const {
  const char* o = "GaitParameters";
  require(cycle_period >= 0.3 && cycle_period <= 5.0, o, "cycle_period", cycle_period,
          "must lie in [0.3, 5] s");
  require(body_height > 0.05 && body_height < 0.2, o, "body_height", body_height,
          "must lie in (0.05, 0.2) m");
  require(foot_spread >= -0.02 && foot_spread <= 0.05, o, "foot_spread", foot_spread,
          "must lie in [-0.02, 0.05] m");
  require(std::abs(foot_shift) <= 0.04, o, "foot_shift", foot_shift, "must lie in [-0.04, 0.04] m");
  require(quick_stand_within >= 0.0 && quick_stand_within <= 0.05, o, "quick_stand_within",
          quick_stand_within, "must lie in [0, 0.05] m");
  require(stride >= 0.0 && stride <= max_stride, o, "stride", stride,
          "must lie in [0, max_stride]");
  require(max_stride > 0.0 && max_stride <= 0.12, o, "max_stride", max_stride,
          "must lie in (0, 0.12] m");
  require(lift_height > 0.0 && lift_height <= 0.05, o, "lift_height", lift_height,
          "must lie in (0, 0.05] m");
  require(sway_amplitude >= 0.0 && sway_amplitude <= sway_max, o, "sway_amplitude", sway_amplitude,
          "must lie in [0, sway_max]");
  require(sway_max >= 0.0 && sway_max <= 0.04, o, "sway_max", sway_max, "must lie in [0, 0.04] m");
  require(sway_full_period > 0.0, o, "sway_full_period", sway_full_period, "must be positive");
  require(min_turn_radius >= 0.1, o, "min_turn_radius", min_turn_radius, "must be at least 0.1 m");
  require(max_rotation_rate > 0.0 && max_rotation_rate <= 1.5, o, "max_rotation_rate",
          max_rotation_rate, "must lie in (0, 1.5] rad/s");
  require(max_pivot >= 0.0 && max_pivot <= 1.0, o, "max_pivot", max_pivot, "must lie in [0, 1] m");
  require(joint_speed_fraction > 0.0 && joint_speed_fraction <= 2.0, o, "joint_speed_fraction",
          joint_speed_fraction, "must lie in (0, 2]");
  require(gravity > 0.0, o, "gravity", gravity, "must be positive");
}

void HeadParameters::validate() const {
  require(gain > 0.0, "HeadParameters", "gain", gain, "must be positive");
  require(max_rate > 0.0, "HeadParameters", "max_rate", max_rate, "must be positive");
}

void FallDetectorParameters::validate() const {
  const char* o = "FallDetectorParameters";
  require(filter_time_constant > 0.0, o, "filter_time_constant", filter_time_constant,
          "must be positive");
  require(fall_tilt > 0.0 && fall_tilt < 3.0, o, "fall_tilt", fall_tilt, "must lie in (0, 3) rad");
  require(upright_tilt > 0.0 && upright_tilt < fall_tilt, o, "upright_tilt", upright_tilt,
          "must lie in (0, fall_tilt)");
  require(persistence >= 0.0, o, "persistence", persistence, "must not be negative");
  require(min_norm >= 0.0, o, "min_norm", min_norm, "must not be negative");
}

}  // namespace qs::locomotion
