// Child processes of the launcher: started with their output (stdout and stderr) piped
// back, prefixed and forwarded line by line to the launcher's stderr (its stdout holds the
// match's results only); stopped in order; never left behind (each child gets SIGTERM
// when the launcher dies, through PR_SET_PDEATHSIG).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <deque>
#include <string>
#include <vector>

namespace qs::launcher {

inline constexpr size_t kTailLines = 10;

struct Child {
  std::string name;  // "sim", "red/2", "monitor"
  std::vector<std::string> argv;
  pid_t pid = -1;
  int out_fd = -1;               // its stdout (its output: results, end-of-run figures)
  int err_fd = -1;               // its stderr (its log lines, at the level it was given)
  std::string partial;           // an unfinished stdout line
  std::string err_partial;       // an unfinished stderr line
  std::deque<std::string> tail;  // its last kTailLines complete lines (for a failure report)
  bool running = false;
  bool stop_requested = false;  // we asked it to stop: SIGTERM is then not a failure
  bool replaced = false;        // it crashed and was started again (--respawn): its exit is
                                // reported, not counted as a failure
  int status = 0;               // waitpid status once exited
  double cpu_s = -1;            // user + system CPU seconds once exited (-1 before)
  bool failed() const;
  std::string describe_exit() const;
};

class ProcessGroup {
 public:
  ~ProcessGroup();
  // Starts a child; throws std::runtime_error if fork/exec set-up fails.
  Child& start(const std::string& name, const std::vector<std::string>& argv);
  // Forwards output and reaps children for up to `wait`; returns the children that
  // exited during the call.
  std::vector<Child*> pump(std::chrono::milliseconds wait);
  // SIGTERM (and SIGCONT, for a stopped child) to one child, SIGKILL after `grace` if it is
  // still running; returns once it is reaped.
  void stop(Child& c, std::chrono::milliseconds grace);
  // SIGTERM to every child at once, then as stop() for each: at most about `grace` in all.
  void stop_all(std::chrono::milliseconds grace);
  std::deque<Child>& children() { return children_; }
  const std::deque<Child>& children() const { return children_; }
  // Where forwarded lines go; a progress line is erased first and redrawn by the caller.
  void set_progress_line(const std::string& line);
  // false: the children's stdout lines are kept in their tails but not forwarded (--quiet:
  // their log lines on stderr, warnings and errors then, are forwarded still).
  void set_relay_output(bool relay) { relay_output_ = relay; }

 private:
  void forward(Child& c, bool flush_all);
  // The complete lines of one of a child's pipes (all with `flush_all`) into its tail and,
  // when `relay`, into `out`.
  static void take_lines(Child& c, int fd, std::string& partial, bool flush_all, bool relay,
                         std::string& out);
  void emit(const std::string& text);
  std::deque<Child> children_;  // stable addresses
  std::string progress_;
  bool relay_output_ = true;
};

}  // namespace qs::launcher
