// vision_accuracy: the vision's accuracy against ground truth on rendered, labelled frames
// (tools/vision_eval), per lighting with that lighting's calibration file. A
// benchmark: it prints figures (Markdown tables) and asserts nothing.
//
//   vision_accuracy [--frames 500] [--seed 1000] [--source DIR] [--robot FILE]
//                   [--field F --calibration C]...   (default: both lightings of deploy/)
//                   [--failures DIR]   (panels of frames with false objects, missed balls)
//                   [--json]   (the figures as one JSON object on stdout, the tables on stderr)
//
// The seed must differ from the one the calibration was fitted with (its header's "fitted:
// seed N" line): frames depend on (seed, index) only, so another seed shares no frame with
// the training set. Bad flags or files: one line on stderr, exit 2.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/config/yaml_config.hpp"
#include "common/model/field_model.hpp"
#include "common/model/robot_model.hpp"
#include "common/util/cli.hpp"
#include "common/util/json_stdout.hpp"
#include "services/robot/vision/pipeline.hpp"
#include "tools/vision_eval/dataset.hpp"
#include "tools/vision_eval/evaluate.hpp"
#include "tools/vision_eval/fit.hpp"
#include "tools/vision_eval/pictures.hpp"

namespace {

using namespace qs;
using namespace qs::vision;

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The "fitted: seed N" of a calibration file's header, or -1.
long long fitted_seed(const std::string& path) {
  std::ifstream in(path);
  const std::regex re("^# fitted: seed ([0-9]+)");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, re)) return std::stoll(m[1]);
    if (!line.empty() && line[0] != '#') break;
  }
  return -1;
}

// Per colour: share of its labelled pixels that carry its bit after the opening, and
// share of other pixels (background included) that carry it.
nlohmann::json print_pixels(const std::vector<int64_t>& own, const std::vector<int64_t>& own_hit,
                            const std::vector<int64_t>& other_hit, int64_t total) {
  nlohmann::json out = nlohmann::json::object();
  std::printf("\nPixels after classification and opening (label image as truth):\n\n");
  std::printf(
      "| colour | labelled px | with its bit %% | other px with the bit %% "
      "|\n|---|---:|---:|---:|\n");
  for (Colour c : kAllColours) {
    const size_t k = static_cast<size_t>(colour_index(c));
    const double with_bit = own[k] ? 1.0 * own_hit[k] / own[k] : 0.0;
    const double others = total - own[k] ? 1.0 * other_hit[k] / (total - own[k]) : 0.0;
    std::printf("| %s | %lld | %.1f | %.3f |\n", colour_name(c), static_cast<long long>(own[k]),
                100 * with_bit, 100 * others);
    out[colour_name(c)] = {
        {"labelled_px", own[k]}, {"with_its_bit", with_bit}, {"other_px_with_the_bit", others}};
  }
  return out;
}

struct Run {
  std::string field, calibration;  // as given (the title)
  std::string field_path, calibration_path, robot_path;
  int frames = 500;
  uint64_t seed = 1000;
  std::string failures;  // folder for failure panels, "" for none
  int max_failures = 24;
};

