#include "services/robot/app/thread_priority.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace qs::robot {

namespace {
constexpr rlim_t kRtTimeUs = 500000;  // us of CPU without blocking before SIGXCPU
}

std::string make_thread_realtime(const char* name, int priority) {
  // the limit is per process and must be set before the policy (it applies at once)
  rlimit rt{};
  if (getrlimit(RLIMIT_RTTIME, &rt) == 0 &&
      (rt.rlim_cur == RLIM_INFINITY || rt.rlim_cur > kRtTimeUs)) {
    rt.rlim_cur = kRtTimeUs;
    if (rt.rlim_max != RLIM_INFINITY && rt.rlim_max < rt.rlim_cur) rt.rlim_cur = rt.rlim_max;
    setrlimit(RLIMIT_RTTIME, &rt);
  }
  sched_param p{};
  p.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  if (rc == 0) return std::string(name) + " SCHED_FIFO " + std::to_string(priority);
  return std::string(name) + " nice 0 (SCHED_FIFO refused: " + std::strerror(rc) + ")";
}

std::string make_thread_background(const char* name, int nice) {
  if (setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), nice) == 0)
    return std::string(name) + " nice " + std::to_string(nice);
  return std::string(name) + " nice ? (" + std::strerror(errno) + ")";
}

}  // namespace qs::robot
