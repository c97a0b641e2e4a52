// quadsoccer-robot: one robot's onboard program as its own process.
#include <CLI/CLI.hpp>

#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <thread>
#include <iostream>

#include "common/config/match_config.hpp"
#include "common/util/clock.hpp"
#include "services/robot/app/onboard_program.hpp"
#include "services/robot/app/robot_node.hpp"

using namespace qs;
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
  // real time: the vision thread, at a lower priority than locomotion (SPEC 2: it is more
  // important to put down a leg than to watch the scene); it pushes its results
  std::thread vision_thread;
  if (!lockstep) {
    vision_thread = std::thread([&] {
      setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 10);
      robot::CameraImage image;
      while (!finished && !dds::Shutdown::requested())
        if (node.wait_new_frame(image, 200ms)) node.send(program.see(image));
    });
  }
  qs_msg_BodySensors sensors;
  robot::CameraImage frame;
  while (!dds::Shutdown::requested()) {
    node.poll_game([&](const qs_msg_RefereeEvent& e) { program.on_event(e); });
    if (node.game().phase == qs_msg_PHASE_FINISHED) break;
    if (!node.next_sensors(sensors, 500ms)) continue;
    if (lockstep && sensors.camera_frame != 0) {
      // lockstep: the frame of this tick is seen before this tick's command, always
      if (node.wait_frame(sensors.camera_frame, frame, 2s)) node.send(program.see(frame));
      else ++missing_frames;
    }
    const auto out = program.act(sensors, node.game());
    node.send(out.command);
    if (out.status) node.send(*out.status);
  }
  finished = true;
  if (vision_thread.joinable()) vision_thread.join();

  // audit for the isolation tests: who this robot's readers were matched with
  std::string peers;
  for (const auto& p : node.matched_writer_participants()) peers += (peers.empty() ? "" : ",") + p;
  std::cout << key.partition() << ": sensor samples " << node.sensor_samples() << ", foreign samples "
            << node.foreign_samples() << ", missing frames " << missing_frames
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
