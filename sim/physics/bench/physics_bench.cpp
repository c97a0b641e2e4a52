// Prints how fast the physics runs: simulated seconds per wall second for 2, 6, 10 and 22
// articulated robots standing in their stand pose (servo targets sent every step) plus a
// rolling ball, with the cost split into collision and solver. Pin it to one core:
//   taskset -c 1 build/sim/physics/physics_bench
#include <time.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "common/util/cli.hpp"
#include "common/util/json_stdout.hpp"
#include "sim/physics/physics_world.hpp"

namespace {

using qs::physics::PhysicsOptions;
using qs::physics::PhysicsWorld;

// CPU time of this thread, s: what one dedicated core would take, whatever else runs
double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Row {
  int robots = 0;
  double sim_s = 0, wall_s = 0, cpu_s = 0;
  double collision_us = 0, solver_us = 0, other_us = 0;  // per step
  int fallen = 0;
};

Row run(int robots, double seconds, const PhysicsOptions& options) {
  const qs::model::RobotModel robot;
  PhysicsWorld w(qs::model::default_field_model(), robot, options);
  // a 6 x 4 grid, 40 cm apart: no two robots touch
  for (int i = 0; i < robots; ++i) {
    const double x = -1.0 + 0.4 * (i % 6), y = -0.6 + 0.4 * (i / 6);
    w.add_robot(qs::RobotKey{i % 2 ? qs::Team::kBlue : qs::Team::kRed, i / 2 + 1},
                {x, y, i % 2 ? 3.14159 : 0.0});
  }
  w.set_ball({0.0, 0.8, w.field().ball.radius}, {0.3, 0.0, 0.0});
  std::array<double, qs::physics::kLegJoints> stand{};
  for (int j = 0; j < qs::physics::kLegJoints; ++j) stand[j] = robot.stand_pose[j % 3];
  const auto step = [&] {
    for (int r = 0; r < w.robot_count(); ++r) w.set_joint_targets(r, stand, 0.0, 0.0);
    w.step();
  };
  for (int i = 0; i < 250; ++i) step();  // settle
  w.reset_timing();
  const long steps = std::lround(seconds / options.step);
  const double c0 = thread_cpu_s();
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < steps; ++i) step();
  const auto t1 = std::chrono::steady_clock::now();
  const double c1 = thread_cpu_s();
  Row row;
  row.robots = robots;
  row.sim_s = static_cast<double>(steps) * options.step;
  row.wall_s = std::chrono::duration<double>(t1 - t0).count();
  row.cpu_s = c1 - c0;
  const auto& t = w.timing();
  const double n = static_cast<double>(t.steps);
  row.collision_us = static_cast<double>(t.collision_ns) / n / 1e3;
  row.solver_us = static_cast<double>(t.solver_ns) / n / 1e3;
  row.other_us = static_cast<double>(t.other_ns) / n / 1e3;
  for (int r = 0; r < w.robot_count(); ++r) row.fallen += w.is_fallen(r);
  return row;
}

int do_main(int argc, char** argv) {
  CLI::App app{"quadsoccer physics benchmark"};
  std::vector<int> counts{2, 6, 10, 22};
  double seconds = 10.0;
  PhysicsOptions options;
  app.add_option("--robots", counts, "robot counts to run")->delimiter(',');
  app.add_option("--seconds", seconds, "simulated seconds per row")->check(CLI::PositiveNumber);
  app.add_option("--step", options.step, "time step, s")->check(CLI::Range(1e-4, 0.02));
  app.add_option("--island-threads", options.island_threads,
                 "threads stepping separate islands (CPU then counts the calling thread only)")
      ->check(CLI::Range(1, 16));
  bool json = false;
  app.add_flag("--json", json, qs::util::kJsonFlagHelp);
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "physics_bench")) return *rc;
  options.validate();
  const qs::util::JsonStdout out(json);
  nlohmann::json figures = {{"benchmark", "physics"},
                            {"step_s", options.step},
                            {"island_threads", options.island_threads},
                            {"erp", options.erp},
                            {"cfm", options.cfm},
                            {"contact_erp", options.contact_erp},
                            {"contact_cfm", options.contact_cfm},
                            {"simulated_s_per_row", seconds},
                            {"rows", nlohmann::json::array()}};

  std::printf(
      "dWorldStep, step %.1f ms, %d island thread(s), ERP %.2g, CFM %.0e, contact soft ERP %.2g "
      "/ CFM %.0e, %.0f s simulated per row\n",
      options.step * 1e3, options.island_threads, options.erp, options.cfm, options.contact_erp,
      options.contact_cfm, seconds);
  // the split comes from the world's wall-clock timers, scaled to the CPU time
  std::printf(
      "| robots | x real time (CPU) | x real time (wall) | CPU us/step | collision us | solver us "
      "| other us | solver us/robot | fallen |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int n : counts) {
    const Row r = run(n, seconds, options);
    const double per_step = r.cpu_s / (r.sim_s / options.step) * 1e6;
    const double scale = per_step / (r.collision_us + r.solver_us + r.other_us);
    std::printf("| %d | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %d |\n", r.robots,
                r.sim_s / r.cpu_s, r.sim_s / r.wall_s, per_step, r.collision_us * scale,
                r.solver_us * scale, r.other_us * scale, r.solver_us * scale / n, r.fallen);
    std::fflush(stdout);
    figures["rows"].push_back({{"robots", r.robots},
                               {"real_time_factor_cpu", r.sim_s / r.cpu_s},
                               {"real_time_factor_wall", r.sim_s / r.wall_s},
                               {"cpu_us_per_step", per_step},
                               {"collision_us", r.collision_us * scale},
                               {"solver_us", r.solver_us * scale},
                               {"other_us", r.other_us * scale},
                               {"solver_us_per_robot", r.solver_us * scale / n},
                               {"fallen", r.fallen}});
  }
  return out.print(figures) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) { return do_main(argc, argv); }
