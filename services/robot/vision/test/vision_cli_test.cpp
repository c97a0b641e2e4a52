// The vision's command-line tools end to end: quadsoccer-vision (JSON out for a PNG and a raw
// YUYV file), quadsoccer-calibrate (a file that loads, overlays) and vision_accuracy (refuses
// the training seed); one-line errors.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/testing/child_process.hpp"
#include "common/testing/test_domain.hpp"
#include "services/robot/vision/calibration.hpp"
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

// One run of a tool through the shell (the arguments are one string, as typed), in the
// test's working directory, stdout and stderr kept apart.
Result run_tool(const std::string& exe, const std::string& args) {
  const auto cwd = std::filesystem::current_path().string();
  const test_support::RunResult r =
      test_support::run({"/bin/sh", "-c", exe + " " + args}, std::chrono::seconds(120),
                        {.merge_stderr = false, .workdir = cwd});
  return Result{r.exit_code, r.out, r.err};
}

Result run(const std::string& args) { return run_tool(QS_VISION_CLI, args); }

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

std::string deploy(const std::string& f);  // a file of the project's deploy/ folder

// The log level: --quiet leaves stderr
// empty, --verbose adds the debug line of what it found; stdout is the same JSON each time.
TEST(VisionCli, QuietSilencesInfoLinesAndVerboseAddsDebugOnes) {
  const std::string png = tmp("levels.png");
  ASSERT_TRUE(cv::imwrite(png, render_scene_bgr(example_scene(2))));
  // the fitted calibration, found from the project folder as a user runs it
  const std::string args =
      png + " --tilt-deg -20 --calibration " + deploy("calibration/overhead.yaml");
  const Result normal = run(args);
  const Result quiet = run(args + " --quiet");
  const Result verbose = run(args + " --verbose");
  std::remove(png.c_str());
  ASSERT_EQ(normal.status, 0) << normal.err;
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  ASSERT_EQ(verbose.status, 0) << verbose.err;
  EXPECT_EQ(normal.err.find("debug"), std::string::npos) << normal.err;
  EXPECT_EQ(normal.err.find(" objects in "), std::string::npos) << normal.err;
  EXPECT_EQ(quiet.err, "");
  EXPECT_NE(verbose.err.find(" objects in "), std::string::npos) << verbose.err;
  EXPECT_EQ(quiet.out, normal.out);
  EXPECT_EQ(verbose.out, normal.out);
  EXPECT_EQ(run(png + " --quiet --verbose").status, 2);
}

TEST(VisionCli, PngInJsonOutWithOverlay) {
  const SceneSpec s = example_scene(2);
  const std::string png = tmp("scene.png"), overlay = tmp("overlay.png");
  ASSERT_TRUE(cv::imwrite(png, render_scene_bgr(s)));
  // the camera looks down (the scene's goal stands below the horizon)
  const Result r = run(png + " --overlay " + overlay + " --tilt-deg -20");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.front(), '[');
  // one JSON array on stdout; the ball with its bearing and distance
  const nlohmann::json objects = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_TRUE(objects.is_array()) << r.out;
  bool ball = false;
  for (const auto& o : objects)
    ball |= o["label"] == "ball" && o["azimuth_deg"].is_number() && o["distance_m"].is_number();
  EXPECT_TRUE(ball) << r.out;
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

// A real PNG of 10000 x 10000 px (a few hundred KB, 300 MB decoded) is refused from its
// header: the tool answers at once, without the memory and time of a decode.
TEST(VisionCli, AHugePngIsRefusedFromItsHeaderBeforeDecoding) {
  const std::string png = tmp("huge.png");
  {
    const cv::Mat black(10000, 10000, CV_8UC1, cv::Scalar(0));
    ASSERT_TRUE(cv::imwrite(png, black));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Result r = run(png);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(png + ": PNG of 10000 x 10000 px is larger than 4096 x 4096 px"),
            std::string::npos)
      << r.err;
  EXPECT_LT(s, 1.0);
  std::remove(png.c_str());
}

std::string deploy(const std::string& f) { return test_support::source_dir() + "/deploy/" + f; }

