#include "sim/bridge/sim_bridge.hpp"

#include <spdlog/spdlog.h>

#include <cstring>

#include "common/dds/convert.hpp"
#include "common/util/clock.hpp"

namespace qs::sim {

namespace {

qs_msg_Vector3 v3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
qs_msg_Quaternion q4(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

qs_msg_BodySensors body_sensors(const RobotKey& key, const Sensing& sensing,
                                const RobotSensing& r) {
  qs_msg_BodySensors s;
  std::memset(&s, 0, sizeof s);
  s.robot = dds::to_msg(key);
  s.tick = sensing.tick;
  s.sim_ns = sensing.sim_ns;
  const physics::RobotSensorData& d = r.body;
  for (int j = 0; j < model::kLegJoints; ++j) {
    s.joint_angle[j] = static_cast<float>(d.joint_angle[j]);
    s.joint_velocity[j] = static_cast<float>(d.joint_velocity[j]);
  }
  s.head_pan = static_cast<float>(d.head_pan);
  s.head_tilt = static_cast<float>(d.head_tilt);
  for (int a = 0; a < 3; ++a) s.accelerometer[a] = static_cast<float>(d.accelerometer[a]);
  for (int l = 0; l < model::kLegs; ++l) s.paw_contact[l] = d.paw_contact[l];
  s.ball_touch = r.ball_touch;
  s.camera_frame = r.camera_frame;
  return s;
}

// Borrows `pixels` (no copy): valid while they are.
qs_msg_CameraFrame camera_frame(const RobotKey& key, const Sensing& sensing, const RobotSensing& r,
                                const std::vector<uint8_t>& pixels) {
  qs_msg_CameraFrame f;
  std::memset(&f, 0, sizeof f);
  f.robot = dds::to_msg(key);
  f.frame = r.camera_frame;
  f.tick = sensing.tick;
  f.capture_ns = sensing.sim_ns;
  f.layout = qs_msg_PIXEL_YUYV;
  f.width = static_cast<uint16_t>(sensing.camera_width);
  f.height = static_cast<uint16_t>(sensing.camera_height);
  f.noise_key = r.noise_key;
  f.noise_sigma = r.noise_key ? sensing.noise_sigma : 0.0f;
  qs_borrow(f.data, const_cast<uint8_t*>(pixels.data()), static_cast<uint32_t>(pixels.size()));
  return f;
}

}  // namespace

struct SimBridge::RobotLink {
  RobotLink(const dds::Participant& p, const model::RobotModel& model, RobotKey k,
            const dds::Topic<qs_msg_CameraFrame>& cam, const dds::Topic<qs_msg_BodySensors>& sens,
            const dds::Topic<qs_msg_JointCommand>& cmd, bool lockstep, bool record)
      : key(k),
        // one publisher per robot partition, or every robot would get every image
        pub(p, {k.partition()}),
        sub(p, {k.partition()}),
        camera(pub, cam, dds::Qos::sensor_stream(2, lockstep)),
        sensors(pub, sens, dds::Qos::sensor_stream(lockstep ? 4 : 1, lockstep)),
        commands(sub, cmd, dds::Qos::command(16)),
        ready(commands.handle()),
        validator(model, k) {
    if (record) {
      try {
        record_pub = std::make_unique<dds::Publisher>(
            p, std::vector<std::string>{topics::record_partition(k.partition())});
        record_camera = std::make_unique<dds::Writer<qs_msg_CameraFrame>>(
            *record_pub, cam, dds::Qos::sensor_stream(2, lockstep));
      } catch (const dds::Error& e) {
        // permissions made before the record partitions (secure init of an older build)
        spdlog::warn(
            "sim: warning: no writer of {}'s frames due for recording in {} ({}): a monitor "
            "reading them (--camera-from record) records no frame of it; run `secure init` "
            "again to allow it",
            k.name(), topics::record_partition(k.partition()), e.what());
        record_camera.reset();
        record_pub.reset();
      }
    }
    for (int i = 0; i < model::kLegJoints; ++i)
      targets.leg[i] = static_cast<float>(model.stand_pose[i % model::kJointsPerLeg]);
  }
  RobotKey key;
  dds::Publisher pub;
  dds::Subscriber sub;
  dds::Writer<qs_msg_CameraFrame> camera;
  // the frames due for recording, in record/<partition> (null: none recorded)
  std::unique_ptr<dds::Publisher> record_pub;
  std::unique_ptr<dds::Writer<qs_msg_CameraFrame>> record_camera;
  dds::Writer<qs_msg_BodySensors> sensors;
  dds::Reader<qs_msg_JointCommand> commands;
  dds::ReadCondition ready;
  CommandValidator validator;
  ServoTargets targets;
  int64_t last_tick = -1;
  std::chrono::steady_clock::time_point last_time{};
  // lockstep: this tick's samples, written again to a reader that matches while the tick
  // waits (a restarted robot process would otherwise wait for sensors already sent)
  qs_msg_BodySensors last_sensors{};
  bool have_sensors = false;
  qs_msg_CameraFrame last_frame{};
  std::vector<uint8_t> last_pixels;
  bool frame_this_tick = false;
  size_t readers_at_publish = 0;
  uint64_t missed_ticks = 0;
};

SimBridge::SimBridge(const dds::DomainConfig& domain, const model::RobotModel& model,
                     const std::vector<RobotKey>& robots, bool lockstep, int record_camera_every)
    : lockstep_(lockstep),
      record_camera_every_(record_camera_every),
      participant_(domain, "sim"),
      camera_topic_(participant_, topics::kCameraFrame),
      sensors_topic_(participant_, topics::kBodySensors),
      command_topic_(participant_, topics::kJointCommand),
      game_topic_(participant_, topics::kGameState),
      event_topic_(participant_, topics::kRefereeEvent),
      truth_topic_(participant_, topics::kGroundTruth),
      game_pub_(participant_, {topics::kGamePartition}),
      truth_pub_(participant_, {topics::kTruthPartition}),
      shutdown_guard_(participant_),
      waitset_(participant_),
      sleep_waitset_(participant_) {
  game_writer_ =
      std::make_unique<dds::Writer<qs_msg_GameState>>(game_pub_, game_topic_, dds::Qos::state(1));
  event_writer_ = std::make_unique<dds::Writer<qs_msg_RefereeEvent>>(game_pub_, event_topic_,
                                                                     dds::Qos::events(64));
  truth_writer_ = std::make_unique<dds::Writer<qs_msg_GroundTruth>>(
      truth_pub_, truth_topic_, dds::Qos::sensor_stream(4, true));
  for (const auto& k : robots) {
    robots_.push_back(std::make_unique<RobotLink>(participant_, model, k, camera_topic_,
                                                  sensors_topic_, command_topic_, lockstep,
                                                  record_camera_every > 0));
    waitset_.attach(robots_.back()->ready, static_cast<intptr_t>(robots_.size()));
  }
  dds::Shutdown::watch(shutdown_guard_);
  waitset_.attach(shutdown_guard_, 0);
  sleep_waitset_.attach(shutdown_guard_, 0);
}

SimBridge::~SimBridge() { dds::Shutdown::unwatch(shutdown_guard_); }

const RobotKey& SimBridge::robot(size_t i) const { return robots_[i]->key; }
const ServoTargets& SimBridge::targets(size_t i) const { return robots_[i]->targets; }
int64_t SimBridge::last_command_tick(size_t i) const { return robots_[i]->last_tick; }
std::chrono::steady_clock::time_point SimBridge::last_command_time(size_t i) const {
  return robots_[i]->last_time;
}
const CommandCounters& SimBridge::command_counters(size_t i) const {
  return robots_[i]->validator.counters();
}
uint64_t SimBridge::missed_ticks(size_t i) const { return robots_[i]->missed_ticks; }
void SimBridge::reset_command_tick(size_t i, uint32_t tick) {
  robots_[i]->validator.reset_tick(tick);
}

void SimBridge::publish_body(size_t i, const Sensing& sensing) {
  RobotLink& r = *robots_[i];
  qs_msg_BodySensors s = body_sensors(r.key, sensing, sensing.robots[i]);
  s.wall_ns = wall_ns();
  r.sensors.write(s);
  r.last_sensors = s;
  r.have_sensors = true;
  r.frame_this_tick = false;
  r.readers_at_publish = r.sensors.matched_readers();
}

void SimBridge::publish_frame(size_t i, const Sensing& sensing,
                              const std::vector<uint8_t>& pixels) {
  RobotLink& r = *robots_[i];
  const RobotSensing& in = sensing.robots[i];
  if (in.camera_frame == 0) return;
  qs_msg_CameraFrame f = camera_frame(r.key, sensing, in, pixels);
  f.wall_ns = wall_ns();
  r.camera.write(f);
  // the monitor's copy; no reader there (no recording): not even serialized
  if (r.record_camera && topics::frame_due_for_recording(f.frame, record_camera_every_) &&
      r.record_camera->matched_readers() > 0) {
    r.record_camera->write(f);
    ++recorded_frames_;
  }
  if (lockstep_) {
    r.last_frame = f;
    r.last_pixels = pixels;
    qs_borrow(r.last_frame.data, r.last_pixels.data(), static_cast<uint32_t>(r.last_pixels.size()));
  }
  r.frame_this_tick = r.last_frame.frame == in.camera_frame;
}

void SimBridge::republish_to_new_readers(size_t i) {
  RobotLink& r = *robots_[i];
  const size_t readers = r.sensors.matched_readers();
  if (!r.have_sensors || readers <= r.readers_at_publish) {
    r.readers_at_publish = std::min(r.readers_at_publish, readers);  // a reader left
    return;
  }
  r.readers_at_publish = readers;
  if (r.frame_this_tick) r.camera.write(r.last_frame);
  r.sensors.write(r.last_sensors);
  ++republished_;
}

void SimBridge::publish_game_state(const GameView& v, GamePhase phase, double real_time_factor) {
  qs_msg_GameState g;
  std::memset(&g, 0, sizeof g);
  g.phase = dds::to_msg(phase);
  g.clock = lockstep_ ? qs_msg_CLOCK_MODE_LOCKSTEP : qs_msg_CLOCK_MODE_REALTIME;
  g.tick = v.tick;
  g.match_time = v.match_time;
  g.duration = v.duration;
  g.half = static_cast<uint8_t>(v.half);
  g.score_red = static_cast<uint16_t>(v.score_red);
  g.score_blue = static_cast<uint16_t>(v.score_blue);
  g.kickoff = dds::to_msg(v.kickoff);
  g.robots_alive = static_cast<uint16_t>(v.robots_alive);
  g.robots_total = static_cast<uint16_t>(v.robots_total);
  g.real_time_factor = real_time_factor;
  g.world_hash = v.world_hash;
  g.seed = v.seed;
  g.event_seq = event_seq_;
  game_writer_->write(g);
}

void SimBridge::publish_event(const referee::RefereeEvent& e) {
  qs_msg_RefereeEvent m;
  std::memset(&m, 0, sizeof m);
  m.seq = ++event_seq_;
  m.kind = dds::to_msg(e.kind);
  m.tick = e.tick;
  m.match_time = e.match_time;
  m.team = dds::to_msg(e.team);
  m.has_robot = e.robot.has_value();
  if (e.robot) m.robot = dds::to_msg(*e.robot);
  std::strncpy(m.detail, e.detail.c_str(), sizeof m.detail - 1);
  event_writer_->write(m);
}

void SimBridge::publish_truth(const WorldTruth& w) {
  qs_msg_GroundTruth t;
  std::memset(&t, 0, sizeof t);
  t.tick = w.tick;
  t.match_time = w.match_time;
  t.world_hash = w.world_hash;
  t.ball.position = v3(w.ball.position);
  t.ball.orientation = {1, 0, 0, 0};
  t.ball.linear_velocity = v3(w.ball.velocity);
  t.ball.angular_velocity = v3(w.ball.angular_velocity);
  truth_robots_.resize(w.robots.size());
  for (size_t i = 0; i < w.robots.size(); ++i) {
    const RobotTruth& s = w.robots[i];
    qs_msg_RobotTruth& r = truth_robots_[i];
    r.robot = dds::to_msg(s.key);
    r.trunk.position = v3(s.trunk.X_FieldTrunk.position);
    r.trunk.orientation = q4(s.trunk.X_FieldTrunk.orientation);
    r.trunk.linear_velocity = v3(s.trunk.velocity);
    r.trunk.angular_velocity = v3(s.trunk.angular_velocity);
    r.fallen = s.fallen;
    r.lost = s.lost;
  }
  qs_borrow(t.robots, truth_robots_.data(), static_cast<uint32_t>(truth_robots_.size()));
  truth_writer_->write(t);
}

size_t SimBridge::poll_commands(uint32_t current, uint32_t window) {
  size_t rejected = 0;
  for (size_t i = 0; i < robots_.size(); ++i) {
    RobotLink& r = *robots_[i];
    r.validator.expect(current, window);
    r.commands.take_each([&](const qs_msg_JointCommand& c, const dds_sample_info_t&) {
      ServoTargets t = r.targets;
      const Verdict v = r.validator.check(c, t);
      if (v == Verdict::kAccepted || v == Verdict::kClamped) {
        r.targets = t;
        r.last_tick = c.tick;
        r.last_time = std::chrono::steady_clock::now();
      }
      if (v != Verdict::kAccepted) {
        rejections_.emplace_back(i, v);
        if (v != Verdict::kClamped) ++rejected;
      }
    });
  }
  return rejected;
}

std::vector<bool> SimBridge::wait_commands(uint32_t tick, const std::vector<bool>& need,
                                           std::chrono::steady_clock::time_point deadline) {
  std::vector<bool> answered(robots_.size(), false);
  const auto count_missed = [&] {
    for (size_t i = 0; i < robots_.size(); ++i) robots_[i]->missed_ticks += need[i] && !answered[i];
    return answered;
  };
  for (;;) {
    poll_commands(tick, 0);
    bool all = true;
    for (size_t i = 0; i < robots_.size(); ++i) {
      answered[i] = robots_[i]->last_tick >= static_cast<int64_t>(tick);
      // a robot whose command writer is gone (its process died or stopped, and its DDS
      // lease ran out) is not waited for: it misses this tick, and the lost rule, which
      // counts ticks, declares it lost; a dead robot never costs the tick deadline
      const bool waiting = need[i] && command_writer_alive(i);
      if (waiting && !answered[i]) republish_to_new_readers(i);
      all = all && (answered[i] || !waiting);
    }
    if (all || dds::Shutdown::requested()) return count_missed();
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return count_missed();
    // wake at least every 50 ms to see a writer vanish
    waitset_.wait(
        std::min<std::chrono::nanoseconds>(deadline - now, std::chrono::milliseconds(50)));
  }
}

std::vector<std::pair<size_t, Verdict>> SimBridge::take_rejections() {
  std::vector<std::pair<size_t, Verdict>> out;
  out.swap(rejections_);
  return out;
}

bool SimBridge::robot_connected(size_t i) const {
  return robots_[i]->commands.matched_writers() > 0 && robots_[i]->sensors.matched_readers() > 0;
}

bool SimBridge::command_writer_alive(size_t i) const {
  return robots_[i]->commands.matched_writers() > 0;
}

std::string SimBridge::robot_missing(size_t i) const {
  std::string out;
  if (robots_[i]->commands.matched_writers() == 0) out = "no command writer";
  if (robots_[i]->sensors.matched_readers() == 0)
    out += std::string(out.empty() ? "" : ", ") + "no sensor reader";
  return out;
}

bool SimBridge::monitor_matched() const {
  if (truth_writer_->matched_readers() == 0) return false;
  for (const auto& r : robots_)
    if (r->record_camera && r->record_camera->matched_readers() == 0) return false;
  return true;
}

bool SimBridge::flush(std::chrono::milliseconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  auto left = [&] {
    return std::max(std::chrono::duration_cast<std::chrono::milliseconds>(
                        end - std::chrono::steady_clock::now()),
                    std::chrono::milliseconds(0));
  };
  bool all = game_writer_->wait_for_acks(left());
  all = event_writer_->wait_for_acks(left()) && all;
  all = truth_writer_->wait_for_acks(left()) && all;
  for (const auto& r : robots_) {
    all = r->sensors.wait_for_acks(left()) && all;
    all = r->camera.wait_for_acks(left()) && all;
    if (r->record_camera) all = r->record_camera->wait_for_acks(left()) && all;
  }
  return all;
}

bool SimBridge::sleep_or_shutdown(std::chrono::nanoseconds d) const {
  if (dds::Shutdown::requested()) return true;
  sleep_waitset_.wait(d);
  return dds::Shutdown::requested();
}

}  // namespace qs::sim
