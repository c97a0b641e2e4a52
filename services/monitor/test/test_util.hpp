// Test helpers for the monitor: a temporary directory, child processes of the tools, and
// polling helpers. Header only; for tests.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "common/testing/test_domain.hpp"

extern char** environ;

namespace qs::monitor::test {

// A fresh directory under /tmp, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "qs-monitor-test-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

// The path of one of the project's executables in the build tree: under QS_BINARY_DIR
// when CTest sets it, else found from this test binary (<build>/services/monitor/).
inline std::string tool(const std::string& name) {
  if (std::getenv("QS_BINARY_DIR")) return test_support::binary_dir() + "/bin/" + name;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe");
  return (exe.parent_path().parent_path().parent_path() / "bin" / name).string();
}

struct ChildResult {
  int exit_code = -1;  // 128 + signal if killed
  std::string out, err;
  bool timed_out = false;
};

// A tool run as a child process, its stdout and stderr captured in files; killed when
// the object goes out of scope.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const TempDir& dir) {
    static int serial = 0;
    const std::string tag = std::to_string(getpid()) + "-" + std::to_string(serial++);
    out_ = dir.file("child-" + tag + ".out");
    err_ = dir.file("child-" + tag + ".err");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    // the child starts with default signal handling whatever this process blocked
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none, both;
    sigemptyset(&none);
    sigemptyset(&both);
    sigaddset(&both, SIGINT);
    sigaddset(&both, SIGTERM);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &both);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const int rc = posix_spawn(&pid_, args[0], &fa, &attr, args.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&attr);
    if (rc != 0) throw std::runtime_error("cannot start " + argv[0]);
  }
  ~Child() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  void signal(int sig) const { kill(pid_, sig); }
  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      finish(status);
      return false;
    }
    return true;
  }
  // Waits for the exit; kills the child after `timeout`.
  ChildResult wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (running()) {
      if (std::chrono::steady_clock::now() >= deadline) {
        result_.timed_out = true;
        kill(pid_, SIGKILL);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    result_.out = read_file(out_);
    result_.err = read_file(err_);
    return result_;
  }
  std::string output_so_far() const { return read_file(out_); }

 private:
  void finish(int status) {
    result_.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    pid_ = 0;
  }
  pid_t pid_ = 0;
  std::string out_, err_;
  ChildResult result_;
};

// Runs a tool to its end.
inline ChildResult run_tool(const std::vector<std::string>& argv, const TempDir& dir,
                            std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
  Child c(argv, dir);
  return c.wait(timeout);
}

// Polls `done` every 10 ms for up to `timeout`; true once it holds.
inline bool eventually(const std::function<bool()>& done,
                       std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

inline size_t count_lines(const std::string& text) {
  size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

}  // namespace qs::monitor::test
