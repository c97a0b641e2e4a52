// viewer_bench LOG [--seeks N]: what a recording costs the viewer. Prints the time to open
// and index it, then the latency of N seeks to random ticks (the state with 5 s of trails,
// as the page asks when trails are on, and the selected robot's camera), p50, p99 and max.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>

#include "common/util/cli.hpp"
#include "common/util/json_stdout.hpp"
#include "common/util/stats.hpp"
#include "services/viewer/recording_source.hpp"

using namespace qs::viewer;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Prints one line of latencies and returns them as JSON.
json print(const char* what, const qs::Samples& v) {
  std::printf("%-28s p50 %7.2f ms  p99 %7.2f ms  max %7.2f ms  (%zu)\n", what, v.quantile(0.5),
              v.quantile(0.99), v.max(), v.size());
  return {{"what", what},
          {"p50_ms", v.quantile(0.5)},
          {"p99_ms", v.quantile(0.99)},
          {"max_ms", v.max()},
          {"seeks", v.size()}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"viewer_bench: open and seek costs of a recording in the viewer"};
  std::string log;
  int seeks = 200;
  app.add_option("log", log, "recording")->required();
  app.add_option("--seeks", seeks, "random seeks to time")->check(CLI::Range(1, 100000));
  bool json_out = false;
  app.add_flag("--json", json_out, qs::util::kJsonFlagHelp);
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "viewer_bench")) return *rc;
  const qs::util::JsonStdout out(json_out);
  json figures = {{"benchmark", "viewer"}, {"recording", log}};
  try {
    const auto t0 = std::chrono::steady_clock::now();
    RecordingSource src(log);
    src.set_context(context_from_match_text(src.config_text()));
    std::printf("%s: ticks %lld..%lld, opened and indexed in %.0f ms\n", log.c_str(),
                static_cast<long long>(src.first_tick()), static_cast<long long>(src.last_tick()),
                ms_since(t0));
    figures["first_tick"] = src.first_tick();
    figures["last_tick"] = src.last_tick();
    figures["open_ms"] = ms_since(t0);
    std::mt19937 rng(1);
    std::uniform_int_distribution<int64_t> tick(src.first_tick(), src.last_tick());
    qs::Samples state, trail, camera;
    for (int i = 0; i < seeks; ++i) {
      const int64_t t = tick(rng);
      auto s0 = std::chrono::steady_clock::now();
      const json a = src.state_at(t, 0);
      state.add(ms_since(s0));
      s0 = std::chrono::steady_clock::now();
      const json b = src.state_at(t, 5);
      trail.add(ms_since(s0));
      s0 = std::chrono::steady_clock::now();
      const json c = src.camera_at("red/1", t);
      camera.add(ms_since(s0));
    }
    figures["seeks"] = {print("seek: state", state), print("seek: state + 5 s trails", trail),
                        print("seek: camera (PNG)", camera)};
  } catch (const std::exception& e) {
    std::fprintf(stderr, "viewer_bench: %s\n", e.what());
    return 2;
  }
  return out.print(figures) ? 0 : 1;
}
