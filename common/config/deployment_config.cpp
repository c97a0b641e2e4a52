#include "common/config/deployment_config.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <map>
#include <set>

#include "common/config/yaml_config.hpp"

namespace qs::config {

bool parse_process_entry(const std::string& text, ProcessEntry& out) {
  static const std::map<std::string, ProcessEntry::Kind> fixed{{"sim", ProcessEntry::kSim},
                                                               {"monitor", ProcessEntry::kMonitor},
                                                               {"viewer", ProcessEntry::kViewer}};
  if (const auto it = fixed.find(text); it != fixed.end()) {
    out.kind = it->second;
    return true;
  }
  const size_t slash = text.find('/');
  const std::string team = text.substr(0, slash);
  if (team != "red" && team != "blue") return false;
  out.robot.team = parse_team(team);
  if (slash == std::string::npos) {
    out.kind = ProcessEntry::kTeam;
    return true;
  }
  const std::string number = text.substr(slash + 1);
  if (number.empty() || number.size() > 2 ||
      !std::all_of(number.begin(), number.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  out.kind = ProcessEntry::kRobot;
  out.robot.number = std::stoi(number);
  return out.robot.number >= 1 && out.robot.number <= kMaxRobotNumber;
}

namespace {

using D = DeploymentConfig;
using H = DeployHost;

std::string list_text(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& e : v) s += (s.empty() ? "" : ", ") + e;
  return "[" + s + "]";
}

void load_processes(const MapReader& r, H& h) {
  const YAML::Node node = r.node("processes");
  if (!node.IsDefined()) return;
  if (!node.IsSequence()) r.fail("processes", "must be a list such as [sim, red, blue/1]");
  h.processes.clear();
  for (const auto& n : node) {
    ProcessEntry e;
    const std::string text = n.IsScalar() ? n.as<std::string>() : "";
    if (!parse_process_entry(text, e))
      r.fail("processes", "'" + text +
                              "' is no process: sim, monitor, viewer, red, blue or red/N, blue/N "
                              "(N 1.." +
                              std::to_string(kMaxRobotNumber) + ")");
    h.processes.push_back(text);
  }
}

void require(const MapReader& r, const std::string& key, const std::string& value) {
  if (value.empty()) r.fail(key, "is required");
}

const Schema<H>& host_schema() {
  static const Schema<H> schema = [] {
    Schema<H> s("one host");
    s.text("name", &H::name, "the host's name (its plan folder; letters, digits, - and _)")
        .text("address", &H::address, "its IPv4 address, which the other hosts reach it on")
        .text("interface", &H::interface, "the network interface DDS uses on it")
        .custom(
            "processes", "list of texts", "", [](const H& h) { return list_text(h.processes); },
            "sim, monitor, viewer, red, blue, red/N, blue/N",
            "what runs there: the simulator, the monitor, the viewer, a whole team, one robot",
            load_processes,
            [](YAML::Emitter& out, const H& h) { out << YAML::Flow << h.processes; })
        .after_load([](const MapReader& r, H& h) {
          require(r, "name", h.name);
          require(r, "address", h.address);
          if (!std::all_of(h.name.begin(), h.name.end(), [](char c) {
                return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
              }))
            r.fail("name", "'" + h.name + "' may hold only letters, digits, - and _");
          in_addr a{};
          if (inet_pton(AF_INET, h.address.c_str(), &a) != 1)
            r.fail("address", "'" + h.address + "' is no IPv4 address");
          require(r, "interface", h.interface);
        });
    return s;
  }();
  return schema;
}

// Across hosts: names and addresses once each, one simulator, at most one monitor and
// one viewer, no process named twice.
void check_hosts(const MapReader& r, D& d) {
  if (d.hosts.empty()) r.fail("hosts", "must list at least one host");
  std::set<std::string> names, addresses, entries;
  int sims = 0;
  for (const H& h : d.hosts) {
    if (!names.insert(h.name).second) r.fail("hosts", "host name '" + h.name + "' is used twice");
    if (!addresses.insert(h.address).second)
      r.fail("hosts", "address " + h.address + " is given to two hosts");
    for (const auto& p : h.processes) {
      if (!entries.insert(p).second) r.fail("hosts", "'" + p + "' is placed twice");
      sims += p == "sim";
    }
  }
  if (sims != 1)
    r.fail("hosts",
           "the simulator ('sim') must run on exactly one host, not " + std::to_string(sims));
}

Schema<D> build_schema() {
  Schema<D> s("a deployment: deploy/hosts/*.yaml");
  s.text("name", &D::name, "the deployment's name (in the units' descriptions)")
      .text("match", &D::match, "the match every host plays, read where the plan is made")
      .text("install_dir", &D::install_dir,
            "the project on every host: its build/bin and the match's files")
      .text("bin_dir", &D::bin_dir, "the programs on every host; \"\" = install_dir/build/bin")
      .text("plan_dir", &D::plan_dir,
            "where each host's plan folder is copied (the units' working directory)")
      .text("secure", &D::secure,
            "\"\": no DDS Security; else the folder `./quadsoccer secure init` made, on every "
            "host (each command gets --secure DIR)")
      .number("start_timeout_s", &D::start_timeout, "s", 1, 3600,
              "wall time the simulator waits for every process on every host (else exit 2)")
      .integer("viewer_port", &D::viewer_port, "", 1, 65535,
               "the viewer's port, on its host's address")
      .list<H>(
          "hosts", &D::hosts, host_schema(), 1, [](size_t) { return H{}; },
          "the hosts and what runs on each")
      .after_load(check_hosts);
  return s;
}

}  // namespace

const Schema<DeploymentConfig>& deployment_schema() {
  static const Schema<DeploymentConfig> schema = build_schema();
  return schema;
}

DeploymentConfig load_deployment_config(const std::string& path) {
  DeploymentConfig d;
  d.file = path;
  const MapReader r(load_file(path), path);
  deployment_schema().load(r, d);
  return d;
}

std::vector<std::vector<RobotKey>> place_robots(const DeploymentConfig& d,
                                                const std::vector<RobotKey>& match_robots) {
  const auto where = [&](const std::string& h) { return d.file + ": host '" + h + "': "; };
  std::map<std::string, std::string> host_of;  // robot name -> host
  std::vector<std::vector<RobotKey>> placed(d.hosts.size());
  const auto place = [&](size_t i, const RobotKey& k) {
    const auto [it, fresh] = host_of.emplace(k.name(), d.hosts[i].name);
    if (!fresh)
      throw ConfigError(where(d.hosts[i].name) + "robot " + k.name() + " already runs on host '" +
                        it->second + "'");
    placed[i].push_back(k);
  };
  for (size_t i = 0; i < d.hosts.size(); ++i)
    for (const auto& text : d.hosts[i].processes) {
      ProcessEntry e;
      parse_process_entry(text, e);
      if (e.kind == ProcessEntry::kTeam) {
        for (const RobotKey& k : match_robots)
          if (k.team == e.robot.team) place(i, k);
      } else if (e.kind == ProcessEntry::kRobot) {
        if (std::find(match_robots.begin(), match_robots.end(), e.robot) == match_robots.end())
          throw ConfigError(where(d.hosts[i].name) + "the match has no robot " + e.robot.name());
        place(i, e.robot);
      }
    }
  for (const RobotKey& k : match_robots)
    if (!host_of.count(k.name()))
      throw ConfigError(d.file + ": robot " + k.name() + " of the match runs on no host");
  return placed;
}

}  // namespace qs::config
