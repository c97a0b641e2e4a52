// The referee-simulator process: the loop joining the DDS-free core (sim/core/sim_world.hpp:
// physics, referee, cameras) to its DDS edge (sim/bridge/sim_bridge.hpp) and the wall clock.
//
// Per tick k (control period `tick`, a whole number of physics steps):
//   1. the core's sensors of tick k (and camera frames when due) to every live robot;
//   2. lockstep: wait for every live robot's command for tick k (deadline per tick; a
//      miss is counted for that robot); real time: take the newest commands;
//   3. the core steps with the validated targets: physics, referee, placements, limp/revive;
//   4. referee events (then the commands rejected this tick), game state and ground truth
//      are published;
//   5. real time: sleep until the wall clock catches up.
// Same seed and inputs in lockstep give the same world: the final hash and the hash trail
// digest are printed, the final hash is published in the last game state.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/config/match_config.hpp"
#include "common/dds/dds.hpp"
#include "sim/bridge/command_validator.hpp"

namespace qs::sim {

struct SimulationOptions {
  config::MatchConfig match;
  dds::DomainConfig domain;
  bool wait_monitor = false;  // start only once a monitor reads ground truth
  // > 0: s of wall time for every robot (and the monitor if waited for) to be matched;
  // after it run() throws StartTimeout naming who is missing instead of starting with
  // fewer (the launcher's supervision). 0: match.join_timeout, then start anyway.
  double start_timeout = 0;
};

// Not every participant was ready within SimulationOptions::start_timeout; what() names
// each one missing and what it lacks.
class StartTimeout : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RobotRunSummary {
  RobotKey robot;
  uint64_t missed_ticks = 0;  // lockstep: waited for and not answered
  CommandCounters commands;
  double walked_m = 0;
  bool lost = false;  // at the end
};

// One stage of the simulator's tick: its cost per tick in microseconds.
struct StageCost {
  std::string name;
  double p50_us = 0, p99_us = 0, mean_us = 0;
};

struct SimulationSummary {
  uint64_t ticks = 0;
  double simulated_s = 0;
  double wall_s = 0;
  double real_time_factor = 0;  // simulated_s / wall_s
  uint64_t final_hash = 0;
  uint64_t trail_digest = 0;
  int score_red = 0, score_blue = 0;
  uint64_t deadline_misses = 0;  // lockstep: ticks a live robot did not answer in time
  std::vector<RobotRunSummary> robots;
  // per tick: render (sensors and due cameras), sensor_writes, wait_commands, step (physics
  // and referee), output_writes (events, game state, ground truth)
  std::vector<StageCost> stages;
  double physics_collision_us = 0, physics_solver_us = 0, physics_other_us = 0;  // per step
  int physics_steps_per_tick = 0;
};

// The end-of-run summary of quadsoccer-sim (common/util/run_summary.hpp): program,
// exit_code, ticks, simulated_s, wall_s, real_time_factor, hash_trail_digest and
// final_world_hash ("0x" and 16 hex digits), score {red, blue}, lockstep_deadline_misses,
// robots_lost (names), robots (per robot: name, missed_ticks, accepted, clamped, rejected
// {stale, future, non_finite, foreign}, walked_m, lost), stages_us_per_tick {stage: {p50,
// p99, mean}} and physics_us_per_step {collision, solver, other, steps_per_tick}.
nlohmann::json summary_json(const SimulationSummary& s, int exit_code);

class Simulation {
 public:
  explicit Simulation(const SimulationOptions& options);
  ~Simulation();
  // Runs the match to its end (or shutdown); prints a summary.
  SimulationSummary run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace qs::sim
