#include "tests/integration/harness.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/testing/test_domain.hpp"

namespace qs::itest {

ChildProcess::ChildProcess(const std::string& name, const std::vector<std::string>& argv)
    : name_(name), log_("/tmp/qs-itest-" + std::to_string(getpid()) + "-" + name + ".log") {
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the test
    if (getppid() != parent) _exit(127);
    const int fd = open(log_.c_str(), O_CREAT | O_TRUNC | O_WRONLY, 0644);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    if (chdir(test_support::source_dir().c_str()) != 0) _exit(126);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && running()) {
    kill(pid_, SIGTERM);
    if (wait(std::chrono::milliseconds(3000)) == -1 && running()) {
      kill(pid_, SIGKILL);
      wait(std::chrono::milliseconds(3000));
    }
  }
  unlink(log_.c_str());
}

bool ChildProcess::running() {
  if (reaped_) return false;
  if (waitpid(pid_, &status_, WNOHANG) == pid_) reaped_ = true;
  return !reaped_;
}

int ChildProcess::wait(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (running() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (!reaped_) return -1;
  return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
}

void ChildProcess::kill_hard() {
  if (running()) kill(pid_, SIGKILL);
}

int ChildProcess::terminate(std::chrono::milliseconds timeout) {
  if (running()) kill(pid_, SIGTERM);
  return wait(timeout);
}

std::string ChildProcess::output() const {
  std::ifstream in(log_);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string bin(const std::string& tool) { return test_support::binary_dir() + "/bin/" + tool; }
std::string source_path(const std::string& rel) { return test_support::source_dir() + "/" + rel; }

std::string write_match(const std::string& name, int red, int blue, double duration, uint64_t seed,
                        const std::string& extra) {
  const std::string path = "/tmp/qs-itest-" + std::to_string(getpid()) + "-" + name + ".yaml";
  std::ofstream out(path);
  out << "name: " << name << "\nduration: " << duration << "\nhalves: 1\nseed: " << seed
      << "\nmode: lockstep\ndomain: " << test_support::test_domain() << "\nteams:\n  red:\n    numbers: [";
  for (int i = 1; i <= red; ++i) out << (i > 1 ? ", " : "") << i;
  out << "]\n    program: stand\n  blue:\n    numbers: [";
  for (int i = 1; i <= blue; ++i) out << (i > 1 ? ", " : "") << i;
  out << "]\n    program: stand\n" << extra;
  return path;
}

std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  std::error_code ec;
  for (const auto& task :
       std::filesystem::directory_iterator("/proc/" + std::to_string(parent) + "/task", ec)) {
    std::ifstream children(task.path() / "children");
    pid_t pid;
    while (children >> pid) out.push_back(pid);
  }
  return out;
}

pid_t child_with(pid_t parent, const std::string& needle) {
  for (const pid_t pid : children_of(parent)) {
    std::ifstream cmd("/proc/" + std::to_string(pid) + "/cmdline");
    std::stringstream ss;
    ss << cmd.rdbuf();
    std::string text = ss.str();
    std::replace(text.begin(), text.end(), '\0', ' ');
    if (text.find(needle) != std::string::npos) return pid;
  }
  return -1;
}

bool process_running(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const size_t paren = line.rfind(')');
  return paren != std::string::npos && paren + 2 < line.size() && line[paren + 2] != 'Z' &&
         line[paren + 2] != 'X';
}

bool eventually(const std::function<bool()>& cond, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return cond();
}

}  // namespace qs::itest
