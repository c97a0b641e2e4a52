// The referee-simulator process: owns the physics world, the referee and the clock, and
// talks to the robots through the SimBridge.
//
// Per tick k (control period `tick`, a whole number of physics steps):
//   1. sensors of tick k (and a camera frame when due) to every live robot;
//   2. lockstep: wait for every live robot's command for tick k (deadline per tick; a
//      miss is counted for that robot); real time: take the newest commands;
//   3. apply the validated targets, step the physics tick/physics_step times;
//   4. the referee judges the new world; its placements and limp/revive orders are applied;
//   5. game state, referee events and ground truth are published;
//   6. real time: sleep until the wall clock catches up.
// Same seed and inputs in lockstep give the same world: the final hash is printed and
// published in the last game state.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/config/match_config.hpp"
#include "common/dds/dds.hpp"

namespace qs::sim {

struct SimulationOptions {
  config::MatchConfig match;
  dds::DomainConfig domain;
  bool wait_monitor = false;   // start only once a monitor reads ground truth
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

struct SimulationSummary {
  uint64_t ticks = 0;
  double simulated_s = 0;
  double wall_s = 0;
  uint64_t final_hash = 0;
  int score_red = 0, score_blue = 0;
};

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
