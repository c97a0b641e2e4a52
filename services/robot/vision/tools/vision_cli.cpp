// quadsoccer-vision: runs the onboard vision on one image and prints the identified objects
// as JSON (a list of {label, azimuth_deg, elevation_deg, distance_m, area_px, bbox, ...}).
//
//   quadsoccer-vision IMAGE [--calibration FILE] [--field FILE] [--overlay OUT.png]
//       (default calibration: the one fitted for the field's lighting, named on stderr)
//                     [--width W --height H] [--fov-deg D] [--camera-height M] [--tilt-deg D]
//
// IMAGE is a picture OpenCV can read (PNG, ...; converted BGR -> YUV) or, if it ends in
// .yuv, raw packed YUYV of --width x --height (176 x 144 by default). Bad input prints one
// line on stderr and exits non-zero.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "common/config/match_config.hpp"
#include "common/config/yaml_config.hpp"
#include "common/model/field_model.hpp"
#include "common/util/cli.hpp"
#include "services/robot/vision/cv_image.hpp"
#include "services/robot/vision/image_header.hpp"
#include "services/robot/vision/overlay.hpp"
#include "services/robot/vision/pipeline.hpp"

namespace {

using namespace qs::vision;

struct Options {
  std::string image;
  std::string calibration;
  std::string field;
  std::string overlay;
  int width = 176;
  int height = 144;
  int overlay_scale = 4;
  double fov_deg = 52.0;
  double camera_height = 0.17;
  double tilt_deg = 0.0;
};

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr const char* kDefaultField = "deploy/fields/default.yaml";

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

// v rounded to `decimals` places, for a readable JSON number.
double rounded(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

void print_json(const VisionPercept& percept, const BeaconTable& beacons) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const ObjectPercept& p : percept.objects) {
    nlohmann::ordered_json o = {{"label", percept_name(p, beacons)}};
    if (p.label == ObjectLabel::kBeacon) o["beacon_id"] = p.beacon_id;
    o["azimuth_deg"] = rounded(deg(p.azimuth), 2);
    o["elevation_deg"] = rounded(deg(p.elevation), 2);
    o["distance_m"] = p.distance >= 0 ? nlohmann::ordered_json(rounded(p.distance, 3)) : nullptr;
    o["area_px"] = p.area;
    o["bbox"] = {p.bbox.x0, p.bbox.y0, p.bbox.x1, p.bbox.y1};
    if (p.label == ObjectLabel::kPlayerRed || p.label == ObjectLabel::kPlayerBlue)
      o["too_close"] = p.too_close;
    out.push_back(o);
  }
  std::fputs((out.dump(2) + "\n").c_str(), stdout);
}

// The camera image as BGR (for the overlay) plus the bytes the pipeline reads.
struct Loaded {
  cv::Mat bgr;
  cv::Mat yuv444;
  std::vector<uint8_t> yuyv;
  ImageView view;
};

Loaded load_image(const Options& o) {
  Loaded l;
  if (ends_with(o.image, ".yuv")) {
    std::ifstream in(o.image, std::ios::binary);
    if (!in) throw InputError(o.image + ": cannot be read");
    l.yuyv.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    const size_t expected = static_cast<size_t>(o.width) * static_cast<size_t>(o.height) * 2;
    if (o.width <= 0 || o.height <= 0 || o.width % 2 != 0)
      throw InputError(o.image + ": --width must be even and positive, --height positive");
    if (l.yuyv.size() != expected)
      throw InputError(o.image + ": " + std::to_string(l.yuyv.size()) + " bytes, but a " +
                       std::to_string(o.width) + "x" + std::to_string(o.height) +
                       " YUYV image has " + std::to_string(expected));
    l.view = view_yuyv(l.yuyv, o.width, o.height);
    l.bgr = yuyv_to_bgr(l.yuyv.data(), o.width, o.height);
  } else {
    try {
      check_image_file_size(o.image,
                            kMaxImageSide);  // the size from the header, before any decoding
    } catch (const ImageHeaderError& e) {
      throw InputError(e.what());
    }
    l.bgr = cv::imread(o.image, cv::IMREAD_COLOR);
    if (l.bgr.empty()) throw InputError(o.image + ": not an image OpenCV can decode");
    l.yuv444 = bgr_to_yuv444(l.bgr);
    l.view = view_yuv444(l.yuv444);
  }
  if (const char* problem = image_problem(l.view)) throw InputError(o.image + ": " + problem);
  return l;
}

