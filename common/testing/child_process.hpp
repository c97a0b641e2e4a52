// Test support: child processes, temporary directories and polling, for every test that runs
// the project's programs (tests/integration, tests/faults, the monitor's and the vision's
// process tests). The one helper for child processes: a child never outlives its test
// (killed by PID when the object goes, and by the kernel if the test itself dies), starts
// with default signal handling, runs in the source directory, and leaves its output in a
// file the test reads while it runs or after it ended.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace qs::test_support {

// What a finished child did. exit_code is its exit status, or 128 + N when signal N ended
// it (as a shell reports it); -1 only if it could not be started.
struct RunResult {
  int exit_code = -1;
  bool timed_out = false;  // killed because it outlived the timeout
  std::string out;         // stdout (and stderr when merged)
  std::string err;         // stderr when kept apart
};

struct ChildOptions {
  bool merge_stderr = true;  // false: stderr in a file of its own (errors())
  std::string workdir;       // "" = the source directory

  static ChildOptions stderr_apart() {
    ChildOptions o;
    o.merge_stderr = false;
    return o;
  }
};

class ChildProcess {
 public:
  ChildProcess(const std::string& name, const std::vector<std::string>& argv,
               ChildOptions options = {});
  ~ChildProcess();  // SIGTERM, then SIGKILL after 3 s; removes the output files
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Waits for exit up to `timeout`; the exit code, or -1 on timeout or death by a signal.
  int wait(std::chrono::milliseconds timeout);
  // Waits up to `timeout`, kills the child (SIGKILL) if it is still running, and returns
  // what it did with its output.
  RunResult finish(std::chrono::milliseconds timeout);
  void kill_hard();  // SIGKILL, as a crash would
  void signal(int sig);
  // SIGTERM and wait (as Ctrl-C would); returns the exit code or -1.
  int terminate(std::chrono::milliseconds timeout);
  bool running();
  std::string output() const;  // everything written so far (stdout, and stderr if merged)
  std::string errors() const;  // stderr so far when kept apart
  pid_t pid() const { return pid_; }

 private:
  std::string out_path_, err_path_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
};

// Runs a program to its end (killed after `timeout`).
RunResult run(const std::vector<std::string>& argv,
              std::chrono::milliseconds timeout = std::chrono::seconds(20),
              ChildOptions options = {});

// A fresh directory under /tmp, removed with everything in it.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A program's `--summary FILE` (common/util/run_summary.hpp) in a temporary directory of
// its own, so that a test reads the program's results instead of matching printed text.
class SummaryFile {
 public:
  const std::string& path() const { return path_; }
  // `argv` with "--summary FILE" appended.
  std::vector<std::string> with(std::vector<std::string> argv) const;
  // What the program wrote; throws std::runtime_error naming the file if it wrote none.
  nlohmann::json read() const;

 private:
  TempDir dir_;
  std::string path_ = dir_.file("summary.json");
};

// A program run to its end with --summary: what it did, and its summary (null when it
// wrote none).
struct SummaryRun {
  RunResult result;
  nlohmann::json summary;
};
SummaryRun run_with_summary(const std::vector<std::string>& argv,
                            std::chrono::milliseconds timeout = std::chrono::seconds(20),
                            ChildOptions options = {});

std::string read_file(const std::string& path);   // "" if it cannot be read
std::string bin(const std::string& tool);         // path of a built executable
std::string source_path(const std::string& rel);  // path of a file in the source tree

// Polls `cond` every `poll` until it holds (true) or `timeout` passes (false).
bool eventually(const std::function<bool()>& cond,
                std::chrono::milliseconds timeout = std::chrono::seconds(5),
                std::chrono::milliseconds poll = std::chrono::milliseconds(10));

// The children of process `parent` (of every thread of it), from /proc.
std::vector<pid_t> children_of(pid_t parent);
// The pid of `parent`'s child whose command line contains `needle`, or -1.
pid_t child_with(pid_t parent, const std::string& needle);
// True while `pid` runs (a zombie or a vanished pid does not).
bool process_running(pid_t pid);

}  // namespace qs::test_support
