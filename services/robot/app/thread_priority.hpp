// Scheduling of the robot program's threads in real-time mode (the paper: locomotion and
// supervision first, monitoring next, vision last: it is more important to put down a leg
// than to watch the scene).
//
//   locomotion  SCHED_FIFO 20 if the process may (root or CAP_SYS_NICE), else the default
//               policy at nice 0; a real-time thread also gets RLIMIT_RTTIME (a runaway
//               loop that never blocks for 0.5 s is stopped by SIGXCPU instead of freezing
//               a core)
//   monitoring  SCHED_FIFO 10 if the process may, else nice 0
//   vision      SCHED_OTHER at nice 10: below both, and below the simulator
// Each call applies to the calling thread only and returns what it achieved, for the
// robot's start line ("locomotion SCHED_FIFO 20").
#pragma once

#include <string>

namespace qs::robot {

// SCHED_FIFO at `priority` (1..99) for this thread, or nice 0 if refused.
std::string make_thread_realtime(const char* name, int priority);
// SCHED_OTHER at `nice` (0..19) for this thread.
std::string make_thread_background(const char* name, int nice);

}  // namespace qs::robot
