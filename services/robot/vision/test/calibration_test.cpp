#include "services/robot/vision/calibration.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <regex>

#include "common/config/match_config.hpp"
#include "common/config/yaml_config.hpp"
#include "common/model/field_model.hpp"

namespace qs::vision {
namespace {

std::string source_dir() {
  const char* s = std::getenv("QS_SOURCE_DIR");
  return s ? s : ".";
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string write_tmp(const std::string& name, const std::string& text) {
  const std::string path =
      "/tmp/qs_vision_calibration_test_" + std::to_string(getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

// The default file with one text substitution.
std::string variant(const std::string& from, const std::string& to) {
  std::string text = read(source_dir() + "/services/robot/vision/default_calibration.yaml");
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The built-in draft (synthetic frames; tests and tools) and its file stay equal. The files in
// deploy/calibration are fitted to rendered frames by quadsoccer-calibrate instead: they
// load, name their lighting and say how they were made.
TEST(VisionCalibrationFile, TheDraftFileEqualsTheBuiltInDefault) {
  const VisionCalibration d = default_calibration();
  EXPECT_NO_THROW(d.validate());
  const std::string f = source_dir() + "/services/robot/vision/default_calibration.yaml";
  const VisionCalibration c = load_calibration(f);
  EXPECT_TRUE(c.same_as(d));
  EXPECT_EQ(c.file, f);
}

TEST(VisionCalibrationFile, TheDeployedFilesAreFittedPerLighting) {
  for (const char* lighting : {"overhead", "spotlights"}) {
    const std::string f = source_dir() + "/deploy/calibration/" + lighting + ".yaml";
    const VisionCalibration c = load_calibration(f);
    EXPECT_EQ(c.name, lighting);
    EXPECT_FALSE(c.same_as(default_calibration())) << f;
    const std::string text = read(f);
    EXPECT_TRUE(std::regex_search(text, std::regex("#   \\./quadsoccer calibrate --field "
                                                   "deploy/fields/[a-z]+\\.yaml .*--out "
                                                   "deploy/calibration/" +
                                                   std::string(lighting) + "\\.yaml")))
        << f;
    EXPECT_TRUE(std::regex_search(text, std::regex("# fitted: seed [0-9]+, frames [0-9]+"))) << f;
  }
}

// A match uses the calibration fitted for its field's lighting unless it names one.
TEST(VisionCalibrationFile, AMatchTakesTheCalibrationOfItsFieldsLighting) {
  const std::string src = source_dir();
  EXPECT_EQ(config::calibration_for_field(src + "/deploy/fields/default.yaml"),
            "deploy/calibration/overhead.yaml");
  EXPECT_EQ(config::calibration_for_field(src + "/deploy/fields/spotlights.yaml"),
            "deploy/calibration/spotlights.yaml");
  EXPECT_EQ(config::load_match_config(src + "/deploy/matches/default.yaml").calibration,
            "deploy/calibration/overhead.yaml");
  const std::string teams = "teams: {red: {numbers: [1]}, blue: {numbers: [1]}}\n";
  const std::string spot =
      write_tmp("spot_match.yaml", teams + "field: " + src + "/deploy/fields/spotlights.yaml\n");
  EXPECT_EQ(config::load_match_config(spot).calibration, "deploy/calibration/spotlights.yaml");
  const std::string builtin = write_tmp("builtin_match.yaml", teams + "calibration: \"\"\n");
  EXPECT_EQ(config::load_match_config(builtin).calibration, "");
  const std::string named = write_tmp("named_match.yaml", teams + "calibration: my.yaml\n");
  EXPECT_EQ(config::load_match_config(named).calibration, "my.yaml");
  // every calibration a field rule names exists
  for (const char* lighting : {"overhead", "spotlights"})
    EXPECT_NO_THROW(load_calibration(src + "/deploy/calibration/" + lighting + ".yaml"));
}

TEST(VisionCalibrationFile, ErrorsNameFileLineKeyAndValue) {
  const std::string unknown =
      write_tmp("unknown.yaml", variant("too_close_area_px:", "too_close_px:"));
  EXPECT_TRUE(std::regex_search(error_of([&] { load_calibration(unknown); }),
                                std::regex(unknown + ":[0-9]+: unknown key 'too_close_px'")));

  const std::string reversed =
      write_tmp("reversed.yaml", variant("orange:    {y: [55, 210]", "orange:    {y: [210, 55]"));
  const std::string e1 = error_of([&] { load_calibration(reversed); });
  EXPECT_TRUE(std::regex_search(
      e1, std::regex(reversed + ":[0-9]+: key 'templates.orange.y'.*min 210 > max 55")))
      << e1;

  const std::string range = write_tmp(
      "range.yaml", variant("v: [120, 136], min_area_px: 40", "v: [120, 300], min_area_px: 40"));
  const std::string e2 = error_of([&] { load_calibration(range); });
  EXPECT_TRUE(std::regex_search(e2, std::regex("key 'templates.white.v' = '300'"))) << e2;

  const std::string missing = write_tmp("missing.yaml", variant("  white:", "  #white:"));
  const std::string e3 = error_of([&] { load_calibration(missing); });
  EXPECT_NE(e3.find("key 'templates.white'"), std::string::npos) << e3;
  EXPECT_NE(e3.find("is required"), std::string::npos) << e3;

  const std::string order = write_tmp("order.yaml", variant("[73, 1.5]", "[30, 1.5]"));
  const std::string e4 = error_of([&] { load_calibration(order); });
  EXPECT_NE(e4.find("key 'distance.ball_area[2]'"), std::string::npos) << e4;
  EXPECT_NE(e4.find("features must strictly increase"), std::string::npos) << e4;

  const std::string nested =
      write_tmp("nested.yaml", variant("min_overlap: 0.5", "min_overlap: 1.5"));
  EXPECT_NE(error_of([&] {
              load_calibration(nested);
            }).find("key 'beacon.min_overlap' = '1.5': must lie in [0, 1]"),
            std::string::npos);

  EXPECT_NE(
      error_of([] { load_calibration("/nonexistent/calibration.yaml"); }).find("cannot be read"),
      std::string::npos);
}

TEST(VisionCalibrationFile, ValidateNamesTheField) {
  VisionCalibration c = default_calibration();
  c.colours[colour_index(Colour::kPink)].box.u = {140, 130};
  EXPECT_NE(error_of([&] { c.validate(); }).find("templates.pink.u = [140, 130]"),
            std::string::npos);
  c = default_calibration();
  c.goal_height.points.resize(1);
  EXPECT_NE(error_of([&] { c.validate(); }).find("distance.goal_height[0]"), std::string::npos);
}

// The draft templates against the field's colours under the lighting they were derived for:
// each band and uniform colour lights exactly its own template, the carpet none.
TEST(VisionCalibrationFile, DefaultTemplatesSeparateTheFieldColours) {
  const ColourTable table = make_colour_table(default_calibration().templates());
  const auto colours = model::default_colours();
  auto classify_rgb = [&](const model::Rgb& rgb, double k) {
    cv::Mat bgr(1, 1, CV_8UC3, cv::Scalar(rgb.b * k, rgb.g * k, rgb.r * k)), yuv;
    cv::cvtColor(bgr, yuv, cv::COLOR_BGR2YUV);
    const cv::Vec3b p = yuv.at<cv::Vec3b>(0, 0);
    return table.classify(p[0], p[1], p[2]);
  };
  const struct {
    const char* field;
    Colour colour;
    double k_min, k_max;
  } cases[] = {{"orange", Colour::kOrange, 0.55, 1.0},  {"pink", Colour::kPink, 0.45, 0.95},
               {"yellow", Colour::kYellow, 0.45, 0.95}, {"blue", Colour::kBlue, 0.45, 0.95},
               {"green", Colour::kGreen, 0.45, 0.9},    {"dark-blue", Colour::kDarkBlue, 0.45, 1.0},
               {"red", Colour::kRed, 0.45, 1.0},        {"wall", Colour::kWhite, 0.45, 1.0}};
  for (const auto& c : cases)
    for (double k = c.k_min; k <= c.k_max + 1e-9; k += 0.05)
      EXPECT_EQ(classify_rgb(colours.at(c.field), k), colour_bit(c.colour))
          << c.field << " at brightness " << k;
  for (double k = 0.8; k <= 1.0 + 1e-9; k += 0.05)
    EXPECT_EQ(classify_rgb(colours.at("carpet"), k), 0) << k;
}

}  // namespace
}  // namespace qs::vision
