// How one robot's onboard program is scheduled (the paper's threads): which thread calls see(),
// act() and sends what, in which order, and who watches them.
//   Lockstep: one thread runs, per tick, the game state and events of that very tick, act(),
//     the command, the status and the belief, then the vision of the frame its sensors
//     announce (whose percepts the next tick's act() takes), in that fixed order, so a match is
//     reproducible. A sample that misses its deadline (the match's tick_deadline, at least
//     2 s) is acted without, and said once.
//   Real time: the paper's three threads (thread_priority.hpp): locomotion and supervision
//     (SCHED_FIFO: body sensors -> act() -> joint command every tick; fall detection and
//     stand-up pre-empt the gait inside act()), monitoring (publishes the status and belief the
//     locomotion thread leaves in a mailbox, and runs the watchdog), vision (nice 10:
//     frames -> see() -> vision report; its percepts are pushed to locomotion, which never
//     waits).
//
// Reads and writes through RobotNode (the DDS edge) only; prints the thread schedule,
// watchdog warnings and end-of-run timings and counts on stdout.
// Cost: per tick one act(), and one see() per frame; a watchdog check every <= 200 ms.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <latch>
#include <string>
#include <thread>

#include "common/util/stats.hpp"
#include "services/robot/app/mailbox.hpp"
#include "services/robot/app/onboard_program.hpp"
#include "services/robot/app/robot_node.hpp"

namespace qs::robot {

// Says once when a loop stops making progress: the body (no sensors for 1 s: the simulator
// gone or paused) or vision (nothing for 2 s while the body runs). A warning is said again
// only after the loop recovered (body: sensors within 100 ms; vision: a frame within 200 ms).
class Watchdog {
 public:
  static constexpr uint64_t kBodySilentNs = 1'000'000'000;
  static constexpr uint64_t kVisionSilentNs = 2'000'000'000;
  static constexpr uint64_t kBodyRecoveredNs = 100'000'000;
  static constexpr uint64_t kVisionRecoveredNs = 200'000'000;

  struct Warnings {
    bool body_silent = false;    // say "no body sensors for 1 s"
    bool vision_silent = false;  // say "vision produced nothing for 2 s while the body runs"
  };
  // `now_ns` and the steady times the body last got sensors and vision last saw a frame; a
  // progress time after `now_ns` (stamped meanwhile by another thread) counts as just now.
  Warnings check(uint64_t now_ns, uint64_t last_tick_ns, uint64_t last_frame_ns);

 private:
  bool warned_body_ = false, warned_vision_ = false;
};

// What a run did, for the end-of-run lines and the summary.
struct RunCounts {
  uint64_t ticks_acted = 0;     // act() calls
  uint64_t frames_seen = 0;     // see() calls
  uint64_t missing_frames = 0;  // lockstep: announced frames that never arrived in time
  bool deadline_hit = false;    // lockstep: a sample came too late, the run left its seed
  double dds_write_s = 0;       // lockstep: summed time in DDS writes (command, report, status)
  double wait_s = 0;            // lockstep: summed time waiting for sensors, game state, frames
};

class RobotScheduler {
 public:
  // `tick_deadline_s`: the match's; lockstep, a tick's game state or frame may take that
  // long (at least 2 s: as long as the simulator waits for this robot's command).
  RobotScheduler(RobotNode& node, OnboardProgram& program, double tick_deadline_s);
  ~RobotScheduler();  // stops and joins the threads it started
  RobotScheduler(const RobotScheduler&) = delete;
  RobotScheduler& operator=(const RobotScheduler&) = delete;

  // Waits for the simulator's game state and opens the streams its clock mode needs; false
  // on shutdown before it came.
  bool join();
  bool lockstep() const { return lockstep_; }
  // Plays until the match is finished or shutdown is requested, then stops the threads and
  // flushes what the robot wrote.
  void run();
  // The end-of-run lines: loop timings and the edge's counts (who the readers matched).
  void print_report() const;
  RunCounts counts() const;

 private:
  void start_threads();
  void vision_loop();
  void monitoring_loop();
  void stop_threads();
  // lockstep: waits for the frame the sensors announce, processes it and reports it
  void see_frame(const qs_msg_BodySensors& sensors, CameraImage& frame);
  void act_once(const qs_msg_BodySensors& sensors);
  void say_unreproducible(const std::string& what);
  std::string who() const { return node_.key().partition(); }

  RobotNode& node_;
  OnboardProgram& program_;
  std::chrono::nanoseconds sample_wait_;
  bool lockstep_ = false;
  RunCounts counts_;                      // but frames_seen:
  std::atomic<uint64_t> frames_seen_{0};  // real time: counted by the vision thread
  // real-time threads
  std::atomic<bool> finished_{false};
  std::thread vision_thread_, monitoring_thread_;
  std::latch threads_started_{2};
  std::string vision_sched_, monitoring_sched_;  // each written by its thread before the latch
  Mailbox<qs_msg_RobotStatus> status_mailbox_;
  Mailbox<BeliefSample> belief_mailbox_;  // left with the status, taken after it
  std::atomic<uint64_t> last_tick_steady_ns_, last_frame_steady_ns_;
  std::string schedule_;
  // timings of the locomotion loop: act() itself, and the simulator's sensor sample to the
  // command sent for it (DDS both ways included)
  Samples act_us_, sensor_to_command_us_;
};

}  // namespace qs::robot
