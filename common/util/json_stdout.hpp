// `--json` for a program whose stdout is otherwise a table or lines for people: while a
// JsonStdout is enabled, everything written to stdout (printf, std::cout, the lines of
// children) goes to stderr instead, and print() writes the program's one JSON object to the
// real stdout, so that `PROGRAM --json | python3 -m json.tool` reads exactly that object.
// Header only; costs two dup() calls.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

namespace qs::util {

class JsonStdout {
 public:
  explicit JsonStdout(bool enabled) {
    if (!enabled) return;
    flush();
    fd_ = dup(STDOUT_FILENO);
    if (fd_ >= 0) dup2(STDERR_FILENO, STDOUT_FILENO);
  }
  ~JsonStdout() {
    if (fd_ < 0) return;
    flush();
    dup2(fd_, STDOUT_FILENO);
    close(fd_);
  }
  JsonStdout(const JsonStdout&) = delete;
  JsonStdout& operator=(const JsonStdout&) = delete;

  bool enabled() const { return fd_ >= 0; }
  // Writes `j` (indented, one newline) to the real stdout; false if that failed. Nothing
  // when not enabled.
  bool print(const nlohmann::json& j) const {
    if (fd_ < 0) return true;
    flush();
    const std::string text = j.dump(2) + "\n";
    return write(fd_, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  }

 private:
  static void flush() {
    std::cout.flush();
    std::fflush(stdout);
  }
  int fd_ = -1;
};

// The help text of every program's --json flag.
inline constexpr const char* kJsonFlagHelp =
    "print the figures as one JSON object on stdout (the table goes to stderr)";

}  // namespace qs::util
