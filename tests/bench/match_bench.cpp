// match_bench (`./quadsoccer bench match`): plays one seeded lockstep match headless through
// the launcher and prints what it cost: x real time, CPU seconds per process kind (sim,
// robots, monitor, launcher) per simulated second, the simulator's per-tick stages (render,
// sensor writes, waiting for commands, step with its physics collision/solver/other per
// step, output writes) and the robots' stages (vision, strategy, gait, DDS writes, waiting)
// per simulated second; as a table on stdout, or with --json as JSON on stdout (the table
// then goes to stderr), and with --json-file FILE also as JSON into FILE. More than 5 robots
// a side play on the field scaled for 11 v 11 (deploy/matches/eleven.yaml) unless --match.
// Reads: the launcher's --summary (which holds every child's summary and CPU) and the UDP
// datagrams received in the network namespace during the match (/proc/net/snmp). Writes: a
// recording in a temporary folder (unless --no-log), removed at the end. Costs: one match.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/testing/child_process.hpp"
#include "common/util/cli.hpp"
#include "common/util/json_stdout.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr int kMaxOnDefaultField = 5;  // robots per team the default field is played with

struct Flags {
  int red = 3, blue = 3;
  double duration = 120;
  long long seed = 1;
  int domain = 222;
  bool no_log = false;
  std::string match;  // "" = default.yaml, or eleven.yaml (the larger field) above 5 a side
  std::string json_out;
  bool json = false;
};

// UDP datagrams received so far in this network namespace (/proc/net/snmp "Udp: InDatagrams");
// -1 if unreadable. Inside the private namespace of ./quadsoccer bench only the match's own.
double udp_datagrams_in() {
  std::ifstream in("/proc/net/snmp");
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.rfind("Udp: ", 0) != 0) continue;
    if (!header) {
      header = true;  // the names; the next Udp: line holds the values, InDatagrams first
      continue;
    }
    return std::stod(line.substr(5));
  }
  return -1;
}

double number(const json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : 0.0;
}

// Sums per process kind: CPU seconds, and the robots' stage seconds.
struct Totals {
  json cpu = json::object();    // kind -> s
  json count = json::object();  // kind -> processes
  json robot_stages = json::object();
  json sim = nullptr;  // the simulator's own summary
};

Totals totals_of(const json& launcher) {
  Totals t;
  for (const auto& p : launcher.value("processes", json::array())) {
    const std::string kind = p.value("kind", "");
    t.cpu[kind] =
        number(t.cpu, kind.c_str()) + (p["cpu_s"].is_number() ? p["cpu_s"].get<double>() : 0);
    t.count[kind] = number(t.count, kind.c_str()) + 1;
    const json& s = p["summary"];
    if (kind == "sim" && s.is_object()) t.sim = s;
    if (kind == "robot" && s.is_object() && s.contains("stages_s"))
      for (const auto& [stage, v] : s["stages_s"].items())
        t.robot_stages[stage] = number(t.robot_stages, stage.c_str()) + v.get<double>();
  }
  return t;
}

