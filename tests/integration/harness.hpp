// Multi-process test support: child processes with their output in a file, killed (by
// PID) when the test ends however it ends; a match file per test on its own DDS domain.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace qs::itest {

class ChildProcess {
 public:
  ChildProcess(const std::string& name, const std::vector<std::string>& argv);
  ~ChildProcess();  // SIGTERM, then SIGKILL after 3 s
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  // Waits for exit up to `timeout`; returns the exit code, or -1 on timeout / signal.
  int wait(std::chrono::milliseconds timeout);
  void kill_hard();  // SIGKILL, as a crash would
  // SIGTERM and wait (as Ctrl-C would); returns the exit code or -1.
  int terminate(std::chrono::milliseconds timeout);
  bool running();
  std::string output() const;  // everything written so far
  pid_t pid() const { return pid_; }

 private:
  std::string name_;
  std::string log_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
};

std::string bin(const std::string& tool);  // path of a built executable
std::string source_path(const std::string& rel);
// Writes a match file for `red` v `blue` robots of `duration` s, lockstep, returns its path.
std::string write_match(const std::string& name, int red, int blue, double duration, uint64_t seed,
                        const std::string& extra = "");
// The children of process `parent` (of every thread of it), from /proc.
std::vector<pid_t> children_of(pid_t parent);
// The pid of `parent`'s child whose command line contains `needle`, or -1.
pid_t child_with(pid_t parent, const std::string& needle);
// True while `pid` runs (a zombie or a vanished pid does not).
bool process_running(pid_t pid);
// Polls `cond` every 50 ms until true or timeout.
bool eventually(const std::function<bool()>& cond, std::chrono::milliseconds timeout);

}  // namespace qs::itest
