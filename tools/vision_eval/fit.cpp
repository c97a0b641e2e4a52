#include "tools/vision_eval/fit.hpp"

#include <algorithm>
#include <cmath>

#include "common/util/check.hpp"
#include "common/util/stats.hpp"
#include "services/robot/vision/pipeline.hpp"
#include "tools/vision_eval/evaluate.hpp"

namespace qs::vision::eval {

namespace {
constexpr int kB = ColourSamples::kBins;
constexpr int kP = kB + 1;  // prefix-sum side
constexpr size_t kCells = static_cast<size_t>(kB) * kB * kB;
constexpr size_t kPrefixCells = static_cast<size_t>(kP) * kP * kP;

size_t cell(int y, int u, int v) {
  return (static_cast<size_t>(y) * kB + static_cast<size_t>(u)) * kB + static_cast<size_t>(v);
}
size_t pcell(int y, int u, int v) {
  return (static_cast<size_t>(y) * kP + static_cast<size_t>(u)) * kP + static_cast<size_t>(v);
}
}  // namespace

struct ColourSamples::Impl {
  model::FieldModel field;
  std::array<std::vector<uint32_t>, kClasses> hist;    // until prepare()
  std::array<std::vector<uint32_t>, kClasses> prefix;  // after prepare(), modular sums
  std::array<std::array<std::array<int64_t, kB>, 3>, kClasses> marginal{};
  std::array<int64_t, kClasses> count{};
  std::array<int, 256> class_of_label{};  // -1: not sampled
};

ColourSamples::ColourSamples(const model::FieldModel& field) : impl_(std::make_unique<Impl>()) {
  impl_->field = field;
  for (auto& h : impl_->hist) h.assign(kCells, 0);
  for (int l = 0; l < 256; ++l) {
    Colour c;
    impl_->class_of_label[static_cast<size_t>(l)] =
        colour_of_label(field, static_cast<render::Label>(l), &c) ? colour_index(c) : kColours;
  }
}
ColourSamples::~ColourSamples() = default;
ColourSamples::ColourSamples(ColourSamples&&) noexcept = default;
ColourSamples& ColourSamples::operator=(ColourSamples&&) noexcept = default;

void ColourSamples::add(const LabelledFrame& f) {
  QS_CHECK(!impl_->hist[0].empty());  // not after prepare()
  Impl& m = *impl_;
  const size_t n = static_cast<size_t>(f.width) * static_cast<size_t>(f.height);
  for (size_t i = 0; i + 1 < n; i += 2) {
    if (f.labels[i] != f.labels[i + 1]) continue;
    const int k = m.class_of_label[static_cast<uint8_t>(f.labels[i])];
    const uint8_t* p = &f.pixels[2 * i];
    const int u = p[1] >> 1, v = p[3] >> 1;
    for (int y : {p[0] >> 1, p[2] >> 1}) {
      ++m.hist[static_cast<size_t>(k)][cell(y, u, v)];
      ++m.marginal[static_cast<size_t>(k)][0][static_cast<size_t>(y)];
      ++m.marginal[static_cast<size_t>(k)][1][static_cast<size_t>(u)];
      ++m.marginal[static_cast<size_t>(k)][2][static_cast<size_t>(v)];
      ++m.count[static_cast<size_t>(k)];
    }
  }
}

int64_t ColourSamples::count(int k) const { return impl_->count[static_cast<size_t>(k)]; }

void ColourSamples::prepare() {
  Impl& m = *impl_;
  for (int k = 0; k < kClasses; ++k) {
    std::vector<uint32_t>& s = m.prefix[static_cast<size_t>(k)];
    const std::vector<uint32_t>& h = m.hist[static_cast<size_t>(k)];
    s.assign(kPrefixCells, 0);
    // inclusion-exclusion in uint32: exact modulo 2^32, and every box sum is below that
    for (int y = 0; y < kB; ++y)
      for (int u = 0; u < kB; ++u)
        for (int v = 0; v < kB; ++v)
          s[pcell(y + 1, u + 1, v + 1)] = h[cell(y, u, v)] + s[pcell(y, u + 1, v + 1)] +
                                          s[pcell(y + 1, u, v + 1)] + s[pcell(y + 1, u + 1, v)] -
                                          s[pcell(y, u, v + 1)] - s[pcell(y, u + 1, v)] -
                                          s[pcell(y + 1, u, v)] + s[pcell(y, u, v)];
    m.hist[static_cast<size_t>(k)] = {};
  }
}

int64_t ColourSamples::count_in(int k, const std::array<int, 3>& lo,
                                const std::array<int, 3>& hi) const {
  const std::vector<uint32_t>& s = impl_->prefix[static_cast<size_t>(k)];
  QS_CHECK(!s.empty());  // prepare() first
  if (lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2]) return 0;
  const int y0 = lo[0], u0 = lo[1], v0 = lo[2], y1 = hi[0] + 1, u1 = hi[1] + 1, v1 = hi[2] + 1;
  const uint32_t sum = s[pcell(y1, u1, v1)] - s[pcell(y0, u1, v1)] - s[pcell(y1, u0, v1)] -
                       s[pcell(y1, u1, v0)] + s[pcell(y0, u0, v1)] + s[pcell(y0, u1, v0)] +
                       s[pcell(y1, u0, v0)] - s[pcell(y0, u0, v0)];
  return sum;
}

