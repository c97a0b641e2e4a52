// Fitting a vision calibration to labelled frames (dataset.hpp): the eight colour templates
// from the pixels' YUV values and labels, and the rough-distance tables from the pipeline's
// features and the true distances.
//
// Colour templates (fit_templates):
//   samples  every pixel pair of a YUYV frame whose two pixels carry the same label (a pair
//            across an object boundary has mixed chroma and belongs to neither), its Y per
//            pixel, U and V shared, binned 2 levels per bin into a 128^3 histogram per
//            vision colour (colour_of_label) plus one for the background (carpet, floor,
//            room, legs).
//   start    per channel the [tail, 1 - tail] quantiles of the colour's own pixels (robust
//            to highlights, shadows and pixels at odd angles).
//   search   greedy local search over the box's six faces (moves of 1, 2, 4, 8 bins in or
//            out) maximising  own pixels inside - c x other pixels inside, c = false_cost
//            or the colour's colour_false_cost, where "other" is every labelled pixel of
//            another colour or of the background. This resolves overlaps between classes
//            (carpet in shade against the green band, shadows against dark blue, orange
//            against red and yellow) by their pixel counts; 3D prefix sums make each box
//            evaluation 16 look-ups. By continuation: the climb runs at 64 c, then at
//            halved costs down to c, each from the last box, and the best box at c (this
//            or a plain climb at c) is kept: growing from the colour's core avoids the
//            first local optimum a shrinking climb from the quantile box falls into.
//   result   inclusive 8-bit bounds; a colour without samples keeps the given template.
// Distance tables (fit_table): samples (feature, true distance) split into up to max_points
//   bins of equal count along the feature; per bin the median feature and the median
//   distance; distances made strictly decreasing by pooling adjacent violators (in log
//   distance, weighted by count); the ends extended by one point each at a quarter and four
//   times the end features along the power law fitted to all samples in log-log, so the
//   table's own extrapolation follows the data's slope.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "services/robot/vision/calibration.hpp"
#include "tools/vision_eval/dataset.hpp"

namespace qs::vision::eval {

class ColourSamples {
 public:
  static constexpr int kBins = 128;              // per channel, 2 levels per bin
  static constexpr int kClasses = kColours + 1;  // the eight colours, then the background

  explicit ColourSamples(const model::FieldModel& field);
  ~ColourSamples();
  ColourSamples(ColourSamples&&) noexcept;
  ColourSamples& operator=(ColourSamples&&) noexcept;

  // Adds every same-label pixel pair of a YUYV frame.
  void add(const LabelledFrame& frame);
  // Pixels of class k (colour_index, or kColours for the background).
  int64_t count(int k) const;
  // Pixels of class k inside [lo, hi] (bins, inclusive) per channel Y, U, V; prepare() first.
  int64_t count_in(int k, const std::array<int, 3>& lo, const std::array<int, 3>& hi) const;
  int64_t total_in(const std::array<int, 3>& lo, const std::array<int, 3>& hi) const;
  // Builds the prefix sums after the last add().
  void prepare();
  // The [q_lo, q_hi] quantile bins of class k's channel c (0 Y, 1 U, 2 V).
  std::array<int, 2> quantile_bins(int k, int c, double q_lo, double q_hi) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct TemplateFitOptions {
  double false_cost = 3.0;  // 1, cost of a lit pixel of another class per own pixel
  std::array<double, kColours> colour_false_cost{};  // per colour, overrides if > 0
  double tail = 0.002;                               // 1, start quantiles [tail, 1 - tail]
  int max_steps = 4000;                              // search moves at most
};

struct TemplateFit {
  ColourTemplate box;
  int64_t own = 0;            // px of the colour
  int64_t own_inside = 0;     // of them inside the box
  int64_t others_inside = 0;  // px of other classes inside the box
  std::array<int64_t, ColourSamples::kClasses> inside_by_class{};  // px per class inside
  bool fitted = false;  // false: no samples, `box` is the template given
};

// Fits every colour's box; `given` is kept for colours without samples.
std::array<TemplateFit, kColours> fit_templates(const ColourSamples& samples,
                                                const ColourTemplates& given,
                                                const TemplateFitOptions& options = {});

struct TableSample {
  double feature = 0;   // px or px^2, > 0
  double distance = 0;  // m, > 0
};

// A table from samples (see the header); `fallback` if fewer than 2 * min_per_bin samples.
DistanceTable fit_table(std::vector<TableSample> samples, const DistanceTable& fallback,
                        int max_points = 10, int min_per_bin = 8);

// A whole calibration fitted to labelled frames: the templates of `base` refitted, then the
// pipeline run with them over the same frames and its features paired with the truth:
//   ball_area    ball_size_feature of ball percepts showing a whole ball (dataset.hpp)
//                -> distance;
//   beacon_area  area (both bands) of beacon percepts with the right id on a whole beacon;
//   goal_height  box height of goal percepts with the right colour whose visible goal
//                pixels touch neither the top nor the bottom row -> distance to the mouth.
// Everything else (area filter, merge gaps, beacon pairing, too-close area) comes from base.
struct CalibrationFit {
  VisionCalibration calibration;
  std::array<TemplateFit, kColours> templates;
  std::vector<TableSample> ball_samples, beacon_samples, goal_samples;
};
CalibrationFit fit_calibration(const std::vector<LabelledFrame>& frames,
                               const model::FieldModel& field, const VisionCalibration& base,
                               const TemplateFitOptions& options = {});

// The segmentation a frame should get: per pixel the bit of colour_of_label (0 for the
// background), as a class image of the frame's size (border 0).
ClassImage ideal_classes(const model::FieldModel& field, const LabelledFrame& frame);

}  // namespace qs::vision::eval