void write_overlay(const Options& o, const Loaded& l, const VisionPipeline& pipeline) {
  const cv::Mat big = draw_percepts(l.bgr, pipeline, o.overlay_scale);
  bool ok = false;
  try {
    ok = cv::imwrite(o.overlay, big);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok)
    throw InputError(o.overlay +
                     ": cannot write the overlay (use a .png name in a writable folder)");
}

// --calibration, else the one fitted for the lighting of the field (--field, else
// deploy/fields/default.yaml), else (outside the project's folder) the built-in draft; says
// on stderr which one it uses when it chose it.
VisionCalibration calibration_of(const Options& o) {
  if (!o.calibration.empty()) return load_calibration(o.calibration);
  const std::string field = o.field.empty() ? std::string(kDefaultField) : o.field;
  const std::string fitted = qs::config::calibration_for_field(field);
  if (!std::filesystem::exists(fitted)) {
    spdlog::warn("quadsoccer-vision: calibration: the built-in draft ({} is not here)", fitted);
    return default_calibration();
  }
  spdlog::info("quadsoccer-vision: calibration: {} (fitted for the lighting of {})", fitted, field);
  return load_calibration(fitted);
}

int run(const Options& o) {
  // a bad file given is refused first, and the default calibration is named only for an
  // image that loaded (a bad image stays one line on stderr)
  std::optional<VisionCalibration> calibration;
  if (!o.calibration.empty()) calibration = load_calibration(o.calibration);
  const BeaconTable beacons = o.field.empty()
                                  ? default_beacon_table()
                                  : beacon_table_from(qs::model::load_field_model(o.field));
  const Loaded l = load_image(o);
  if (!calibration) calibration = calibration_of(o);
  VisionPipeline pipeline(*calibration, beacons);
  CameraGeometry camera;
  camera.horizontal_fov = o.fov_deg * std::numbers::pi / 180.0;
  camera.height = o.camera_height;
  camera.tilt = o.tilt_deg * std::numbers::pi / 180.0;
  const VisionPercept& percept = pipeline.process(l.view, camera);
  if (percept.error) throw InputError(o.image + ": " + percept.error);
  spdlog::debug("quadsoccer-vision: {} objects in {} ({} x {} px)", percept.objects.size(), o.image,
                l.view.width, l.view.height);
  print_json(percept, pipeline.beacons());
  if (!o.overlay.empty()) write_overlay(o, l, pipeline);
  return 0;
}

int do_main(int argc, char** argv) {
  Options o;
  CLI::App app{"quadsoccer-vision: the onboard vision on one image; prints JSON"};
  app.add_option("image", o.image, "PNG (or any image OpenCV reads) or raw YUYV .yuv")->required();
  app.add_option("--calibration", o.calibration,
                 "vision calibration YAML (default: the one fitted for the field's lighting, "
                 "deploy/calibration/<lighting>.yaml)");
  app.add_option("--field", o.field,
                 "field YAML for the beacon list (default: deploy/fields/default.yaml's)");
  app.add_option("--overlay", o.overlay,
                 "write the segmentation with boxes and labels to this PNG");
  app.add_option("--overlay-scale", o.overlay_scale, "overlay magnification")
      ->check(CLI::Range(1, 16));
  app.add_option("--width", o.width, "raw .yuv width, px (even)");
  app.add_option("--height", o.height, "raw .yuv height, px");
  app.add_option("--fov-deg", o.fov_deg, "horizontal field of view, degrees")
      ->check(CLI::Range(1.0, 179.0));
  app.add_option("--camera-height", o.camera_height, "camera height above the carpet, m")
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--tilt-deg", o.tilt_deg, "camera tilt above the horizontal, degrees")
      ->check(CLI::Range(-89.0, 89.0));
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "quadsoccer-vision")) return *rc;
  try {
    return run(o);
  } catch (const qs::config::ConfigError& e) {  // bad input: exit 2, like every tool here
    std::fprintf(stderr, "quadsoccer-vision: error: %s\n", e.what());
    return 2;
  } catch (const InputError& e) {
    std::fprintf(stderr, "quadsoccer-vision: error: %s\n", e.what());
    return 2;
  } catch (const cv::Exception& e) {
    std::fprintf(stderr, "quadsoccer-vision: error: OpenCV: %s\n", e.err.c_str());
  }
  return 1;
}

}  // namespace

int main(int argc, char** argv) { return do_main(argc, argv); }
