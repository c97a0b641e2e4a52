#include "sim/physics/physics_world.hpp"

#include <ode/ode.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "common/util/check.hpp"

static_assert(sizeof(dReal) == sizeof(double),
              "quadsoccer expects ODE built with double precision");

namespace qs::physics {

namespace {

using Clock = std::chrono::steady_clock;

std::uint64_t ns_between(Clock::time_point a, Clock::time_point b) {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(b - a).count());
}

// What a geom belongs to, packed into its user-data word (an integer, never a pointer, so
// nothing depends on addresses).
enum class Kind : unsigned { kGround = 1, kWall = 2, kBall = 3, kRobot = 4 };
enum class Part : unsigned { kNone = 0, kTrunk, kHead, kThigh, kShin, kPaw };

struct Tag {
  Kind kind = Kind::kGround;
  Part part = Part::kNone;
  int leg = 0;
  int robot = -1;
};

void* encode(const Tag& t) {
  const std::uintptr_t v =
      static_cast<std::uintptr_t>(t.kind) | static_cast<std::uintptr_t>(t.part) << 4 |
      static_cast<std::uintptr_t>(t.leg) << 8 | static_cast<std::uintptr_t>(t.robot + 1) << 12;
  return reinterpret_cast<void*>(v);
}

Tag decode(dGeomID g) {
  const auto v = reinterpret_cast<std::uintptr_t>(dGeomGetData(g));
  Tag t;
  t.kind = static_cast<Kind>(v & 0xf);
  t.part = static_cast<Part>((v >> 4) & 0xf);
  t.leg = static_cast<int>((v >> 8) & 0xf);
  t.robot = static_cast<int>(v >> 12) - 1;
  return t;
}

// collision categories: static geoms never test against each other
constexpr unsigned long kCategoryStatic = 1;
constexpr unsigned long kCategoryMoving = 2;

// ODE's non-fatal messages (e.g. "LCP internal error" on a degenerate contact set) are
// counted, and only the first one is printed
std::atomic<std::uint64_t> g_ode_messages{0};

void count_ode_message(int num, const char* msg, va_list ap) {
  if (g_ode_messages.fetch_add(1) == 0) {
    char text[512];
    std::vsnprintf(text, sizeof text, msg, ap);
    spdlog::warn("ODE message {} (further ones are only counted): {}", num, text);
  }
}

void init_ode() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetMessageHandler(&count_ode_message);
  });
  thread_local bool thread_ready = false;
  if (!thread_ready) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    thread_ready = true;
  }
}

Eigen::Vector3d vec(const dReal* v) { return {v[0], v[1], v[2]}; }

Eigen::Matrix3d rotation(const dReal* r) {
  // ODE stores a 3x4 row-major matrix
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = r[4 * i + j];
  return m;
}

void set_rotation(dBodyID b, const Eigen::Matrix3d& m) {
  dMatrix3 r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[4 * i + j] = m(i, j);
    r[4 * i + 3] = 0;
  }
  dBodySetRotation(b, r);
}

void set_pose(dBodyID b, const Eigen::Isometry3d& x) {
  dBodySetPosition(b, x.translation().x(), x.translation().y(), x.translation().z());
  set_rotation(b, x.linear());
}

Pose3 body_pose(dBodyID b) {
  Pose3 p;
  p.position = vec(dBodyGetPosition(b));
  const dReal* q = dBodyGetQuaternion(b);
  p.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  return p;
}

bool body_finite(dBodyID b) {
  const dReal* arrays[] = {dBodyGetPosition(b), dBodyGetLinearVel(b), dBodyGetAngularVel(b)};
  for (const dReal* a : arrays)
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(a[i])) return false;
  const dReal* q = dBodyGetQuaternion(b);
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(q[i])) return false;
  return true;
}

void zero_velocity(dBodyID b) {
  dBodySetLinearVel(b, 0, 0, 0);
  dBodySetAngularVel(b, 0, 0, 0);
  dBodySetForce(b, 0, 0, 0);
  dBodySetTorque(b, 0, 0, 0);
}

double clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

// FNV-1a, 64 bit
struct Fnv {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= c[i];
      h *= 0x100000001b3ull;
    }
  }
  void real(double v) { bytes(&v, sizeof v); }
  void reals(const dReal* v, int n) {
    for (int i = 0; i < n; ++i) real(v[i]);
  }
  void u64(std::uint64_t v) { bytes(&v, sizeof v); }
};

std::string describe(const char* field, double value, const char* constraint) {
  std::ostringstream m;
  m << "PhysicsOptions." << field << " = " << value << ": " << constraint;
  return m.str();
}

}  // namespace

void PhysicsOptions::validate() const {
  const auto need = [](bool ok, const char* field, double value, const char* constraint) {
    if (!ok) throw std::invalid_argument(describe(field, value, constraint));
  };
  need(step > 0 && step <= 0.02, "step", step, "must lie in (0, 0.02] s");
  need(gravity >= 0 && gravity < 100, "gravity", gravity, "must lie in [0, 100) m/s^2");
  need(erp > 0 && erp <= 1, "erp", erp, "must lie in (0, 1]");
  need(cfm >= 0 && cfm < 1, "cfm", cfm, "must lie in [0, 1)");
  need(contact_erp > 0 && contact_erp <= 1, "contact_erp", contact_erp, "must lie in (0, 1]");
  need(contact_cfm >= 0 && contact_cfm < 1, "contact_cfm", contact_cfm, "must lie in [0, 1)");
  need(surface_layer >= 0 && surface_layer < 0.01, "surface_layer", surface_layer,
       "must lie in [0, 0.01) m");
  need(max_correcting_speed > 0, "max_correcting_speed", max_correcting_speed, "must be positive");
  need(robot_friction >= 0, "robot_friction", robot_friction, "must be >= 0");
  need(ball_robot_friction >= 0, "ball_robot_friction", ball_robot_friction, "must be >= 0");
  need(ball_wall_friction >= 0, "ball_wall_friction", ball_wall_friction, "must be >= 0");
  need(bounce_min_speed >= 0, "bounce_min_speed", bounce_min_speed, "must be >= 0");
  need(max_contacts >= 1 && max_contacts <= 16, "max_contacts", max_contacts,
       "must lie in [1, 16]");
  need(fallen_tilt > 0 && fallen_tilt < M_PI, "fallen_tilt", fallen_tilt,
       "must lie in (0, pi) rad");
  need(island_threads >= 1 && island_threads <= 16, "island_threads", island_threads,
       "must lie in [1, 16]");
}

