#include "common/model/robot_model.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

#include "common/config/schema.hpp"

namespace qs::model {

namespace {

using config::ConfigError;
using config::MapReader;
using config::Schema;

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

const Schema<JointLimits>& limits_schema() {
  static const Schema<JointLimits> s = [] {
    Schema<JointLimits> l("a joint's range and servo limits");
    l.number("lower", &JointLimits::lower, "rad", -3.2, 3.2, "lowest angle")
        .number("upper", &JointLimits::upper, "rad", -3.2, 3.2, "highest angle (> lower)")
        .number("max_torque", &JointLimits::max_torque, "N m", 0.01, 100.0, "servo torque limit")
        .number("max_speed", &JointLimits::max_speed, "rad/s", 0.1, 100.0, "servo speed limit");
    l.after_load([](const MapReader& r, JointLimits& j) {
      if (j.lower >= j.upper) r.fail("upper", "must be greater than lower");
    });
    return l;
  }();
  return s;
}

const Schema<Servo>& servo_schema() {
  static const Schema<Servo> s = [] {
    Schema<Servo> v("the joint servos");
    v.number("gain", &Servo::gain, "1/s", 0.1, 1000.0,
             "commanded joint speed = gain * (target - angle), clamped to max_speed");
    return v;
  }();
  return s;
}

// The stand pose inside the joint limits, read after the limits of the same map.
void check_stand_pose(const MapReader& l, const RobotModel& m) {
  for (int j = 0; j < kJointsPerLeg; ++j) {
    const double q = m.stand_pose[static_cast<size_t>(j)];
    const JointLimits& lim = m.leg_limits[static_cast<size_t>(j)];
    if (q < lim.lower || q > lim.upper) {
      std::ostringstream w;
      w << "element " << j << " = " << q << " lies outside the joint limits [" << lim.lower << ", "
        << lim.upper << "]";
      l.fail("stand_pose", w.str());
    }
  }
}

Schema<RobotModel> legs_schema() {
  using M = RobotModel;
  Schema<M> l("the four legs (all alike, mirrored)");
  l.number("hip_x", &M::hip_x, "m", 0.0, 0.5, "|x| of the hips in the trunk frame")
      .number("hip_y", &M::hip_y, "m", 0.0, 0.5, "|y| of the hips")
      .number("hip_z", &M::hip_z, "m", -0.5, 0.5, "z of the hips")
      .number("thigh_length", &M::thigh_length, "m", 0.01, 0.5, "hip to knee")
      .number("shin_length", &M::shin_length, "m", 0.01, 0.5, "knee to the paw sphere's centre")
      .number("limb_radius", &M::limb_radius, "m", 0.001, 0.05, "capsule radius of thigh and shin")
      .number("paw_radius", &M::paw_radius, "m", 0.001, 0.05, "paw sphere")
      .number("thigh_mass", &M::thigh_mass, "kg", 0.001, 5.0, "")
      .number("shin_mass", &M::shin_mass, "kg", 0.001, 5.0, "paw included");
  const char* joints[kJointsPerLeg] = {"rotator", "elevator", "knee"};
  for (size_t j = 0; j < kJointsPerLeg; ++j)
    l.section<JointLimits>(
        joints[j], [j](M& m) -> JointLimits& { return m.leg_limits[j]; }, limits_schema());
  l.numbers("stand_pose", &M::stand_pose, kJointsPerLeg, "rad", -3.2, 3.2,
            "rotator, elevator, knee; the same for every leg");
  l.after_load(check_stand_pose);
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

const Schema<RobotModel>& robot_schema() {
  using M = RobotModel;
  static const Schema<M> schema = [] {
    Schema<M> trunk("the trunk box"), head("the head box, its camera and its two joints");
    trunk.number("length", &M::trunk_length, "m", 0.02, 1.0, "along x")
        .number("width", &M::trunk_width, "m", 0.02, 1.0, "along y")
        .number("height", &M::trunk_height, "m", 0.01, 1.0, "along z")
        .number("mass", &M::trunk_mass, "kg", 0.01, 50.0, "");
    head.numbers("neck_position", &M::neck_position, 3, "m", -1.0, 1.0,
                 "trunk frame; the pan and tilt axes meet here")
        .number("length", &M::head_length, "m", 0.005, 0.5, "along the head's x")
        .number("width", &M::head_width, "m", 0.005, 0.5, "along the head's y")
        .number("height", &M::head_height, "m", 0.005, 0.5, "along the head's z")
        .number("mass", &M::head_mass, "kg", 0.001, 10.0, "")
        .numbers("camera_offset", &M::camera_offset, 3, "m", -0.5, 0.5,
                 "camera position in the head frame")
        .section("pan", &M::head_pan, limits_schema())
        .section("tilt", &M::head_tilt, limits_schema());
    Schema<M> s("a robot file");
    s.text("name", &M::name, "identifier used in logs")
        .section("trunk", trunk)
        .section("head", head)
        .section("legs", legs_schema())
        .section("servo", &M::servo, servo_schema());
    return s;
  }();
  return schema;
}

RobotModel load_robot_model(const std::string& path) {
  const MapReader top(config::load_file(path), path);
  RobotModel m;
  robot_schema().load(top, m);
  m.validate(path);
  return m;
}

}  // namespace qs::model