json report_of(const Flags& f, const json& launcher, double wall_s, double log_mb,
               double datagrams) {
  const Totals t = totals_of(launcher);
  const double sim_s = t.sim.is_object() ? number(t.sim, "simulated_s") : 0;
  const double per = sim_s > 0 ? 1.0 / sim_s : 0;
  json cpu = json::object();
  double total = 0;
  for (const auto& [kind, s] : t.cpu.items()) {
    cpu[kind] = {
        {"cpu_s", s}, {"per_simulated_s", s.get<double>() * per}, {"processes", t.count[kind]}};
    total += s.get<double>();
  }
  json robots = json::object();
  for (const auto& [stage, s] : t.robot_stages.items())
    robots[stage] = {{"s", s}, {"per_simulated_s", s.get<double>() * per}};
  return {
      {"red", f.red},
      {"blue", f.blue},
      {"seed", f.seed},
      {"match", f.match},
      {"recording", !f.no_log},
      {"recording_mb", log_mb},
      {"simulated_s", sim_s},
      {"wall_s", wall_s},
      {"match_wall_s", t.sim.is_object() ? number(t.sim, "wall_s") : 0},
      {"x_real_time", wall_s > 0 ? sim_s / wall_s : 0},
      {"cpu", cpu},
      {"cpu_total_per_simulated_s", total * per},
      {"udp_datagrams_per_simulated_s", datagrams >= 0 ? datagrams * per : -1.0},
      {"sim_stages_us_per_tick", t.sim.is_object() ? t.sim["stages_us_per_tick"] : json()},
      {"physics_us_per_step", t.sim.is_object() ? t.sim["physics_us_per_step"] : json()},
      {"robot_stages_all_robots", robots},
      {"hash_trail_digest", t.sim.is_object() ? t.sim["hash_trail_digest"] : json()},
      {"lockstep_deadline_misses", t.sim.is_object() ? t.sim["lockstep_deadline_misses"] : json()}};
}

