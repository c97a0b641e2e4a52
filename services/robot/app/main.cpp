// quadsoccer-robot: one robot's onboard program as its own process: the DDS edge
// (robot_node), the program (onboard_program) and its scheduling (robot_scheduler).
// Writes, with --summary FILE, an end-of-run JSON summary (docs/architecture.md).
#include <CLI/CLI.hpp>
#include <iostream>

#include "common/config/match_config.hpp"
#include "common/dds/process_main.hpp"
#include "common/dds/security.hpp"
#include "common/util/cli.hpp"
#include "common/util/clock.hpp"
#include "common/util/run_summary.hpp"
#include "services/robot/app/onboard_program.hpp"
#include "services/robot/app/robot_node.hpp"
#include "services/robot/app/robot_scheduler.hpp"
#include "services/robot/strategy/team_loader.hpp"

using namespace qs;

namespace {

struct Options {
  RobotKey key;
  dds::DomainConfig domain;
  config::MatchConfig match;
  std::string summary;
};

// Parses and checks the flags; returns an exit code when the program must stop (help,
// bad input), nothing when it may run.
std::optional<int> parse_options(int argc, char** argv, Options& o) {
  CLI::App app{"quadsoccer robot: one robot's onboard program (vision, locomotion, strategy)"};
  std::string team, match_file = "deploy/matches/default.yaml";
  int number = 0;
  app.add_option("--team", team, "red or blue")->required();
  app.add_option("--number", number, "robot number, 1..11")->required();
  app.add_option("--domain", o.domain.domain_id, "DDS domain id (0..230)");
  app.add_option("--dds-config", o.domain.config_file,
                 "Cyclone XML merged over the loopback settings (multi-host use)");
  app.add_option("--secure", o.domain.secure_dir, dds::kSecureFlagHelp);
  app.add_option("--match", match_file,
                 "match file (program, rules, calibration, learning parameters, domain)");
  app.add_option("--summary", o.summary, "write an end-of-run JSON summary to this file");
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "quadsoccer-robot")) return *rc;
  try {
    o.key = make_robot_key(team, number);
    o.match = config::load_match_config(match_file);
    // a team library that cannot be loaded is bad input, said before anything starts
    strategy::load_team_library((o.key.team == Team::kRed ? o.match.red : o.match.blue).library);
    if (!app.get_option("--domain")->count()) o.domain.domain_id = o.match.domain;
    o.domain.validate();
    if (!o.domain.secure_dir.empty()) dds::security_files(o.domain.secure_dir, o.key.partition());
  } catch (const std::exception& e) {
    std::cerr << "quadsoccer-robot: " << e.what() << "\n";
    return 2;
  }
  return std::nullopt;
}

nlohmann::json summary_of(const Options& o, const robot::RobotScheduler& scheduler,
                          const robot::RobotNode& node, const robot::OnboardProgram& program,
                          double wall_s) {
  const robot::RunCounts c = scheduler.counts();
  const robot::ProgramCounts p = program.counts();
  nlohmann::json weights = nlohmann::json::array();
  for (const auto& [rule, weight] : p.weights)
    weights.push_back({{"rule", rule}, {"weight", weight}});
  return {{"program", "quadsoccer-robot"},
          {"exit_code", 0},
          {"robot", o.key.name()},
          {"lockstep", scheduler.lockstep()},
          {"ticks_acted", c.ticks_acted},
          {"frames_seen", c.frames_seen},
          {"frames_refused", node.refused_frames()},
          {"frames_missing", c.missing_frames},
          {"ball_touches", p.touches},
          {"ball_contact_ticks", p.contact_ticks},
          {"goals", p.goals},
          {"weights", weights},
          {"followed_from_seed", scheduler.lockstep() && !c.deadline_hit},
          {"wall_s", wall_s},
          // summed over the run; the DDS and waiting figures are the lockstep loop's
          {"stages_s",
           {{"vision", p.vision_s},
            {"strategy", p.strategy_s},
            {"gait", p.gait_s},
            {"dds_writes", c.dds_write_s},
            {"waiting", c.wait_s}}}};
}

int do_main(int argc, char** argv) {
  const uint64_t start_ns = steady_ns();
  Options o;
  if (const auto rc = parse_options(argc, argv, o)) return *rc;
  robot::RobotNode node(o.domain, o.key);
  robot::OnboardProgram program(o.key, o.match);
  robot::RobotScheduler scheduler(node, program, o.match.tick_deadline);
  if (scheduler.join()) {
    scheduler.run();
    scheduler.print_report();
    std::cout << o.key.partition() << ": " << program.finish() << std::endl;
  }
  std::string error;
  const double wall_s = static_cast<double>(steady_ns() - start_ns) * 1e-9;
  if (!util::write_run_summary(o.summary, summary_of(o, scheduler, node, program, wall_s),
                               &error)) {
    std::cerr << "quadsoccer-robot: " << error << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return dds::run_process("quadsoccer-robot", argc, argv, do_main);
}