Eigen::Isometry3d Pose3::isometry() const {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.translation() = position;
  x.linear() = orientation.normalized().toRotationMatrix();
  return x;
}

struct PhysicsWorld::Impl {
  struct Robot {
    RobotKey key;
    dSpaceID space = nullptr;
    dBodyID trunk = nullptr;
    std::array<dBodyID, kLegs> thigh{}, shin{};
    std::array<dJointID, kLegs> shoulder{}, knee{};  // universal (rotator, elevator), hinge
    dGeomID head_geom = nullptr;
    std::array<double, kLegJoints> target{};
    double pan = 0, tilt = 0, pan_rate = 0, tilt_rate = 0, pan_target = 0, tilt_target = 0;
    bool limp = false;
    bool enabled = true;
    Eigen::Vector3d velocity_before = Eigen::Vector3d::Zero();  // trunk COM, field frame
    Eigen::Vector3d accelerometer = Eigen::Vector3d::Zero();
    std::array<bool, kLegs> paw_contact{};
    Eigen::Vector3d pending_impulse = Eigen::Vector3d::Zero();
    Pose2 last_good;
  };

  model::FieldModel field;
  model::RobotModel rmodel;
  PhysicsOptions opt;
  dWorldID world = nullptr;
  dThreadingImplementationID threading = nullptr;  // island_threads > 1
  dThreadingThreadPoolID pool = nullptr;
  dSpaceID space = nullptr;
  dJointGroupID contacts = nullptr;
  dBodyID ball = nullptr;
  bool ball_on_ground = false;
  std::vector<Robot> robots;
  std::vector<char> touched;  // per robot, this step
  std::vector<int> touches;
  Eigen::Vector3d com_in_trunk = Eigen::Vector3d::Zero();  // trunk body origin in the trunk frame
  std::uint64_t steps = 0;
  PhysicsTiming timing;
  Anomalies anomalies;
  std::vector<dContact> contact_buffer;

  Impl(const model::FieldModel& f, const model::RobotModel& r, const PhysicsOptions& o)
      : field(f), rmodel(r), opt(o) {
    opt.validate();
    field.validate(field.file.empty() ? "field" : field.file);
    rmodel.validate("robot model");
    init_ode();
    world = dWorldCreate();
    dWorldSetGravity(world, 0, 0, -opt.gravity);
    dWorldSetERP(world, opt.erp);
    dWorldSetCFM(world, opt.cfm);
    dWorldSetContactSurfaceLayer(world, opt.surface_layer);
    dWorldSetContactMaxCorrectingVel(world, opt.max_correcting_speed);
    dWorldSetAutoDisableFlag(world, 0);
    space = dSimpleSpaceCreate(nullptr);
    contacts = dJointGroupCreate(0);
    contact_buffer.resize(static_cast<std::size_t>(opt.max_contacts));
    build_field();
    build_ball();
    start_island_threads();
  }

