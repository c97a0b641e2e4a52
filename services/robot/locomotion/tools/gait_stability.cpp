// gait_stability: the static stability margin of every gait over one cycle, with and
// without the lateral sway. Prints the parameters and a Markdown table, and draws margin
// against phase for each gait into a PNG (default docs/img/gait_stability.png) with
// matplotlib (scripts/qs_plot.py) from a CSV of the curves (kept with --data FILE).
//
//   gait_stability [--robot deploy/robots/quadruped.yaml] [--out docs/img/gait_stability.png]
//                  [--data FILE.csv]
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/util/cli.hpp"
#include "common/util/plot.hpp"
#include "services/robot/locomotion/gait_limits.hpp"
#include "services/robot/locomotion/gait_pattern.hpp"
#include "services/robot/locomotion/stability.hpp"

namespace qs::locomotion {
namespace {

struct Row {
  std::string name;
  GaitPattern pattern;
  StabilityProfile profile;
  double joint_speed = 0.0;  // peak over the cycle, fraction of the servo limit
};

void print_table(const std::vector<Row>& rows, const GaitParameters& params) {
  const double omega = 2.0 * M_PI / params.cycle_period;
  std::printf(
      "| gait | v cm/s | yaw rad/s | a mm | a*omega mm/s | tan rho | margin mm at 0 / T/4 / T/2 / "
      "3T/4, "
      "sway | same, no sway | min mm sway / no sway | peak joint speed / limit |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    const auto& p = r.profile;
    const double a = std::abs(r.pattern.sway_amplitude());
    std::printf(
        "| %s | %.1f | %.2f | %.1f | %.0f | %.2f | %.1f / %.1f / %.1f / %.1f | %.1f / %.1f / %.1f "
        "/ %.1f | %.1f / %.1f | %.2f |\n",
        r.name.c_str(), 100 * r.pattern.twist().v, r.pattern.twist().omega, 1e3 * a,
        1e3 * a * omega, r.pattern.tan_rho(), 1e3 * p.at_quarter[0], 1e3 * p.at_quarter[1],
        1e3 * p.at_quarter[2], 1e3 * p.at_quarter[3], 1e3 * p.at_quarter_no_sway[0],
        1e3 * p.at_quarter_no_sway[1], 1e3 * p.at_quarter_no_sway[2], 1e3 * p.at_quarter_no_sway[3],
        1e3 * p.min_margin, 1e3 * p.min_margin_no_sway, r.joint_speed);
  }
}

// The margin against phase of every gait, as CSV for scripts/qs_plot.py.
void write_data(const std::vector<Row>& rows, const std::string& path) {
  std::ofstream out(path);
  out << "gait,sway_mm,phase,margin_mm,margin_no_sway_mm\n";
  char line[160];
  for (const Row& r : rows)
    for (const auto& s : r.profile.samples) {
      std::snprintf(line, sizeof line, "\"%s\",%.2f,%.4f,%.3f,%.3f\n", r.name.c_str(),
                    1e3 * std::abs(r.pattern.sway_amplitude()), s.phase, 1e3 * s.margin,
                    1e3 * s.margin_no_sway);
      out << line;
    }
  if (!out) throw std::runtime_error("cannot write " + path);
}

// The figure (matplotlib): from `data` if given (kept), else from a temporary file.
void draw(const std::vector<Row>& rows, const std::string& png, const std::string& data) {
  const std::string csv = data.empty() ? (std::filesystem::temp_directory_path() /
                                          ("gait_stability_" + std::to_string(getpid()) + ".csv"))
                                             .string()
                                       : data;
  write_data(rows, csv);
  const std::string error = util::draw_plot("gait-stability", csv, png);
  if (data.empty()) std::filesystem::remove(csv);
  if (!error.empty()) throw std::runtime_error(error);
}

int do_main(int argc, char** argv) {
  CLI::App app{"Static stability margin of each gait over a cycle, with and without sway"};
  std::string robot, out = "docs/img/gait_stability.png", data;
  app.add_option("--robot", robot, "robot file (deploy/robots/*.yaml); default: built-in model");
  app.add_option("--out", out, "PNG to write");
  app.add_option("--data", data, "keep the plotted curves in this CSV (default: none kept)");
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "gait_stability")) return *rc;

