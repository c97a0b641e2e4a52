#include "tools/deploy/deploy_plan.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "common/dds/dds.hpp"

namespace qs::deploy {

namespace fs = std::filesystem;
using config::ConfigError;
using config::DeploymentConfig;
using config::MatchConfig;

namespace {

std::string on_hosts(const std::string& path, const std::string& install_dir) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(install_dir) / path).lexically_normal().string();
}

std::string bin(const DeploymentConfig& d, const std::string& exe) {
  const fs::path dir =
      d.bin_dir.empty() ? fs::path(d.install_dir) / "build" / "bin" : fs::path(d.bin_dir);
  return (dir / exe).string();
}

// The options every process of the host gets: the match's domain, the host's DDS file and,
// with security, the identity folder.
std::vector<std::string> common_args(const DeploymentConfig& d, const MatchConfig& m) {
  std::vector<std::string> a{"--domain", std::to_string(m.domain), "--dds-config", "dds.xml"};
  if (!d.secure.empty()) a.insert(a.end(), {"--secure", d.secure});
  return a;
}

ProcessPlan with_common(ProcessPlan p, const DeploymentConfig& d, const MatchConfig& m) {
  const auto a = common_args(d, m);
  p.argv.insert(p.argv.end(), a.begin(), a.end());
  return p;
}

ProcessPlan sim_process(const DeploymentConfig& d, const MatchConfig& m, bool monitor) {
  return with_common({"sim",
                      {bin(d, "quadsoccer-sim"), "--match", "match.yaml",
                       monitor ? "--wait-monitor" : "--no-wait-monitor", "--start-timeout",
                       config::number_text(d.start_timeout), "--summary", "sim-summary.json"}},
                     d, m);
}

ProcessPlan robot_process(const DeploymentConfig& d, const MatchConfig& m, const RobotKey& k) {
  const std::string team = team_name(k.team), number = std::to_string(k.number);
  return with_common(
      {"robot-" + team + "-" + number,
       {bin(d, "quadsoccer-robot"), "--team", team, "--number", number, "--match", "match.yaml",
        "--summary", "robot-" + team + "-" + number + "-summary.json"}},
      d, m);
}

ProcessPlan monitor_process(const DeploymentConfig& d, const MatchConfig& m) {
  return with_common(
      {"monitor",
       {bin(d, "quadsoccer-monitor"), "--log", m.log, "--camera-every",
        std::to_string(m.camera_every), "--camera-from", "record", "--match-info", "match.yaml"}},
      d, m);
}

ProcessPlan viewer_process(const DeploymentConfig& d, const MatchConfig& m,
                           const config::DeployHost& h) {
  return with_common({"viewer",
                      {bin(d, "quadsoccer-view"), "--match", "match.yaml", "--bind", h.address,
                       "--port", std::to_string(d.viewer_port)}},
                     d, m);
}

bool runs(const DeploymentConfig& d, const std::string& what) {
  for (const auto& h : d.hosts)
    for (const auto& p : h.processes)
      if (p == what) return true;
  return false;
}

}  // namespace

MatchConfig match_on_hosts(const MatchConfig& match, const std::string& install_dir) {
  MatchConfig m = match;
  for (std::string* p : {&m.field, &m.robot_model, &m.calibration, &m.red.rules, &m.blue.rules,
                         &m.learning.weights_dir})
    *p = on_hosts(*p, install_dir);
  return m;
}

std::vector<HostPlan> make_plan(const DeploymentConfig& d, const MatchConfig& match) {
  const MatchConfig m = match_on_hosts(match, d.install_dir);
  const bool monitor = runs(d, "monitor");
  if (monitor && m.log.empty())
    throw ConfigError(d.file + ": the monitor runs on a host but the match " + m.file +
                      " records nothing (log: \"\")");
  const auto robots = config::place_robots(d, m.robots());
  dds::NetworkProfile net;
  net.peers.clear();
  for (const auto& h : d.hosts) net.peers.push_back(h.address);
  std::vector<HostPlan> plan;
  for (size_t i = 0; i < d.hosts.size(); ++i) {
    HostPlan hp;
    hp.host = d.hosts[i];
    net.interface = hp.host.interface;
    hp.dds_xml = dds::network_config_xml(net);
    hp.match_yaml = config::match_config_yaml(m);
    for (const auto& p : hp.host.processes) {
      if (p == "sim") hp.processes.push_back(sim_process(d, m, monitor));
      if (p == "monitor") hp.processes.push_back(monitor_process(d, m));
      if (p == "viewer") hp.processes.push_back(viewer_process(d, m, hp.host));
    }
    for (const RobotKey& k : robots[i]) hp.processes.push_back(robot_process(d, m, k));
    plan.push_back(std::move(hp));
  }
  return plan;
}