int64_t ColourSamples::total_in(const std::array<int, 3>& lo, const std::array<int, 3>& hi) const {
  int64_t n = 0;
  for (int k = 0; k < kClasses; ++k) n += count_in(k, lo, hi);
  return n;
}

std::array<int, 2> ColourSamples::quantile_bins(int k, int c, double q_lo, double q_hi) const {
  const auto& h = impl_->marginal[static_cast<size_t>(k)][static_cast<size_t>(c)];
  const int64_t n = impl_->count[static_cast<size_t>(k)];
  std::array<int, 2> out{0, kB - 1};
  int64_t acc = 0;
  bool have_lo = false;
  for (int b = 0; b < kB; ++b) {
    acc += h[static_cast<size_t>(b)];
    if (!have_lo && acc > q_lo * static_cast<double>(n)) {
      out[0] = b;
      have_lo = true;
    }
    if (acc >= q_hi * static_cast<double>(n)) {
      out[1] = b;
      break;
    }
  }
  return out;
}

std::array<TemplateFit, kColours> fit_templates(const ColourSamples& s,
                                                const ColourTemplates& given,
                                                const TemplateFitOptions& o) {
  std::array<TemplateFit, kColours> out;
  for (int k = 0; k < kColours; ++k) {
    TemplateFit& fit = out[static_cast<size_t>(k)];
    const double target = o.colour_false_cost[static_cast<size_t>(k)] > 0
                              ? o.colour_false_cost[static_cast<size_t>(k)]
                              : o.false_cost;
    fit.box = given[static_cast<size_t>(k)];
    fit.own = s.count(k);
    if (fit.own == 0) continue;
    std::array<int, 3> lo, hi;
    for (int c = 0; c < 3; ++c) {
      const auto q = s.quantile_bins(k, c, o.tail, 1 - o.tail);
      lo[static_cast<size_t>(c)] = q[0];
      hi[static_cast<size_t>(c)] = q[1];
    }
    auto score = [&](const std::array<int, 3>& l, const std::array<int, 3>& h, double cost) {
      const int64_t own = s.count_in(k, l, h);
      return static_cast<double>(own) - cost * static_cast<double>(s.total_in(l, h) - own);
    };
    // greedy moves of one face at a time, the best first, until none improves
    auto climb = [&](std::array<int, 3>& l0, std::array<int, 3>& h0, double cost) {
      double best = score(l0, h0, cost);
      for (int step = 0; step < o.max_steps; ++step) {
        double best_move = best;
        std::array<int, 3> best_lo = l0, best_hi = h0;
        for (size_t c = 0; c < 3; ++c)
          for (int d : {1, 2, 4, 8, -1, -2, -4, -8})
            for (int face = 0; face < 2; ++face) {
              std::array<int, 3> l = l0, h = h0;
              if (face == 0)
                l[c] += d;
              else
                h[c] -= d;
              if (l[c] < 0 || h[c] > kB - 1 || l[c] > h[c]) continue;
              const double v = score(l, h, cost);
              if (v > best_move) {
                best_move = v;
                best_lo = l;
                best_hi = h;
              }
            }
        if (!(best_move > best)) break;
        best = best_move;
        l0 = best_lo;
        h0 = best_hi;
      }
    };
    // continuation: climb at a high cost first (the colour's core), then at lower costs
    // down to the target, so the box grows from the core instead of shrinking into the
    // first local optimum; keep the best box at the target cost, the plain climb included
    std::array<int, 3> best_lo = lo, best_hi = hi;
    climb(best_lo, best_hi, target);
    double best = score(best_lo, best_hi, target);
    std::array<int, 3> l = lo, h = hi;
    for (double cost = 64 * target; cost >= target * 0.999; cost /= 2) {
      climb(l, h, cost);
      const double v = score(l, h, target);
      if (v > best) {
        best = v;
        best_lo = l;
        best_hi = h;
      }
    }
    lo = best_lo;
    hi = best_hi;
    fit.box = {{2 * lo[0], 2 * hi[0] + 1}, {2 * lo[1], 2 * hi[1] + 1}, {2 * lo[2], 2 * hi[2] + 1}};
    fit.own_inside = s.count_in(k, lo, hi);
    fit.others_inside = s.total_in(lo, hi) - fit.own_inside;
    for (int j = 0; j < ColourSamples::kClasses; ++j)
      fit.inside_by_class[static_cast<size_t>(j)] = s.count_in(j, lo, hi);
    fit.fitted = true;
  }
  return out;
}