  // ODE's built-in thread pool steps the islands; without it (an ODE built without its
  // threading implementation) the caller steps them all, with the same result.
  void start_island_threads() {
    if (opt.island_threads <= 1) return;
    threading = dThreadingAllocateMultiThreadedImplementation();
    if (!threading) return;
    pool = dThreadingAllocateThreadPool(static_cast<unsigned>(opt.island_threads - 1), 0,
                                        dAllocateFlagBasicData, nullptr);
    if (!pool) {
      dThreadingFreeImplementation(threading);
      threading = nullptr;
      return;
    }
    dThreadingThreadPoolServeMultiThreadedImplementation(pool, threading);
    dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading),
                                         threading);
    dWorldSetStepIslandsProcessingMaxThreadCount(world, static_cast<unsigned>(opt.island_threads));
  }

  ~Impl() {
    if (threading) {
      dThreadingImplementationShutdownProcessing(threading);
      dThreadingFreeThreadPool(pool);
      dWorldSetStepThreadingImplementation(world, nullptr, nullptr);
      dThreadingFreeImplementation(threading);
    }
    dJointGroupDestroy(contacts);
    dSpaceDestroy(space);  // cleanup mode: destroys the robot spaces and every geom
    dWorldDestroy(world);
  }

  Robot& at(int i) {
    if (i < 0 || i >= static_cast<int>(robots.size()))
      throw std::out_of_range("robot index " + std::to_string(i) + " out of range (" +
                              std::to_string(robots.size()) + " robots)");
    return robots[static_cast<std::size_t>(i)];
  }
  const Robot& at(int i) const { return const_cast<Impl*>(this)->at(i); }

  dGeomID static_box(const Eigen::Vector3d& centre, const Eigen::Vector3d& size) {
    dGeomID g = dCreateBox(space, size.x(), size.y(), size.z());
    dGeomSetPosition(g, centre.x(), centre.y(), centre.z());
    dGeomSetData(g, encode(Tag{Kind::kWall}));
    dGeomSetCategoryBits(g, kCategoryStatic);
    dGeomSetCollideBits(g, kCategoryMoving);
    return g;
  }

  // carpet plane, walls with gaps for the goal mouths, goal boxes (back and side walls)
  void build_field() {
    dGeomID ground = dCreatePlane(space, 0, 0, 1, 0);
    dGeomSetData(ground, encode(Tag{Kind::kGround}));
    dGeomSetCategoryBits(ground, kCategoryStatic);
    dGeomSetCollideBits(ground, kCategoryMoving);
    const double L = field.length, W = field.width, t = field.wall_thickness, h = field.wall_height;
    const double gw = field.goal_width, gd = field.goal_depth, gh = field.goal_height;
    for (int s : {-1, 1}) {
      // long walls, covering the corners
      static_box({0, s * (0.5 * W + 0.5 * t), 0.5 * h}, {L + 2 * t, t, h});
      // short walls either side of the goal mouth
      const double seg = 0.5 * (W - gw);
      for (int side : {-1, 1})
        static_box({s * (0.5 * L + 0.5 * t), side * (0.5 * gw + 0.5 * seg), 0.5 * h}, {t, seg, h});
      // goal: back wall and two side walls behind the goal line
      static_box({s * (0.5 * L + gd + 0.5 * t), 0, 0.5 * gh}, {t, gw + 2 * t, gh});
      for (int side : {-1, 1})
        static_box({s * (0.5 * L + 0.5 * gd), side * (0.5 * gw + 0.5 * t), 0.5 * gh}, {gd, t, gh});
    }
  }

  void build_ball() {
    ball = dBodyCreate(world);
    dMass m;
    dMassSetSphereTotal(&m, field.ball.mass, field.ball.radius);
    dBodySetMass(ball, &m);
    dGeomID g = dCreateSphere(space, field.ball.radius);
    dGeomSetBody(g, ball);
    dGeomSetData(g, encode(Tag{Kind::kBall}));
    dGeomSetCategoryBits(g, kCategoryMoving);
    dGeomSetCollideBits(g, kCategoryStatic | kCategoryMoving);
    dBodySetPosition(ball, 0, 0, field.ball.radius);
  }

  static dGeomID robot_geom(dGeomID g, dBodyID b, int robot, Part part, int leg) {
    dGeomSetBody(g, b);
    dGeomSetData(g, encode(Tag{Kind::kRobot, part, leg, robot}));
    dGeomSetCategoryBits(g, kCategoryMoving);
    dGeomSetCollideBits(g, kCategoryStatic | kCategoryMoving);
    return g;
  }

  Eigen::Isometry3d trunk_frame(const Pose2& p) const {
    Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
    x.translation() = Eigen::Vector3d(p.x, p.y, rmodel.stand_height());
    x.linear() = Eigen::AngleAxisd(p.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return x;
  }

  static Eigen::Vector3d leg_q(const std::array<double, kLegJoints>& q, int leg) {
    return {q[3 * leg], q[3 * leg + 1], q[3 * leg + 2]};
  }

  // Sets every body of robot i to the configuration (X_FieldTrunk, q), at rest.
  void set_configuration(Robot& r, const Eigen::Isometry3d& X_FT,
                         const std::array<double, kLegJoints>& q) {
    Eigen::Isometry3d trunk = X_FT;
    trunk.translate(com_in_trunk);
    set_pose(r.trunk, trunk);
    zero_velocity(r.trunk);
    for (int leg = 0; leg < kLegs; ++leg) {
      const Eigen::Vector3d ql = leg_q(q, leg);
      Eigen::Isometry3d thigh = X_FT * rmodel.thigh_in_trunk(leg, ql);
      thigh.translate(Eigen::Vector3d(0, 0, -0.5 * rmodel.thigh_length));
      Eigen::Isometry3d shin = X_FT * rmodel.shin_in_trunk(leg, ql);
      shin.translate(Eigen::Vector3d(0, 0, -0.5 * rmodel.shin_length));
      set_pose(r.thigh[leg], thigh);
      set_pose(r.shin[leg], shin);
      zero_velocity(r.thigh[leg]);
      zero_velocity(r.shin[leg]);
    }
    r.velocity_before = Eigen::Vector3d::Zero();
    r.accelerometer = X_FT.linear().transpose() * Eigen::Vector3d(0, 0, opt.gravity);
  }

  std::array<double, kLegJoints> stand_pose() const {
    std::array<double, kLegJoints> q{};
    for (int i = 0; i < kLegJoints; ++i) q[i] = rmodel.stand_pose[i % 3];
    return q;
  }

  std::array<double, kLegJoints> clamp_to_limits(const std::array<double, kLegJoints>& q) const {
    std::array<double, kLegJoints> out{};
    for (int i = 0; i < kLegJoints; ++i) {
      const auto& l = rmodel.leg_limits[i % 3];
      out[i] = clamp(q[i], l.lower, l.upper);
    }
    return out;
  }

  int add_robot(const RobotKey& key, const Pose2& start) {
    for (const Robot& r : robots)
      if (r.key == key) throw std::invalid_argument("robot " + key.name() + " added twice");
    if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.theta))
      throw std::invalid_argument("robot " + key.name() + ": start pose is not finite");
    const int index = static_cast<int>(robots.size());
    Robot r;
    r.key = key;
    r.space = dSimpleSpaceCreate(space);
    dSpaceSetCleanup(r.space, 1);
    dGeomSetCategoryBits(reinterpret_cast<dGeomID>(r.space), kCategoryMoving);
    dGeomSetCollideBits(reinterpret_cast<dGeomID>(r.space), kCategoryStatic | kCategoryMoving);

    // trunk: box plus the head box, one body whose origin is the joint centre of mass
    dMass mt, mh;
    dMassSetBoxTotal(&mt, rmodel.trunk_mass, rmodel.trunk_length, rmodel.trunk_width,
                     rmodel.trunk_height);
    dMassSetBoxTotal(&mh, rmodel.head_mass, rmodel.head_length, rmodel.head_width,
                     rmodel.head_height);
    const Eigen::Vector3d head_centre = rmodel.head_in_trunk(0, 0) * rmodel.head_box_centre();
    dMassTranslate(&mh, head_centre.x(), head_centre.y(), head_centre.z());
    dMassAdd(&mt, &mh);
    com_in_trunk = Eigen::Vector3d(mt.c[0], mt.c[1], mt.c[2]);
    dMassTranslate(&mt, -mt.c[0], -mt.c[1], -mt.c[2]);
    r.trunk = dBodyCreate(world);
    dBodySetMass(r.trunk, &mt);
    dGeomID tg = robot_geom(
        dCreateBox(r.space, rmodel.trunk_length, rmodel.trunk_width, rmodel.trunk_height), r.trunk,
        index, Part::kTrunk, 0);
    dGeomSetOffsetPosition(tg, -com_in_trunk.x(), -com_in_trunk.y(), -com_in_trunk.z());
    r.head_geom =
        robot_geom(dCreateBox(r.space, rmodel.head_length, rmodel.head_width, rmodel.head_height),
                   r.trunk, index, Part::kHead, 0);

    // legs: capsules spanning hip-knee and knee-paw; the shin carries the paw sphere
    const double rad = rmodel.limb_radius;
    for (int leg = 0; leg < kLegs; ++leg) {
      dMass m;
      r.thigh[leg] = dBodyCreate(world);
      const double thigh_cyl = std::max(rmodel.thigh_length - 2 * rad, 1e-4);
      dMassSetCapsuleTotal(&m, rmodel.thigh_mass, 3, rad, thigh_cyl);
      dBodySetMass(r.thigh[leg], &m);
      robot_geom(dCreateCapsule(r.space, rad, thigh_cyl), r.thigh[leg], index, Part::kThigh, leg);
      r.shin[leg] = dBodyCreate(world);
      const double shin_cyl = std::max(rmodel.shin_length - 2 * rad, 1e-4);
      dMassSetCapsuleTotal(&m, rmodel.shin_mass, 3, rad, shin_cyl);
      dBodySetMass(r.shin[leg], &m);
      robot_geom(dCreateCapsule(r.space, rad, shin_cyl), r.shin[leg], index, Part::kShin, leg);
      dGeomID paw = robot_geom(dCreateSphere(r.space, rmodel.paw_radius), r.shin[leg], index,
                               Part::kPaw, leg);
      dGeomSetOffsetPosition(paw, 0, 0, -0.5 * rmodel.shin_length);
    }

    // joints are created with all angles zero so that ODE's angle readings are the model's
    const Eigen::Isometry3d X_FT = trunk_frame(start);
    set_configuration(r, X_FT, std::array<double, kLegJoints>{});
    const Eigen::Matrix3d R = X_FT.linear();
    for (int leg = 0; leg < kLegs; ++leg) {
      const Eigen::Vector3d hip = X_FT * rmodel.hip(leg);
      const Eigen::Vector3d knee = X_FT * rmodel.knee_position(leg, Eigen::Vector3d::Zero());
      // ODE reads a joint angle as body1's rotation relative to body2, so the axes point the
      // opposite way of the model's positive rotations (paw forward, paw outward)
      const Eigen::Vector3d pitch_axis = R * Eigen::Vector3d::UnitY();
      const Eigen::Vector3d roll_axis =
          R * (model::is_left(leg) ? -1.0 : 1.0) * Eigen::Vector3d::UnitX();
      dJointID u = dJointCreateUniversal(world, nullptr);
      dJointAttach(u, r.trunk, r.thigh[leg]);
      dJointSetUniversalAnchor(u, hip.x(), hip.y(), hip.z());
      // ODE checks each new axis against the other one: go through a third, perpendicular
      // axis so that the two are never parallel on the way
      const Eigen::Vector3d spare = R * Eigen::Vector3d::UnitZ();
      dJointSetUniversalAxis1(u, spare.x(), spare.y(), spare.z());
      dJointSetUniversalAxis2(u, roll_axis.x(), roll_axis.y(), roll_axis.z());
      dJointSetUniversalAxis1(u, pitch_axis.x(), pitch_axis.y(), pitch_axis.z());
      dJointSetUniversalParam(u, dParamLoStop, rmodel.leg_limits[0].lower);
      dJointSetUniversalParam(u, dParamHiStop, rmodel.leg_limits[0].upper);
      dJointSetUniversalParam(u, dParamLoStop2, rmodel.leg_limits[1].lower);
      dJointSetUniversalParam(u, dParamHiStop2, rmodel.leg_limits[1].upper);
      r.shoulder[leg] = u;
      dJointID k = dJointCreateHinge(world, nullptr);
      dJointAttach(k, r.thigh[leg], r.shin[leg]);
      dJointSetHingeAnchor(k, knee.x(), knee.y(), knee.z());
      dJointSetHingeAxis(k, pitch_axis.x(), pitch_axis.y(), pitch_axis.z());
      dJointSetHingeParam(k, dParamLoStop, rmodel.leg_limits[2].lower);
      dJointSetHingeParam(k, dParamHiStop, rmodel.leg_limits[2].upper);
      r.knee[leg] = k;
    }
    robots.push_back(r);
    touched.push_back(0);
    reset_robot(index, start);
    return index;
  }

  void place(int i, const Eigen::Isometry3d& X_FT, const std::array<double, kLegJoints>& q,
             double pan, double tilt) {
    Robot& r = at(i);
    const auto qc = clamp_to_limits(q);
    set_configuration(r, X_FT, qc);
    r.target = qc;
    r.pan = r.pan_target = clamp(pan, rmodel.head_pan.lower, rmodel.head_pan.upper);
    r.tilt = r.tilt_target = clamp(tilt, rmodel.head_tilt.lower, rmodel.head_tilt.upper);
    r.pan_rate = r.tilt_rate = 0;
    r.pending_impulse.setZero();
    r.paw_contact = {};
    r.limp = false;
    set_enabled(i, true);
    update_head_geom(r);
    const Eigen::Vector3d fwd = X_FT.linear().col(0);
    r.last_good =
        Pose2{X_FT.translation().x(), X_FT.translation().y(), std::atan2(fwd.y(), fwd.x())};
  }

  void reset_robot(int i, const Pose2& p) { place(i, trunk_frame(p), stand_pose(), 0, 0); }

  void set_enabled(int i, bool on) {
    Robot& r = at(i);
    r.enabled = on;
    auto each = [&](auto f) {
      f(r.trunk);
      for (int leg = 0; leg < kLegs; ++leg) {
        f(r.thigh[leg]);
        f(r.shin[leg]);
      }
    };
    if (on) {
      each([](dBodyID b) { dBodyEnable(b); });
      dGeomEnable(reinterpret_cast<dGeomID>(r.space));
    } else {
      each([](dBodyID b) {
        zero_velocity(b);
        dBodyDisable(b);
      });
      dGeomDisable(reinterpret_cast<dGeomID>(r.space));
    }
  }

  void update_head_geom(Robot& r) {
    const Eigen::Isometry3d X_TH = rmodel.head_in_trunk(r.pan, r.tilt);
    const Eigen::Vector3d c = X_TH * rmodel.head_box_centre() - com_in_trunk;
    dGeomSetOffsetPosition(r.head_geom, c.x(), c.y(), c.z());
    dMatrix3 m;
    const Eigen::Matrix3d R = X_TH.linear();
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) m[4 * a + b] = R(a, b);
      m[4 * a + 3] = 0;
    }
    dGeomSetOffsetRotation(r.head_geom, m);
  }

  // contact surface for a pair of geoms
  dSurfaceParameters surface(const Tag& a, const Tag& b) const {
    dSurfaceParameters s;
    std::memset(&s, 0, sizeof s);
    s.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    s.soft_erp = opt.contact_erp;
    s.soft_cfm = opt.contact_cfm;
    const bool ball = a.kind == Kind::kBall || b.kind == Kind::kBall;
    const bool ground = a.kind == Kind::kGround || b.kind == Kind::kGround;
    const bool wall = a.kind == Kind::kWall || b.kind == Kind::kWall;
    if (ground) {
      s.mu = field.carpet_friction;
    } else if (ball) {
      // restitution only where the ball meets a wall or a robot (bounce makes the step dearer)
      s.mu = wall ? opt.ball_wall_friction : opt.ball_robot_friction;
      s.mode |= dContactBounce;
      s.bounce = field.ball.restitution;
      s.bounce_vel = opt.bounce_min_speed;
    } else {
      s.mu = opt.robot_friction;
    }
    return s;
  }

  static void near_callback(void* data, dGeomID o1, dGeomID o2) {
    static_cast<Impl*>(data)->near(o1, o2);
  }

  void near(dGeomID o1, dGeomID o2) {
    // a robot's own geoms share its space, which is never collided with itself
    if (dGeomIsSpace(o1) || dGeomIsSpace(o2)) {
      dSpaceCollide2(o1, o2, this, &near_callback);
      return;
    }
    const Tag a = decode(o1), b = decode(o2);
    if (a.kind == Kind::kRobot && b.kind == Kind::kRobot && a.robot == b.robot) return;
    const int n = dCollide(o1, o2, opt.max_contacts, &contact_buffer[0].geom, sizeof(dContact));
    if (n <= 0) return;
    const dSurfaceParameters s = surface(a, b);
    dBodyID b1 = dGeomGetBody(o1), b2 = dGeomGetBody(o2);
    for (int k = 0; k < n; ++k) {
      dContact& c = contact_buffer[static_cast<std::size_t>(k)];
      c.surface = s;
      dJointID j = dJointCreateContact(world, contacts, &c);
      dJointAttach(j, b1, b2);
    }
    for (const Tag* t : {&a, &b}) {
      const Tag& other = t == &a ? b : a;
      if (t->kind == Kind::kRobot && t->part == Part::kPaw && other.kind == Kind::kGround)
        robots[static_cast<std::size_t>(t->robot)].paw_contact[t->leg] = true;
      if (t->kind == Kind::kRobot && other.kind == Kind::kBall)
        touched[static_cast<std::size_t>(t->robot)] = 1;
      if (t->kind == Kind::kBall && other.kind == Kind::kGround) ball_on_ground = true;
    }
  }

  void drive_servos(Robot& r) {
    const double dt = opt.step;
    for (int leg = 0; leg < kLegs; ++leg) {
      const auto speed = [&](int j, double angle) {
        const auto& l = rmodel.leg_limits[j];
        return clamp(rmodel.servo.gain * (r.target[3 * leg + j] - angle), -l.max_speed,
                     l.max_speed);
      };
      const auto fmax = [&](int j) { return r.limp ? 0.0 : rmodel.leg_limits[j].max_torque; };
      dReal a1 = 0, a2 = 0;
      dJointGetUniversalAngles(r.shoulder[leg], &a1, &a2);
      dJointSetUniversalParam(r.shoulder[leg], dParamVel, speed(0, a1));
      dJointSetUniversalParam(r.shoulder[leg], dParamFMax, fmax(0));
      dJointSetUniversalParam(r.shoulder[leg], dParamVel2, speed(1, a2));
      dJointSetUniversalParam(r.shoulder[leg], dParamFMax2, fmax(1));
      dJointSetHingeParam(r.knee[leg], dParamVel, speed(2, dJointGetHingeAngle(r.knee[leg])));
      dJointSetHingeParam(r.knee[leg], dParamFMax, fmax(2));
    }
    // head: a kinematic servo of the same law (limp heads stay where they are)
    if (!r.limp) {
      const auto move = [&](double& angle, double& rate, double target,
                            const model::JointLimits& l) {
        rate = clamp(rmodel.servo.gain * (target - angle), -l.max_speed, l.max_speed);
        angle = clamp(angle + rate * dt, l.lower, l.upper);
      };
      move(r.pan, r.pan_rate, r.pan_target, rmodel.head_pan);
      move(r.tilt, r.tilt_rate, r.tilt_target, rmodel.head_tilt);
    } else {
      r.pan_rate = r.tilt_rate = 0;
    }
    update_head_geom(r);
  }

  // rolling resistance: the carpet decelerates a rolling ball by rolling_friction * g; a
  // matching torque keeps a rolling ball rolling so the contact friction has nothing to do
  void ball_forces() {
    if (!ball_on_ground) return;
    const double r = field.ball.radius, m = field.ball.mass;
    const Eigen::Vector3d v = vec(dBodyGetLinearVel(ball));
    const Eigen::Vector3d vh(v.x(), v.y(), 0);
    const double speed = vh.norm();
    dMass mass;
    dBodyGetMass(ball, &mass);
    const double inertia = mass.I[0];
    if (speed > 1e-9) {
      const double decel = std::min(field.ball.rolling_friction * opt.gravity, speed / opt.step);
      const Eigen::Vector3d a = -decel * vh / speed;
      const Eigen::Vector3d alpha = Eigen::Vector3d::UnitZ().cross(a) / r;
      dBodyAddForce(ball, m * a.x(), m * a.y(), 0);
      dBodyAddTorque(ball, inertia * alpha.x(), inertia * alpha.y(), 0);
    }
    // spin about the vertical is braked at the same rate
    const double wz = dBodyGetAngularVel(ball)[2];
    if (wz != 0) {
      const double brake =
          std::min(field.ball.rolling_friction * opt.gravity / r, std::abs(wz) / opt.step);
      dBodyAddTorque(ball, 0, 0, -std::copysign(inertia * brake, wz));
    }
  }

  bool robot_finite(const Robot& r) const {
    if (!body_finite(r.trunk)) return false;
    for (int leg = 0; leg < kLegs; ++leg)
      if (!body_finite(r.thigh[leg]) || !body_finite(r.shin[leg])) return false;
    return true;
  }

  void step() {
    init_ode();
    const auto t0 = Clock::now();
    for (Robot& r : robots) {
      r.paw_contact = {};
      if (!r.enabled) continue;
      drive_servos(r);
      r.velocity_before = vec(dBodyGetLinearVel(r.trunk));
      if (!r.pending_impulse.isZero()) {
        const Eigen::Vector3d f = r.pending_impulse / opt.step;
        dBodyAddForce(r.trunk, f.x(), f.y(), f.z());
        r.pending_impulse.setZero();
      }
    }
    std::fill(touched.begin(), touched.end(), 0);
    ball_on_ground = false;
    const auto t1 = Clock::now();
    dJointGroupEmpty(contacts);
    dSpaceCollide(space, this, &near_callback);
    const auto t2 = Clock::now();
    ball_forces();
    const std::uint64_t messages = g_ode_messages.load();
    const auto t3 = Clock::now();
    dWorldStep(world, opt.step);
    const auto t4 = Clock::now();
    anomalies.solver_messages += g_ode_messages.load() - messages;
    ++steps;
    // sensors and the non-finite guard
    touches.clear();
    for (std::size_t i = 0; i < robots.size(); ++i) {
      Robot& r = robots[i];
      if (touched[i]) touches.push_back(static_cast<int>(i));
      if (!r.enabled) continue;
      if (!robot_finite(r)) {
        ++anomalies.robot_resets;
        reset_robot(static_cast<int>(i), r.last_good);
        continue;
      }
      const Eigen::Vector3d v = vec(dBodyGetLinearVel(r.trunk));
      const Eigen::Vector3d accel = (v - r.velocity_before) / opt.step;
      const Eigen::Matrix3d R = rotation(dBodyGetRotation(r.trunk));
      r.accelerometer = R.transpose() * (accel + Eigen::Vector3d(0, 0, opt.gravity));
      const Eigen::Vector3d p = vec(dBodyGetPosition(r.trunk));
      r.last_good = Pose2{p.x(), p.y(), std::atan2(R(1, 0), R(0, 0))};
    }
    if (!body_finite(ball)) {
      ++anomalies.ball_resets;
      BallState centre;
      centre.position = Eigen::Vector3d(0, 0, field.ball.radius);
      set_ball_state(centre);
    }
    const auto t5 = Clock::now();
    ++timing.steps;
    timing.collision_ns += ns_between(t1, t2);
    timing.solver_ns += ns_between(t3, t4);
    timing.other_ns += ns_between(t0, t1) + ns_between(t2, t3) + ns_between(t4, t5);
  }

  void set_ball_state(const BallState& s) {
    dBodyEnable(ball);
    dBodySetPosition(ball, s.position.x(), s.position.y(), s.position.z());
    dBodySetLinearVel(ball, s.velocity.x(), s.velocity.y(), s.velocity.z());
    dBodySetAngularVel(ball, s.angular_velocity.x(), s.angular_velocity.y(),
                       s.angular_velocity.z());
    dBodySetForce(ball, 0, 0, 0);
    dBodySetTorque(ball, 0, 0, 0);
    dMatrix3 id;
    dRSetIdentity(id);
    dBodySetRotation(ball, id);
    ball_on_ground = s.on_ground;
  }

  Eigen::Isometry3d trunk_pose(const Robot& r) const {
    Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
    x.linear() = rotation(dBodyGetRotation(r.trunk));
    x.translation() = vec(dBodyGetPosition(r.trunk)) - x.linear() * com_in_trunk;
    return x;
  }
};

