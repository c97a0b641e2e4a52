#include "common/util/plot.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "common/util/data_dir.hpp"

namespace qs::util {

namespace {

// Runs argv to its end; its exit code (127: could not start) and its stderr's text.
int run_collecting_stderr(const std::vector<std::string>& argv, std::string& err) {
  int fds[2];
  if (pipe(fds) != 0) {
    err = std::string("pipe: ") + std::strerror(errno);
    return 127;
  }
  const pid_t pid = fork();
  if (pid < 0) {
    err = std::string("fork: ") + std::strerror(errno);
    close(fds[0]);
    close(fds[1]);
    return 127;
  }
  if (pid == 0) {
    dup2(fds[1], STDERR_FILENO);
    dup2(fds[1], STDOUT_FILENO);
    close(fds[0]);
    close(fds[1]);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    dprintf(STDERR_FILENO, "cannot start %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  close(fds[1]);
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) err.append(buf, static_cast<size_t>(n));
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The last non-empty line of a text.
std::string last_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  const size_t nl = text.rfind('\n');
  return nl == std::string::npos ? text : text.substr(nl + 1);
}

}  // namespace

std::string draw_plot(const std::string& kind, const std::string& data, const std::string& png) {
  const std::string script = resolve_data_path("scripts/qs_plot.py");
  std::error_code ec;
  if (!std::filesystem::exists(script, ec))
    return "the plot script scripts/qs_plot.py is not here (" + script + ")";
  const std::string python = "/usr/bin/python3";
  if (access(python.c_str(), X_OK) != 0)
    return python + " is missing (./quadsoccer installs python3 and python3-matplotlib)";
  std::string err;
  const int code = run_collecting_stderr({python, script, kind, data, png}, err);
  if (code == 0) return "";
  return "drawing " + png + " failed (exit " + std::to_string(code) + "): " + last_line(err);
}

}  // namespace qs::util
