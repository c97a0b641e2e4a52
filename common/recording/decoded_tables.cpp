#include "common/recording/decoded_tables.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <type_traits>

#include "common/dds/cdr.hpp"
#include "common/dds/types.hpp"
#include "common/recording/log_format.hpp"
#include "common/recording/match_summary.hpp"
#include "common/util/game.hpp"

namespace qs::recording {

namespace {

// ---- enum names, as the IDL spells them (lower case, without the prefix)
template <size_t N>
std::string name_in(const char* const (&names)[N], int value) {
  if (value >= 0 && static_cast<size_t>(value) < N) return names[value];
  std::string unknown(1, '?');  // a value this build has no name for
  unknown += std::to_string(value);
  return unknown;
}
constexpr const char* kGaits[] = {"stand",     "forward",    "backward", "turn_left", "turn_right",
                                  "rotate_cw", "rotate_ccw", "kick",     "recovery"};
static_assert(std::size(kGaits) == qs_msg_GAIT_RECOVERY + 1);
constexpr const char* kLabels[] = {"ball",       "beacon",      "goal_yellow", "goal_blue",
                                   "player_red", "player_blue", "edge"};
static_assert(std::size(kLabels) == qs_msg_OBJ_EDGE + 1);
constexpr const char* kPhases[] = {"initial", "kickoff", "playing", "halftime", "finished"};
static_assert(std::size(kPhases) == qs_msg_PHASE_FINISHED + 1);
constexpr const char* kKinds[] = {"goal",       "ball_touched", "robot_fallen",    "robot_reset",
                                  "robot_lost", "robot_joined", "ball_reset",      "kickoff",
                                  "halftime",   "match_end",    "command_rejected"};
static_assert(std::size(kKinds) == qs_msg_EVENT_COMMAND_REJECTED + 1);
constexpr const char* kClocks[] = {"realtime", "lockstep"};
static_assert(std::size(kClocks) == qs_msg_CLOCK_MODE_LOCKSTEP + 1);
constexpr const char* kLayouts[] = {"yuyv", "yuv444"};
static_assert(std::size(kLayouts) == qs_msg_PIXEL_YUV444 + 1);
constexpr const char* kSides[] = {"partner", "opponent"};
static_assert(std::size(kSides) == qs_msg_PLAYER_OPPONENT + 1);
constexpr const char* kTeams[] = {"red", "blue"};
static_assert(std::size(kTeams) == qs_msg_TEAM_BLUE + 1);

std::string hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// ---- a value of any field type as a cell, and its column type
template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};

template <class R>
constexpr ColumnType type_of() {
  if constexpr (is_optional<R>::value)
    return type_of<typename R::value_type>();
  else if constexpr (std::is_floating_point_v<R>)
    return ColumnType::kReal;
  else if constexpr (std::is_integral_v<R> || std::is_enum_v<R>)
    return ColumnType::kInteger;
  else
    return ColumnType::kText;
}

template <class R>
Cell to_cell(const R& v) {
  if constexpr (is_optional<R>::value)
    return v ? to_cell(*v) : Cell{};
  else if constexpr (std::is_same_v<R, float>)
    return Cell{v};
  else if constexpr (std::is_floating_point_v<R>)
    return Cell{static_cast<double>(v)};
  else if constexpr (std::is_integral_v<R> || std::is_enum_v<R>)
    return Cell{static_cast<int64_t>(v)};
  else
    return Cell{std::string(v)};
}

// A table whose rows are made from elements of type E: per column a name and a getter.
template <class E>
struct Spec {
  size_t index = 0;
  DecodedTable table;
  std::vector<std::function<Cell(const E&)>> getters;

