// gait_stability: the static stability margin of every gait over one cycle, with and
// without the lateral sway. Prints the parameters and a Markdown table, and draws margin
// against phase for each gait into a PNG (default docs/gait_stability.png).
//
//   gait_stability [--robot deploy/robots/quadruped.yaml] [--out docs/gait_stability.png]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "common/util/cli.hpp"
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

void draw(const std::vector<Row>& rows, const std::string& path) {
  const int cols = 3, panel_w = 420, panel_h = 270, margin_l = 52, margin_b = 34, margin_t = 26;
  const int grid_rows = static_cast<int>((rows.size() + cols - 1) / cols);
  cv::Mat img(grid_rows * panel_h + 40, cols * panel_w, CV_8UC3, cv::Scalar(255, 255, 255));
  double lo = 0.0, hi = 0.0;
  for (const Row& r : rows)
    for (const auto& s : r.profile.samples) {
      lo = std::min({lo, s.margin, s.margin_no_sway});
      hi = std::max({hi, s.margin, s.margin_no_sway});
    }
  lo = std::floor(lo * 1e3 / 5.0) * 5.0;
  hi = std::ceil(hi * 1e3 / 5.0) * 5.0;
  const cv::Scalar ink(40, 40, 40), grid(225, 225, 225), sway(200, 90, 20), plain(60, 60, 220);
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  cv::putText(img,
              "static stability margin (mm) vs phase: blue = with sway, red dashed = without sway",
              {12, grid_rows * panel_h + 26}, font, 0.5, ink, 1, cv::LINE_AA);
  for (size_t i = 0; i < rows.size(); ++i) {
    const int ox = static_cast<int>(i % cols) * panel_w, oy = static_cast<int>(i / cols) * panel_h;
    const int x0 = ox + margin_l, x1 = ox + panel_w - 14, y0 = oy + margin_t,
              y1 = oy + panel_h - margin_b;
    const auto X = [&](double phase) {
      return static_cast<int>(std::lround(x0 + phase * (x1 - x0)));
    };
    const auto Y = [&](double mm) {
      return static_cast<int>(std::lround(y1 - (mm - lo) / (hi - lo) * (y1 - y0)));
    };
    // grid: quarter instants and 5 mm steps
    for (double mm = lo; mm <= hi + 1e-9; mm += 5.0) {
      cv::line(img, {x0, Y(mm)}, {x1, Y(mm)}, mm == 0.0 ? ink : grid, 1);
      char t[16];
      std::snprintf(t, sizeof t, "%.0f", mm);
      cv::putText(img, t, {ox + 18, Y(mm) + 4}, font, 0.35, ink, 1, cv::LINE_AA);
    }
    for (int k = 0; k <= 4; ++k) {
      cv::line(img, {X(0.25 * k), y0}, {X(0.25 * k), y1}, grid, 1);
      static const char* labels[] = {"0", "T/4", "T/2", "3T/4", "T"};
      cv::putText(img, labels[k], {X(0.25 * k) - 8, y1 + 16}, font, 0.35, ink, 1, cv::LINE_AA);
    }
    cv::rectangle(img, {x0, y0}, {x1, y1}, ink, 1);
    const Row& r = rows[i];
    char title[96];
    std::snprintf(title, sizeof title, "%s  (a = %.1f mm)", r.name.c_str(),
                  1e3 * std::abs(r.pattern.sway_amplitude()));
    cv::putText(img, title, {x0, oy + 18}, font, 0.45, ink, 1, cv::LINE_AA);
    // curves; a sample at phase 1 closes the cycle
    const auto& s = r.profile.samples;
    for (size_t j = 0; j < s.size(); ++j) {
      const size_t n = (j + 1) % s.size();
      const double p0 = s[j].phase, p1 = n == 0 ? 1.0 : s[n].phase;
      if ((j / 4) % 2 == 0)  // dashes of four samples
        cv::line(img, {X(p0), Y(1e3 * s[j].margin_no_sway)}, {X(p1), Y(1e3 * s[n].margin_no_sway)},
                 plain, 2, cv::LINE_AA);
      cv::line(img, {X(p0), Y(1e3 * s[j].margin)}, {X(p1), Y(1e3 * s[n].margin)}, sway, 2,
               cv::LINE_AA);
    }
  }
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write " + path);
}

int do_main(int argc, char** argv) {
  CLI::App app{"Static stability margin of each gait over a cycle, with and without sway"};
  std::string robot, out = "docs/gait_stability.png";
  app.add_option("--robot", robot, "robot file (deploy/robots/*.yaml); default: built-in model");
  app.add_option("--out", out, "PNG to write");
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
  draw(rows, out);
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