TEST(VisionCalibrateCli, BadFlagsAndFilesAreOneLineAndExit2) {
  const std::string field = deploy("fields/default.yaml") + " --robot " +
                            deploy("robots/quadruped.yaml"),
                    out = tmp("cal.yaml");
  const struct {
    std::string args, says;
  } cases[] = {
      {"--out " + out, "--field is required"},
      {"--field " + field + " --out " + out + " --bogus", "--bogus"},
      {"--field " + field + " --out " + out + " --frames 0", "--frames"},
      {"--field /nonexistent/field.yaml --out " + out, "/nonexistent/field.yaml: cannot be read"},
      {"--field " + deploy("fields/default.yaml") + " --out " + out +
           " --robot /nonexistent/robot.yaml",
       "/nonexistent/robot.yaml: cannot be read"},
      {"--field " + field + " --out /nonexistent/folder/cal.yaml",
       "/nonexistent/folder/cal.yaml: cannot be written"},
      {"--field " + field + " --out " + out + " --frames 2 --false-cost-for purple=3",
       "--false-cost-for purple=3: must be COLOUR=COST"}};
  for (const auto& c : cases) {
    const Result r = run_tool(QS_CALIBRATE_CLI, c.args);
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << c.args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("quadsoccer-calibrate: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << ": " << r.err;
  }
  std::remove(out.c_str());
}

TEST(VisionCalibrateCli, WritesACalibrationThatLoadsAndOverlays) {
  const std::string out = tmp("fitted.yaml"), dir = tmp("overlays");
  const Result r = run_tool(QS_CALIBRATE_CLI, "--field " + deploy("fields/default.yaml") +
                                                  " --robot " + deploy("robots/quadruped.yaml") +
                                                  " --frames 40 --seed 5 --out " + out +
                                                  " --overlays " + dir + " --overlay-frames 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const VisionCalibration c = load_calibration(out);
  EXPECT_EQ(c.name, "overhead");
  EXPECT_FALSE(c.same_as(default_calibration()));
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("# fitted: seed 5, frames 40"), std::string::npos) << text;
  EXPECT_NE(text.find("#   ./quadsoccer calibrate --field "), std::string::npos) << text;
  int pictures = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const cv::Mat m = cv::imread(e.path().string());
    EXPECT_FALSE(m.empty()) << e.path();
    ++pictures;
  }
  EXPECT_EQ(pictures, 3);  // two frames and the tables
  std::filesystem::remove_all(dir);
  std::remove(out.c_str());
}

TEST(VisionAccuracyCli, RefusesTheCalibrationsTrainingSeed) {
  const std::string args = "--frames 3 --field " + deploy("fields/default.yaml") +
                           " --calibration " + deploy("calibration/overhead.yaml");
  const Result same = run_tool(QS_VISION_ACCURACY, args + " --seed 1");
  EXPECT_EQ(same.status, 2);
  EXPECT_EQ(lines(same.err), 1) << same.err;
  EXPECT_NE(same.err.find("was fitted with seed 1"), std::string::npos) << same.err;
  const Result other = run_tool(QS_VISION_ACCURACY, args + " --seed 1000");
  EXPECT_EQ(other.status, 0) << other.err;
  EXPECT_NE(other.out.find("Ball recall at >= 20 visible px"), std::string::npos) << other.out;
  // --json: the same figures as one object on stdout, the tables on stderr
  const Result json = run_tool(QS_VISION_ACCURACY, args + " --seed 1000 --json");
  ASSERT_EQ(json.status, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out, nullptr, false);
  ASSERT_TRUE(j.is_object()) << json.out;
  ASSERT_EQ(j.at("lightings").size(), 1u) << json.out;
  EXPECT_EQ(j.at("lightings")[0].at("frames"), 3) << json.out;
  EXPECT_EQ(j.at("lightings")[0].at("lighting"), "overhead") << json.out;
  EXPECT_TRUE(j.at("lightings")[0].at("ball_precision").is_number()) << json.out;
  EXPECT_NE(json.err.find("Ball recall at >= 20 visible px"), std::string::npos) << json.err;
}

TEST(VisionCli, ThroughTheWrapperStdoutIsJsonAndStderrNamesTheFittedCalibration) {
  const std::string png = tmp("wrapped.png");
  ASSERT_TRUE(cv::imwrite(png, render_scene_bgr(example_scene(2))));
  // in the project's folder, as a user types it: the default field's fitted calibration
  const std::string build =
      std::filesystem::path(QS_VISION_CLI).parent_path().parent_path().string();
  const test_support::RunResult r =
      test_support::run({"/bin/sh", "-c",
                         "QS_NO_BUILD=1 QS_BUILD_DIR=" + build + " ./quadsoccer vision " + png +
                             " | python3 -m json.tool"},
                        std::chrono::seconds(120), {.merge_stderr = false, .workdir = ""});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out, nullptr, false).is_array()) << r.out;
  EXPECT_NE(r.err.find("calibration: deploy/calibration/overhead.yaml (fitted for the lighting "
                       "of deploy/fields/default.yaml)"),
            std::string::npos)
      << r.err;
  std::remove(png.c_str());
}

}  // namespace
}  // namespace qs::vision
