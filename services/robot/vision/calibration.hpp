// The vision calibration for one field and lighting (deploy/calibration/*.yaml): the eight
// colour templates, the area filter and merge gap, beacon pairing tolerances, the
// player-too-close alert and the rough-distance look-up tables.
//
// Units: template bounds are 8-bit YUV levels (OpenCV COLOR_BGR2YUV, see image.hpp);
// areas and lengths are pixels at reference_width_px (the pipeline rescales table inputs and
// the too-close area for other widths: areas by (reference / width)^2, lengths by
// reference / width); distances are metres.
//
// File format (every key below; unknown keys are errors):
//   name: overhead
//   reference_width_px: 176
//   min_area_px: 12            # default for every template
//   merge_gap_px: 3            # default for every template
//   too_close_area_px: 3000
//   templates:                 # all eight, each {y: [min, max], u: [..], v: [..]} and
//     orange: {y: [55, 210], u: [40, 97], v: [165, 235], min_area_px: 9}  # + optional overrides
//     ...
//   beacon: {max_gap_px: 4, min_overlap: 0.5, max_area_ratio: 4.0}
//   distance:                  # [[feature, metres], ...], feature strictly increasing
//     ball_area: [[18, 3.0], [41, 2.0], ...]       # px -> m
//     beacon_area: [...]                            # px (both bands) -> m
//     goal_height: [...]                            # px (bounding-box height) -> m
#pragma once

#include <array>
#include <string>
#include <vector>

#include "common/config/schema.hpp"
#include "services/robot/vision/classify.hpp"

namespace qs::vision {

// A monotone look-up table feature -> distance, interpolated piecewise linearly in
// (log feature, log distance); beyond the ends the end segments are extended (a power law,
// which is what perspective gives: area ~ 1 / d^2, height ~ 1 / d).
struct DistanceTable {
  struct Point {
    double feature = 0;   // px or px^2, > 0, strictly increasing along the table
    double distance = 0;  // m, > 0, strictly decreasing along the table
    bool operator==(const Point&) const = default;
  };
  std::vector<Point> points;

  // m; negative if the table has fewer than two points or feature <= 0.
  double distance(double feature) const;
  bool operator==(const DistanceTable&) const = default;
};

// How a pink object and a yellow, blue or green object form a beacon (the paper's identification).
struct BeaconPairing {
  int max_gap_px = 4;           // px, empty rows allowed between the two bands
  double min_overlap = 0.5;     // 1, horizontal overlap / narrower band width
  double max_area_ratio = 4.0;  // 1, larger band area / smaller band area
  bool operator==(const BeaconPairing&) const = default;
};

struct ColourCalibration {
  ColourTemplate box;    // YUV levels
  int min_area_px = 12;  // px, components below are dropped (step 4)
  int merge_gap_px = 3;  // px, parts with box_gap <= this are merged (step 5)
  bool operator==(const ColourCalibration&) const = default;
};

struct VisionCalibration {
  std::string name = "default";
  int reference_width_px = 176;                     // px, image width the pixel figures refer to
  std::array<ColourCalibration, kColours> colours;  // indexed by colour_index()
  BeaconPairing beacon;
  int too_close_area_px = 3000;  // px, a player object this large raises the alert
  DistanceTable ball_area;       // px -> m
  DistanceTable beacon_area;     // px -> m
  DistanceTable goal_height;     // px -> m
  std::string file;              // where it was loaded from, "" if built in

  ColourTemplates templates() const;
  // Throws config::ConfigError naming the file, the key, the value and the broken rule.
  void validate() const;
  // Equal apart from `file`.
  bool same_as(const VisionCalibration& o) const;
};

// The hand-derived draft for an overhead-lit green carpet with the colours of
// deploy/fields/default.yaml, tuned to the synthetic frames of tools/synthetic_scene.hpp;
// services/robot/vision/default_calibration.yaml holds the same values. Matches use the
// files fitted to rendered frames instead (deploy/calibration/*.yaml, quadsoccer-calibrate).
VisionCalibration default_calibration();

// The calibration as a file load_calibration() reads back equal (same_as): the format
// above, `header` as comment lines first (each line prefixed "# "). Template-level
// min_area_px / merge_gap_px are written where they differ from the file-level defaults
// (the most common values). Numbers are written with up to 6 significant digits.
std::string calibration_to_yaml(const VisionCalibration& calibration, const std::string& header);

// Loads a calibration file; strict: unknown or missing keys and out-of-range values throw
// config::ConfigError with file, line, key and value.
VisionCalibration load_calibration(const std::string& path);
// The keys of a calibration file (load, docs/config.md).
const config::Schema<VisionCalibration>& calibration_schema();

}  // namespace qs::vision