  Spec(size_t i, std::string name, std::string topic, std::string doc, bool in_log = true,
       bool at_end = true)
      : index(i), table{std::move(name), std::move(topic), std::move(doc), {}, in_log, at_end} {}
  template <class F>
  Spec& operator()(std::string column, F get) {
    using R = std::decay_t<std::invoke_result_t<F, const E&>>;
    table.columns.push_back({std::move(column), type_of<R>()});
    getters.push_back([get](const E& e) { return to_cell(get(e)); });
    return *this;
  }
  // team and number of the robot `id(e)` names
  template <class F>
  Spec& robot(F id) {
    (*this)("team", [id](const E& e) { return std::string(name_in(kTeams, id(e).team)); });
    return (*this)("number", [id](const E& e) { return id(e).number; });
  }
};

struct TruthRobot {
  const qs_msg_GroundTruth* g;
  const qs_msg_RobotTruth* r;
};
double yaw_of(const qs_msg_Quaternion& q) {
  return std::atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
}

// vision reports carry their capture time; the tick is that time over the tick period
struct Vision {
  const qs_msg_VisionReport* v;
  int64_t tick_ns;  // 0: unknown
  std::optional<int64_t> tick() const {
    if (tick_ns <= 0) return std::nullopt;
    return static_cast<int64_t>(
        std::llround(static_cast<double>(v->capture_ns) / static_cast<double>(tick_ns)));
  }
};
struct VisionItem {
  Vision v;
  uint32_t i;
  const qs_msg_VisionObject& o() const { return v.v->objects._buffer[i]; }
};
struct StatusItem {
  const qs_msg_RobotStatus* s;
  uint32_t i;
  float value;
  const TeamRoleNames* roles;
};
// A status with the recording's role names.
struct StatusRow {
  const qs_msg_RobotStatus* m;
  const TeamRoleNames* roles;
};

// The name of role value `role` of a robot of `team`: its team library's, else role_name().
std::string role_text(const TeamRoleNames& roles, int32_t team, size_t role) {
  const auto names = roles.find(team == qs_msg_TEAM_BLUE ? Team::kBlue : Team::kRed);
  if (names != roles.end() && role < names->second.size()) return names->second[role];
  return role_name(role);
}
struct PlayerItem {
  const qs_msg_RobotBelief* b;
  uint32_t i;
  const qs_msg_PerceivedPlayer& p() const { return b->players._buffer[i]; }
};

enum TableIndex : size_t {
  kGroundTruthTable,
  kBallTruthTable,
  kStatusTable,
  kRuleWeightsTable,
  kRoleSecondsTable,
  kBeliefTable,
  kBeliefPlayersTable,
  kGameStateTable,
  kRefereeEventTable,
  kVisionReportTable,
  kVisionObjectTable,
  kBodySensorsTable,
  kJointCommandTable,
  kCameraFrameTable,
  kTableCount
};

Spec<TruthRobot> ground_truth_spec() {
  using E = TruthRobot;
  Spec<E> s(kGroundTruthTable, "ground_truth", topics::kGroundTruth,
            "one row per robot per tick: the simulator's true pose and motion of its trunk", true,
            false);
  s("tick", [](const E& e) { return e.g->tick; })("match_time_s",
                                                  [](const E& e) { return e.g->match_time; });
  s.robot([](const E& e) { return e.r->robot; });
  s("x_m", [](const E& e) { return e.r->trunk.position.x; })("y_m", [](const E& e) {
    return e.r->trunk.position.y;
  })("z_m", [](const E& e) { return e.r->trunk.position.z; })("yaw_rad", [](const E& e) {
    return yaw_of(e.r->trunk.orientation);
  })("qw", [](const E& e) { return e.r->trunk.orientation.w; })("qx", [](const E& e) {
    return e.r->trunk.orientation.x;
  })("qy", [](const E& e) { return e.r->trunk.orientation.y; })("qz", [](const E& e) {
    return e.r->trunk.orientation.z;
  })("vx_m_s", [](const E& e) { return e.r->trunk.linear_velocity.x; })("vy_m_s", [](const E& e) {
    return e.r->trunk.linear_velocity.y;
  })("vz_m_s", [](const E& e) { return e.r->trunk.linear_velocity.z; })("wz_rad_s", [](const E& e) {
    return e.r->trunk.angular_velocity.z;
  })("fallen", [](const E& e) { return e.r->fallen; })("lost", [](const E& e) {
    return e.r->lost;
  });
  return s;
}

Spec<qs_msg_GroundTruth> ball_truth_spec() {
  using E = qs_msg_GroundTruth;
  Spec<E> s(kBallTruthTable, "ball_truth", topics::kGroundTruth,
            "one row per tick: the ball's true position and velocity, the world hash after it",
            true, false);
  s("tick", [](const E& e) { return e.tick; })("match_time_s", [](const E& e) {
    return e.match_time;
  })("x_m", [](const E& e) { return e.ball.position.x; })("y_m", [](const E& e) {
    return e.ball.position.y;
  })("z_m", [](const E& e) { return e.ball.position.z; })("vx_m_s", [](const E& e) {
    return e.ball.linear_velocity.x;
  })("vy_m_s", [](const E& e) { return e.ball.linear_velocity.y; })("vz_m_s", [](const E& e) {
    return e.ball.linear_velocity.z;
  })("world_hash", [](const E& e) { return hex(e.world_hash); });
  return s;
}

Spec<StatusRow> status_spec() {
  using E = StatusRow;
  Spec<E> s(kStatusTable, "robot_status", topics::kRobotStatus,
            "one row per status (every 200 ms per robot): role, gait, counts, pose estimate");
  s("tick", [](const E& e) { return e.m->tick; });
  s.robot([](const E& e) { return e.m->robot; });
  s("role", [](const E& e) {
    return role_text(*e.roles, e.m->robot.team, static_cast<size_t>(e.m->role));
  })("selected_rule", [](const E& e) { return e.m->selected_rule; })("gait", [](const E& e) {
    return name_in(kGaits, e.m->gait);
  })("gait_phase", [](const E& e) { return e.m->gait_phase; })("fallen", [](const E& e) {
    return e.m->fallen;
  })("falls", [](const E& e) { return e.m->falls; })("touches", [](const E& e) {
    return e.m->touches;
  })("goals", [](const E& e) { return e.m->goals; })("pose_x_m", [](const E& e) {
    return e.m->pose_estimate.x;
  })("pose_y_m", [](const E& e) { return e.m->pose_estimate.y; })("pose_theta_rad", [](const E& e) {
    return e.m->pose_estimate.theta;
  })("pose_sigma_m", [](const E& e) { return e.m->pose_sigma; })("locomotion_us", [](const E& e) {
    return e.m->timings.locomotion_us;
  })("vision_us", [](const E& e) { return e.m->timings.vision_us; })("strategy_us", [](const E& e) {
    return e.m->timings.strategy_us;
  })("locomotion_max_us", [](const E& e) {
    return e.m->timings.locomotion_max_us;
  })("missed_ticks", [](const E& e) { return e.m->timings.missed_ticks; });
  return s;
}

Spec<StatusItem> status_item_spec(size_t index, const char* name, const char* doc, const char* key,
                                  const char* value, bool by_role) {
  using E = StatusItem;
  Spec<E> s(index, name, topics::kRobotStatus, doc, true, false);
  s("tick", [](const E& e) { return e.s->tick; });
  s.robot([](const E& e) { return e.s->robot; });
  if (by_role)
    s(key, [](const E& e) { return role_text(*e.roles, e.s->robot.team, e.i); });
  else
    s(key, [](const E& e) { return e.i; });
  s(value, [](const E& e) { return e.value; });
  return s;
}

Spec<qs_msg_RobotBelief> belief_spec() {
  using E = qs_msg_RobotBelief;
  auto known = [](const E& e, auto v) { return e.ball.known ? std::optional(v) : std::nullopt; };
  Spec<E> s(kBeliefTable, "robot_belief", topics::kRobotBelief,
            "one row per belief (with each status): pose estimate and the believed ball");
  s("tick", [](const E& e) { return e.tick; });
  s.robot([](const E& e) { return e.robot; });
  s("pose_x_m", [](const E& e) { return e.pose_estimate.x; })(
      "pose_y_m", [](const E& e) { return e.pose_estimate.y; })("pose_theta_rad", [](const E& e) {
    return e.pose_estimate.theta;
  })("pose_sigma_m", [](const E& e) { return e.pose_sigma; })("heading_sigma_rad", [](const E& e) {
    return e.heading_sigma;
  })("ball_known", [](const E& e) { return e.ball.known; })("ball_seen", [](const E& e) {
    return e.ball.seen;
  })("ball_x_m", [known](const E& e) {
    return known(e, e.ball.x);
  })("ball_y_m", [known](const E& e) {
    return known(e, e.ball.y);
  })("ball_sigma_m", [known](const E& e) {
    return known(e, e.ball.sigma);
  })("ball_age_s", [known](const E& e) {
    return known(e, e.ball.age);
  })("ball_certainty", [](const E& e) { return e.ball.certainty; })("players", [](const E& e) {
    return e.players._length;
  });
  return s;
}

Spec<PlayerItem> belief_players_spec() {
  using E = PlayerItem;
  Spec<E> s(kBeliefPlayersTable, "belief_players", topics::kRobotBelief,
            "one row per player a belief holds: who the robot believes is where", true, false);
  s("tick", [](const E& e) { return e.b->tick; });
  s.robot([](const E& e) { return e.b->robot; });
  s("player", [](const E& e) { return e.i; })(
      "side", [](const E& e) { return name_in(kSides, e.p().side); })("x_m", [](const E& e) {
    return e.p().x;
  })("y_m", [](const E& e) { return e.p().y; })("age_s", [](const E& e) {
    return e.p().age;
  })("certainty", [](const E& e) { return e.p().certainty; })("seen", [](const E& e) {
    return e.p().seen;
  })("too_close", [](const E& e) { return e.p().too_close; });
  return s;
}

Spec<qs_msg_GameState> game_state_spec() {
  using E = qs_msg_GameState;
  Spec<E> s(kGameStateTable, "game_state", topics::kGameState,
            "one row per game state (every tick): tick is the tick played next", true, false);
  s("tick", [](const E& e) { return e.tick; })(
      "match_time_s", [](const E& e) { return e.match_time; })("phase", [](const E& e) {
    return name_in(kPhases, e.phase);
  })("clock", [](const E& e) { return name_in(kClocks, e.clock); })("duration_s", [](const E& e) {
    return e.duration;
  })("half", [](const E& e) { return e.half; })("score_red", [](const E& e) {
    return e.score_red;
  })("score_blue", [](const E& e) { return e.score_blue; })("kickoff", [](const E& e) {
    return name_in(kTeams, e.kickoff);
  })("robots_alive", [](const E& e) { return e.robots_alive; })("robots_total", [](const E& e) {
    return e.robots_total;
  })("real_time_factor", [](const E& e) {
    return e.real_time_factor;
  })("world_hash", [](const E& e) { return hex(e.world_hash); })("seed", [](const E& e) {
    return e.seed;
  })("event_seq", [](const E& e) { return e.event_seq; });
  return s;
}

Spec<qs_msg_RefereeEvent> referee_event_spec() {
  using E = qs_msg_RefereeEvent;
  auto robot = [](const E& e, int64_t v) { return e.has_robot ? std::optional(v) : std::nullopt; };
  Spec<E> s(kRefereeEventTable, "referee_event", topics::kRefereeEvent,
            "one row per referee event; team and number of the robot it names, if any");
  s("seq", [](const E& e) { return e.seq; })("tick", [](const E& e) { return e.tick; })(
      "match_time_s", [](const E& e) { return e.match_time; })("kind", [](const E& e) {
    return name_in(kKinds, e.kind);
  })("team", [](const E& e) { return name_in(kTeams, e.team); })("number", [robot](const E& e) {
    return robot(e, e.robot.number);
  })("detail", [](const E& e) { return std::string(e.detail); });
  return s;
}

Spec<Vision> vision_report_spec() {
  using E = Vision;
  Spec<E> s(kVisionReportTable, "vision_report", topics::kVisionReport,
            "one row per vision report (camera frame): timing and the number of objects", true,
            false);
  s("tick", [](const E& e) { return e.tick(); })("frame", [](const E& e) { return e.v->frame; });
  s.robot([](const E& e) { return e.v->robot; });
  s("capture_ns", [](const E& e) { return e.v->capture_ns; })(
      "latency_us", [](const E& e) { return e.v->latency_us; })("processing_us", [](const E& e) {
    return e.v->processing_us;
  })("objects", [](const E& e) { return e.v->objects._length; });
  return s;
}

Spec<VisionItem> vision_object_spec() {
  using E = VisionItem;
  Spec<E> s(kVisionObjectTable, "vision_object", topics::kVisionReport,
            "one row per object a vision report identified, in report order", true, false);
  s("tick", [](const E& e) { return e.v.tick(); })("frame",
                                                   [](const E& e) { return e.v.v->frame; });
  s.robot([](const E& e) { return e.v.v->robot; });
  s("object", [](const E& e) { return e.i; })("label", [](const E& e) {
    return name_in(kLabels, e.o().label);
  })("beacon_id", [](const E& e) { return e.o().beacon_id; })("azimuth_rad", [](const E& e) {
    return e.o().azimuth;
  })("elevation_rad", [](const E& e) { return e.o().elevation; })("distance_m", [](const E& e) {
    return e.o().distance;
  })("area_px", [](const E& e) { return e.o().area; })("bbox_x0_px", [](const E& e) {
    return e.o().bbox.x0;
  })("bbox_y0_px", [](const E& e) { return e.o().bbox.y0; })("bbox_x1_px", [](const E& e) {
    return e.o().bbox.x1;
  })("bbox_y1_px", [](const E& e) { return e.o().bbox.y1; })("too_close", [](const E& e) {
    return e.o().too_close;
  });
  return s;
}

// columns name_0_unit .. name_{n-1}_unit of an array member
template <class E, class F>
void array_columns(Spec<E>& s, const std::string& name, const std::string& unit, int n, F at) {
  for (int i = 0; i < n; ++i)
    s(name + "_" + std::to_string(i) + unit, [at, i](const E& e) { return at(e, i); });
}

Spec<qs_msg_BodySensors> body_sensors_spec() {
  using E = qs_msg_BodySensors;
  Spec<E> s(kBodySensorsTable, "body_sensors", topics::kBodySensors,
            "one row per robot per tick: joints (index 3 leg + joint), head, IMU, paws", false);
  s("tick", [](const E& e) { return e.tick; })("sim_ns", [](const E& e) { return e.sim_ns; });
  s.robot([](const E& e) { return e.robot; });
  array_columns(s, "joint_angle", "_rad", 12, [](const E& e, int i) { return e.joint_angle[i]; });
  array_columns(s, "joint_velocity", "_rad_s", 12,
                [](const E& e, int i) { return e.joint_velocity[i]; });
  s("head_pan_rad", [](const E& e) { return e.head_pan; })("head_tilt_rad", [](const E& e) {
    return e.head_tilt;
  })("accel_x_m_s2", [](const E& e) { return e.accelerometer[0]; })("accel_y_m_s2", [](const E& e) {
    return e.accelerometer[1];
  })("accel_z_m_s2", [](const E& e) { return e.accelerometer[2]; });
  array_columns(s, "paw_contact", "", 4, [](const E& e, int i) { return e.paw_contact[i]; });
  s("ball_touch", [](const E& e) { return e.ball_touch; })(
      "camera_frame", [](const E& e) { return e.camera_frame; });
  return s;
}

Spec<qs_msg_JointCommand> joint_command_spec() {
  using E = qs_msg_JointCommand;
  Spec<E> s(kJointCommandTable, "joint_command", topics::kJointCommand,
            "one row per robot per tick: the servo targets it sent", false);
  s("tick", [](const E& e) { return e.tick; });
  s.robot([](const E& e) { return e.robot; });
  array_columns(s, "leg_target", "_rad", 12, [](const E& e, int i) { return e.leg_target[i]; });
  s("head_pan_rad", [](const E& e) { return e.head_pan; })("head_tilt_rad",
                                                           [](const E& e) { return e.head_tilt; });
  return s;
}

Spec<qs_msg_CameraFrame> camera_frame_spec() {
  using E = qs_msg_CameraFrame;
  Spec<E> s(kCameraFrameTable, "camera_frame", topics::kCameraFrame,
            "one row per recorded camera frame: its numbers and size (pixels: sample_data)", false);
  s("tick", [](const E& e) { return e.tick; })("frame", [](const E& e) { return e.frame; });
  s.robot([](const E& e) { return e.robot; });
  s("capture_ns", [](const E& e) { return e.capture_ns; })("layout", [](const E& e) {
    return name_in(kLayouts, e.layout);
  })("width_px", [](const E& e) { return e.width; })("height_px", [](const E& e) {
    return e.height;
  })("bytes", [](const E& e) { return e.data._length; });
  return s;
}

struct Specs {
  Spec<TruthRobot> ground_truth = ground_truth_spec();
  Spec<qs_msg_GroundTruth> ball_truth = ball_truth_spec();
  Spec<StatusRow> status = status_spec();
  Spec<StatusItem> rule_weights = status_item_spec(
      kRuleWeightsTable, "robot_rule_weights",
      "one row per rule weight a status holds (learning robots)", "rule", "weight", false);
  Spec<StatusItem> role_seconds = status_item_spec(
      kRoleSecondsTable, "robot_role_seconds",
      "one row per role a status holds: seconds of play spent in it", "role", "time_s", true);
  Spec<qs_msg_RobotBelief> belief = belief_spec();
  Spec<PlayerItem> belief_players = belief_players_spec();
  Spec<qs_msg_GameState> game_state = game_state_spec();
  Spec<qs_msg_RefereeEvent> referee_event = referee_event_spec();
  Spec<Vision> vision_report = vision_report_spec();
  Spec<VisionItem> vision_object = vision_object_spec();
  Spec<qs_msg_BodySensors> body_sensors = body_sensors_spec();
  Spec<qs_msg_JointCommand> joint_command = joint_command_spec();
  Spec<qs_msg_CameraFrame> camera_frame = camera_frame_spec();
};

const Specs& specs() {
  static const Specs s;
  return s;
}

// Rows out of decoded samples.
class Emitter {
 public:
  Emitter(RowSink& sink, DecodeCounts& counts) : sink_(sink), counts_(counts) {}
  template <class E>
  void operator()(const Spec<E>& spec, const E& e) {
    cells_.clear();
    for (const auto& get : spec.getters) cells_.push_back(get(e));
    sink_.row(spec.index, cells_);
    ++counts_.rows[spec.index];
  }