DistanceTable fit_table(std::vector<TableSample> samples, const DistanceTable& fallback,
                        int max_points, int min_per_bin) {
  samples.erase(std::remove_if(samples.begin(), samples.end(),
                               [](const TableSample& t) {
                                 return !(t.feature > 0) || !(t.distance > 0) ||
                                        !std::isfinite(t.feature) || !std::isfinite(t.distance);
                               }),
                samples.end());
  const int n = static_cast<int>(samples.size());
  if (n < 2 * min_per_bin || max_points < 2) return fallback;
  std::sort(samples.begin(), samples.end(),
            [](const TableSample& a, const TableSample& b) { return a.feature < b.feature; });

  // equal-count bins: median log feature, median log distance
  const int bins = std::min(max_points, n / min_per_bin);
  struct Bin {
    double lf, ld, w;
  };
  std::vector<Bin> pts;
  auto median = [](std::vector<double> v) { return median_of(std::move(v)); };
  for (int b = 0; b < bins; ++b) {
    const int i0 = b * n / bins, i1 = (b + 1) * n / bins;
    std::vector<double> lf, ld;
    for (int i = i0; i < i1; ++i) {
      lf.push_back(std::log(samples[static_cast<size_t>(i)].feature));
      ld.push_back(std::log(samples[static_cast<size_t>(i)].distance));
    }
    pts.push_back({median(lf), median(ld), static_cast<double>(i1 - i0)});
  }

  // strictly decreasing distances: pool adjacent violators (non-increasing), then merge ties
  std::vector<Bin> pooled;
  for (const Bin& p : pts) {
    pooled.push_back(p);
    while (pooled.size() >= 2 && pooled[pooled.size() - 1].ld >= pooled[pooled.size() - 2].ld) {
      const Bin a = pooled[pooled.size() - 2], b = pooled.back();
      pooled.pop_back();
      const double w = a.w + b.w;
      pooled.back() = {(a.lf * a.w + b.lf * b.w) / w, (a.ld * a.w + b.ld * b.w) / w, w};
    }
  }
  std::vector<Bin> clean;
  for (const Bin& p : pooled)
    if (clean.empty() || (p.lf > clean.back().lf + 1e-9 && p.ld < clean.back().ld - 1e-9))
      clean.push_back(p);
  if (clean.size() < 2) return fallback;

  // the power law of all samples (least squares in log-log) for the extended ends
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const TableSample& t : samples) {
    const double x = std::log(t.feature), y = std::log(t.distance);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  std::vector<DistanceTable::Point> raw;
  const double ext = std::log(4.0);
  if (slope < 0)
    raw.push_back({std::exp(clean.front().lf - ext), std::exp(clean.front().ld - slope * ext)});
  for (const Bin& p : clean) raw.push_back({std::exp(p.lf), std::exp(p.ld)});
  if (slope < 0)
    raw.push_back({std::exp(clean.back().lf + ext), std::exp(clean.back().ld + slope * ext)});
  // rounded as the file holds them (0.1 px, 1 mm), still strictly monotone
  DistanceTable t;
  for (const DistanceTable::Point& p : raw) {
    const DistanceTable::Point r{std::round(p.feature * 10) / 10,
                                 std::round(p.distance * 1000) / 1000};
    if (r.feature > 0 && r.distance > 0 &&
        (t.points.empty() ||
         (r.feature > t.points.back().feature && r.distance < t.points.back().distance)))
      t.points.push_back(r);
  }
  return t.points.size() >= 2 ? t : fallback;
}

