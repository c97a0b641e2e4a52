// One match across three hosts on one machine: network namespaces a, b, c joined by veth
// links to a bridge, inside an outer namespace that holds only loopback (three_hosts.sh).
// The simulator runs on a, the red robots on b, the blue robots and the monitor on c, each
// started with the files `./quadsoccer deploy plan` wrote for its host (its eth0, unicast
// peers, no multicast). Checks that a lockstep match gives the hash trail of the same seed
// on one host, reports cross-host latency and loss from the recording, and that a host cut
// off for 3 s in a real-time match has its robots declared lost, then rejoin.
// Root only (network namespaces): skipped with the reason otherwise.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <regex>

#include "common/config/match_config.hpp"
#include "common/recording/log_reader.hpp"
#include "common/recording/sqlite.hpp"
#include "common/testing/test_domain.hpp"
#include "common/util/stats.hpp"
#include "tests/integration/harness.hpp"

using namespace qs;
using namespace qs::itest;
using namespace std::chrono_literals;
using test_support::read_file;
using test_support::RunResult;
using test_support::TempDir;

namespace {

// Why the namespaces cannot be built here ("" when they can).
std::string why_no_namespaces() {
  if (geteuid() != 0) return "needs root to create network namespaces";
  const RunResult r =
      test_support::run({"/usr/bin/unshare", "-mnpf", "--kill-child", "/bin/true"}, 10s);
  return r.exit_code == 0 ? "" : "unshare -mnpf fails here: " + r.out;
}

// A 3 v 3 match of one half of `duration` s, seed 7, on this test's domain, recorded into match.db.
std::string write_match(const TempDir& dir, double duration, config::ClockMode mode) {
  config::MatchConfig m = config::load_match_config(source_path("deploy/matches/default.yaml"));
  m.name = "three-hosts";
  m.duration = duration;
  m.halves = 1;
  m.seed = 7;
  m.mode = mode;
  m.domain = test_support::test_domain();
  m.log = "match.db";
  m.learning.weights_dir = "";
  for (std::string* p : {&m.field, &m.robot_model, &m.calibration, &m.red.rules})
    *p = source_path(*p);
  std::ofstream(dir.file("match.yaml")) << config::match_config_yaml(m);
  return dir.file("match.yaml");
}

// The three-host deployment of deploy/hosts/three-hosts.yaml on this build, then its plan.
std::string plan(const TempDir& dir, const std::string& match) {
  std::string yaml = read_file(source_path("deploy/hosts/three-hosts.yaml"));
  yaml = std::regex_replace(yaml, std::regex("match: [^\\n]*"), "match: " + match);
  yaml = std::regex_replace(yaml, std::regex("install_dir: [^\\n]*"),
                            "install_dir: " + test_support::source_dir() +
                                "\nbin_dir: " + test_support::binary_dir() + "/bin");
  yaml = std::regex_replace(yaml, std::regex("start_timeout_s: [^\\n]*"), "start_timeout_s: 60");
  std::ofstream(dir.file("deploy.yaml")) << yaml;
  const RunResult r = test_support::run(
      {bin("quadsoccer-deploy"), "plan", dir.file("deploy.yaml"), "--out", dir.file("plan")}, 20s);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  return dir.file("plan");
}

// Runs three_hosts.sh in its own outer namespace; its output and each host's logs.
std::string run_hosts(const std::string& plan_dir, const std::vector<std::string>& extra) {
  std::vector<std::string> argv{"/usr/bin/unshare",
                                "-mnpf",
                                "--kill-child",
                                "--mount-proc",
                                "/bin/bash",
                                source_path("tests/hosts/three_hosts.sh"),
                                plan_dir};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const RunResult r = test_support::run(argv, 150s);
  std::string out = r.out + (r.timed_out ? "\nhosts: TIMED OUT\n" : "");
  for (const char* f : {"a/sim.log", "b/robot-red-1.log", "c/monitor.log"})
    out += std::string("---- ") + f + "\n" + read_file(plan_dir + "/" + f);
  return out;
}

double percentile(const std::vector<double>& v, double q) {
  return v.empty() ? -1 : quantile_of(v, q);
}

// One-way latency (reception on c minus the writer's stamp, us) of one topic by the writer's
// host, and the samples recorded per writer; prints them.
std::map<std::string, size_t> report_latency(const std::string& db_path, const std::string& topic,
                                             const std::map<std::string, std::string>& host_of) {
  // through the recording's reader: its samples may sit in compressed blocks
  const recording::LogReader reader(db_path);
  std::map<int64_t, std::string> writer_of;
  for (const auto& st : reader.streams())
    if (st.topic == topic) writer_of[st.id] = st.writer;
  std::map<std::string, std::vector<double>> by_host;
  std::map<std::string, size_t> per_writer;
  reader.for_each_of({topic}, [&](const recording::LoggedSample& smp) {
    const auto w = writer_of.find(smp.stream);
    if (w == writer_of.end()) return true;
    ++per_writer[w->second];
    for (const auto& [prefix, host] : host_of)
      if (w->second.rfind(prefix, 0) == 0)
        by_host[host].push_back(static_cast<double>(smp.reception_ns - smp.source_ns) / 1e3);
    return true;
  });
  for (const auto& [host, v] : by_host)
    std::printf(
        "three hosts: %s %s -> c: %zu samples, one-way latency median %.0f us, p99 %.0f "
        "us (clock offset %s-c: 0 ns, one kernel clock)\n",
        topic.c_str(), host.c_str(), v.size(), percentile(v, 0.5), percentile(v, 0.99),
        host.c_str());
  return per_writer;
}

int64_t losses(const std::string& db_path) {
  recording::sql::Db db(db_path, recording::sql::Db::Mode::kReadOnly);
  recording::sql::Stmt q(db, "SELECT COALESCE(SUM(count), 0) FROM losses");
  return q.step() ? q.int_at(0) : -1;
}

nlohmann::json read_json(const std::string& path) {
  const std::string text = read_file(path);
  return text.empty() ? nlohmann::json() : nlohmann::json::parse(text, nullptr, false);
}

}  // namespace