 private:
  RowSink& sink_;
  DecodeCounts& counts_;
  std::vector<Cell> cells_;
};

template <class T, class Fn>
bool decode_then(const LoggedSample& sample, Fn fn) {
  dds::Decoded<T> d;
  if (!d.decode(sample.cdr, sample.size)) return false;
  fn(*d);
  return true;
}

bool truth_rows(const LoggedSample& sample, Emitter& emit) {
  const Specs& s = specs();
  return decode_then<qs_msg_GroundTruth>(sample, [&](const qs_msg_GroundTruth& g) {
    for (uint32_t i = 0; i < g.robots._length; ++i)
      emit(s.ground_truth, TruthRobot{&g, &g.robots._buffer[i]});
    emit(s.ball_truth, g);
  });
}

bool status_rows(const LoggedSample& sample, const TeamRoleNames& roles, Emitter& emit) {
  const Specs& s = specs();
  return decode_then<qs_msg_RobotStatus>(sample, [&](const qs_msg_RobotStatus& m) {
    emit(s.status, StatusRow{&m, &roles});
    for (uint32_t i = 0; i < m.rule_weights._length; ++i)
      emit(s.rule_weights, StatusItem{&m, i, m.rule_weights._buffer[i], &roles});
    for (uint32_t i = 0; i < m.role_seconds._length; ++i)
      emit(s.role_seconds, StatusItem{&m, i, m.role_seconds._buffer[i], &roles});
  });
}

bool belief_rows(const LoggedSample& sample, Emitter& emit) {
  const Specs& s = specs();
  return decode_then<qs_msg_RobotBelief>(sample, [&](const qs_msg_RobotBelief& b) {
    emit(s.belief, b);
    for (uint32_t i = 0; i < b.players._length; ++i) emit(s.belief_players, PlayerItem{&b, i});
  });
}

bool vision_rows(const LoggedSample& sample, int64_t tick_ns, Emitter& emit) {
  const Specs& s = specs();
  return decode_then<qs_msg_VisionReport>(sample, [&](const qs_msg_VisionReport& v) {
    const Vision vision{&v, tick_ns};
    emit(s.vision_report, vision);
    for (uint32_t i = 0; i < v.objects._length; ++i) emit(s.vision_object, VisionItem{vision, i});
  });
}

template <class T>
bool one_row(const Spec<T>& spec, const LoggedSample& sample, Emitter& emit) {
  return decode_then<T>(sample, [&](const T& m) { emit(spec, m); });
}

// What rows need besides their sample: the tick period and the team libraries' role names.
struct RowContext {
  int64_t tick_ns = 0;
  TeamRoleNames roles;
};

// The rows of one sample of `topic`; false if its CDR does not decode.
bool rows_of(const std::string& topic, const LoggedSample& sample, const RowContext& c,
             Emitter& emit) {
  const int64_t tick_ns = c.tick_ns;
  const Specs& s = specs();
  if (topic == topics::kGroundTruth) return truth_rows(sample, emit);
  if (topic == topics::kRobotStatus) return status_rows(sample, c.roles, emit);
  if (topic == topics::kRobotBelief) return belief_rows(sample, emit);
  if (topic == topics::kVisionReport) return vision_rows(sample, tick_ns, emit);
  if (topic == topics::kGameState) return one_row(s.game_state, sample, emit);
  if (topic == topics::kRefereeEvent) return one_row(s.referee_event, sample, emit);
  if (topic == topics::kBodySensors) return one_row(s.body_sensors, sample, emit);
  if (topic == topics::kJointCommand) return one_row(s.joint_command, sample, emit);
  if (topic == topics::kCameraFrame) return one_row(s.camera_frame, sample, emit);
  return true;
}

// ns per tick, from the first body sensors sample past tick 0 (0 if there is none)
int64_t tick_period_ns(const LogReader& log) {
  int64_t period = 0;
  log.for_each_of({topics::kBodySensors}, [&](const LoggedSample& sample) {
    decode_then<qs_msg_BodySensors>(sample, [&](const qs_msg_BodySensors& b) {
      if (b.tick > 0)
        period = static_cast<int64_t>(std::llround(static_cast<double>(b.sim_ns) / b.tick));
    });
    return period == 0;
  });
  return period;
}

}  // namespace

