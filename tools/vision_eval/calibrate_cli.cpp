// quadsoccer-calibrate: fits a vision calibration (colour templates and distance tables) to
// frames the simulator's renderer makes of random match situations, with their label images
// and true distances (tools/vision_eval), and writes it in the format of
// calibration.hpp with a header saying how it was made. Optionally writes figures a person
// can check (matplotlib, scripts/qs_plot.py): per frame the camera image, the segmentation
// the labels ask for, and the pipeline's segmentation with its objects, with the colour
// classes' legend; and the fitted distance tables with their samples.
//
//   quadsoccer-calibrate --field deploy/fields/default.yaml --out deploy/calibration/overhead.yaml
//       [--robot FILE] [--frames 600] [--seed 1] [--name NAME] [--base CALIBRATION]
//       [--false-cost 3] [--false-cost-for COLOUR=COST]... [--overlays DIR] [--overlay-frames 8]
//
// Paths are relative to the working folder (the project folder under ./quadsoccer).
// Bad flags or files: one line on stderr, exit 2.
#include <stdlib.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "common/config/yaml_config.hpp"
#include "common/model/field_model.hpp"
#include "common/model/robot_model.hpp"
#include "common/util/cli.hpp"
#include "common/util/plot.hpp"
#include "tools/vision_eval/dataset.hpp"
#include "tools/vision_eval/fit.hpp"
#include "tools/vision_eval/pictures.hpp"

