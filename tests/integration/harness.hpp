// Multi-process test support: a match file per test on its own DDS domain, and the child
// processes of common/testing/child_process.hpp (killed by PID when the test ends however
// it ends).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/testing/child_process.hpp"

namespace qs::itest {

// The child processes and polling of common/testing, under the names these tests use.
using test_support::bin;
using test_support::child_with;
using test_support::ChildProcess;
using test_support::children_of;
using test_support::eventually;
using test_support::process_running;
using test_support::source_path;
using test_support::SummaryFile;

// Writes a match file for `red` v `blue` robots of `duration` s, lockstep, returns its path.
std::string write_match(const std::string& name, int red, int blue, double duration, uint64_t seed,
                        const std::string& extra = "");

// The simulator's hash trail as a launcher's --summary holds it, "0x... over N ticks", or ""
// when the summary has none (the simulator never finished).
inline std::string hash_trail(const nlohmann::json& launch_summary) {
  if (!launch_summary.contains("hash_trail_digest")) return "";
  return launch_summary["hash_trail_digest"].get<std::string>() + " over " +
         std::to_string(launch_summary["hash_trail_ticks"].get<long long>()) + " ticks";
}

}  // namespace qs::itest