CalibrationFit fit_calibration(const std::vector<LabelledFrame>& frames,
                               const model::FieldModel& field, const VisionCalibration& base,
                               const TemplateFitOptions& options) {
  CalibrationFit out;
  // the templates from the pixels
  ColourSamples samples(field);
  for (const LabelledFrame& f : frames) samples.add(f);
  samples.prepare();
  out.templates = fit_templates(samples, base.templates(), options);
  out.calibration = base;
  out.calibration.file.clear();
  for (size_t k = 0; k < out.templates.size(); ++k)
    out.calibration.colours[k].box = out.templates[k].box;

  // the tables from the pipeline's features with those templates
  VisionPipeline pipeline(out.calibration, beacon_table_from(field));
  for (const LabelledFrame& f : frames) {
    const VisionPercept& p = pipeline.process(f.view(), f.truth.camera);
    const std::vector<PerceptMatch> m = match_percepts(f, p);
    const double s = static_cast<double>(base.reference_width_px) / f.width;
    for (size_t i = 0; i < p.objects.size(); ++i) {
      const ObjectPercept& o = p.objects[i];
      if (!m[i].identity_ok || m[i].truth == nullptr) continue;
      const ObjectTruth& t = *m[i].truth;
      if (m[i].kind == PerceptMatch::kBall && t.whole)
        out.ball_samples.push_back({ball_size_feature(o.area, o.bbox) * s * s, t.distance});
      else if (m[i].kind == PerceptMatch::kBeacon && t.whole)
        out.beacon_samples.push_back({o.area * s * s, t.distance});
      else if (m[i].kind == PerceptMatch::kGoal && t.bbox.y0 > 0 && t.bbox.y1 < f.height - 1)
        out.goal_samples.push_back({o.bbox.height() * s, t.distance});
    }
  }
  out.calibration.ball_area = fit_table(out.ball_samples, base.ball_area);
  out.calibration.beacon_area = fit_table(out.beacon_samples, base.beacon_area);
  out.calibration.goal_height = fit_table(out.goal_samples, base.goal_height);
  out.calibration.validate();
  return out;
}

ClassImage ideal_classes(const model::FieldModel& field, const LabelledFrame& f) {
  std::array<uint8_t, 256> bit{};
  for (int l = 0; l < 256; ++l) {
    Colour c;
    if (colour_of_label(field, static_cast<render::Label>(l), &c))
      bit[static_cast<size_t>(l)] = colour_bit(c);
  }
  ClassImage out(f.width, f.height, 0);
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) out.set(x, y, bit[static_cast<uint8_t>(f.label(x, y))]);
  return out;
}

}  // namespace qs::vision::eval
