// quadsoccer-deploy (`./quadsoccer deploy plan FILE [--out DIR]`): one folder per host of a
// deployment file with its DDS configuration, match, run.sh and systemd units
// (tools/deploy/deploy_plan.hpp, docs/deployment.md). Bad input: one line, exit 2.
#include <CLI/CLI.hpp>
#include <iostream>

#include "common/util/cli.hpp"
#include "tools/deploy/deploy_plan.hpp"

using namespace qs;

namespace {

int plan(const std::string& file, std::string out) {
  try {
    const config::DeploymentConfig d = config::load_deployment_config(file);
    config::MatchConfig m = config::load_match_config(d.match);
    m.validate();
    if (out.empty()) out = "plans/" + d.name;
    const auto hosts = deploy::make_plan(d, m);
    deploy::write_plan(hosts, d, out);
    std::cout << "deploy plan '" << d.name << "': match '" << m.name << "' (" << m.robots().size()
              << " robots, domain " << m.domain << (d.secure.empty() ? "" : ", secure") << ") on "
              << hosts.size() << (hosts.size() == 1 ? " host" : " hosts") << ", in " << out
              << "/\n";
    for (const auto& h : hosts) {
      std::cout << "  " << h.host.name << " (" << h.host.address << ", "
                << h.host.interface << "):";
      for (const auto& p : h.processes) std::cout << " " << p.name;
      std::cout << "\n";
    }
    std::cout << "copy each folder to " << d.plan_dir << " on its host; start it there with "
              << d.plan_dir << "/run.sh or its systemd units (docs/deployment.md)\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "quadsoccer deploy: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quadsoccer deploy: one match across several hosts (docs/deployment.md)"};
  app.require_subcommand(1);
  std::string file, out;
  CLI::App* p = app.add_subcommand("plan", "write each host's DDS configuration, commands, units");
  p->add_option("file", file, "deployment file (deploy/hosts/NAME.yaml)")->required();
  p->add_option("--out", out, "output folder (default plans/<deployment name>)");
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "quadsoccer deploy")) return *rc;
  return plan(file, out);
}