std::string command_line(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& w : argv) {
    const bool plain = !w.empty() && w.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyz"
                                         "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789-_./=:,+@") == std::string::npos;
    std::string q = w;
    if (!plain) {
      q = "'";
      for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
      q += "'";
    }
    s += (s.empty() ? "" : " ") + q;
  }
  return s;
}

namespace {

void write_file(const fs::path& path, const std::string& text, bool executable = false) {
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
  if (executable)
    fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add);
}

std::string run_script(const HostPlan& hp, const DeploymentConfig& d) {
  std::string s =
      "#!/bin/sh\n"
      "# Host '" +
      hp.host.name + "' (" + hp.host.address + ") of deployment '" + d.name +
      "', written by ./quadsoccer deploy plan.\n"
      "# Starts this host's processes (each logs to NAME.log here) and waits for them;\n"
      "# Ctrl-C or SIGTERM stops them. ./run.sh NAME... starts only those.\n"
      "cd \"$(dirname \"$0\")\" || exit 2\n"
      "pids=\"\"\n"
      "start() { name=$1; shift\n"
      "  if [ -n \"$only\" ] && ! echo \" $only \" | grep -q \" $name \"; then return; fi\n"
      "  \"$@\" >\"$name.log\" 2>&1 &\n"
      "  pids=\"$pids $!\"; echo \"started $name (pid $!), log $name.log\"; }\n"
      "only=\"$*\"\n"
      "trap 'kill $pids 2>/dev/null; wait; exit 130' INT TERM\n";
  for (const auto& p : hp.processes) s += "start " + p.name + " " + command_line(p.argv) + "\n";
  return s + "wait\n";
}

std::string unit_file(const HostPlan& hp, const ProcessPlan& p, const DeploymentConfig& d) {
  return "# written by ./quadsoccer deploy plan\n"
         "[Unit]\n"
         "Description=quadsoccer " +
         p.name + " (deployment " + d.name + ", host " + hp.host.name +
         ")\n"
         "After=network-online.target\n"
         "Wants=network-online.target\n"
         "PartOf=quadsoccer.target\n\n"
         "[Service]\n"
         "Type=simple\n"
         "WorkingDirectory=" +
         d.plan_dir +
         "\n"
         "ExecStart=" +
         command_line(p.argv) +
         "\n"
         "Restart=no\n"
         "KillSignal=SIGTERM\n"
         "TimeoutStopSec=10\n\n"
         "[Install]\n"
         "WantedBy=quadsoccer.target\n";
}

std::string target_file(const HostPlan& hp, const DeploymentConfig& d) {
  std::string wants;
  for (const auto& p : hp.processes) wants += " quadsoccer-" + p.name + ".service";
  return "# written by ./quadsoccer deploy plan\n"
         "[Unit]\n"
         "Description=quadsoccer: every process of host " +
         hp.host.name + " (deployment " + d.name +
         ")\n"
         "Wants=" +
         wants.substr(wants.empty() ? 0 : 1) + "\n";
}

}  // namespace

void write_plan(const std::vector<HostPlan>& plan, const DeploymentConfig& d,
                const std::string& out_dir) {
  for (const auto& hp : plan) {
    const fs::path dir = fs::path(out_dir) / hp.host.name;
    std::error_code ec;
    fs::create_directories(dir / "systemd", ec);
    if (ec)
      throw std::runtime_error("cannot create " + (dir / "systemd").string() + ": " + ec.message());
    write_file(dir / "dds.xml", hp.dds_xml + "\n");
    write_file(dir / "match.yaml",
               "# effective match written by ./quadsoccer deploy plan\n" + hp.match_yaml);
    write_file(dir / "run.sh", run_script(hp, d), true);
    for (const auto& p : hp.processes)
      write_file(dir / "systemd" / ("quadsoccer-" + p.name + ".service"), unit_file(hp, p, d));
    write_file(dir / "systemd" / "quadsoccer.target", target_file(hp, d));
  }
}

}  // namespace qs::deploy
