#include "services/launcher/process_group.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <thread>

namespace qs::launcher {

bool Child::failed() const {
  if (running) return false;
  if (WIFEXITED(status)) return WEXITSTATUS(status) != 0;
  if (WIFSIGNALED(status))
    return !(stop_requested && (WTERMSIG(status) == SIGTERM || WTERMSIG(status) == SIGINT));
  return true;
}

std::string Child::describe_exit() const {
  if (running) return "running";
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + strsignal(WTERMSIG(status));
  return "unknown status";
}

ProcessGroup::~ProcessGroup() { stop_all(std::chrono::milliseconds(2000)); }

Child& ProcessGroup::start(const std::string& name, const std::vector<std::string>& argv) {
  int fds[2], err[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + strerror(errno));
  if (pipe2(err, O_CLOEXEC) != 0) {
    close(fds[0]);
    close(fds[1]);
    throw std::runtime_error(std::string("pipe: ") + strerror(errno));
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + strerror(errno));
  if (pid == 0) {
    // child: own process group (Ctrl-C goes to the launcher, which stops children in order),
    // SIGTERM if the launcher dies, signals unblocked, output into the pipe
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    sigset_t all;
    sigemptyset(&all);
    pthread_sigmask(SIG_SETMASK, &all, nullptr);
    dup2(fds[1], STDOUT_FILENO);
    dup2(err[1], STDERR_FILENO);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    dprintf(STDERR_FILENO, "cannot start %s: %s\n", args[0], strerror(errno));
    _exit(127);
  }
  close(fds[1]);
  close(err[1]);
  fcntl(fds[0], F_SETFL, O_NONBLOCK);
  fcntl(err[0], F_SETFL, O_NONBLOCK);
  Child c;
  c.name = name;
  c.argv = argv;
  c.pid = pid;
  c.out_fd = fds[0];
  c.err_fd = err[0];
  c.running = true;
  children_.push_back(std::move(c));
  return children_.back();
}

void ProcessGroup::set_progress_line(const std::string& line) {
  progress_ = line;
  if (isatty(STDERR_FILENO)) {
    std::cerr << "\r\033[K" << progress_ << std::flush;
  } else if (!line.empty()) {
    std::cerr << progress_ << "\n";
  }
}

void ProcessGroup::emit(const std::string& text) {
  if (isatty(STDERR_FILENO) && !progress_.empty()) std::cerr << "\r\033[K";
  std::cerr << text << std::flush;
  if (isatty(STDERR_FILENO) && !progress_.empty()) std::cerr << progress_ << std::flush;
}

void ProcessGroup::take_lines(Child& c, int fd, std::string& partial, bool flush_all, bool relay,
                              std::string& out) {
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n <= 0) break;
    partial.append(buf, static_cast<size_t>(n));
  }
  auto line = [&](std::string text) {
    if (relay) out += "[" + c.name + "] " + text + "\n";
    c.tail.push_back(std::move(text));
    if (c.tail.size() > kTailLines) c.tail.pop_front();
  };
  size_t pos;
  while ((pos = partial.find('\n')) != std::string::npos) {
    line(partial.substr(0, pos));
    partial.erase(0, pos + 1);
  }
  if (flush_all && !partial.empty()) {
    line(partial);
    partial.clear();
  }
}

void ProcessGroup::forward(Child& c, bool flush_all) {
  std::string out;
  take_lines(c, c.err_fd, c.err_partial, flush_all, true, out);
  take_lines(c, c.out_fd, c.partial, flush_all, relay_output_, out);
  if (!out.empty()) emit(out);
}

std::vector<Child*> ProcessGroup::pump(std::chrono::milliseconds wait) {
  std::vector<pollfd> pfds;
  for (auto& c : children_)
    if (c.out_fd >= 0) {
      pfds.push_back({c.out_fd, POLLIN, 0});
      pfds.push_back({c.err_fd, POLLIN, 0});
    }
  if (!pfds.empty())
    poll(pfds.data(), pfds.size(), static_cast<int>(wait.count()));
  else
    std::this_thread::sleep_for(wait);
  std::vector<Child*> exited;
  for (auto& c : children_) {
    if (c.out_fd >= 0) forward(c, false);
    if (!c.running) continue;
    int st = 0;
    rusage ru{};
    if (wait4(c.pid, &st, WNOHANG, &ru) == c.pid) {
      c.running = false;
      c.status = st;
      c.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e6;
      if (c.out_fd >= 0) {
        forward(c, true);
        close(c.out_fd);
        close(c.err_fd);
        c.out_fd = c.err_fd = -1;
      }
      exited.push_back(&c);
    }
  }
  return exited;
}

void ProcessGroup::stop(Child& c, std::chrono::milliseconds grace) {
  if (!c.running) return;
  c.stop_requested = true;
  kill(c.pid, SIGTERM);
  kill(c.pid, SIGCONT);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (c.running && std::chrono::steady_clock::now() < deadline)
    pump(std::chrono::milliseconds(20));
  if (c.running) {
    kill(c.pid, SIGKILL);
    while (c.running) pump(std::chrono::milliseconds(20));
  }
}

void ProcessGroup::stop_all(std::chrono::milliseconds grace) {
  for (auto& c : children_)
    if (c.running) {
      c.stop_requested = true;
      kill(c.pid, SIGTERM);
      kill(c.pid, SIGCONT);
    }
  const auto deadline = std::chrono::steady_clock::now() + grace;
  for (auto& c : children_)
    stop(c, std::max(std::chrono::duration_cast<std::chrono::milliseconds>(
                         deadline - std::chrono::steady_clock::now()),
                     std::chrono::milliseconds(0)));
}

}  // namespace qs::launcher
