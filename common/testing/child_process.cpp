#include "common/testing/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "common/testing/test_domain.hpp"
#include "common/util/run_summary.hpp"

namespace qs::test_support {

namespace {

std::string output_path(const std::string& name, const char* stream) {
  static std::atomic<int> serial{0};
  return "/tmp/qs-test-" + std::to_string(getpid()) + "-" + std::to_string(serial++) + "-" + name +
         "." + stream;
}

}  // namespace

ChildProcess::ChildProcess(const std::string& name, const std::vector<std::string>& argv,
                           ChildOptions options)
    : out_path_(output_path(name, "out")),
      err_path_(options.merge_stderr ? "" : output_path(name, "err")) {
  if (argv.empty()) throw std::invalid_argument("ChildProcess " + name + ": no program");
  const std::string workdir = options.workdir.empty() ? source_dir() : options.workdir;
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("ChildProcess " + name + ": fork failed");
  if (pid_ == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the test
    if (getppid() != parent) _exit(127);
    // default signal handling, whatever the test blocked or ignored
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGPIPE, SIG_DFL);
    const int out = open(out_path_.c_str(), O_CREAT | O_TRUNC | O_WRONLY, 0644);
    const int err =
        err_path_.empty() ? out : open(err_path_.c_str(), O_CREAT | O_TRUNC | O_WRONLY, 0644);
    if (out < 0 || err < 0) _exit(126);
    dup2(out, STDOUT_FILENO);
    dup2(err, STDERR_FILENO);
    if (chdir(workdir.c_str()) != 0) _exit(126);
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
  unlink(out_path_.c_str());
  if (!err_path_.empty()) unlink(err_path_.c_str());
}

bool ChildProcess::running() {
  if (reaped_) return false;
  if (waitpid(pid_, &status_, WNOHANG) == pid_) reaped_ = true;
  return !reaped_;
}

int ChildProcess::wait(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (running() && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (!reaped_) return -1;
  return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
}

RunResult ChildProcess::finish(std::chrono::milliseconds timeout) {
  RunResult r;
  if (wait(timeout) == -1 && running()) {
    r.timed_out = true;
    kill(pid_, SIGKILL);
    wait(std::chrono::milliseconds(5000));
  }
  if (reaped_) r.exit_code = WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_);
  r.out = output();
  r.err = errors();
  return r;
}

void ChildProcess::kill_hard() {
  if (running()) kill(pid_, SIGKILL);
}

void ChildProcess::signal(int sig) {
  if (running()) kill(pid_, sig);
}

int ChildProcess::terminate(std::chrono::milliseconds timeout) {
  signal(SIGTERM);
  return wait(timeout);
}

std::string ChildProcess::output() const { return read_file(out_path_); }
std::string ChildProcess::errors() const { return err_path_.empty() ? "" : read_file(err_path_); }

RunResult run(const std::vector<std::string>& argv, std::chrono::milliseconds timeout,
              ChildOptions options) {
  ChildProcess child(argv.empty() ? "none" : std::filesystem::path(argv[0]).filename().string(),
                     argv, options);
  return child.finish(timeout);
}

TempDir::TempDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "qs-test-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
  path_ = tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::vector<std::string> SummaryFile::with(std::vector<std::string> argv) const {
  argv.insert(argv.end(), {"--summary", path_});
  return argv;
}

nlohmann::json SummaryFile::read() const { return util::read_run_summary(path_); }

SummaryRun run_with_summary(const std::vector<std::string>& argv, std::chrono::milliseconds timeout,
                            ChildOptions options) {
  const SummaryFile file;
  SummaryRun r;
  r.result = run(file.with(argv), timeout, options);
  if (std::filesystem::exists(file.path())) r.summary = file.read();
  return r;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string bin(const std::string& tool) { return binary_dir() + "/bin/" + tool; }
std::string source_path(const std::string& rel) { return source_dir() + "/" + rel; }

bool eventually(const std::function<bool()>& cond, std::chrono::milliseconds timeout,
                std::chrono::milliseconds poll) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(poll);
  }
  return cond();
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
    std::string text = read_file("/proc/" + std::to_string(pid) + "/cmdline");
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

}  // namespace qs::test_support
