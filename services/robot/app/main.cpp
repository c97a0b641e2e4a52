// quadsoccer-robot: one robot's onboard program as its own process.
#include <CLI/CLI.hpp>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <cstring>
#include <thread>
#include <iostream>

#include "common/config/match_config.hpp"
#include "common/util/clock.hpp"
#include "common/util/stats.hpp"
#include "services/robot/app/onboard_program.hpp"
#include "services/robot/app/robot_node.hpp"
#include "services/robot/app/thread_priority.hpp"

using namespace qs;
using qs::robot::make_thread_background;
using qs::robot::make_thread_realtime;
using namespace std::chrono_literals;

namespace {

int do_main(int argc, char** argv) {
  CLI::App app{"quadsoccer robot: one robot's onboard program (vision, locomotion, strategy)"};
  std::string team;
  int number = 0;
  dds::DomainConfig domain;
  std::string match_file;
  app.add_option("--team", team, "red or blue")->required();
  app.add_option("--number", number, "robot number, 1..11")->required();
  app.add_option("--domain", domain.domain_id, "DDS domain id (0..230)");
  app.add_option("--dds-config", domain.config_file, "Cyclone XML for multi-host use (default: loopback only)");
  app.add_option("--match", match_file, "match file (program, rules, learning parameters)");
  CLI11_PARSE(app, argc, argv);

  RobotKey key;
  config::MatchConfig match;
  try {
    key = make_robot_key(team, number);
    if (!match_file.empty()) match = config::load_match_config(match_file);
    if (!match_file.empty() && !app.get_option("--domain")->count()) domain.domain_id = match.domain;
    domain.validate();
  } catch (const std::exception& e) {
    std::cerr << "quadsoccer-robot: " << e.what() << "\n";
    return 2;
  }

  robot::RobotNode node(domain, key);
  robot::OnboardProgram program(key, match);
  std::cout << key.partition() << ": waiting for the simulator on domain " << domain.domain_id << std::endl;
  const auto game = node.wait_for_game();
  if (!game) return 0;
  const bool lockstep = game->clock == qs_msg_CLOCK_LOCKSTEP;
  node.open_streams(lockstep);
  std::cout << key.partition() << ": joined (" << (lockstep ? "lockstep" : "real time") << ")" << std::endl;

  std::atomic<bool> finished{false};
  uint64_t missing_frames = 0;
  // Lockstep: one thread runs vision, then locomotion and supervision, then publishes the
  // status, in that fixed order per tick, so a match is reproducible.
  // Real time: the paper's three threads (thread_priority.hpp): locomotion and supervision
  // (SCHED_FIFO: body sensors -> act() -> joint command every tick; fall detection and
  // stand-up pre-empt the gait inside act()), monitoring (publishes the status the
  // locomotion thread leaves, and watches both other threads), vision (nice 10: frames ->
  // see() -> vision report; its percepts are pushed to locomotion, which never waits).
  std::thread vision_thread, monitoring_thread;
  std::mutex status_mutex;
  std::condition_variable status_ready;
  std::optional<qs_msg_RobotStatus> status_mailbox;
  std::atomic<uint64_t> last_tick_steady_ns{steady_ns()}, last_frame_steady_ns{steady_ns()};
  std::string schedule = "lockstep: vision, locomotion, status in a fixed order per tick";
  if (!lockstep) {
    schedule = make_thread_realtime("locomotion", 20);
    std::mutex started_mutex;
    std::string vision_sched, monitoring_sched;
    vision_thread = std::thread([&] {
      {
        std::lock_guard<std::mutex> l(started_mutex);
        vision_sched = make_thread_background("vision", 10);
      }
      robot::CameraImage image;
      while (!finished && !dds::Shutdown::requested())
        if (node.wait_new_frame(image, 200ms)) {
          node.send(program.see(image));
          last_frame_steady_ns = steady_ns();
        }
    });
    monitoring_thread = std::thread([&] {
      {
        std::lock_guard<std::mutex> l(started_mutex);
        monitoring_sched = make_thread_realtime("monitoring", 10);
      }
      bool warned_loco = false, warned_vision = false;
      std::unique_lock<std::mutex> lock(status_mutex);
      while (!finished && !dds::Shutdown::requested()) {
        status_ready.wait_for(lock, 200ms, [&] { return status_mailbox.has_value() || finished.load(); });
        if (status_mailbox) {
          const qs_msg_RobotStatus st = *status_mailbox;
          status_mailbox.reset();
          lock.unlock();
          node.send(st);
          lock.lock();
        }
        // watchdog: say once when a thread stops making progress (the loop ends with the match)
        const uint64_t now = steady_ns();
        if (!warned_loco && now - last_tick_steady_ns > 1'000'000'000ull) {
          std::cout << key.partition() << ": warning: no body sensors for 1 s (simulator gone or paused?)" << std::endl;
          warned_loco = true;
        }
        if (now - last_tick_steady_ns < 100'000'000ull) warned_loco = false;
        if (!warned_vision && now - last_frame_steady_ns > 2'000'000'000ull &&
            now - last_tick_steady_ns < 100'000'000ull) {
          std::cout << key.partition() << ": warning: vision produced nothing for 2 s while the body runs" << std::endl;
          warned_vision = true;
        }
        if (now - last_frame_steady_ns < 200'000'000ull) warned_vision = false;
      }
    });
    std::this_thread::sleep_for(10ms);  // let both threads say how they are scheduled
    std::lock_guard<std::mutex> l(started_mutex);
    schedule += ", " + monitoring_sched + ", " + vision_sched;
  }
  std::cout << key.partition() << ": threads: " << schedule << std::endl;

  // timings of the locomotion loop: act() itself, and the simulator's sensor sample to
  // the command sent for it (DDS both ways included)
  Samples act_us, sensor_to_command_us;
  qs_msg_BodySensors sensors;
  robot::CameraImage frame;
  const auto on_event = [&](const qs_msg_RefereeEvent& e) { program.on_event(e); };
  // lockstep: how long a tick's game state or frame may take (as long as the simulator waits
  // for this robot's command); acting without it would make the course depend on timing
  const auto sample_wait = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(std::max(match.tick_deadline, 2.0)));
  bool said_unreproducible = false;
  const auto say_unreproducible = [&](const std::string& what) {
    if (said_unreproducible) return;
    said_unreproducible = true;
    std::cout << key.partition() << ": warning: " << what << " did not arrive in time; acting without it, so this "
              << "lockstep match no longer follows from its seed alone" << std::endl;
  };
  while (!dds::Shutdown::requested()) {
    if (!lockstep) node.poll_game(on_event);
    if (node.game().phase == qs_msg_PHASE_FINISHED) break;
    if (!node.next_sensors(sensors, 500ms)) {
      if (lockstep) node.refresh_game();  // only to notice the end; events wait for their tick
      continue;
    }
    last_tick_steady_ns = steady_ns();
    // lockstep: act on the simulator's game state and events for this very tick, never on
    // whichever arrived first (sensors and game state travel on different topics)
    if (lockstep && !node.sync_game(sensors.tick, sample_wait, on_event) && !dds::Shutdown::requested())
      say_unreproducible("the game state of tick " + std::to_string(sensors.tick));
    if (lockstep && sensors.camera_frame != 0) {
      // lockstep: the frame of this tick is seen before this tick's command, always
      if (node.wait_frame(sensors.camera_frame, frame, sample_wait)) {
        node.send(program.see(frame));
      } else if (!dds::Shutdown::requested()) {
        ++missing_frames;
        say_unreproducible("camera frame " + std::to_string(sensors.camera_frame) + " of tick " +
                           std::to_string(sensors.tick));
      }
    }
    const uint64_t t0 = steady_ns();
    const auto out = program.act(sensors, node.game());
    node.send(out.command);
    act_us.add(static_cast<double>(steady_ns() - t0) / 1e3);
    const int64_t source = node.last_sensors_source_ns();
    if (source > 0) sensor_to_command_us.add(static_cast<double>(static_cast<int64_t>(wall_ns()) - source) / 1e3);
    if (out.status) {
      if (lockstep) {
        node.send(*out.status);
      } else {
        std::lock_guard<std::mutex> l(status_mutex);
        status_mailbox = out.status;
        status_ready.notify_one();
      }
    }
  }
  finished = true;
  status_ready.notify_all();
  if (vision_thread.joinable()) vision_thread.join();
  if (monitoring_thread.joinable()) monitoring_thread.join();
  if (!node.flush(2000ms))
    std::cout << key.partition() << ": warning: not every reader acknowledged the last samples within 2 s" << std::endl;

