#include "sim/bridge/sim_bridge.hpp"

namespace qs::sim {

struct SimBridge::RobotLink {
  RobotLink(const dds::Participant& p, const model::RobotModel& model, RobotKey k,
            const dds::Topic<qs_msg_CameraFrame>& cam, const dds::Topic<qs_msg_BodySensors>& sens,
            const dds::Topic<qs_msg_JointCommand>& cmd, bool lockstep)
      : key(k),
        // one publisher per robot partition, or every robot would get every image
        pub(p, {k.partition()}),
        sub(p, {k.partition()}),
        camera(pub, cam, dds::Qos::sensor_stream(2, lockstep)),
        sensors(pub, sens, dds::Qos::sensor_stream(lockstep ? 4 : 1, lockstep)),
        commands(sub, cmd, dds::Qos::command(16)),
        ready(commands.handle()),
        validator(model, k) {
    for (int i = 0; i < model::kLegJoints; ++i)
      targets.leg[i] = static_cast<float>(model.stand_pose[i % model::kJointsPerLeg]);
  }
  RobotKey key;
  dds::Publisher pub;
  dds::Subscriber sub;
  dds::Writer<qs_msg_CameraFrame> camera;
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
};

SimBridge::SimBridge(const dds::DomainConfig& domain, const model::RobotModel& model,
                     const std::vector<RobotKey>& robots, bool lockstep)
    : lockstep_(lockstep),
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
  game_writer_ = std::make_unique<dds::Writer<qs_msg_GameState>>(game_pub_, game_topic_, dds::Qos::state(1));
  event_writer_ = std::make_unique<dds::Writer<qs_msg_RefereeEvent>>(game_pub_, event_topic_, dds::Qos::events(64));
  truth_writer_ = std::make_unique<dds::Writer<qs_msg_GroundTruth>>(truth_pub_, truth_topic_,
                                                                   dds::Qos::sensor_stream(4, true));
  for (const auto& k : robots) {
    robots_.push_back(std::make_unique<RobotLink>(participant_, model, k, camera_topic_, sensors_topic_,
                                                  command_topic_, lockstep));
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
std::chrono::steady_clock::time_point SimBridge::last_command_time(size_t i) const { return robots_[i]->last_time; }
const CommandCounters& SimBridge::command_counters(size_t i) const { return robots_[i]->validator.counters(); }
void SimBridge::reset_command_tick(size_t i, uint32_t tick) { robots_[i]->validator.reset_tick(tick); }

void SimBridge::publish_sensors(size_t i, const qs_msg_BodySensors& s) {
  RobotLink& r = *robots_[i];
  r.sensors.write(s);
  r.last_sensors = s;
  r.have_sensors = true;
  r.frame_this_tick = s.camera_frame != 0 && r.last_frame.frame == s.camera_frame;
  r.readers_at_publish = r.sensors.matched_readers();
}

void SimBridge::publish_frame(size_t i, const qs_msg_CameraFrame& f) {
  RobotLink& r = *robots_[i];
  r.camera.write(f);
  if (!lockstep_) return;
  r.last_frame = f;
  r.last_pixels.assign(f.data._buffer, f.data._buffer + f.data._length);
  qs_borrow(r.last_frame.data, r.last_pixels.data(), static_cast<uint32_t>(r.last_pixels.size()));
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
void SimBridge::publish_game_state(const qs_msg_GameState& g) const { game_writer_->write(g); }
void SimBridge::publish_event(const qs_msg_RefereeEvent& e) const { event_writer_->write(e); }
void SimBridge::publish_truth(const qs_msg_GroundTruth& t) const { truth_writer_->write(t); }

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
    if (all || dds::Shutdown::requested()) return answered;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return answered;
    // wake at least every 50 ms to see a writer vanish
    waitset_.wait(std::min<std::chrono::nanoseconds>(deadline - now, std::chrono::milliseconds(50)));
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

bool SimBridge::command_writer_alive(size_t i) const { return robots_[i]->commands.matched_writers() > 0; }

std::string SimBridge::robot_missing(size_t i) const {
  std::string out;
  if (robots_[i]->commands.matched_writers() == 0) out = "no command writer";
  if (robots_[i]->sensors.matched_readers() == 0)
    out += std::string(out.empty() ? "" : ", ") + "no sensor reader";
  return out;
}

bool SimBridge::flush(std::chrono::milliseconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  auto left = [&] {
    return std::max(std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now()),
                    std::chrono::milliseconds(0));
  };
  bool all = game_writer_->wait_for_acks(left());
  all = event_writer_->wait_for_acks(left()) && all;
  all = truth_writer_->wait_for_acks(left()) && all;
  for (const auto& r : robots_) {
    all = r->sensors.wait_for_acks(left()) && all;
    all = r->camera.wait_for_acks(left()) && all;
  }
  return all;
}

bool SimBridge::sleep_or_shutdown(std::chrono::nanoseconds d) const {
  if (dds::Shutdown::requested()) return true;
  sleep_waitset_.wait(d);
  return dds::Shutdown::requested();
}

}  // namespace qs::sim