namespace {

using namespace qs;
using namespace qs::vision;

struct Options {
  std::string field;
  std::string robot = "deploy/robots/quadruped.yaml";
  std::string out;
  std::string base;
  std::string name;
  std::string overlays;
  int frames = 600;
  uint64_t seed = 1;
  int overlay_frames = 8;
  double false_cost = 3.0;
  std::vector<std::string> colour_costs;  // "colour=cost"
};

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string command_line(int argc, char** argv) {
  std::string s = "quadsoccer-calibrate";
  for (int i = 1; i < argc; ++i) s += std::string(" ") + argv[i];
  return s;
}

// A temporary folder for the figures' data, removed with everything in it.
class DataFolder {
 public:
  DataFolder() {
    std::string name =
        (std::filesystem::temp_directory_path() / "quadsoccer-calibrate-XXXXXX").string();
    if (!mkdtemp(name.data())) throw std::runtime_error("cannot create a temporary folder");
    path_ = name;
  }
  ~DataFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  DataFolder(const DataFolder&) = delete;
  DataFolder& operator=(const DataFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Draws one figure (matplotlib) from its data; a figure that cannot be drawn is an error.
void plot(const std::string& kind, const std::string& data, const std::string& png) {
  if (const std::string error = util::draw_plot(kind, data, png); !error.empty())
    throw std::runtime_error(error);
  std::printf("wrote %s\n", png.c_str());
}

// --overlays: figures of evenly spaced frames and of the fitted tables, drawn from data
// written to a temporary folder (removed after).
void write_overlays(const Options& o, const model::FieldModel& field,
                    const std::vector<eval::LabelledFrame>& frames,
                    const eval::CalibrationFit& fit) {
  const DataFolder data;
  VisionPipeline pipeline(fit.calibration, beacon_table_from(field));
  const int n = std::min(o.overlay_frames, o.frames);
  for (int j = 0; j < n; ++j) {
    const eval::LabelledFrame& f = frames[static_cast<size_t>(j * o.frames / n)];
    const std::string stem = "frame_" + std::to_string(f.index);
    plot("calibration-frame", eval::write_frame_figure_data(data.path(), stem, field, f, pipeline),
         o.overlays + "/" + stem + ".png");
  }
  const std::string tables = data.path() + "/tables.csv";
  eval::write_tables_csv(
      tables, {{"ball", "area px", &fit.ball_samples, &fit.calibration.ball_area},
               {"beacon", "area px", &fit.beacon_samples, &fit.calibration.beacon_area},
               {"goal", "box height px", &fit.goal_samples, &fit.calibration.goal_height}});
  plot("calibration-tables", tables, o.overlays + "/tables.png");
}

int run(const Options& o, const std::string& command) {
  const model::FieldModel field = model::load_field_model(o.field);
  const model::RobotModel robot = model::load_robot_model(o.robot);
  const VisionCalibration base = o.base.empty() ? default_calibration() : load_calibration(o.base);
  eval::TemplateFitOptions fit_options;
  fit_options.false_cost = o.false_cost;
  std::string costs = std::to_string(o.false_cost).substr(0, 4);
  for (const std::string& cc : o.colour_costs) {
    const size_t eq = cc.find('=');
    Colour c;
    double v = 0;
    try {
      v = eq == std::string::npos ? 0 : std::stod(cc.substr(eq + 1));
    } catch (const std::exception&) {
      v = 0;
    }
    if (eq == std::string::npos || !parse_colour(cc.substr(0, eq), &c) || !(v > 0))
      throw InputError("--false-cost-for " + cc +
                       ": must be COLOUR=COST with a template colour and a positive cost");
    fit_options.colour_false_cost[static_cast<size_t>(colour_index(c))] = v;
    costs += " (" + cc.substr(0, eq) + " " + cc.substr(eq + 1) + ")";
  }
  if (!o.overlays.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.overlays, ec);
    if (ec || !std::filesystem::is_directory(o.overlays))
      throw InputError(o.overlays + ": cannot create the overlay folder");
  }
  // the output must be writable before the work; the probe leaves no file behind
  {
    std::error_code ec;
    const bool existed = std::filesystem::exists(o.out, ec);
    const bool ok = static_cast<bool>(std::ofstream(o.out, std::ios::app));
    if (!existed) std::filesystem::remove(o.out, ec);
    if (!ok) throw InputError(o.out + ": cannot be written");
  }

  // the frames, then the fit
  eval::DatasetOptions data;
  data.seed = o.seed;
  eval::DatasetGenerator generator(field, robot, data);
  std::vector<eval::LabelledFrame> frames;
  frames.reserve(static_cast<size_t>(o.frames));
  for (int i = 0; i < o.frames; ++i) frames.push_back(generator.frame(i));
  eval::CalibrationFit fit = eval::fit_calibration(frames, field, base, fit_options);
  const char* lighting =
      field.lighting.kind == model::Lighting::kSpotlights ? "spotlights" : "overhead";
  fit.calibration.name = o.name.empty() ? std::string(lighting) : o.name;

  // the file, with how it was made
  std::string header = "Vision calibration for " + o.field + " (" + lighting +
                       " lighting), fitted by quadsoccer-calibrate. Format: "
                       "services/robot/vision/calibration.hpp.\n"
                       "Made with (from the project folder):\n  ./quadsoccer calibrate" +
                       command.substr(std::string("quadsoccer-calibrate").size()) +
                       "\nfitted: seed " + std::to_string(o.seed) + ", frames " +
                       std::to_string(o.frames) + ", robot " + o.robot + "\n" +
                       "Frames: random match situations rendered by sim/render with label images "
                       "(tools/vision_eval/dataset.hpp).\n"
                       "Templates: per colour the box maximising own pixels - " +
                       costs +
                       " x other classes' pixels inside,\nstarted from the 0.2..99.8 % quantiles "
                       "(eval/fit.hpp). Training pixels, own inside / own, others inside:\n";
  for (Colour c : kAllColours) {
    const eval::TemplateFit& t = fit.templates[static_cast<size_t>(colour_index(c))];
    char line[160];
    if (t.fitted)
      std::snprintf(line, sizeof line, "  %-9s %6.2f %% of %lld px, %lld px of others\n",
                    colour_name(c), 100.0 * t.own_inside / t.own, static_cast<long long>(t.own),
                    static_cast<long long>(t.others_inside));
    else
      std::snprintf(line, sizeof line, "  %-9s no samples: kept from the base calibration\n",
                    colour_name(c));
    header += line;
    // which classes the box also takes
    std::string also;
    for (int j = 0; t.fitted && j < eval::ColourSamples::kClasses; ++j) {
      const int64_t n = t.inside_by_class[static_cast<size_t>(j)];
      if (j == colour_index(c) || n == 0) continue;
      also += std::string(also.empty() ? "" : ", ") +
              (j < kColours ? colour_name(static_cast<Colour>(j)) : "background") + " " +
              std::to_string(n);
    }
    if (!also.empty()) header += "            (" + also + ")\n";
  }
  header +=
      "Tables: median true horizontal distance per equal-count bin of the pipeline's "
      "feature\n(whole balls: " +
      std::to_string(fit.ball_samples.size()) +
      ", whole beacons: " + std::to_string(fit.beacon_samples.size()) +
      ", goals: " + std::to_string(fit.goal_samples.size()) +
      " samples), ends extended along the fitted power law.\n"
      "Area filter, merge gaps, beacon pairing and too-close area from " +
      (o.base.empty() ? std::string("the built-in default") : o.base) + ".";
  const std::string yaml = calibration_to_yaml(fit.calibration, header);
  {
    std::ofstream out(o.out, std::ios::trunc);
    out << yaml;
    if (!out) throw InputError(o.out + ": cannot be written");
  }
  // it must read back as written
  const VisionCalibration back = load_calibration(o.out);
  if (!back.same_as(fit.calibration))
    throw std::logic_error(o.out + ": reads back different from what was written");
  std::printf("wrote %s (%d frames, seed %llu)\n%s", o.out.c_str(), o.frames,
              static_cast<unsigned long long>(o.seed), header.c_str());
  std::printf("\n");

  if (!o.overlays.empty()) write_overlays(o, field, frames, fit);
  return 0;
}

int do_main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "quadsoccer-calibrate: fits the vision's colour templates and distance tables to "
      "rendered, labelled frames and writes a calibration file"};
  app.add_option("--field", o.field, "field YAML (its colours and lighting)")->required();
  app.add_option("--out", o.out, "calibration YAML to write")->required();
  app.add_option("--robot", o.robot, "robot model YAML");
  app.add_option("--frames", o.frames, "frames to render and fit")->check(CLI::Range(1, 100000));
  app.add_option("--seed", o.seed, "data set seed (the benchmark must use another)");
  app.add_option("--name", o.name, "calibration name (default: the lighting kind)");
  app.add_option("--base", o.base,
                 "calibration whose area filter, merge gaps, pairing and too-close area are kept "
                 "(default: built in)");
  app.add_option("--false-cost", o.false_cost,
                 "template fit: cost of a lit pixel of another class per own pixel")
      ->check(CLI::Range(0.01, 1000.0));
  app.add_option("--false-cost-for", o.colour_costs,
                 "COLOUR=COST: another false cost for one template (repeatable), e.g. orange=8");
  app.add_option("--overlays", o.overlays, "folder for overlay PNGs (created)");
  app.add_option("--overlay-frames", o.overlay_frames, "frames drawn into the overlay folder")
      ->check(CLI::Range(1, 1000));
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "quadsoccer-calibrate")) return *rc;
  try {
    return run(o, command_line(argc, argv));
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "quadsoccer-calibrate: error: %s\n", e.what());
  } catch (const InputError& e) {
    std::fprintf(stderr, "quadsoccer-calibrate: error: %s\n", e.what());
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "quadsoccer-calibrate: error: %s\n", e.what());
  } catch (const std::runtime_error& e) {  // the calibration is written; a figure is not
    std::fprintf(stderr, "quadsoccer-calibrate: error: %s\n", e.what());
    return 1;
  }
  return 2;
}

}  // namespace

int main(int argc, char** argv) { return do_main(argc, argv); }
