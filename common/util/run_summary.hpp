// A process's machine-readable end-of-run summary: one JSON object, written when the process
// ends (the `--summary FILE` option of quadsoccer-sim, -robot, -monitor and -launch), so that
// tests and scripts read results instead of matching printed text. Every summary holds
// "program" (e.g. "quadsoccer-sim") and "exit_code"; the rest is the program's own (see
// docs/architecture.md, "End-of-run summaries").
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace qs::util {

// Writes `summary` to `path` atomically (a temporary file renamed over it), so a reader
// never sees half a summary. Returns false and sets `error` to one line naming the file and
// the cause when it cannot be written. An empty path writes nothing and returns true.
bool write_run_summary(const std::string& path, const nlohmann::json& summary, std::string* error);

// Reads a summary; throws std::runtime_error naming the file when it is missing or not JSON.
nlohmann::json read_run_summary(const std::string& path);

}  // namespace qs::util
