// A synthetic match for the monitor's fault tests: a participant named "sim" that writes
// what the simulator and the robots write, with the simulator's QoS in lockstep, tick by
// tick: per robot body sensors, a joint command and (every `camera_every_ticks`) a camera
// frame and a vision report, plus ground truth and the game state every tick, a referee
// event every 50 ticks and a robot status every 20. Cheap next to a real match (no physics,
// no vision), and every number of every stream is known.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/convert.hpp"
#include "common/dds/dds.hpp"
#include "common/dds/types.hpp"
#include "common/util/robot_id.hpp"
#include "services/monitor/test/samples.hpp"

namespace qs::faults {

class SyntheticMatch {
 public:
  SyntheticMatch(const dds::DomainConfig& domain, int robots_per_team, int camera_every_ticks = 7)
      : participant_(domain, "sim"),
        sensors_t_(participant_, topics::kBodySensors),
        commands_t_(participant_, topics::kJointCommand),
        camera_t_(participant_, topics::kCameraFrame),
        vision_t_(participant_, topics::kVisionReport),
        status_t_(participant_, topics::kRobotStatus),
        game_t_(participant_, topics::kGameState),
        events_t_(participant_, topics::kRefereeEvent),
        truth_t_(participant_, topics::kGroundTruth),
        game_pub_(participant_, {topics::kGamePartition}),
        truth_pub_(participant_, {topics::kTruthPartition}),
        game_(game_pub_, game_t_, dds::Qos::state(1)),
        events_(game_pub_, events_t_, dds::Qos::events(64)),
        truth_(truth_pub_, truth_t_, dds::Qos::sensor_stream(4, true)),
        camera_every_(camera_every_ticks) {
    for (Team team : {Team::kRed, Team::kBlue})
      for (int n = 1; n <= robots_per_team; ++n)
        robots_.push_back(std::make_unique<Robot>(*this, RobotKey{team, n}));
  }
  ~SyntheticMatch() { stop(); }

  // Publishes ticks 1, 2, ... every `period` on a thread of its own until stop().
  void start(std::chrono::microseconds period) {
    thread_ = std::thread([this, period] {
      auto next = std::chrono::steady_clock::now();
      while (!stop_) {
        publish_tick(++tick_);
        next += period;
        std::this_thread::sleep_until(next);
      }
    });
  }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  uint32_t tick() const { return tick_; }
  // Samples written so far, all topics.
  uint64_t written() const { return written_; }
  bool wait_for_monitor(std::chrono::milliseconds timeout) const {
    return truth_.wait_for_readers(1, timeout);
  }

  void publish_tick(uint32_t tick) {
    for (auto& r : robots_) {
      r->sensors.write(monitor::test::body_sensors(r->key, tick));
      r->commands.write(monitor::test::joint_command(r->key, tick));
      written_ += 2;
      if (tick % camera_every_ == 1) {
        ++r->frame;
        r->camera.write(monitor::test::camera_frame(r->key, r->frame, pixels_));
        auto v = monitor::test::zeroed<qs_msg_VisionReport>();
        v.robot = dds::to_msg(r->key);
        v.frame = r->frame;
        r->vision.write(v);
        written_ += 2;
      }
      if (tick % 20 == 0) {
        auto s = monitor::test::zeroed<qs_msg_RobotStatus>();
        s.robot = dds::to_msg(r->key);
        s.tick = tick;
        r->status.write(s);
        ++written_;
      }
    }
    auto truth = monitor::test::zeroed<qs_msg_GroundTruth>();
    truth.tick = tick;
    truth.world_hash = tick * 2654435761u;
    truth_.write(truth);
    auto g = monitor::test::game_state(tick);
    g.clock = qs_msg_CLOCK_MODE_LOCKSTEP;
    game_.write(g);
    written_ += 2;
    if (tick % 50 == 0) {
      auto e = monitor::test::referee_event(++event_seq_);
      e.tick = tick;
      events_.write(e);
      ++written_;
    }
  }

 private:
  struct Robot {
    Robot(const SyntheticMatch& m, RobotKey k)
        : key(k),
          sim_pub(m.participant_, {k.partition()}),
          sensors(sim_pub, m.sensors_t_, dds::Qos::sensor_stream(4, true)),
          camera(sim_pub, m.camera_t_, dds::Qos::sensor_stream(2, true)),
          commands(sim_pub, m.commands_t_, dds::Qos::command(16)),
          vision(sim_pub, m.vision_t_, dds::Qos::sensor_stream(4, true)),
          status(sim_pub, m.status_t_, dds::Qos::state(1)) {}
    RobotKey key;
    dds::Publisher sim_pub;
    dds::Writer<qs_msg_BodySensors> sensors;
    dds::Writer<qs_msg_CameraFrame> camera;
    dds::Writer<qs_msg_JointCommand> commands;
    dds::Writer<qs_msg_VisionReport> vision;
    dds::Writer<qs_msg_RobotStatus> status;
    uint32_t frame = 0;
  };

  dds::Participant participant_;
  dds::Topic<qs_msg_BodySensors> sensors_t_;
  dds::Topic<qs_msg_JointCommand> commands_t_;
  dds::Topic<qs_msg_CameraFrame> camera_t_;
  dds::Topic<qs_msg_VisionReport> vision_t_;
  dds::Topic<qs_msg_RobotStatus> status_t_;
  dds::Topic<qs_msg_GameState> game_t_;
  dds::Topic<qs_msg_RefereeEvent> events_t_;
  dds::Topic<qs_msg_GroundTruth> truth_t_;
  dds::Publisher game_pub_, truth_pub_;
  dds::Writer<qs_msg_GameState> game_;
  dds::Writer<qs_msg_RefereeEvent> events_;
  dds::Writer<qs_msg_GroundTruth> truth_;
  std::vector<std::unique_ptr<Robot>> robots_;
  std::vector<uint8_t> pixels_;
  int camera_every_;
  uint64_t event_seq_ = 0;
  std::atomic<uint32_t> tick_{0};
  std::atomic<uint64_t> written_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace qs::faults