const char* sql_type(ColumnType t) {
  switch (t) {
    case ColumnType::kInteger:
      return "INTEGER";
    case ColumnType::kReal:
      return "REAL";
    case ColumnType::kText:
      break;
  }
  return "TEXT";
}

const std::vector<DecodedTable>& decoded_tables() {
  static const std::vector<DecodedTable> all = [] {
    const Specs& s = specs();
    std::vector<DecodedTable> v = {
        s.ground_truth.table,  s.ball_truth.table,    s.status.table,         s.rule_weights.table,
        s.role_seconds.table,  s.belief.table,        s.belief_players.table, s.game_state.table,
        s.referee_event.table, s.vision_report.table, s.vision_object.table,  s.body_sensors.table,
        s.joint_command.table, s.camera_frame.table};
    return v;
  }();
  static_assert(kTableCount == 14);
  return all;
}

bool in_set(const DecodedTable& t, TableSet set) {
  return set == TableSet::kAll || (t.in_log && (set == TableSet::kInLog || t.at_end));
}

DecodeCounts decode_samples(const LogReader& log, RowSink& sink, TableSet set) {
  DecodeCounts counts;
  counts.rows.assign(kTableCount, 0);
  std::map<int64_t, std::string> topic_of;
  for (const Stream& s : log.streams()) topic_of[s.id] = s.topic;
  std::vector<std::string> topics;
  for (const DecodedTable& t : decoded_tables())
    if (in_set(t, set) && std::find(topics.begin(), topics.end(), t.topic) == topics.end())
      topics.push_back(t.topic);
  const RowContext context{tick_period_ns(log), recorded_role_names(log)};
  Emitter emit(sink, counts);
  log.for_each_of(topics, [&](const LoggedSample& sample) {
    ++counts.samples;
    if (!rows_of(topic_of[sample.stream], sample, context, emit)) ++counts.undecodable;
    return true;
  });
  return counts;
}