  char timing[256];
  std::snprintf(timing, sizeof timing,
                "locomotion tick p50 %.0f us, p99 %.0f us, max %.0f us; sensors to command p50 %.0f us, p99 %.0f us, "
                "max %.0f us over %zu ticks",
                act_us.quantile(0.5), act_us.quantile(0.99), act_us.max(), sensor_to_command_us.quantile(0.5),
                sensor_to_command_us.quantile(0.99), sensor_to_command_us.max(), act_us.size());
  std::cout << key.partition() << ": " << timing << std::endl;

  // audit for the isolation tests: who this robot's readers were matched with
  std::string peers;
  for (const auto& p : node.matched_writer_participants()) peers += (peers.empty() ? "" : ",") + p;
  std::cout << key.partition() << ": sensor samples " << node.sensor_samples() << ", foreign samples "
            << node.foreign_samples() << ", missing frames " << missing_frames << ", late game states "
            << node.late_game_states() << ", ticks received twice " << node.repeated_sensors()
            << ", frames refused " << node.refused_frames()
            << ", matched writers [" << peers << "]" << std::endl;
  std::cout << key.partition() << ": " << program.finish() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  dds::Shutdown::install();
  try {
    return do_main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "quadsoccer-robot: " << e.what() << "\n";
    return 1;
  }
}