PhysicsWorld::PhysicsWorld(const model::FieldModel& field, const model::RobotModel& robot,
                           const PhysicsOptions& options)
    : impl_(std::make_unique<Impl>(field, robot, options)) {}

PhysicsWorld::~PhysicsWorld() = default;

int PhysicsWorld::add_robot(const RobotKey& key, const Pose2& start) {
  return impl_->add_robot(key, start);
}

int PhysicsWorld::robot_count() const { return static_cast<int>(impl_->robots.size()); }

const RobotKey& PhysicsWorld::robot_key(int robot) const { return impl_->at(robot).key; }

int PhysicsWorld::find_robot(const RobotKey& key) const {
  for (std::size_t i = 0; i < impl_->robots.size(); ++i)
    if (impl_->robots[i].key == key) return static_cast<int>(i);
  return -1;
}

void PhysicsWorld::set_joint_targets(int robot, const float leg[kLegJoints], float head_pan,
                                     float head_tilt) {
  std::array<double, kLegJoints> q{};
  for (int i = 0; i < kLegJoints; ++i) q[i] = leg[i];
  set_joint_targets(robot, q, head_pan, head_tilt);
}

void PhysicsWorld::set_joint_targets(int robot, const std::array<double, kLegJoints>& leg,
                                     double head_pan, double head_tilt) {
  Impl::Robot& r = impl_->at(robot);
  const model::RobotModel& m = impl_->rmodel;
  for (int i = 0; i < kLegJoints; ++i) {
    if (!std::isfinite(leg[i])) {
      ++impl_->anomalies.nonfinite_targets;
      continue;
    }
    const auto& l = m.leg_limits[i % 3];
    r.target[i] = clamp(leg[i], l.lower, l.upper);
  }
  if (std::isfinite(head_pan)) {
    r.pan_target = clamp(head_pan, m.head_pan.lower, m.head_pan.upper);
  } else {
    ++impl_->anomalies.nonfinite_targets;
  }
  if (std::isfinite(head_tilt)) {
    r.tilt_target = clamp(head_tilt, m.head_tilt.lower, m.head_tilt.upper);
  } else {
    ++impl_->anomalies.nonfinite_targets;
  }
}

