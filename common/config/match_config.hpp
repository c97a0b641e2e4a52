// A match description (deploy/matches/*.yaml): who plays, for how long, with which world,
// seed, clock mode, DDS domain and log. Read by the launcher, the simulator and the robots.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/util/robot_id.hpp"

namespace qs::config {

enum class ClockMode { kLockstep, kRealtime };

struct TeamConfig {
  std::vector<int> numbers;        // robot numbers, 1..11, unique
  std::string program = "default"; // "learning" (weighted rules), "fixed" (four-point model), "stand"
  std::string rules;               // rule file for the learning program
};

struct LearningConfig {
  double C = 120.0;        // weight gained by the selected rule on a ball touch
  double B = 3000.0;       // weight gained on a goal
  double epsilon = 0.003;  // decay per 200 ms cycle of rules that did not fire
  std::string weights_dir = "logs/weights";  // weights saved at the end, loaded at the start
};

inline constexpr uint64_t kMaxSeed = 9'000'000'000'000'000;  // exact as a YAML number (double)

struct MatchConfig {
  std::string name = "default";
  std::string file;                 // where it was read from ("" for built-in defaults)
  double duration = 120.0;          // s, simulated, whole match
  int halves = 2;
  uint64_t seed = 1;
  ClockMode mode = ClockMode::kLockstep;
  uint32_t domain = 7;              // DDS domain id
  std::string log;                  // recording path; "" = no monitor
  std::string field = "deploy/fields/default.yaml";
  std::string robot_model = "deploy/robots/quadruped.yaml";
  // vision calibration for the field and lighting; "" = the vision's built-in draft. A match
  // file's `calibration: auto` (or no key) means calibration_for_field(field).
  std::string calibration;
  TeamConfig red;
  TeamConfig blue;
  // simulator timing
  double tick = 0.01;               // s, control period (sensors out, commands in)
  double physics_step = 0.002;      // s
  double camera_rate = 15.0;        // frames/s
  int camera_width = 176;           // px
  int camera_height = 144;          // px
  double tick_deadline = 10.0;      // s of wall time a lockstep tick waits for a live robot's command
                                    // (a dead or stopped process is not waited for: its DDS lease ends)
  double join_timeout = 60.0;       // s of wall time to wait for every robot at start
  // s of wall time the launcher gives every process to be ready (each robot joined, the
  // monitor recording) before kick-off; not ready by then: the match does not start
  double start_timeout = 10.0;
  // referee
  double ball_stuck_s = 15.0;
  double fallen_reset_s = 0.0;      // 0 = off: robots get up by themselves
  double lost_after_s = 2.0;        // s without commands before a robot is lost: simulated s (ticks)
                                    // in lockstep, wall s in real time
  // monitor
  int camera_every = 15;            // record every Nth camera frame per robot (1 = all)
  LearningConfig learning;

  std::vector<RobotKey> robots() const;
  // Throws ConfigError naming the field and value.
  void validate() const;
};

// Loads a match file; throws ConfigError with file, line, key and value.
MatchConfig load_match_config(const std::string& path);
// The calibration fitted for a field's lighting: deploy/calibration/<lighting.kind>.yaml
// (overhead or spotlights, as the field file's `lighting.kind`; overhead if the file has no
// such key or cannot be read, which the field's own loader reports). Relative to the working
// folder, like the match's other paths.
std::string calibration_for_field(const std::string& field_path);
// Teams of N robots numbered 1..N.
std::vector<int> numbers_1_to(int n);
const char* clock_mode_name(ClockMode m);
ClockMode parse_clock_mode(const std::string& text);

}  // namespace qs::config