namespace {
// Rows into the tables of the recording, through one prepared INSERT per table.
class SqlSink : public RowSink {
 public:
  SqlSink(const sql::Db& db, TableSet set) {
    for (const DecodedTable& t : decoded_tables()) {
      std::string sql = "INSERT INTO " + t.name + " VALUES (";
      for (size_t i = 0; i < t.columns.size(); ++i) sql += i ? ",?" : "?";
      inserts_.push_back(in_set(t, set) ? std::make_unique<sql::Stmt>(db, sql + ")") : nullptr);
    }
  }
  void row(size_t table, const std::vector<Cell>& cells) override {
    if (!inserts_[table]) return;
    sql::Stmt& q = *inserts_[table];
    for (size_t i = 0; i < cells.size(); ++i) {
      const int col = static_cast<int>(i) + 1;
      std::visit(
          [&](const auto& v) {
            using V = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<V, std::monostate>)
              q.bind_null(col);
            else if constexpr (std::is_same_v<V, float>)
              q.bind(col, static_cast<double>(v));
            else
              q.bind(col, v);
          },
          cells[i]);
    }
    q.run();
  }

 private:
  std::vector<std::unique_ptr<sql::Stmt>> inserts_;
};

std::string create_sql(const DecodedTable& t) {
  std::string sql = "DROP TABLE IF EXISTS " + t.name + ";\nCREATE TABLE " + t.name + " (";
  bool has_tick = false;
  for (size_t i = 0; i < t.columns.size(); ++i) {
    sql += (i ? ", " : "") + t.columns[i].name + " " + sql_type(t.columns[i].type);
    has_tick = has_tick || t.columns[i].name == "tick";
  }
  sql += ");\n";
  if (has_tick) sql += "CREATE INDEX " + t.name + "_by_tick ON " + t.name + "(tick);\n";
  return sql;
}
}  // namespace