void print_table(const json& r) {
  std::printf(
      "match: %d red v %d blue (%s), seed %lld, %.1f s simulated in %.1f s wall: %.2fx real "
      "time (the played ticks alone: %.2fx); recording %s\n",
      r["red"].get<int>(), r["blue"].get<int>(), r["match"].get<std::string>().c_str(),
      r["seed"].get<long long>(), r["simulated_s"].get<double>(), r["wall_s"].get<double>(),
      r["x_real_time"].get<double>(),
      r["match_wall_s"].get<double>() > 0
          ? r["simulated_s"].get<double>() / r["match_wall_s"].get<double>()
          : 0.0,
      r["recording"].get<bool>()
          ? (std::to_string(static_cast<int>(r["recording_mb"].get<double>() + 0.5)) + " MB")
                .c_str()
          : "off");
  std::printf("\nCPU per simulated second\n  %-10s %9s %10s %9s\n", "process", "processes", "cpu s",
              "s per s");
  for (const char* kind : {"sim", "robot", "monitor", "viewer", "launcher"}) {
    if (!r["cpu"].contains(kind)) continue;
    const json& c = r["cpu"][kind];
    std::printf("  %-10s %9d %10.2f %9.3f\n", kind, c["processes"].get<int>(),
                c["cpu_s"].get<double>(), c["per_simulated_s"].get<double>());
  }
  std::printf("  %-10s %9s %10s %9.3f\n", "total", "", "",
              r["cpu_total_per_simulated_s"].get<double>());
  std::printf("  UDP datagrams received per simulated second: %.0f\n",
              r["udp_datagrams_per_simulated_s"].get<double>());
  std::printf("\nsimulator per tick (us)\n  %-14s %8s %8s %8s\n", "stage", "p50", "p99", "mean");
  for (const char* stage : {"render", "sensor_writes", "wait_commands", "step", "output_writes"}) {
    const json& st = r["sim_stages_us_per_tick"];
    if (!st.is_object() || !st.contains(stage)) continue;
    const json& v = st[stage];
    std::printf("  %-14s %8.0f %8.0f %8.0f\n", stage, number(v, "p50"), number(v, "p99"),
                number(v, "mean"));
  }
  const json& ph = r["physics_us_per_step"];
  if (ph.is_object())
    std::printf(
        "  physics per step (%d per tick): collision %.1f us, solver %.1f us, other "
        "%.1f us\n",
        ph.value("steps_per_tick", 0), number(ph, "collision"), number(ph, "solver"),
        number(ph, "other"));
  std::printf("\nrobots, all together, per simulated second\n  %-12s %9s\n", "stage", "s per s");
  for (const char* stage : {"vision", "strategy", "gait", "dds_writes", "waiting"}) {
    const json& st = r["robot_stages_all_robots"];
    if (st.contains(stage))
      std::printf("  %-12s %9.3f\n", stage, st[stage]["per_simulated_s"].get<double>());
  }
  std::printf(
      "\nhash trail digest %s, lockstep deadline misses %s\n",
      r["hash_trail_digest"].is_string() ? r["hash_trail_digest"].get<std::string>().c_str() : "?",
      r["lockstep_deadline_misses"].dump().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  Flags f;
  CLI::App app{"match_bench (./quadsoccer bench match): what one seeded headless match costs"};
  app.add_option("--red", f.red, "red robots")->check(CLI::Range(1, 11))->capture_default_str();
  app.add_option("--blue", f.blue, "blue robots")->check(CLI::Range(1, 11))->capture_default_str();
  app.add_option("--duration", f.duration, "simulated seconds of play")
      ->check(CLI::Range(1.0, 3600.0))
      ->capture_default_str();
  app.add_option("--seed", f.seed, "match seed")->capture_default_str();
  app.add_option("--domain", f.domain, "DDS domain id")
      ->check(CLI::Range(0, 230))
      ->capture_default_str();
  app.add_option("--match", f.match,
                 "match file (default: deploy/matches/default.yaml, or deploy/matches/eleven.yaml, "
                 "the field scaled for 11 v 11, when a team has more than 5 robots)");
  app.add_flag("--no-log", f.no_log, "no monitor and no recording");
  app.add_flag("--json", f.json, qs::util::kJsonFlagHelp);
  app.add_option("--json-file", f.json_out, "also write the figures as JSON to this file");
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "match_bench")) return *rc;
  if (f.match.empty())
    f.match = std::max(f.red, f.blue) > kMaxOnDefaultField ? "deploy/matches/eleven.yaml"
                                                           : "deploy/matches/default.yaml";
  const qs::util::JsonStdout json_stdout(f.json);
  const fs::path bin = fs::canonical("/proc/self/exe").parent_path();
  qs::test_support::TempDir tmp;
  const std::string summary = tmp.file("launcher.json"), log = tmp.file("bench.db");
  std::vector<std::string> cmd = {(bin / "quadsoccer-launch").string(),
                                  "--config",
                                  f.match,
                                  "--red",
                                  std::to_string(f.red),
                                  "--blue",
                                  std::to_string(f.blue),
                                  "--duration",
                                  std::to_string(f.duration),
                                  "--seed",
                                  std::to_string(f.seed),
                                  "--domain",
                                  std::to_string(f.domain),
                                  "--weights-dir",
                                  "",
                                  "--summary",
                                  summary};
  if (f.no_log)
    cmd.push_back("--no-log");
  else
    cmd.insert(cmd.end(), {"--log", log});
  const double datagrams0 = udp_datagrams_in();
  const auto t0 = std::chrono::steady_clock::now();
  const auto res =
      qs::test_support::run(cmd, std::chrono::seconds(static_cast<long>(f.duration * 20 + 300)));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double datagrams1 = udp_datagrams_in();
  std::ifstream in(summary);
  const json launcher = in ? json::parse(in, nullptr, false) : json();
  if (res.exit_code != 0 || !launcher.is_object()) {
    spdlog::error("match_bench: the match failed (exit {}); its last output:\n{}", res.exit_code,
                  res.out.substr(res.out.size() > 2000 ? res.out.size() - 2000 : 0));
    return 1;
  }
  std::error_code ec;
  const double log_mb = f.no_log ? 0 : static_cast<double>(fs::file_size(log, ec)) / 1e6;
  const json report = report_of(f, launcher, wall, ec ? 0 : log_mb,
                                datagrams0 >= 0 && datagrams1 >= 0 ? datagrams1 - datagrams0 : -1);
  print_table(report);
  if (!f.json_out.empty()) {
    std::ofstream out(f.json_out);
    out << report.dump(2) << "\n";
    if (!out) {
      spdlog::error("match_bench: cannot write {}", f.json_out);
      return 1;
    }
  }
  return json_stdout.print(report) ? 0 : 1;
}
