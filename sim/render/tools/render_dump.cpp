// render_dump: writes example head-camera frames as PNG so people can see what the robots
// see: for each field file (overhead, spotlights) one frame from a robot near the
// halfway line looking at the ball and the blue goal, and a sheet of several views with
// their label images. Images are scaled up (nearest neighbour) for viewing.
//
//   render_dump --out docs/img [--scale 3] [--sheet-scale 1]
// writes render_overhead.png, render_spotlights.png, render_views.png, render_labels.png.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "common/util/cli.hpp"
#include "sim/render/camera_renderer.hpp"

namespace {

using namespace qs;
using render::Label;

// YUYV or YUV444 bytes to BGR with OpenCV's inverse of COLOR_BGR2YUV.
cv::Mat to_bgr(const render::RenderedFrame& f) {
  cv::Mat yuv(f.height, f.width, CV_8UC3);
  for (int r = 0; r < f.height; ++r)
    for (int c = 0; c < f.width; ++c) {
      const size_t i = static_cast<size_t>(r) * f.width + c;
      cv::Vec3b& p = yuv.at<cv::Vec3b>(r, c);
      if (f.layout == render::PixelLayout::kYuyv) {
        const uint8_t* pair = &f.pixels[2 * (i & ~size_t{1})];
        p = {(i & 1) ? pair[2] : pair[0], pair[1], pair[3]};
      } else {
        p = {f.pixels[3 * i], f.pixels[3 * i + 1], f.pixels[3 * i + 2]};
      }
    }
  cv::Mat bgr;
  cv::cvtColor(yuv, bgr, cv::COLOR_YUV2BGR);
  return bgr;
}

// A false-colour picture of the label image.
cv::Mat labels_bgr(const render::RenderedFrame& f) {
  cv::Mat out(f.height, f.width, CV_8UC3);
  for (int r = 0; r < f.height; ++r)
    for (int c = 0; c < f.width; ++c) {
      const Label l = f.labels[static_cast<size_t>(r) * f.width + c];
      cv::Vec3b v{0, 0, 0};
      switch (l) {
        case Label::kCarpet:
          v = {40, 110, 30};
          break;
        case Label::kLine:
          v = {200, 200, 200};
          break;
        case Label::kWall:
          v = {255, 255, 255};
          break;
        case Label::kFloor:
          v = {90, 90, 90};
          break;
        case Label::kGoalYellow:
          v = {0, 220, 255};
          break;
        case Label::kGoalBlue:
          v = {255, 80, 0};
          break;
        case Label::kBall:
          v = {0, 128, 255};
          break;
        case Label::kRobotRed:
          v = {0, 0, 255};
          break;
        case Label::kRobotBlue:
          v = {140, 0, 0};
          break;
        case Label::kRobotLeg:
          v = {160, 0, 160};
          break;
        case Label::kBeaconPole:
          v = {180, 180, 140};
          break;
        default:
          if (render::is_beacon(l)) {
            const int id = render::beacon_id(l);
            v = render::is_top_band(l) ? cv::Vec3b(255, 0, 255)
                                       : cv::Vec3b(uchar(40 * id), 255, uchar(255 - 40 * id));
          }
      }
      out.at<cv::Vec3b>(r, c) = v;
    }
  return out;
}

cv::Mat scaled(const cv::Mat& m, int s) {
  cv::Mat out;
  cv::resize(m, out, cv::Size(), s, s, cv::INTER_NEAREST);
  return out;
}

struct View {
  render::Scene scene;
  Eigen::Isometry3d X_FieldCamera;
};

// A match-like scene: three red and three blue robots, the ball ahead of red 1.
render::Scene match_scene(const model::RobotModel& m) {
  render::Scene s;
  s.ball = {0.35, 0.1, 0.04};
  s.robots.push_back(render::standing_robot(m, render::Team::kRed, -0.1, -0.05, 0.15, 0.2, -0.3));
  s.robots.push_back(render::standing_robot(m, render::Team::kRed, -0.6, 0.5, -0.3));
  s.robots.push_back(render::standing_robot(m, render::Team::kRed, -1.1, 0.0, 0.0));
  s.robots.push_back(render::standing_robot(m, render::Team::kBlue, 0.7, -0.25, 2.6, 0.3));
  s.robots.push_back(render::standing_robot(m, render::Team::kBlue, 0.55, 0.45, -2.2));
  s.robots.push_back(render::standing_robot(m, render::Team::kBlue, 1.25, 0.05, 3.14));
  return s;
}

// Robot i of s with its head turned toward `target` (m, field frame), and its camera.
View view_from(const model::RobotModel& m, render::Scene s, size_t i,
               const Eigen::Vector3d& target) {
  render::SceneRobot& r = s.robots[i];
  const Eigen::Vector3d d = target - render::camera_pose(m, r.X_FieldTrunk, 0, 0).translation();
  const Eigen::Vector3d fwd = r.X_FieldTrunk.linear().col(0);
  const double pan =
      std::remainder(std::atan2(d.y(), d.x()) - std::atan2(fwd.y(), fwd.x()), 2 * M_PI);
  const double tilt = std::atan2(d.z(), std::hypot(d.x(), d.y()));
  std::array<double, render::kLegJoints> q{};
  for (int j = 0; j < render::kLegJoints; ++j) q[j] = m.stand_pose[j % 3];
  r = render::robot_in_pose(m, r.team, r.X_FieldTrunk, q, pan, tilt);
  return {s, render::camera_pose(m, r.X_FieldTrunk, pan, tilt)};
}

std::vector<View> views(const model::RobotModel& m) {
  const render::Scene s = match_scene(m);
  std::vector<View> v;
  // red 1 looking at the ball, the blue goal behind it
  v.push_back(view_from(m, s, 0, s.ball));
  // red 2 on the right wing looking across at the pink-green beacon
  {
    render::Scene t = s;
    t.robots[1] = render::standing_robot(m, render::Team::kRed, -0.5, -0.55, 1.0);
    v.push_back(view_from(m, t, 1, {0.0, 0.97, 0.2}));
  }
  // red 3 (goalie) looking back at its own yellow goal and a corner beacon
  {
    render::Scene t = s;
    t.robots[2] = render::standing_robot(m, render::Team::kRed, -0.8, -0.2, 2.6);
    v.push_back(view_from(m, t, 2, {-1.45, 0.3, 0.08}));
  }
  // blue 1 near the ball, red 1 behind it
  v.push_back(view_from(m, s, 3, s.ball));
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Writes example head-camera frames and label images as PNG"};
  std::string out = "docs/img", source = QS_SOURCE_DIR;
  int scale = 3, sheet_scale = 1;
  app.add_option("--out", out, "output folder");
  app.add_option("--source", source, "project folder (deploy/ is read from there)");
  app.add_option("--scale", scale, "integer magnification of the single frames")
      ->check(CLI::Range(1, 8));
  app.add_option("--sheet-scale", sheet_scale, "integer magnification of the sheets")
      ->check(CLI::Range(1, 8));
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "render_dump")) return *rc;
  try {
    const model::RobotModel robot =
        model::load_robot_model(source + "/deploy/robots/quadruped.yaml");
    const std::vector<View> vs = views(robot);
    std::vector<cv::Mat> sheet_rows, label_rows;
    for (const char* name : {"overhead", "spotlights"}) {
      const std::string file = std::string(name) == "overhead" ? "default" : "spotlights";
      const model::FieldModel field =
          model::load_field_model(source + "/deploy/fields/" + file + ".yaml");
      render::CameraRenderer r(field, robot);
      std::vector<cv::Mat> frames, labels;
      for (size_t i = 0; i < vs.size(); ++i) {
        render::CameraNoise noise(i + 1);
        render::RenderedFrame f;
        f.width = r.options().width;
        f.height = r.options().height;
        f.layout = r.options().layout;
        r.render(vs[i].scene, vs[i].X_FieldCamera, noise, f.pixels, &f.labels);
        if (i == 0) {
          const std::string path = out + "/render_" + name + ".png";
          if (!cv::imwrite(path, scaled(to_bgr(f), scale)))
            throw std::runtime_error("cannot write " + path);
          std::printf("wrote %s\n", path.c_str());
        }
        frames.push_back(scaled(to_bgr(f), sheet_scale));
        labels.push_back(scaled(labels_bgr(f), sheet_scale));
      }
      cv::Mat row, lrow;
      cv::hconcat(frames, row);
      cv::hconcat(labels, lrow);
      sheet_rows.push_back(row);
      label_rows.push_back(lrow);
    }
    cv::Mat sheet, lsheet;
    cv::vconcat(sheet_rows, sheet);
    const std::string views_path = out + "/render_views.png",
                      labels_path = out + "/render_labels.png";
    if (!cv::imwrite(views_path, sheet)) throw std::runtime_error("cannot write " + views_path);
    cv::vconcat(label_rows[0], lsheet);
    if (!cv::imwrite(labels_path, lsheet)) throw std::runtime_error("cannot write " + labels_path);
    std::printf("wrote %s (overhead above, spotlights below)\nwrote %s\n", views_path.c_str(),
                labels_path.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_dump: %s\n", e.what());
    return 1;
  }
  return 0;
}