DecodeCounts write_decoded_tables(const std::string& path, TableSet set) {
  const LogReader log(path, true);
  try {
    log.db().exec("BEGIN");
    std::string names;
    for (const DecodedTable& t : decoded_tables()) {
      log.db().exec(in_set(t, set) ? create_sql(t) : "DROP TABLE IF EXISTS " + t.name);
      if (in_set(t, set)) names += (names.empty() ? "" : ",") + t.name;
    }
    DecodeCounts counts;
    {
      SqlSink sink(log.db(), set);
      counts = decode_samples(log, sink, set);
    }
    sql::Stmt mark(log.db(), "INSERT OR REPLACE INTO match (key, value) VALUES (?, ?)");
    mark.bind(1, std::string(log_format::kKeyDecoded))
        .bind(2, std::to_string(log_format::kDecodedTablesVersion))
        .run();
    mark.bind(1, std::string(log_format::kKeyDecodedTables)).bind(2, names).run();
    log.db().exec("COMMIT");
    return counts;
  } catch (const sql::Error& e) {
    try {
      log.db().exec("ROLLBACK");
    } catch (const sql::Error&) {
    }
    throw LogError("'" + path + "': decoded tables not written: " + e.what());
  }
}

std::string cell_text(const Cell& c) {
  return std::visit(
      [](const auto& v) -> std::string {
        using V = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<V, std::monostate>) {
          return "";
        } else if constexpr (std::is_same_v<V, std::string>) {
          return v;
        } else if constexpr (std::is_same_v<V, int64_t>) {
          return std::to_string(v);
        } else {
          char buf[40];
          const auto r = std::to_chars(buf, buf + sizeof buf, v);
          return std::string(buf, r.ptr);
        }
      },
      c);
}

}  // namespace qs::recording
