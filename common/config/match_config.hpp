// A match description (deploy/matches/*.yaml): who plays, for how long, with which world,
// seed, clock mode, DDS domain, log and the referee's parameters. Read by the launcher, the
// simulator and the robots. One table (match_schema()) holds every key, its type, unit,
// default and range: it loads, validates and writes a match, and docs/config.md is made from
// it (quadsoccer-config-doc).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/config/referee_config.hpp"
#include "common/config/schema.hpp"
#include "common/util/robot_id.hpp"

namespace qs::config {

enum class ClockMode { kLockstep, kRealtime };

struct TeamConfig {
  std::vector<int> numbers;  // robot numbers, 1..11, unique
  std::string program =
      "default";      // "learning" (weighted rules), "fixed" (four-point model), "stand"
  std::string rules;  // rule file for the learning program
  // a team library adding roles and predicates the rule file may name
  // (services/robot/strategy/team_loader.hpp: lib<library>.so on the team search path)
  std::string library;
  bool operator==(const TeamConfig&) const = default;
};

struct LearningConfig {
  double C = 120.0;         // weight gained by the selected rule on a ball touch
  double B = 3000.0;        // weight gained on a goal
  double epsilon = 0.003;   // decay per 200 ms cycle of rules that did not fire
  std::string weights_dir;  // "" = fresh weights; a folder: loaded at the start, saved at the end
  bool operator==(const LearningConfig&) const = default;
};

inline constexpr uint64_t kMaxSeed = 9'000'000'000'000'000;  // exact as a YAML number (double)

// The referee's parameters a match gets when its file is silent: RefereeConfig's own, but a
// 2 s half-time break.
inline RefereeConfig match_referee_defaults() {
  RefereeConfig r;
  r.halftime_s = 2.0;
  return r;
}

struct MatchConfig {
  std::string name = "default";
  std::string file;         // where it was read from ("" for built-in defaults)
  double duration = 120.0;  // s, simulated, whole match
  int halves = 2;
  uint64_t seed = 1;
  ClockMode mode = ClockMode::kLockstep;
  uint32_t domain = 7;  // DDS domain id
  std::string log;      // recording path; "" = no monitor
  std::string field = "deploy/fields/default.yaml";
  std::string robot_model = "deploy/robots/quadruped.yaml";
  // vision calibration for the field and lighting; "" = the vision's built-in draft. A match
  // file's `calibration: auto` (or no key) means calibration_for_field(field).
  std::string calibration;
  TeamConfig red;
  TeamConfig blue;
  // simulator timing
  double tick = 0.01;           // s, control period (sensors out, commands in)
  double physics_step = 0.005;  // s
  int physics_threads = 1;      // threads stepping separate physics islands (same result as 1)
  double camera_rate = 15.0;    // frames/s
  int camera_width = 176;       // px
  int camera_height = 144;      // px
  double tick_deadline = 10.0;  // s of wall time a lockstep tick waits for a live robot's command
                                // (a dead or stopped process is not waited for: its DDS lease ends)
  double join_timeout = 60.0;   // s of wall time to wait for every robot at start
  // s of wall time the launcher gives every process to be ready (each robot joined, the
  // monitor recording) before kick-off; not ready by then: the match does not start
  double start_timeout = 10.0;
  // the referee's pauses and thresholds (its duration and halves are not read: the match's
  // own above are, see referee_rules())
  RefereeConfig referee = match_referee_defaults();
  // monitor
  int camera_every = 15;  // record every Nth camera frame per robot (1 = all)
  LearningConfig learning;

  std::vector<RobotKey> robots() const;
  // The referee's parameters for this match: `referee` with the match's duration and halves.
  RefereeConfig referee_rules() const;
  // Throws ConfigError naming the field and value: every key's range (match_schema()), then
  // what ties keys together (tick and physics_step, camera_rate and tick, the teams).
  void validate() const;
  bool operator==(const MatchConfig&) const = default;
};

// Every key of a match file (`file` is none: it is where the file was read from).
const Schema<MatchConfig>& match_schema();
// Loads a match file; throws ConfigError with file, line, key and value.
MatchConfig load_match_config(const std::string& path);
// The same from a match description's text (e.g. the one a recording carries); `name`
// stands for the file in messages.
MatchConfig parse_match_config(const std::string& text, const std::string& name);
// The match as a YAML document of every key (calibration resolved, never "auto"), which
// load_match_config reads back into an equal MatchConfig (its `file` aside).
std::string match_config_yaml(const MatchConfig& m);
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
