// `./quadsoccer deploy plan`: a deployment (common/config/deployment_config.hpp) and its
// match turned into one folder per host: the host's Cyclone DDS configuration (its
// interface, multicast off, every host's address as a unicast peer, the project's other
// settings), the effective match (paths resolved on the hosts), a run.sh that starts the
// host's processes by hand and one systemd unit per process with a target for them all.
// Reads the deployment's match and the files it names (checked as the launcher checks
// them); writes OUT/<host>/...; costs milliseconds.
#pragma once

#include <string>
#include <vector>

#include "common/config/deployment_config.hpp"
#include "common/config/match_config.hpp"

namespace qs::deploy {

struct ProcessPlan {
  std::string name;               // sim, monitor, viewer, robot-red-1
  std::vector<std::string> argv;  // the command, binary first (absolute)
};

struct HostPlan {
  config::DeployHost host;
  std::string dds_xml;     // dds.xml
  std::string match_yaml;  // match.yaml
  std::vector<ProcessPlan> processes;
};

// The effective match on the hosts: relative file paths resolved against install_dir (the
// recording's path stays relative: to the host's plan folder).
config::MatchConfig match_on_hosts(const config::MatchConfig& m, const std::string& install_dir);
// The plan of every host; throws config::ConfigError naming what does not fit (a robot on
// no host, a monitor without a recording path).
std::vector<HostPlan> make_plan(const config::DeploymentConfig& d, const config::MatchConfig& m);
// Writes each host's folder under out_dir; throws std::runtime_error naming a file it
// cannot write.
void write_plan(const std::vector<HostPlan>& plan, const config::DeploymentConfig& d,
                const std::string& out_dir);
// A command as a shell (and systemd) reads it: words quoted where needed.
std::string command_line(const std::vector<std::string>& argv);

}  // namespace qs::deploy
