// The simulator core: one tick of the referee-simulator in plain C++, no DDS, no clock.
//
// Why sim/core and not sim/app: the tick is a library (qs_sim_core) that unit tests and
// tools link without a DDS participant; sim/app keeps only the loop that joins it to the
// DDS edge (sim/bridge), the wall clock and the reports.
//
// Reads: the match (tick, physics step, camera rate and size, seed, clock mode, robots),
// the referee's parameters, the field and robot models; per tick the robots' servo targets
// and the age of their last valid command (TickInputs).
// Writes: per tick the body sensors and camera frames of every robot (Sensing), then the
// referee's events and the ground truth after the step (TickOutputs); the hash trail.
// Owns: the physics world (ODE), the referee, the cameras; one SimRobot per robot.
// Cost: sense() renders the frames due (about 1 ms each for 176 x 144); step() runs
// tick / physics_step physics steps and one referee step.
//
// A tick k is two calls, because the robots' commands for tick k answer tick k's sensors:
//   1. sense(): every robot's body sensors (and ball-touch flag) of tick k, and a camera
//      frame for each robot not lost whose schedule is due (every schedule advances every
//      tick, a lost robot's too, so a robot that rejoins keeps its turn);
//   2. step(inputs): the targets of every robot not lost to the physics, tick /
//      physics_step physics steps, the referee judges the new world (in lockstep a
//      command's age counts ticks, in real time inputs give it in wall s), its placements
//      (with a seeded error of a few mm and degrees) and limp/revive orders are applied;
//      the tick advances and the world hash joins the hash trail.
// Same match, referee parameters and inputs give the same world hash after every tick.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "common/config/match_config.hpp"
#include "common/model/field_model.hpp"
#include "common/model/robot_model.hpp"
#include "common/util/hash.hpp"
#include "sim/core/camera_schedule.hpp"
#include "sim/core/servo_targets.hpp"
#include "sim/physics/physics_world.hpp"
#include "sim/referee/referee.hpp"
#include "sim/render/camera_renderer.hpp"

namespace qs::sim {

// Everything the simulator keeps per robot.
struct SimRobot {
  SimRobot(RobotKey k, int b, CameraSchedule s, uint64_t noise_seed)
      : key(k), body(b), camera(s), noise(noise_seed) {}
  RobotKey key;
  int body = -1;      // index in the physics world (and in SimWorld::robots())
  bool lost = false;  // the referee made it limp; no camera frames until it rejoins
  CameraSchedule camera;
  render::CameraNoise noise;    // seeded from the match seed and the robot's index
  uint32_t frame = 0;           // number of the last camera frame, 0 before the first
  std::vector<uint8_t> pixels;  // the last camera frame (YUYV)
  double walked_m = 0;          // m the trunk travelled on the carpet (placements are not walking)
  Eigen::Vector2d last_xy = Eigen::Vector2d::Zero();  // m, trunk, field frame, last tick
};

// What robot i gets at the start of a tick.
struct RobotSensing {
  physics::RobotSensorData body;
  bool ball_touch = false;    // touched the ball since its previous sensors
  uint32_t camera_frame = 0;  // frame taken this tick (pixels in SimRobot::pixels), 0 none
  uint64_t noise_key = 0;     // key of that frame's noise (camera_noise.hpp), 0 none
};

struct Sensing {
  uint32_t tick = 0;
  uint64_t sim_ns = 0;                      // simulated time of the tick
  int camera_width = 0, camera_height = 0;  // px
  float noise_sigma = 0;                    // levels of camera noise (0: none)
  std::vector<RobotSensing> robots;         // index as SimWorld::robots()
};

// What the DDS edge knows of robot i's commands when the tick steps.
struct RobotInput {
  ServoTargets targets;            // the last accepted targets (the stand pose before any)
  int64_t last_command_tick = -1;  // tick of the last accepted command, -1 none yet
  double wall_command_age_s = 0;   // real time only: wall s since it (since the start if none)
};

struct TickInputs {
  std::vector<RobotInput> robots;  // index as SimWorld::robots()
};

struct RobotTruth {
  RobotKey key;
  physics::TrunkState trunk;
  bool fallen = false;
  bool lost = false;
};

// The world after a tick (what GroundTruth carries).
struct WorldTruth {
  uint32_t tick = 0;
  double match_time = 0;  // s
  uint64_t world_hash = 0;
  physics::BallState ball;
  std::vector<RobotTruth> robots;
};

struct TickOutputs {
  std::vector<referee::RefereeEvent> events;  // the referee's, in order (seq is the edge's)
  bool finished = false;                      // the match is over
  WorldTruth truth;
};

// The game as the game state shows it (the clock mode, real-time factor and event
// sequence number are the edge's).
struct GameView {
  GamePhase phase = GamePhase::kInitial;
  uint32_t tick = 0;                    // the next tick to run
  double match_time = 0, duration = 0;  // s
  int half = 1, score_red = 0, score_blue = 0;
  Team kickoff = Team::kRed;
  int robots_alive = 0, robots_total = 0;
  uint64_t world_hash = 0;
  uint64_t seed = 0;
};

class SimWorld {
 public:
  // Robots start near the centre line until the referee's kick-off formation places them.
  // Throws std::invalid_argument if the referee or physics parameters are invalid.
  SimWorld(const config::MatchConfig& match, const referee::RefereeConfig& rules,
           const model::FieldModel& field, const model::RobotModel& robot_model);

  // sense_body() then render_due().
  const Sensing& sense();
  // The body sensors of tick k and the numbers of the frames due (none rendered yet), so
  // the edge can send the body sensors before the frames: robots without a frame act
  // while the frames render.
  const Sensing& sense_body();
  // Renders the frames sense_body() numbered into each robot's pixels (once per tick).
  void render_due();
  TickOutputs step(const TickInputs& inputs);
  // Leave INITIAL at the next step even if some robots are silent.
  void request_start() { referee_.request_start(); }

  uint32_t tick() const { return tick_; }
  bool lockstep() const { return match_.mode == config::ClockMode::kLockstep; }
  const std::vector<SimRobot>& robots() const { return robots_; }
  const referee::RefereeState& referee_state() const { return referee_.state(); }
  GameView game() const;
  // Physics state and score.
  uint64_t world_hash() const;
  // fnv_mix of every tick's world hash so far (replay --trail --digest).
  uint64_t trail_digest() const { return trail_digest_; }
  int steps_per_tick() const { return steps_per_tick_; }
  const physics::PhysicsWorld& physics() const { return physics_; }
  // For scenarios and tests: put the ball somewhere, push a robot.
  physics::PhysicsWorld& physics() { return physics_; }

 private:
  void build_scene();
  referee::WorldSnapshot snapshot(const TickInputs& inputs) const;
  void apply(const referee::RefereeActions& a);
  void track_walked(bool after_placement);
  WorldTruth truth() const;

  config::MatchConfig match_;
  model::FieldModel field_;
  model::RobotModel robot_model_;
  physics::PhysicsWorld physics_;
  referee::Referee referee_;
  render::CameraRenderer renderer_;
  int steps_per_tick_;
  std::vector<SimRobot> robots_;
  render::Scene scene_;
  Sensing sensing_;
  std::vector<int> touches_;  // robots that touched the ball this tick
  bool have_last_xy_ = false;
  std::mt19937_64 placement_rng_;
  uint64_t trail_digest_ = kFnvOffsetBasis;
  uint32_t tick_ = 0;
  bool rendered_tick_ = true;  // render_due() ran for the last sense_body()
};

}  // namespace qs::sim
