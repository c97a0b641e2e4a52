#include "services/robot/app/robot_scheduler.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "common/util/clock.hpp"
#include "services/robot/app/thread_priority.hpp"

namespace qs::robot {

using namespace std::chrono_literals;

Watchdog::Warnings Watchdog::check(uint64_t now_ns, uint64_t last_tick_ns, uint64_t last_frame_ns) {
  const uint64_t body_age = now_ns > last_tick_ns ? now_ns - last_tick_ns : 0;
  const uint64_t vision_age = now_ns > last_frame_ns ? now_ns - last_frame_ns : 0;
  Warnings w;
  if (!warned_body_ && body_age > kBodySilentNs) w.body_silent = warned_body_ = true;
  if (body_age < kBodyRecoveredNs) warned_body_ = false;
  if (!warned_vision_ && vision_age > kVisionSilentNs && body_age < kBodyRecoveredNs)
    w.vision_silent = warned_vision_ = true;
  if (vision_age < kVisionRecoveredNs) warned_vision_ = false;
  return w;
}

RobotScheduler::RobotScheduler(RobotNode& node, OnboardProgram& program, double tick_deadline_s)
    : node_(node),
      program_(program),
      sample_wait_(std::chrono::duration_cast<std::chrono::nanoseconds>(
          std::chrono::duration<double>(std::max(tick_deadline_s, 2.0)))),
      last_tick_steady_ns_(steady_ns()),
      last_frame_steady_ns_(steady_ns()) {}

RobotScheduler::~RobotScheduler() { stop_threads(); }

bool RobotScheduler::join() {
  spdlog::info("{}: waiting for the simulator on domain {}", who(), node_.domain_id());
  const auto game = node_.wait_for_game();
  if (!game) return false;
  lockstep_ = game->clock == qs_msg_CLOCK_MODE_LOCKSTEP;
  spdlog::debug("{}: first game state: tick {}, phase {}, {} robots", who(), game->tick,
                static_cast<int>(game->phase), game->robots_total);
  node_.open_streams(lockstep_);
  spdlog::info("{}: joined ({})", who(), lockstep_ ? "lockstep" : "real time");
  return true;
}

RunCounts RobotScheduler::counts() const {
  RunCounts c = counts_;
  c.frames_seen = frames_seen_;
  return c;
}

void RobotScheduler::start_threads() {
  schedule_ = "lockstep: vision, locomotion, status in a fixed order per tick";
  if (lockstep_) return;
  schedule_ = make_thread_realtime("locomotion", 20);
  vision_thread_ = std::thread([this] {
    vision_sched_ = make_thread_background("vision", 10);
    threads_started_.count_down();
    vision_loop();
  });
  monitoring_thread_ = std::thread([this] {
    monitoring_sched_ = make_thread_realtime("monitoring", 10);
    threads_started_.count_down();
    monitoring_loop();
  });
  threads_started_.wait();  // both threads said how they are scheduled
  schedule_ += ", " + monitoring_sched_ + ", " + vision_sched_;
}

void RobotScheduler::vision_loop() {
  CameraImage image;
  while (!finished_ && !dds::Shutdown::requested())
    if (node_.wait_new_frame(image, 200ms)) {
      node_.send(program_.see(image));
      ++frames_seen_;
      last_frame_steady_ns_ = steady_ns();
    }
}

void RobotScheduler::monitoring_loop() {
  Watchdog watchdog;
  while (!finished_ && !dds::Shutdown::requested()) {
    if (const auto status = status_mailbox_.wait_take(200ms)) node_.send(*status);
    if (auto belief = belief_mailbox_.take()) node_.send(belief->msg());
    const Watchdog::Warnings w =
        watchdog.check(steady_ns(), last_tick_steady_ns_, last_frame_steady_ns_);
    if (w.body_silent)
      spdlog::warn("{}: warning: no body sensors for 1 s (simulator gone or paused?)", who());
    if (w.vision_silent)
      spdlog::warn("{}: warning: vision produced nothing for 2 s while the body runs", who());
  }
}

void RobotScheduler::stop_threads() {
  finished_ = true;
  status_mailbox_.close();
  if (vision_thread_.joinable()) vision_thread_.join();
  if (monitoring_thread_.joinable()) monitoring_thread_.join();
}

void RobotScheduler::say_unreproducible(const std::string& what) {
  if (counts_.deadline_hit) return;
  counts_.deadline_hit = true;
  spdlog::warn(
      "{}: warning: {} did not arrive in time; acting without it, so this lockstep match no "
      "longer follows from its seed alone",
      who(), what);
}

void RobotScheduler::run() {
  start_threads();
  spdlog::info("{}: threads: {}", who(), schedule_);
  qs_msg_BodySensors sensors;
  CameraImage frame;
  const auto on_event = [&](const qs_msg_RefereeEvent& e) { program_.on_event(e); };
  while (!dds::Shutdown::requested()) {
    if (!lockstep_) node_.poll_game(on_event);
    if (node_.game().phase == qs_msg_PHASE_FINISHED) break;
    uint64_t w0 = steady_ns();
    const bool got = node_.next_sensors(sensors, 500ms);
    counts_.wait_s += (steady_ns() - w0) / 1e9;
    if (!got) {
      if (lockstep_) node_.refresh_game();  // only to notice the end; events wait for their tick
      continue;
    }
    last_tick_steady_ns_ = steady_ns();
    // lockstep: act on the simulator's game state and events for this very tick, never on
    // whichever arrived first (sensors and game state travel on different topics)
    w0 = steady_ns();
    if (lockstep_ && !node_.sync_game(sensors.tick, sample_wait_, on_event) &&
        !dds::Shutdown::requested())
      say_unreproducible("the game state of tick " + std::to_string(sensors.tick));
    counts_.wait_s += (steady_ns() - w0) / 1e9;
    act_once(sensors);
    // lockstep: the frame taken at this tick is seen after this tick's command and before
    // the next one's, always: its objects reach the strategy one tick (10 ms) after the
    // capture, and the simulator renders it while this robot acts instead of before
    if (lockstep_ && sensors.camera_frame != 0) see_frame(sensors, frame);
  }
  stop_threads();
  if (!node_.flush(2000ms))
    spdlog::warn("{}: warning: not every reader acknowledged the last samples within 2 s", who());
}

void RobotScheduler::see_frame(const qs_msg_BodySensors& sensors, CameraImage& frame) {
  const uint64_t w0 = steady_ns();
  const bool have = node_.wait_frame(sensors.camera_frame, frame, sample_wait_);
  counts_.wait_s += (steady_ns() - w0) / 1e9;
  if (have) {
    const auto report = program_.see(frame);
    const uint64_t s0 = steady_ns();
    node_.send(report);
    counts_.dds_write_s += (steady_ns() - s0) / 1e9;
    ++frames_seen_;
  } else if (!dds::Shutdown::requested()) {
    ++counts_.missing_frames;
    say_unreproducible("camera frame " + std::to_string(sensors.camera_frame) + " of tick " +
                       std::to_string(sensors.tick));
  }
}

void RobotScheduler::act_once(const qs_msg_BodySensors& sensors) {
  const uint64_t t0 = steady_ns();
  const auto out = program_.act(sensors, node_.game());
  const uint64_t w0 = steady_ns();
  node_.send(out.command);
  const uint64_t w1 = steady_ns();
  counts_.dds_write_s += (w1 - w0) / 1e9;
  ++counts_.ticks_acted;
  act_us_.add(static_cast<double>(w1 - t0) / 1e3);
  const int64_t source = node_.last_sensors_source_ns();
  if (source > 0)
    sensor_to_command_us_.add(static_cast<double>(static_cast<int64_t>(wall_ns()) - source) / 1e3);
  if (!out.status) return;
  auto belief = out.belief;
  if (lockstep_) {
    const uint64_t s0 = steady_ns();
    node_.send(*out.status);
    if (belief) node_.send(belief->msg());
    counts_.dds_write_s += (steady_ns() - s0) / 1e9;
  } else {
    if (belief) belief_mailbox_.put(std::move(*belief));
    status_mailbox_.put(*out.status);
  }
}

void RobotScheduler::print_report() const {
  char timing[256];
  std::snprintf(timing, sizeof timing,
                "locomotion tick p50 %.0f us, p99 %.0f us, max %.0f us; sensors to command p50 "
                "%.0f us, p99 %.0f us, "
                "max %.0f us over %zu ticks",
                act_us_.quantile(0.5), act_us_.quantile(0.99), act_us_.max(),
                sensor_to_command_us_.quantile(0.5), sensor_to_command_us_.quantile(0.99),
                sensor_to_command_us_.max(), act_us_.size());
  std::cout << who() << ": " << timing << std::endl;

  // audit for the isolation tests: who this robot's readers were matched with
  std::string peers;
  for (const auto& p : node_.matched_writer_participants()) peers += (peers.empty() ? "" : ",") + p;
  std::cout << who() << ": sensor samples " << node_.sensor_samples() << ", foreign samples "
            << node_.foreign_samples() << ", missing frames " << counts_.missing_frames
            << ", late game states " << node_.late_game_states() << ", ticks received twice "
            << node_.repeated_sensors() << ", frames refused " << node_.refused_frames()
            << ", matched writers [" << peers << "]" << std::endl;
}

}  // namespace qs::robot