void PhysicsWorld::step() { impl_->step(); }

std::uint64_t PhysicsWorld::step_count() const { return impl_->steps; }

double PhysicsWorld::time() const { return static_cast<double>(impl_->steps) * impl_->opt.step; }

RobotSensorData PhysicsWorld::robot_sensors(int robot) const {
  const Impl::Robot& r = impl_->at(robot);
  RobotSensorData s;
  for (int leg = 0; leg < kLegs; ++leg) {
    dReal a1 = 0, a2 = 0;
    dJointGetUniversalAngles(r.shoulder[leg], &a1, &a2);
    s.joint_angle[3 * leg] = a1;
    s.joint_angle[3 * leg + 1] = a2;
    s.joint_angle[3 * leg + 2] = dJointGetHingeAngle(r.knee[leg]);
    s.joint_velocity[3 * leg] = dJointGetUniversalAngle1Rate(r.shoulder[leg]);
    s.joint_velocity[3 * leg + 1] = dJointGetUniversalAngle2Rate(r.shoulder[leg]);
    s.joint_velocity[3 * leg + 2] = dJointGetHingeAngleRate(r.knee[leg]);
  }
  s.head_pan = r.pan;
  s.head_tilt = r.tilt;
  s.accelerometer = r.accelerometer;
  s.paw_contact = r.paw_contact;
  return s;
}

