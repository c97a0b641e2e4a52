// quadsoccer-vision end to end: JSON out for a PNG and a raw YUYV file, one-line errors.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "services/robot/vision/cv_image.hpp"
#include "services/robot/vision/tools/synthetic_scene.hpp"

namespace qs::vision {
namespace {

struct Result {
  int status = -1;
  std::string out;
  std::string err;
};

std::string tmp(const std::string& name) {
  return "/tmp/qs_vision_cli_test_" + std::to_string(getpid()) + "_" + name;
}

Result run(const std::string& args) {
  const std::string err_file = tmp("stderr.txt");
  const std::string cmd = std::string(QS_VISION_CLI) + " " + args + " 2>" + err_file;
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream e(err_file);
  r.err.assign(std::istreambuf_iterator<char>(e), std::istreambuf_iterator<char>());
  std::remove(err_file.c_str());
  return r;
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

TEST(VisionCli, PngInJsonOutWithOverlay) {
  const SceneSpec s = example_scene(2);
  const std::string png = tmp("scene.png"), overlay = tmp("overlay.png");
  ASSERT_TRUE(cv::imwrite(png, render_scene_bgr(s)));
  // the camera looks down (the scene's goal stands below the horizon)
  const Result r = run(png + " --overlay " + overlay + " --tilt-deg -20");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.front(), '[');
  EXPECT_NE(r.out.find("{\"label\": \"ball\", \"azimuth_deg\": "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"label\": \"beacon-"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"label\": \"goal-"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"label\": \"player-red\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"label\": \"edge\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"bbox\": ["), std::string::npos);
  EXPECT_NE(r.out.find("\"distance_m\": null"), std::string::npos) << "players have no distance";
  const cv::Mat o = cv::imread(overlay);
  EXPECT_EQ(o.cols, 4 * 176);
  EXPECT_EQ(o.rows, 4 * 144);
  std::remove(png.c_str());
  std::remove(overlay.c_str());
}

TEST(VisionCli, RawYuyvIn) {
  const auto yuyv = yuv444_to_yuyv(bgr_to_yuv444(render_scene_bgr(example_scene(5))));
  const std::string raw = tmp("frame.yuv");
  std::ofstream(raw, std::ios::binary)
      .write(reinterpret_cast<const char*>(yuyv.data()), static_cast<std::streamsize>(yuyv.size()));
  const Result ok = run(raw + " --width 176 --height 144");
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_NE(ok.out.find("\"label\": \"ball\""), std::string::npos);
  const Result bad = run(raw + " --width 170 --height 144");
  EXPECT_NE(bad.status, 0);
  EXPECT_EQ(lines(bad.err), 1) << bad.err;
  EXPECT_NE(bad.err.find("50688 bytes, but a 170x144 YUYV image has 48960"), std::string::npos)
      << bad.err;
  std::remove(raw.c_str());
}

TEST(VisionCli, BadInputIsOneLineAndNonZero) {
  const Result missing = run(tmp("nothing.png"));
  EXPECT_NE(missing.status, 0);
  EXPECT_EQ(lines(missing.err), 1) << missing.err;
  EXPECT_NE(missing.err.find("cannot be read"), std::string::npos);

  const std::string junk = tmp("junk.png");
  std::ofstream(junk) << "not a picture";
  const Result undecodable = run(junk);
  EXPECT_NE(undecodable.status, 0);
  EXPECT_EQ(lines(undecodable.err), 1) << undecodable.err;

  const std::string cal = tmp("bad.yaml");
  std::ofstream(cal) << "name: x\ncolour: 3\n";
  const Result bad_cal = run(junk + " --calibration " + cal);
  EXPECT_NE(bad_cal.status, 0);
  EXPECT_EQ(lines(bad_cal.err), 1) << bad_cal.err;
  EXPECT_NE(bad_cal.err.find(cal + ":2: unknown key 'colour'"), std::string::npos) << bad_cal.err;

  const Result no_args = run("");
  EXPECT_NE(no_args.status, 0);
  EXPECT_EQ(lines(no_args.err), 1) << no_args.err;
  std::remove(junk.c_str());
  std::remove(cal.c_str());
}

}  // namespace
}  // namespace qs::vision