// Prints the lighting's tables; returns the same figures as JSON.
nlohmann::json run_one(const Run& r) {
  const int frames = r.frames;
  const uint64_t seed = r.seed;
  const model::FieldModel field = model::load_field_model(r.field_path);
  const model::RobotModel robot = model::load_robot_model(r.robot_path);
  const VisionCalibration calibration = load_calibration(r.calibration_path);
  const long long trained = fitted_seed(r.calibration_path);
  if (trained >= 0 && static_cast<uint64_t>(trained) == seed)
    throw InputError(r.calibration_path + " was fitted with seed " + std::to_string(trained) +
                     ": use another --seed (no overlap between training and test frames)");

  eval::DatasetOptions data;
  data.seed = seed;
  eval::DatasetGenerator generator(field, robot, data);
  VisionPipeline pipeline(calibration, beacon_table_from(field));
  eval::AccuracyReport report;
  std::vector<int64_t> own(kColours), own_hit(kColours), other_hit(kColours);
  int64_t total = 0;
  std::vector<double> vision_us;
  int failures_written = 0;
  const char* lighting =
      field.lighting.kind == model::Lighting::kSpotlights ? "spotlights" : "overhead";
  for (int i = 0; i < frames; ++i) {
    const eval::LabelledFrame f = generator.frame(i);
    const auto t0 = std::chrono::steady_clock::now();
    const VisionPercept& p = pipeline.process(f.view(), f.truth.camera);
    vision_us.push_back(
        1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    const std::string failed = report.add(f, p);
    if (!failed.empty() && !r.failures.empty() && failures_written < r.max_failures) {
      const std::string path = r.failures + "/" + lighting + "_" + std::to_string(i) + ".png";
      spdlog::info("vision_accuracy: frame {}: {} -> {}", i, failed, path);
      if (!eval::write_png(path, eval::frame_panel(field, f, pipeline, failed)))
        throw InputError(path + ": cannot be written");
      ++failures_written;
    }
    // pixel agreement of the opened segmentation with the labels
    const ClassImage want = eval::ideal_classes(field, f);
    for (int y = 0; y < f.height; ++y)
      for (int x = 0; x < f.width; ++x) {
        const uint8_t w = want.at(x, y), got = pipeline.opened().at(x, y);
        ++total;
        for (int k = 0; k < kColours; ++k) {
          const uint8_t bit = static_cast<uint8_t>(1u << k);
          if (w & bit) {
            ++own[static_cast<size_t>(k)];
            own_hit[static_cast<size_t>(k)] += (got & bit) ? 1 : 0;
          } else if (got & bit) {
            ++other_hit[static_cast<size_t>(k)];
          }
        }
      }
  }
  report.print(stdout, std::string(lighting) + " (" + r.field + ", " + r.calibration + ", seed " +
                           std::to_string(seed) + ")");
  const nlohmann::json pixels = print_pixels(own, own_hit, other_hit, total);
  const eval::Spread t = eval::spread_of(vision_us);
  std::printf(
      "\nvision time per frame on these frames: median %.1f us, p95 %.1f us (not a timed "
      "benchmark: see vision_bench)\n",
      t.median, t.p95);
  nlohmann::json j = {{"lighting", lighting},
                      {"field", r.field},
                      {"calibration", r.calibration},
                      {"seed", seed},
                      {"pixels", pixels},
                      {"vision_us", {{"median", t.median}, {"p95", t.p95}}}};
  j.update(report.to_json());
  return j;
}

int do_main(int argc, char** argv) {
  int frames = 500;
  uint64_t seed = 1000;
  std::string source = QS_SOURCE_DIR;
  std::string robot = "deploy/robots/quadruped.yaml";
  std::vector<std::string> fields, calibrations;
  std::string failures;
  bool json = false;
  CLI::App app{"vision_accuracy: the vision against ground truth on rendered frames, per lighting"};
  app.add_option("--frames", frames, "frames per lighting")->check(CLI::Range(1, 1000000));
  app.add_option("--seed", seed, "data set seed (not the calibration's)");
  app.add_option("--source", source, "project folder: relative paths are read from there");
  app.add_option("--robot", robot, "robot model YAML");
  app.add_option("--field", fields, "field YAML (repeat; pairs with --calibration)");
  app.add_option("--calibration", calibrations,
                 "calibration YAML for the --field at the same place");
  app.add_option(
      "--failures", failures,
      "folder (created) for panels of frames with false objects, missed balls, wrong ids");
  app.add_flag("--json", json, qs::util::kJsonFlagHelp);
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "vision_accuracy")) return *rc;
  const qs::util::JsonStdout json_stdout(json);
  if (fields.size() != calibrations.size()) {
    std::fprintf(stderr, "vision_accuracy: error: give as many --calibration as --field\n");
    return 2;
  }
  if (fields.empty()) {
    fields = {"deploy/fields/default.yaml", "deploy/fields/spotlights.yaml"};
    calibrations = {"deploy/calibration/overhead.yaml", "deploy/calibration/spotlights.yaml"};
  }
  auto path = [&](const std::string& p) { return p.empty() || p[0] == '/' ? p : source + "/" + p; };
  try {
    std::printf("# Vision accuracy: %d frames per lighting, seed %llu\n", frames,
                static_cast<unsigned long long>(seed));
    if (!failures.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(failures, ec);
      if (ec || !std::filesystem::is_directory(failures))
        throw InputError(failures + ": cannot create the folder");
    }
    nlohmann::json lightings = nlohmann::json::array();
    for (size_t i = 0; i < fields.size(); ++i) {
      Run r;
      r.field = fields[i];
      r.calibration = calibrations[i];
      r.field_path = path(fields[i]);
      r.calibration_path = path(calibrations[i]);
      r.robot_path = path(robot);
      r.frames = frames;
      r.seed = seed;
      r.failures = failures;
      lightings.push_back(run_one(r));
    }
    const nlohmann::json out = {{"program", "vision_accuracy"},
                                {"frames", frames},
                                {"seed", seed},
                                {"lightings", lightings}};
    return json_stdout.print(out) ? 0 : 1;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "vision_accuracy: error: %s\n", e.what());
  } catch (const InputError& e) {
    std::fprintf(stderr, "vision_accuracy: error: %s\n", e.what());
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "vision_accuracy: error: %s\n", e.what());
  }
  return 2;
}

}  // namespace

int main(int argc, char** argv) { return do_main(argc, argv); }
