// quadsoccer-view: the web viewer. `quadsoccer-view LOG` serves a recording (play, pause,
// seek, rate, jumps to goals, touches and falls); `quadsoccer-view --domain D` a live match
// through a read-only DDS participant "viewer". Prints "quadsoccer-view: http://ADDR:PORT/"
// on stdout once it serves (the launcher's and the tests' ready signal), runs until SIGINT,
// SIGTERM or --duration. Bad input (flags, an unreadable recording, a bad address, a busy
// port): one line on stderr, exit 2. Writes --summary FILE (JSON) at the end.
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "common/dds/process_main.hpp"
#include "common/dds/security.hpp"
#include "common/util/cli.hpp"
#include "common/util/run_summary.hpp"
#include "services/viewer/http_server.hpp"
#include "services/viewer/live_source.hpp"
#include "services/viewer/recording_source.hpp"

using namespace qs;
using namespace qs::viewer;

namespace {

constexpr int kBadInput = 2;

struct Flags {
  std::string log;
  std::optional<uint32_t> domain;
  std::string match = "deploy/matches/default.yaml";
  std::string dds_config;
  std::string secure_dir;  // live: DDS Security with the viewer's identity there
  std::string bind = "127.0.0.1";
  int port = 8080;
  double duration = 0;  // s wall, 0 = until a signal
  int nice = 10;        // live: the viewer takes only the CPU the match leaves
  std::string summary;
};

std::optional<int> parse(int argc, char** argv, Flags& f) {
  CLI::App app{"quadsoccer-view: the web viewer of a recording (LOG) or a live match (--domain)"};
  app.add_option("log", f.log, "recording to view (SQLite, as the monitor writes it)");
  app.add_option("--domain", f.domain, "view the live match on this DDS domain (0..230)")
      ->check(CLI::Range(0u, kMaxDomainId));
  app.add_option("--match", f.match, "live: the match file (field, rule names, tick)");
  app.add_option("--dds-config", f.dds_config,
                 "live: Cyclone XML merged over the loopback settings");
  app.add_option("--secure", f.secure_dir, dds::kSecureFlagHelp);
  app.add_option("--bind", f.bind, "address to listen on (default 127.0.0.1)");
  app.add_option("--port", f.port, "port to listen on (default 8080)");
  app.add_option("--duration", f.duration, "stop after this many wall seconds (0 = never)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--nice", f.nice,
                 "live: CPU priority offset of the viewer's threads (default 10: below the "
                 "match's processes, so watching does not slow the match)")
      ->check(CLI::Range(0, 19));
  app.add_option("--summary", f.summary, "write the end-of-run summary (JSON) to this file");
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "quadsoccer-view")) return *rc;
  if (f.log.empty() == !f.domain.has_value()) {
    std::cerr << "quadsoccer-view: give either a recording or --domain D (see --help)\n";
    return kBadInput;
  }
  try {
    if (!f.secure_dir.empty()) dds::security_files(f.secure_dir, "viewer");
  } catch (const dds::SecurityConfigError& e) {
    std::cerr << "quadsoccer-view: " << e.what() << "\n";
    return kBadInput;
  }
  return std::nullopt;
}

ViewerApi recording_api(const RecordingSource& src, const MatchContext& ctx) {
  ViewerApi api;
  api.info = [&src, field = field_json(ctx.field)] {
    json i = src.info();
    i["mode"] = "recording";
    i["field"] = field;
    return i;
  };
  api.state = [&src](int64_t tick, double trail) { return src.state_at(tick, trail); };
  api.camera = [&src](const std::string& robot, int64_t tick) {
    return src.camera_at(robot, tick);
  };
  api.next = [&src](const std::string& kind, int64_t tick) { return src.next_event(kind, tick); };
  return api;
}

ViewerApi live_api(LiveSource& src, const MatchContext& ctx) {
  ViewerApi api;
  api.live = true;
  api.info = [field = field_json(ctx.field), tick_s = ctx.tick_s] {
    return json{{"mode", "live"}, {"field", field}, {"tick_s", tick_s}};
  };
  api.state = [&src](int64_t, double trail) { return src.state(trail); };
  api.camera = [&src](const std::string& robot, int64_t) { return src.camera(robot); };
  api.wait_news = [&src](uint64_t seen) {
    return src.wait_news(seen, std::chrono::milliseconds(100));
  };
  return api;
}

// Serves until a signal or the duration; returns the exit code (and writes the summary).
int serve(const Flags& f, ViewerApi api, json summary) {
  ViewerServer server(std::move(api));
  if (const std::string why = server.bind(f.bind, f.port); !why.empty()) {
    std::cerr << "quadsoccer-view: " << why << "\n";
    return kBadInput;
  }
  server.start();
  const std::string url = "http://" + f.bind + ":" + std::to_string(f.port) + "/";
  std::cout << "quadsoccer-view: " << url << std::endl;
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  while (!dds::Shutdown::requested() && (f.duration <= 0 || elapsed() < f.duration))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  server.stop();
  summary.update({{"program", "quadsoccer-view"},
                  {"exit_code", 0},
                  {"url", url},
                  {"requests", server.requests()},
                  {"wall_s", elapsed()}});
  std::string error;
  if (!util::write_run_summary(f.summary, summary, &error)) {
    std::cerr << "quadsoccer-view: " << error << "\n";
    return 1;
  }
  return 0;
}

int do_main(int argc, char** argv) {
  Flags f;
  if (const auto code = parse(argc, argv, f)) return *code;
  // the cheap checks first: a bad address or a busy port before a recording is indexed
  if (const std::string why = listen_problem(f.bind, f.port); !why.empty()) {
    std::cerr << "quadsoccer-view: " << why << "\n";
    return kBadInput;
  }
  if (!f.log.empty()) {
    std::unique_ptr<RecordingSource> src;
    MatchContext ctx;
    try {
      src = std::make_unique<RecordingSource>(f.log);
      ctx = context_from_match_text(src->config_text());
    } catch (const std::exception& e) {
      std::cerr << "quadsoccer-view: " << e.what() << "\n";
      return kBadInput;
    }
    src->set_context(ctx);
    spdlog::info("quadsoccer-view: {}: ticks {}..{}, indexed in {:g} s", f.log, src->first_tick(),
                 src->last_tick(), src->open_seconds());
    return serve(f, recording_api(*src, ctx),
                 {{"mode", "recording"}, {"recording", f.log}, {"open_s", src->open_seconds()}});
  }
  MatchContext ctx;
  try {
    ctx = context_from_match_file(f.match);
  } catch (const std::exception& e) {
    std::cerr << "quadsoccer-view: " << e.what() << "\n";
    return kBadInput;
  }
  // before any thread starts: Linux keeps the nice value per thread and new threads inherit it
  // (an offset from the priority the viewer was started with, as nice(1) gives it)
  errno = 0;
  const int started_at = getpriority(PRIO_PROCESS, 0);
  if (f.nice > 0 &&
      (errno != 0 || setpriority(PRIO_PROCESS, 0, std::min(started_at + f.nice, 19)) != 0))
    spdlog::warn("quadsoccer-view: cannot lower the CPU priority: {}", std::strerror(errno));
  dds::DomainConfig dc;
  dc.domain_id = *f.domain;
  dc.config_file = f.dds_config;
  dc.secure_dir = f.secure_dir;
  LiveSource src(dc, ctx);
  const int code = serve(f, live_api(src, ctx), {{"mode", "live"}, {"domain", *f.domain}});
  return code;
}

}  // namespace

int main(int argc, char** argv) { return dds::run_process("quadsoccer-view", argc, argv, do_main); }