TrunkState PhysicsWorld::trunk_state(int robot) const {
  const Impl::Robot& r = impl_->at(robot);
  const Eigen::Isometry3d X = impl_->trunk_pose(r);
  TrunkState t;
  t.X_FieldTrunk.position = X.translation();
  t.X_FieldTrunk.orientation = Eigen::Quaterniond(X.linear());
  dVector3 v;
  dBodyGetPointVel(r.trunk, X.translation().x(), X.translation().y(), X.translation().z(), v);
  t.velocity = vec(v);
  t.angular_velocity = vec(dBodyGetAngularVel(r.trunk));
  return t;
}

RobotLinkPoses PhysicsWorld::link_poses(int robot) const {
  const Impl::Robot& r = impl_->at(robot);
  const Eigen::Isometry3d X = impl_->trunk_pose(r);
  RobotLinkPoses p;
  p.trunk.position = X.translation();
  p.trunk.orientation = Eigen::Quaterniond(X.linear());
  const Eigen::Isometry3d H = X * impl_->rmodel.head_in_trunk(r.pan, r.tilt);
  p.head.position = H.translation();
  p.head.orientation = Eigen::Quaterniond(H.linear());
  for (int leg = 0; leg < kLegs; ++leg) {
    p.thigh[leg] = body_pose(r.thigh[leg]);
    p.shin[leg] = body_pose(r.shin[leg]);
    p.paw[leg] = p.shin[leg].isometry() * Eigen::Vector3d(0, 0, -0.5 * impl_->rmodel.shin_length);
  }
  return p;
}

