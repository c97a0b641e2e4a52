// The deployment file and `deploy plan`: what each host's folder holds, and the one-line
// refusals of a deployment that does not fit its match.
#include "tools/deploy/deploy_plan.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "common/dds/dds.hpp"
#include "common/testing/child_process.hpp"

using namespace qs;
using namespace qs::test_support;

namespace {

config::DeploymentConfig three_hosts() {
  return config::load_deployment_config(source_path("deploy/hosts/three-hosts.yaml"));
}

config::MatchConfig default_match() {
  return config::load_match_config(source_path("deploy/matches/default.yaml"));
}

size_t count(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// Loading `yaml` as a deployment file: the error's text ("" if it loaded).
std::string load_error(const std::string& yaml) {
  TempDir dir;
  std::ofstream(dir.file("d.yaml")) << yaml;
  try {
    config::load_deployment_config(dir.file("d.yaml"));
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(DeployPlan, EachHostGetsItsInterfaceEveryPeerAndOnlyItsProcesses) {
  const auto plan = deploy::make_plan(three_hosts(), default_match());
  ASSERT_EQ(plan.size(), 3u);
  for (const auto& hp : plan) {
    EXPECT_NE(hp.dds_xml.find("<NetworkInterface name=\"eth0\"/>"), std::string::npos);
    EXPECT_NE(hp.dds_xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
    EXPECT_NE(hp.dds_xml.find("<MaxMessageSize>65500B</MaxMessageSize>"), std::string::npos);
    for (const char* a : {"198.18.0.2", "198.18.0.3", "198.18.0.4"})
      EXPECT_NE(hp.dds_xml.find(std::string("<Peer address=\"") + a + "\"/>"), std::string::npos)
          << hp.host.name;
    EXPECT_EQ(hp.dds_xml.find("127.0.0.1"), std::string::npos);
  }
  ASSERT_EQ(plan[0].processes.size(), 1u);
  EXPECT_EQ(plan[0].processes[0].name, "sim");
  EXPECT_EQ(deploy::command_line(plan[0].processes[0].argv),
            "/opt/quadsoccer/build/bin/quadsoccer-sim --match match.yaml --wait-monitor "
            "--start-timeout 120 --summary sim-summary.json --domain 7 --dds-config dds.xml");
  ASSERT_EQ(plan[1].processes.size(), 3u);
  EXPECT_EQ(plan[1].processes[2].name, "robot-red-3");
  ASSERT_EQ(plan[2].processes.size(), 4u);
  EXPECT_EQ(plan[2].processes[0].name, "monitor");
  // the match as the hosts read it: the project's files under install_dir
  EXPECT_NE(plan[1].match_yaml.find("/opt/quadsoccer/deploy/rules/red.yaml"), std::string::npos);
}

TEST(DeployPlan, WritesConfigurationMatchScriptAndOneUnitPerProcess) {
  TempDir out;
  config::DeploymentConfig d = three_hosts();
  d.secure = "/etc/quadsoccer/secure";
  deploy::write_plan(deploy::make_plan(d, default_match()), d, out.path().string());
  const std::string run = read_file(out.file("c/run.sh"));
  EXPECT_EQ(count(run, "\nstart "), 4u) << run;
  EXPECT_EQ(count(run, "--secure /etc/quadsoccer/secure"), 4u) << run;
  const std::string unit = read_file(out.file("b/systemd/quadsoccer-robot-red-2.service"));
  EXPECT_NE(unit.find("WorkingDirectory=/etc/quadsoccer\n"), std::string::npos) << unit;
  EXPECT_NE(unit.find("ExecStart=/opt/quadsoccer/build/bin/quadsoccer-robot --team red --number 2"),
            std::string::npos)
      << unit;
  const std::string target = read_file(out.file("b/systemd/quadsoccer.target"));
  EXPECT_NE(target.find("quadsoccer-robot-red-1.service quadsoccer-robot-red-2.service"),
            std::string::npos);
  // what a host reads back is a match the simulator accepts, and a DDS file the merge takes
  EXPECT_NO_THROW(config::load_match_config(out.file("a/match.yaml")).validate());
  dds::DomainConfig dc;
  dc.config_file = out.file("a/dds.xml");
  std::string merged;
  dds::domain_config_xml(dc, &merged);
  EXPECT_NE(merged.find("replaced General/Interfaces"), std::string::npos) << merged;
}

TEST(DeployPlan, RefusesARobotOnNoHostOrOnTwo) {
  config::DeploymentConfig d = three_hosts();
  d.hosts[1].processes = {"red/1", "red/2"};
  try {
    deploy::make_plan(d, default_match());
    FAIL() << "red/3 runs nowhere";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("robot red/3 of the match runs on no host"),
              std::string::npos)
        << e.what();
  }
  d.hosts[1].processes = {"red", "blue/1"};
  EXPECT_THROW(deploy::make_plan(d, default_match()), config::ConfigError);
}

TEST(DeployPlan, RefusesBadDeploymentFilesWithTheKey) {
  const std::string host = "hosts:\n  - {name: a, address: 198.18.0.2, processes: [sim]}\n";
  EXPECT_EQ(load_error(host), "");
  EXPECT_NE(load_error("hosts:\n  - {name: a, address: 198.18.0.999, processes: [sim]}\n")
                .find("'198.18.0.999' is no IPv4 address"),
            std::string::npos);
  EXPECT_NE(load_error("hosts:\n  - {name: a, address: 198.18.0.2, processes: [sim, goalie]}\n")
                .find("'goalie' is no process"),
            std::string::npos);
  EXPECT_NE(load_error("hosts:\n  - {name: a, address: 198.18.0.2, processes: [red]}\n")
                .find("'sim') must run on exactly one host"),
            std::string::npos);
  EXPECT_NE(load_error(host + "  - {name: b, address: 198.18.0.2, processes: [red]}\n")
                .find("address 198.18.0.2 is given to two hosts"),
            std::string::npos);
  EXPECT_NE(load_error(host + "colour: red\n").find("colour"), std::string::npos);
}

TEST(DeployPlan, CommandLineExitsTwoWithOneLineOnBadInput) {
  TempDir dir;
  std::ofstream(dir.file("d.yaml")) << "hosts: []\n";
  const RunResult r =
      run({bin("quadsoccer-deploy"), "plan", dir.file("d.yaml"), "--out", dir.file("out")});
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(count(r.out, "\n"), 1u) << r.out;
  EXPECT_NE(r.out.find("hosts"), std::string::npos) << r.out;
}