TEST(ThreeHosts, LockstepMatchAcrossHostsGivesTheOneHostHashTrail) {
  if (const std::string why = why_no_namespaces(); !why.empty()) GTEST_SKIP() << why;
  TempDir dir;
  const std::string match = write_match(dir, 5, config::ClockMode::kLockstep);
  const std::string p = plan(dir, match);
  const std::string out = run_hosts(p, {});
  const nlohmann::json sim = read_json(p + "/a/sim-summary.json");
  ASSERT_TRUE(sim.is_object()) << out;
  EXPECT_EQ(sim["exit_code"], 0) << out;
  const size_t ticks = sim["ticks"].get<size_t>();
  EXPECT_GT(ticks, 500u) << out;
  EXPECT_EQ(sim["robots_lost"].size(), 0u) << out;
  EXPECT_EQ(sim["lockstep_deadline_misses"], 0) << out;

  // the same match on one host (loopback), by the launcher
  const SummaryFile one;
  const RunResult r = test_support::run(
      one.with({bin("quadsoccer-launch"), "--config", match, "--log", dir.file("one.db")}), 120s);
  const nlohmann::json launch = one.read();
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(sim["hash_trail_digest"], launch["hash_trail_digest"]) << out << "\n" << r.out;
  std::printf("three hosts: hash trail %s over %lld ticks; one host %s\n",
              sim["hash_trail_digest"].get<std::string>().c_str(), sim["ticks"].get<long long>(),
              hash_trail(launch).c_str());

  // cross-host latency and loss, from the recording the monitor made on c
  const std::string db = p + "/c/match.db";
  report_latency(db, "qs_ground_truth", {{"sim", "a"}});
  const auto commands =
      report_latency(db, "qs_joint_command", {{"robot/red", "b"}, {"robot/blue", "c"}});
  for (const char* robot : {"robot/red/1", "robot/red/3", "robot/blue/2"}) {
    EXPECT_EQ(commands.count(robot) ? commands.at(robot) : 0u, ticks) << robot;
  }
  EXPECT_EQ(losses(db), 0);
  std::printf("three hosts: recording losses %lld\n", static_cast<long long>(losses(db)));
}

TEST(ThreeHosts, HostCutOffThreeSecondsHasItsRobotsLostThenRejoin) {
  if (const std::string why = why_no_namespaces(); !why.empty()) GTEST_SKIP() << why;
  TempDir dir;
  const std::string p = plan(dir, write_match(dir, 12, config::ClockMode::kRealtime));
  const std::string out = run_hosts(p, {"b", "3"});
  ASSERT_NE(out.find("hosts: cut b"), std::string::npos) << out;
  const std::string sim = read_file(p + "/a/sim.log");
  for (const char* robot : {"red/1", "red/2", "red/3"}) {
    const size_t lost = sim.find(std::string("robot lost ") + robot);
    ASSERT_NE(lost, std::string::npos) << robot << " was not declared lost\n" << out;
    EXPECT_NE(sim.find(std::string("robot joined ") + robot, lost), std::string::npos)
        << robot << " did not rejoin\n"
        << out;
  }
  for (const char* robot : {"blue/1", "blue/2", "blue/3"})
    EXPECT_EQ(sim.find(std::string("robot lost ") + robot), std::string::npos) << out;
  EXPECT_NE(sim.find("match end"), std::string::npos) << out;
  std::smatch m;
  for (const char* line : {"hosts: plugged [^\n]*", "hosts: every lost robot[^\n]*"})
    if (std::regex_search(out, m, std::regex(line)))
      std::printf("three hosts: %s\n", m[0].str().substr(7).c_str());
  for (std::string::const_iterator from = sim.begin();
       std::regex_search(from, sim.end(), m,
                         std::regex("sim: t ([0-9.]+) s: robot (lost|joined) "
                                    "(red/[0-9])"));
       from = m.suffix().first)
    std::printf("three hosts: t %s s: %s %s\n", m[1].str().c_str(), m[3].str().c_str(),
                m[2].str().c_str());
}