Pose3 PhysicsWorld::camera_pose(int robot) const {
  const Impl::Robot& r = impl_->at(robot);
  const Eigen::Isometry3d C = impl_->trunk_pose(r) * impl_->rmodel.camera_in_trunk(r.pan, r.tilt);
  Pose3 p;
  p.position = C.translation();
  p.orientation = Eigen::Quaterniond(C.linear());
  return p;
}

bool PhysicsWorld::is_fallen(int robot) const {
  const Impl::Robot& r = impl_->at(robot);
  const double up_z = dBodyGetRotation(r.trunk)[10];  // R(2, 2): trunk z axis . field z
  return up_z < std::cos(impl_->opt.fallen_tilt);
}

const std::vector<int>& PhysicsWorld::ball_touches() const { return impl_->touches; }

BallState PhysicsWorld::ball_state() const {
  BallState s;
  s.position = vec(dBodyGetPosition(impl_->ball));
  s.velocity = vec(dBodyGetLinearVel(impl_->ball));
  s.angular_velocity = vec(dBodyGetAngularVel(impl_->ball));
  s.on_ground = impl_->ball_on_ground;
  return s;
}

void PhysicsWorld::set_ball(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity) {
  BallState s;
  s.position = position;
  s.velocity = velocity;
  const double r = impl_->field.ball.radius;
  s.on_ground = std::abs(position.z() - r) <= 0.001;
  if (s.on_ground)
    s.angular_velocity =
        Eigen::Vector3d::UnitZ().cross(Eigen::Vector3d(velocity.x(), velocity.y(), 0)) / r;
  set_ball(s);
}