  const model::RobotModel model =
      robot.empty() ? model::RobotModel{} : model::load_robot_model(robot);
  const GaitParameters params;
  params.validate();
  const LegKinematics kin(model);
  const GaitGeometry geo = make_gait_geometry(kin, params);
  const double v = params.default_speed(), r_min = params.min_turn_radius;

  struct Named {
    const char* name;
    GaitSpec spec;
  };
  const Named gaits[] = {
      {"forward", {GaitKind::kForward, v, 0, 0}},
      {"forward, fastest", {GaitKind::kForward, params.max_speed(), 0, 0}},
      {"stepping in place", {GaitKind::kForward, 0, 0, 0}},
      {"backward", {GaitKind::kBackward, v, 0, 0}},
      {"turn left, r = 0.5 m", {GaitKind::kTurnLeft, v, 0.5, 0}},
      {"turn left, r = 0.15 m", {GaitKind::kTurnLeft, v, r_min, 0}},
      {"turn right, r = 0.15 m", {GaitKind::kTurnRight, v, r_min, 0}},
      {"rotate ccw, 0.5 rad/s", {GaitKind::kRotateCcw, 0, 0, 0.5}},
      {"rotate cw, 0.5 rad/s", {GaitKind::kRotateCw, 0, 0, 0.5}},
      {"orbit ccw, pivot 0.15 m, fastest", {GaitKind::kRotateCcw, 0, 0, 1.0, 0.15}},
      {"orbit ccw, pivot 0.2 m, fastest", {GaitKind::kRotateCcw, 0, 0, 1.0, 0.2}},
      {"orbit ccw, pivot 0.3 m, fastest", {GaitKind::kRotateCcw, 0, 0, 1.0, 0.3}},
      {"orbit cw, pivot 0.2 m, fastest", {GaitKind::kRotateCw, 0, 0, 1.0, 0.2}},
  };
  std::vector<Row> rows;
  double worst_ik = 0.0;
  for (const Named& g : gaits) {
    // as Locomotion would run it: within reach, stroke and joint-speed limits
    const GaitPattern p(geo, params, normalise_spec(g.spec, geo, params, &kin));
    rows.push_back({g.name, p, analyse_stability(p, kin, 400), peak_joint_speed_ratio(p, kin)});
    worst_ik = std::max(worst_ik, rows.back().profile.unreachable_error);
  }

  const GaitPattern& fwd = rows.front().pattern;
  const double d0 = sway_deviation_for(params.sway_amplitude, params.cycle_period, params.gravity,
                                       fwd.tan_rho(), geo.com_height, v);
  std::printf(
      "cycle T %.2f s, duty factor %.2f, stride %.1f cm (v %.1f cm/s), max stride %.1f cm"
      " (v %.1f cm/s), lift %.1f cm\n",
      params.cycle_period, kDutyFactor, 100 * params.stride, 100 * v, 100 * params.max_stride,
      100 * params.max_speed(), 100 * params.lift_height);
  std::printf(
      "body height %.1f cm; G at x %+.1f mm, height h %.1f mm; stand footholds x %+.1f / %+.1f mm,"
      " |y| %.1f mm\n",
      100 * params.body_height, 1e3 * geo.com.x(), 1e3 * geo.com_height,
      1e3 * geo.neutral[model::kFrontLeft].x(), 1e3 * geo.neutral[model::kHindLeft].x(),
      1e3 * geo.neutral[model::kFrontLeft].y());
  std::printf(
      "sway: a0 %.1f mm tuned at tan rho0 %.3f (rho0 %.1f deg) -> d0 %.1f mm; "
      "period cut-off 2 pi sqrt(h/g) = %.2f s\n",
      1e3 * params.sway_amplitude, fwd.tan_rho(), std::atan(fwd.tan_rho()) * 180 / M_PI, 1e3 * d0,
      2 * M_PI * std::sqrt(geo.com_height / params.gravity));
  std::printf("worst IK residual over all cycles: %.2g m\n\n", worst_ik);
  print_table(rows, params);
  draw(rows, out, data);
  std::printf("\nwrote %s\n", out.c_str());
  return 0;
}

}  // namespace
}  // namespace qs::locomotion

int main(int argc, char** argv) {
  try {
    return qs::locomotion::do_main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gait_stability: %s\n", e.what());
    return 1;
  }
}
