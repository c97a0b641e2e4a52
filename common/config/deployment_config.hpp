// A deployment (deploy/hosts/*.yaml): one match played across several hosts, each named,
// with its address and interface, and which processes run there (the simulator, robots by
// team or one by one, the monitor, the viewer). One table (deployment_schema()) loads and
// validates it and makes its part of docs/config.md; `./quadsoccer deploy plan` turns it
// into each host's DDS configuration, commands and systemd units (tools/deploy).
// Reads the deployment file only (the match it names is read by the plan); costs nothing
// beyond parsing a few hundred bytes.
#pragma once

#include <string>
#include <vector>

#include "common/config/schema.hpp"
#include "common/util/robot_id.hpp"

namespace qs::config {

struct DeployHost {
  std::string name;                    // host name, used for its plan folder
  std::string address;                 // IPv4 address the other hosts reach it on
  std::string interface = "eth0";      // the network interface DDS uses there
  std::vector<std::string> processes;  // sim, monitor, viewer, red, blue, red/N, blue/N
  bool operator==(const DeployHost&) const = default;
};

struct DeploymentConfig {
  std::string name = "deployment";
  std::string file;  // where it was read from ("" for built-in defaults)
  std::string match = "deploy/matches/default.yaml";  // the match every host plays
  std::string install_dir = "/opt/quadsoccer";        // the project (build/bin) on every host
  std::string bin_dir;  // the programs on every host; "" = install_dir/build/bin
  std::string plan_dir = "/etc/quadsoccer";  // where each host's plan folder is copied
  std::string secure;  // "": no DDS Security; else the folder of `secure init` on every host
  double start_timeout = 120;  // s wall the simulator waits for every process on every host
  int viewer_port = 8080;
  std::vector<DeployHost> hosts;
  bool operator==(const DeploymentConfig&) const = default;
};

// What a process entry names: the simulator, the monitor, the viewer, or robots.
struct ProcessEntry {
  enum Kind { kSim, kMonitor, kViewer, kTeam, kRobot } kind = kSim;
  RobotKey robot;  // kTeam: its team; kRobot: the robot
};
// Parses "sim", "monitor", "viewer", "red", "blue", "red/2"; false if it is none of them.
bool parse_process_entry(const std::string& text, ProcessEntry& out);

const Schema<DeploymentConfig>& deployment_schema();
// Loads and checks a deployment file; throws ConfigError "file:line: key ...: what".
DeploymentConfig load_deployment_config(const std::string& path);
// The robots of a match's teams placed on hosts: for each host, the robots it runs, in the
// order of its entries. Throws ConfigError naming a robot no host or two hosts run, or a
// robot entry the match has no such robot for.
std::vector<std::vector<RobotKey>> place_robots(const DeploymentConfig& d,
                                                const std::vector<RobotKey>& match_robots);

}  // namespace qs::config