void PhysicsWorld::set_ball(const BallState& state) {
  if (!state.position.allFinite() || !state.velocity.allFinite() ||
      !state.angular_velocity.allFinite()) {
    ++impl_->anomalies.nonfinite_inputs;
    return;
  }
  impl_->set_ball_state(state);
}

void PhysicsWorld::reset_robot(int robot, const Pose2& pose) {
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) {
    ++impl_->anomalies.nonfinite_inputs;
    return;
  }
  impl_->reset_robot(robot, pose);
}

void PhysicsWorld::place_robot(int robot, const Pose3& X_FieldTrunk,
                               const std::array<double, kLegJoints>& q, double head_pan,
                               double head_tilt) {
  bool finite =
      X_FieldTrunk.position.allFinite() && X_FieldTrunk.orientation.coeffs().allFinite() &&
      X_FieldTrunk.orientation.norm() > 0.5 && std::isfinite(head_pan) && std::isfinite(head_tilt);
  for (double v : q) finite = finite && std::isfinite(v);
  if (!finite) {
    ++impl_->anomalies.nonfinite_inputs;
    return;
  }
  impl_->place(robot, X_FieldTrunk.isometry(), q, head_pan, head_tilt);
}

void PhysicsWorld::set_limp(int robot, bool limp) { impl_->at(robot).limp = limp; }

bool PhysicsWorld::is_limp(int robot) const { return impl_->at(robot).limp; }

void PhysicsWorld::set_enabled(int robot, bool enabled) { impl_->set_enabled(robot, enabled); }

bool PhysicsWorld::is_enabled(int robot) const { return impl_->at(robot).enabled; }

void PhysicsWorld::apply_impulse(int robot, const Eigen::Vector3d& impulse) {
  Impl::Robot& r = impl_->at(robot);
  if (!impulse.allFinite()) {
    ++impl_->anomalies.nonfinite_inputs;
    return;
  }
  r.pending_impulse += impulse;
}

std::uint64_t PhysicsWorld::state_hash() const {
  Fnv h;
  const auto body = [&](dBodyID b) {
    h.reals(dBodyGetPosition(b), 3);
    h.reals(dBodyGetQuaternion(b), 4);
    h.reals(dBodyGetLinearVel(b), 3);
    h.reals(dBodyGetAngularVel(b), 3);
  };
  h.u64(impl_->steps);
  body(impl_->ball);
  for (const Impl::Robot& r : impl_->robots) {
    body(r.trunk);
    for (int leg = 0; leg < kLegs; ++leg) {
      body(r.thigh[leg]);
      body(r.shin[leg]);
    }
    for (double t : r.target) h.real(t);
    for (double v : {r.pan, r.tilt, r.pan_rate, r.tilt_rate, r.pan_target, r.tilt_target})
      h.real(v);
    h.u64(static_cast<std::uint64_t>(r.limp) | static_cast<std::uint64_t>(r.enabled) << 1);
    h.reals(r.pending_impulse.data(), 3);
  }
  return h.h;
}

const PhysicsTiming& PhysicsWorld::timing() const { return impl_->timing; }

void PhysicsWorld::reset_timing() { impl_->timing = PhysicsTiming{}; }

const Anomalies& PhysicsWorld::anomalies() const { return impl_->anomalies; }

const PhysicsOptions& PhysicsWorld::options() const { return impl_->opt; }

const model::FieldModel& PhysicsWorld::field() const { return impl_->field; }

const model::RobotModel& PhysicsWorld::robot_model() const { return impl_->rmodel; }

}  // namespace qs::physics
