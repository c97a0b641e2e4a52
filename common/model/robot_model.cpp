#include "common/model/robot_model.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

#include "common/config/yaml_config.hpp"

namespace qs::model {

namespace {

using config::ConfigError;
using config::MapReader;

// Rotation about the trunk's y axis such that a positive angle swings a hanging paw
// toward +x (so about -y in the right-handed sense).
Eigen::Matrix3d pitch(double q) {
  return Eigen::AngleAxisd(-q, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

// Rotation about x such that a positive angle swings a hanging paw away from the midline.
Eigen::Matrix3d roll(int leg, double q) {
  return Eigen::AngleAxisd(is_left(leg) ? q : -q, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

[[noreturn]] void invalid(const std::string& file, const std::string& field, double value,
                          const std::string& what) {
  std::ostringstream m;
  m << file << ": " << field << " = " << value << ": " << what;
  throw ConfigError(m.str());
}

// A 3-vector written as [x, y, z].
Eigen::Vector3d vec3(const MapReader& r, const std::string& key, const Eigen::Vector3d& fallback,
                     double lo, double hi) {
  const YAML::Node n = r.node(key);
  if (!n.IsDefined()) return fallback;
  if (!n.IsSequence() || n.size() != 3) r.fail(key, "must be a list of 3 numbers [x, y, z]");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    try {
      v[i] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      r.fail(key, "must be a list of 3 numbers [x, y, z]");
    }
    if (!std::isfinite(v[i]) || v[i] < lo || v[i] > hi) {
      std::ostringstream m;
      m << "element " << i << " = " << n[i].Scalar() << " must lie in [" << lo << ", " << hi << "]";
      r.fail(key, m.str());
    }
  }
  return v;
}

JointLimits read_limits(const MapReader& parent, const std::string& key, const JointLimits& d) {
  if (!parent.has(key)) return d;
  const MapReader r = parent.map(key);
  r.allow_only({"lower", "upper", "max_torque", "max_speed"});
  JointLimits l;
  l.lower = r.number_in("lower", d.lower, -3.2, 3.2);
  l.upper = r.number_in("upper", d.upper, -3.2, 3.2);
  l.max_torque = r.number_in("max_torque", d.max_torque, 0.01, 100.0);
  l.max_speed = r.number_in("max_speed", d.max_speed, 0.1, 100.0);
  if (l.lower >= l.upper) r.fail("upper", "must be greater than lower");
  return l;
}

void check_limits(const std::string& file, const std::string& name, const JointLimits& l) {
  if (!(l.lower < l.upper)) invalid(file, name + ".lower", l.lower, "must be below upper");
  if (!(l.max_torque > 0)) invalid(file, name + ".max_torque", l.max_torque, "must be positive");
  if (!(l.max_speed > 0)) invalid(file, name + ".max_speed", l.max_speed, "must be positive");
}

}  // namespace

Eigen::Vector3d RobotModel::hip(int leg) const {
  return {is_front(leg) ? hip_x : -hip_x, is_left(leg) ? hip_y : -hip_y, hip_z};
}

Eigen::Isometry3d RobotModel::thigh_in_trunk(int leg, const Eigen::Vector3d& q) const {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.translation() = hip(leg);
  x.linear() = pitch(q[0]) * roll(leg, q[1]);
  return x;
}

Eigen::Isometry3d RobotModel::shin_in_trunk(int leg, const Eigen::Vector3d& q) const {
  Eigen::Isometry3d x = thigh_in_trunk(leg, q);
  x.translate(Eigen::Vector3d(0, 0, -thigh_length));
  x.rotate(pitch(q[2]));
  return x;
}

Eigen::Vector3d RobotModel::paw_position(int leg, const Eigen::Vector3d& q) const {
  return shin_in_trunk(leg, q) * Eigen::Vector3d(0, 0, -shin_length);
}

Eigen::Vector3d RobotModel::knee_position(int leg, const Eigen::Vector3d& q) const {
  return thigh_in_trunk(leg, q) * Eigen::Vector3d(0, 0, -thigh_length);
}

Eigen::Isometry3d RobotModel::head_in_trunk(double pan, double tilt) const {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.translate(neck_position);
  x.rotate(Eigen::AngleAxisd(pan, Eigen::Vector3d::UnitZ()));
  x.rotate(Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitY()));
  return x;
}

Eigen::Isometry3d RobotModel::camera_in_trunk(double pan, double tilt) const {
  Eigen::Isometry3d x = head_in_trunk(pan, tilt);
  x.translate(camera_offset);
  return x;
}

Eigen::Vector3d RobotModel::head_box_centre() const {
  return {camera_offset.x() - 0.5 * head_length, 0.0, 0.0};
}

double RobotModel::total_mass() const {
  return trunk_mass + head_mass + kLegs * (thigh_mass + shin_mass);
}

double RobotModel::stand_height() const {
  const Eigen::Vector3d q(stand_pose[0], stand_pose[1], stand_pose[2]);
  double lowest = 0.0;
  for (int leg = 0; leg < kLegs; ++leg) lowest = std::min(lowest, paw_position(leg, q).z());
  return paw_radius - lowest;
}

void RobotModel::validate(const std::string& file) const {
  const auto positive = [&](const char* field, double v) {
    if (!(v > 0) || !std::isfinite(v)) invalid(file, field, v, "must be positive");
  };
  positive("trunk.length", trunk_length);
  positive("trunk.width", trunk_width);
  positive("trunk.height", trunk_height);
  positive("trunk.mass", trunk_mass);
  positive("head.length", head_length);
  positive("head.width", head_width);
  positive("head.height", head_height);
  positive("head.mass", head_mass);
  positive("legs.thigh_length", thigh_length);
  positive("legs.shin_length", shin_length);
  positive("legs.limb_radius", limb_radius);
  positive("legs.paw_radius", paw_radius);
  positive("legs.thigh_mass", thigh_mass);
  positive("legs.shin_mass", shin_mass);
  positive("legs.hip_x", hip_x);
  positive("legs.hip_y", hip_y);
  positive("servo.gain", servo.gain);
  if (hip_x > 0.5 * trunk_length)
    invalid(file, "legs.hip_x", hip_x, "must not exceed trunk.length / 2");
  if (hip_y > 0.5 * trunk_width)
    invalid(file, "legs.hip_y", hip_y, "must not exceed trunk.width / 2");
  if (std::abs(hip_z) > 0.5 * trunk_height)
    invalid(file, "legs.hip_z", hip_z,
            "must lie within the trunk height (|hip_z| <= trunk.height / 2)");
  if (limb_radius * 2 >= thigh_length)
    invalid(file, "legs.limb_radius", limb_radius, "too thick for the thigh");
  if (paw_radius < limb_radius)
    invalid(file, "legs.paw_radius", paw_radius, "must be at least legs.limb_radius");
  check_limits(file, "head.pan", head_pan);
  check_limits(file, "head.tilt", head_tilt);
  static const char* names[kJointsPerLeg] = {"legs.rotator", "legs.elevator", "legs.knee"};
  for (int j = 0; j < kJointsPerLeg; ++j) {
    check_limits(file, names[j], leg_limits[j]);
    const double q = stand_pose[j];
    if (q < leg_limits[j].lower || q > leg_limits[j].upper)
      invalid(file, "legs.stand_pose[" + std::to_string(j) + "]", q,
              std::string("outside the limits of ") + names[j]);
  }
  if (head_pan.lower > 0 || head_pan.upper < 0)
    invalid(file, "head.pan.lower", head_pan.lower, "range must contain 0");
  if (head_tilt.lower > 0 || head_tilt.upper < 0)
    invalid(file, "head.tilt.lower", head_tilt.lower, "range must contain 0");
  // the stand pose must put the paws below the trunk
  const double h = stand_height();
  if (!(h > 0.5 * trunk_height + paw_radius))
    invalid(file, "legs.stand_pose[2]", stand_pose[2], "stand pose leaves the trunk on the ground");
}

RobotModel load_robot_model(const std::string& path) {
  const YAML::Node root = config::load_file(path);
  const MapReader top(root, path);
  top.allow_only({"name", "trunk", "head", "legs", "servo"});
  RobotModel m;
  m.name = top.text("name", m.name);
  if (top.has("trunk")) {
    const MapReader t = top.map("trunk");
    t.allow_only({"length", "width", "height", "mass"});
    m.trunk_length = t.number_in("length", m.trunk_length, 0.02, 1.0);
    m.trunk_width = t.number_in("width", m.trunk_width, 0.02, 1.0);
    m.trunk_height = t.number_in("height", m.trunk_height, 0.01, 1.0);
    m.trunk_mass = t.number_in("mass", m.trunk_mass, 0.01, 50.0);
  }
  if (top.has("head")) {
    const MapReader h = top.map("head");
    h.allow_only(
        {"neck_position", "length", "width", "height", "mass", "camera_offset", "pan", "tilt"});
    m.neck_position = vec3(h, "neck_position", m.neck_position, -1.0, 1.0);
    m.head_length = h.number_in("length", m.head_length, 0.005, 0.5);
    m.head_width = h.number_in("width", m.head_width, 0.005, 0.5);
    m.head_height = h.number_in("height", m.head_height, 0.005, 0.5);
    m.head_mass = h.number_in("mass", m.head_mass, 0.001, 10.0);
    m.camera_offset = vec3(h, "camera_offset", m.camera_offset, -0.5, 0.5);
    m.head_pan = read_limits(h, "pan", m.head_pan);
    m.head_tilt = read_limits(h, "tilt", m.head_tilt);
  }
  if (top.has("legs")) {
    const MapReader l = top.map("legs");
    l.allow_only({"hip_x", "hip_y", "hip_z", "thigh_length", "shin_length", "limb_radius",
                  "paw_radius", "thigh_mass", "shin_mass", "rotator", "elevator", "knee",
                  "stand_pose"});
    m.hip_x = l.number_in("hip_x", m.hip_x, 0.0, 0.5);
    m.hip_y = l.number_in("hip_y", m.hip_y, 0.0, 0.5);
    m.hip_z = l.number_in("hip_z", m.hip_z, -0.5, 0.5);
    m.thigh_length = l.number_in("thigh_length", m.thigh_length, 0.01, 0.5);
    m.shin_length = l.number_in("shin_length", m.shin_length, 0.01, 0.5);
    m.limb_radius = l.number_in("limb_radius", m.limb_radius, 0.001, 0.05);
    m.paw_radius = l.number_in("paw_radius", m.paw_radius, 0.001, 0.05);
    m.thigh_mass = l.number_in("thigh_mass", m.thigh_mass, 0.001, 5.0);
    m.shin_mass = l.number_in("shin_mass", m.shin_mass, 0.001, 5.0);
    m.leg_limits[0] = read_limits(l, "rotator", m.leg_limits[0]);
    m.leg_limits[1] = read_limits(l, "elevator", m.leg_limits[1]);
    m.leg_limits[2] = read_limits(l, "knee", m.leg_limits[2]);
    const Eigen::Vector3d d(m.stand_pose[0], m.stand_pose[1], m.stand_pose[2]);
    const Eigen::Vector3d s = vec3(l, "stand_pose", d, -3.2, 3.2);
    for (int j = 0; j < kJointsPerLeg; ++j) {
      if (s[j] < m.leg_limits[j].lower || s[j] > m.leg_limits[j].upper) {
        std::ostringstream w;
        w << "element " << j << " = " << s[j] << " lies outside the joint limits ["
          << m.leg_limits[j].lower << ", " << m.leg_limits[j].upper << "]";
        l.fail("stand_pose", w.str());
      }
      m.stand_pose[j] = s[j];
    }
  }
  if (top.has("servo")) {
    const MapReader s = top.map("servo");
    s.allow_only({"gain"});
    m.servo.gain = s.number_in("gain", m.servo.gain, 0.1, 1000.0);
  }
  m.validate(path);
  return m;
}

}  // namespace qs::model
