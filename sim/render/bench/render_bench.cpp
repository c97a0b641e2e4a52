// render_bench: cost of one head-camera frame for both lightings. Each frame is a fresh
// random scene: six robots (three per team) at random places and headings on the carpet
// with random leg angles near the stand pose, the ball at a random place, and the camera of
// a random one of them with random pan and tilt. Prints a Markdown table: the thread's CPU
// time per frame (median, 10th and 90th percentile, mean; what a dedicated core gives),
// the wall-clock median, and the share of one core that 6 cameras at 15 frames/s would
// take at the CPU median.
//
//   taskset -c 1 render_bench [--frames 3000] [--width 176 --height 144] [--seed 1]
#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "common/util/cli.hpp"
#include "common/util/data_dir.hpp"
#include "common/util/json_stdout.hpp"
#include "common/util/stats.hpp"
#include "sim/render/camera_renderer.hpp"

namespace {

using namespace qs;

double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

struct Sample {
  render::Scene scene;
  Eigen::Isometry3d X_FieldCamera;
};

Sample random_sample(const model::FieldModel& f, const model::RobotModel& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ux(-0.5 * f.length + 0.1, 0.5 * f.length - 0.1),
      uy(-0.5 * f.width + 0.1, 0.5 * f.width - 0.1), uth(-M_PI, M_PI), upan(-1.2, 1.2),
      utilt(-0.8, 0.2), uq(-0.3, 0.3);
  Sample s;
  s.scene.ball = {ux(rng), uy(rng), f.ball.radius};
  for (int i = 0; i < 6; ++i) {
    std::array<double, render::kLegJoints> q{};
    for (int j = 0; j < render::kLegJoints; ++j) q[j] = m.stand_pose[j % 3] + uq(rng);
    const Eigen::Isometry3d X = render::standing_trunk_pose(m, ux(rng), uy(rng), uth(rng));
    s.scene.robots.push_back(render::robot_in_pose(
        m, i < 3 ? render::Team::kRed : render::Team::kBlue, X, q, upan(rng), utilt(rng)));
  }
  const int who = static_cast<int>(rng() % 6);
  s.X_FieldCamera = render::camera_pose(m, s.scene.robots[who].X_FieldTrunk, upan(rng), utilt(rng));
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Head-camera rendering cost per frame, both lightings"};
  int frames = 3000, width = 176, height = 144;
  uint64_t seed = 1;
  bool no_shadows = false;
  std::string source = qs::util::data_dir();
  app.add_option("--frames", frames, "frames per lighting")->check(CLI::Range(10, 1000000));
  app.add_option("--width", width, "px");
  app.add_option("--height", height, "px");
  app.add_option("--seed", seed, "scene generator seed");
  app.add_flag("--no-shadows", no_shadows, "spotlights without shadows (to see what shadows cost)");
  app.add_option("--source", source, "folder that holds deploy/ (default: the data folder)");
  bool json = false;
  app.add_flag("--json", json, qs::util::kJsonFlagHelp);
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "render_bench")) return *rc;
  const qs::util::JsonStdout out(json);
  nlohmann::json figures = {{"benchmark", "render"}, {"width_px", width},
                            {"height_px", height},   {"shadows", !no_shadows},
                            {"seed", seed},          {"rows", nlohmann::json::array()}};
  try {
    const model::RobotModel robot =
        model::load_robot_model(source + "/deploy/robots/quadruped.yaml");
    std::printf(
        "| lighting | frames | CPU median ms | CPU p10 ms | CPU p90 ms | CPU mean ms | wall median "
        "ms | hit tests/frame | shadow tests/frame | 6 cameras x 15/s, share of a core |\n");
    std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const char* file : {"default", "spotlights"}) {
      const model::FieldModel field =
          model::load_field_model(source + "/deploy/fields/" + file + ".yaml");
      render::RenderOptions o;
      o.width = width;
      o.height = height;
      o.shadows = !no_shadows;
      render::CameraRenderer r(field, robot, o);
      render::CameraNoise noise(seed);
      std::mt19937_64 rng(seed);
      std::vector<Sample> samples;
      for (int i = 0; i < frames; ++i) samples.push_back(random_sample(field, robot, rng));
      std::vector<uint8_t> pixels;
      Samples ms, cpu;
      double hits = 0, shadows = 0;
      // a few frames to warm the caches
      for (int i = 0; i < 20; ++i)
        r.render(samples[i % samples.size()].scene, samples[0].X_FieldCamera, noise, pixels);
      const double cpu0 = thread_cpu_s();
      for (const Sample& s : samples) {
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = thread_cpu_s();
        r.render(s.scene, s.X_FieldCamera, noise, pixels);
        cpu.add(1e3 * (thread_cpu_s() - c0));
        ms.add(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                   .count());
        hits += static_cast<double>(r.stats().hit_tests);
        shadows += static_cast<double>(r.stats().shadow_tests);
      }
      const double cpu_ms = 1e3 * (thread_cpu_s() - cpu0) / frames;
      const double median = cpu.quantile(0.5);
      const char* lighting =
          field.lighting.kind == model::Lighting::kSpotlights ? "spotlights" : "overhead";
      std::printf("| %s | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.0f | %.0f | %.1f%% |\n",
                  lighting, frames, median, cpu.quantile(0.1), cpu.quantile(0.9), cpu_ms,
                  ms.quantile(0.5), hits / frames, shadows / frames,
                  100.0 * median * 1e-3 * 6 * 15);
      figures["rows"].push_back({{"lighting", lighting},
                                 {"frames", frames},
                                 {"cpu_median_ms", median},
                                 {"cpu_p10_ms", cpu.quantile(0.1)},
                                 {"cpu_p90_ms", cpu.quantile(0.9)},
                                 {"cpu_mean_ms", cpu_ms},
                                 {"wall_median_ms", ms.quantile(0.5)},
                                 {"hit_tests_per_frame", hits / frames},
                                 {"shadow_tests_per_frame", shadows / frames},
                                 {"core_share_6_cameras_15_hz", median * 1e-3 * 6 * 15}});
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_bench: %s\n", e.what());
    return 1;
  }
  return out.print(figures) ? 0 : 1;
}
