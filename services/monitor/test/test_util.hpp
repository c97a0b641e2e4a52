// Test helpers for the monitor's tests: the child processes, temporary directories and
// polling of common/testing (with the --summary helpers), and a line count.
#pragma once

#include <chrono>
#include <fstream>
#include <string>
#include <vector>

#include "common/testing/child_process.hpp"
#include "common/testing/test_domain.hpp"

namespace qs::monitor::test {

using test_support::bin;
using test_support::ChildOptions;
using test_support::ChildProcess;
using test_support::eventually;
using test_support::read_file;
using test_support::run_with_summary;
using test_support::RunResult;
using test_support::SummaryFile;
using test_support::SummaryRun;
using test_support::TempDir;

// A tool run to its end with stdout and stderr kept apart (killed after `timeout`).
inline RunResult run_tool(const std::vector<std::string>& argv,
                          std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
  return test_support::run(argv, timeout, ChildOptions::stderr_apart());
}

inline size_t count_lines(const std::string& text) {
  size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

}  // namespace qs::monitor::test
