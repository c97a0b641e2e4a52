// vision_bench: time per frame of the onboard vision (classification to spotting) on
// synthetic 176 x 144 frames, next to OpenCV's straightforward chain (cv::inRange per
// template, cv::morphologyEx MORPH_OPEN per plane, cv::connectedComponentsWithStats per
// plane), one cv::LUT pass over the YUYV frame (the brief's floor) and a memcpy of it (the
// memory floor). Prints medians and ratios as a Markdown table and checks that the chain
// and ours find the same number of components (exit 1 if not). Run pinned to one core:
// taskset -c 1 vision_bench.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "common/util/cli.hpp"
#include "common/util/json_stdout.hpp"
#include "common/util/stats.hpp"
#include "services/robot/vision/cv_image.hpp"
#include "services/robot/vision/pipeline.hpp"
#include "services/robot/vision/simd.hpp"
#include "services/robot/vision/tools/synthetic_scene.hpp"

namespace {

using namespace qs::vision;
using Clock = std::chrono::steady_clock;

struct Frame {
  cv::Mat bgr;
  cv::Mat yuv444;
  std::vector<uint8_t> yuyv;
};

struct Stat {
  double median_us = 0;
  double p90_us = 0;
};

// Runs f(frame index) `iterations` times over the frames, returns median and 90th percentile.
Stat time_it(size_t n_frames, int iterations, const std::function<void(size_t)>& f) {
  for (int i = 0; i < 200; ++i)
    f(static_cast<size_t>(i) % n_frames);  // warm caches and branch predictors
  qs::Samples us;
  for (int i = 0; i < iterations; ++i) {
    const auto t0 = Clock::now();
    f(static_cast<size_t>(i) % n_frames);
    const auto t1 = Clock::now();
    us.add(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  return {us.quantile(0.5), us.quantile(0.9)};
}

// OpenCV's chain for one frame: per template inRange, 3x3 opening, labelling with stats.
struct OpenCvChain {
  std::array<cv::Scalar, kColours> lo, hi;
  cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  cv::Mat mask, opened, labels, stats, centroids;

  explicit OpenCvChain(const VisionCalibration& c) {
    for (size_t i = 0; i < kColours; ++i) {
      const ColourTemplate& t = c.colours[i].box;
      lo[i] = cv::Scalar(t.y.min, t.u.min, t.v.min);
      hi[i] = cv::Scalar(t.y.max, t.u.max, t.v.max);
    }
  }
  // Returns the number of components over all planes (background excluded).
  int run(const cv::Mat& yuv444, int stages = 3) {
    int n = 0;
    for (size_t i = 0; i < kColours; ++i) {
      cv::inRange(yuv444, lo[i], hi[i], mask);
      if (stages < 2) continue;
      cv::morphologyEx(mask, opened, cv::MORPH_OPEN, kernel);
      if (stages < 3) continue;
      n += cv::connectedComponentsWithStats(opened, labels, stats, centroids, 8, CV_32S) - 1;
    }
    return n;
  }
};

// The frames, their size and the timed runs per row.
struct Bench {
  std::vector<Frame> frames;
  int width = 0, height = 0, iterations = 0;
  size_t nf() const { return frames.size(); }
  Stat time(const std::function<void(size_t)>& f) const { return time_it(nf(), iterations, f); }
};

volatile size_t sink = 0;  // keeps the timed results alive

std::vector<Frame> make_frames(int n_frames, int width, int height) {
  std::vector<Frame> frames;
  for (int i = 0; i < n_frames; ++i) {
    Frame f;
    f.bgr = render_scene_bgr(example_scene(static_cast<uint64_t>(i + 1), width, height));
    f.yuv444 = bgr_to_yuv444(f.bgr);
    f.yuyv = yuv444_to_yuyv(f.yuv444);
    frames.push_back(std::move(f));
  }
  return frames;
}

// The rows of the table, in its order.
struct Timings {
  bool avx2 = false;  // AVX2 paths on
  Stat full_yuyv, full_444, full_portable;
  Stat classify, open, planes, label;
  Stat cv_full, cv_inrange, cv_open, cv_lut;
  Stat memcpy;
};

// Whole pipeline: YUYV in, YUV444 in, YUYV with AVX2 off.
void time_pipeline(const Bench& b, VisionPipeline& pipeline, const CameraGeometry& camera,
                   Timings& t) {
  t.full_yuyv = b.time([&](size_t i) {
    sink = sink +
           pipeline.process(view_yuyv(b.frames[i].yuyv, b.width, b.height), camera).objects.size();
  });
  t.full_444 = b.time([&](size_t i) {
    sink = sink + pipeline.process(view_yuv444(b.frames[i].yuv444), camera).objects.size();
  });
  t.avx2 = set_avx2_enabled(false);
  t.full_portable = b.time([&](size_t i) {
    sink = sink +
           pipeline.process(view_yuyv(b.frames[i].yuyv, b.width, b.height), camera).objects.size();
  });
  set_avx2_enabled(t.avx2);
}

// Stage by stage, with the library's stage API (each row includes the stages before it).
void time_stages(const Bench& b, const VisionCalibration& cal, Timings& t) {
  const int width = b.width, height = b.height;
  const ColourTable table = make_colour_table(cal.templates());
  ClassImage classes(width, height, kErodeBorder), opened(width, height, 0);
  Opening3x3 opening;
  BitPlanes planes;
  ComponentLabeller labeller;
  ObjectMerger merger;
  std::vector<Component> comps;
  std::vector<ImageObject> objs;
  comps.reserve(4096);
  objs.reserve(1024);
  t.classify = b.time(
      [&](size_t i) { classify(view_yuyv(b.frames[i].yuyv, width, height), table, classes); });
  t.open = b.time([&](size_t i) {
    classify(view_yuyv(b.frames[i].yuyv, width, height), table, classes);  // subtracted below
    opening.apply(classes, opened);
  });
  t.planes = b.time([&](size_t i) {
    classify(view_yuyv(b.frames[i].yuyv, width, height), table, classes);
    opening.apply(classes, opened);
    to_bit_planes(opened, planes);
  });
  t.label = b.time([&](size_t i) {
    classify(view_yuyv(b.frames[i].yuyv, width, height), table, classes);
    opening.apply(classes, opened);
    to_bit_planes(opened, planes);
    comps.clear();
    objs.clear();
    for (int c = 0; c < kColours; ++c) {
      const size_t begin = comps.size();
      const auto& cc = cal.colours[static_cast<size_t>(c)];
      labeller.label(planes, c, static_cast<uint32_t>(cc.min_area_px), comps);
      merger.merge(std::span<const Component>(comps.data() + begin, comps.size() - begin),
                   static_cast<uint32_t>(cc.min_area_px), cc.merge_gap_px, objs);
    }
    sink = sink + objs.size();
  });
}

// OpenCV's chain and its stages, one cv::LUT pass, a memcpy (b: non-const for cv::Mat views).
void time_floors(Bench& b, OpenCvChain& cv_chain, Timings& t) {
  t.cv_full = b.time(
      [&](size_t i) { sink = sink + static_cast<size_t>(cv_chain.run(b.frames[i].yuv444)); });
  t.cv_inrange = b.time([&](size_t i) { cv_chain.run(b.frames[i].yuv444, 1); });
  t.cv_open = b.time([&](size_t i) { cv_chain.run(b.frames[i].yuv444, 2); });
  cv::Mat lut(1, 256, CV_8U), lut_out;
  for (int i = 0; i < 256; ++i) lut.at<uint8_t>(i) = static_cast<uint8_t>(255 - i);
  t.cv_lut = b.time([&](size_t i) {
    const cv::Mat src(b.height, b.width * 2, CV_8UC1, b.frames[i].yuyv.data());
    cv::LUT(src, lut, lut_out);
  });
  std::vector<uint8_t> copy(b.frames[0].yuyv.size());
  t.memcpy = b.time([&](size_t i) {
    std::memcpy(copy.data(), b.frames[i].yuyv.data(), copy.size());
    sink = sink + copy[i];
  });
}

// Frames on which our component count (area filter off) equals OpenCV's chain on YUV444.
int count_agreement(const Bench& b, const VisionCalibration& cal, const CameraGeometry& camera,
                    OpenCvChain& cv_chain) {
  VisionCalibration no_filter = cal;
  for (auto& c : no_filter.colours) c.min_area_px = 0;
  VisionPipeline unfiltered(no_filter);
  int agree = 0;
  for (size_t i = 0; i < b.nf(); ++i) {
    const uint32_t ours = unfiltered.process(view_yuv444(b.frames[i].yuv444), camera).components;
    agree += static_cast<int>(ours) == cv_chain.run(b.frames[i].yuv444) ? 1 : 0;
  }
  return agree;
}

// objects, components: per frame. Returns the same figures as JSON.
nlohmann::json print_table(const Bench& b, double objects, double components, const Timings& t,
                           int agree) {
  const size_t nf = b.nf();
  std::printf(
      "frames: %zu synthetic %dx%d (carpet, wall band, ball, beacon, goal, player, noise sigma 2), "
      "%.1f objects and %.1f components per frame; %d timed runs per row; one thread; AVX2 paths "
      "%s\n\n",
      nf, b.width, b.height, objects, components, b.iterations,
      t.avx2 ? "on" : "off (CPU lacks AVX2)");
  std::printf("| what | median us | p90 us | vs our pipeline |\n|---|---:|---:|---:|\n");
  nlohmann::json rows = nlohmann::json::array();
  auto row = [&](const char* what, const Stat& s) {
    std::printf("| %s | %.2f | %.2f | %.2fx |\n", what, s.median_us, s.p90_us,
                s.median_us / t.full_yuyv.median_us);
    rows.push_back({{"what", what},
                    {"median_us", s.median_us},
                    {"p90_us", s.p90_us},
                    {"vs_pipeline", s.median_us / t.full_yuyv.median_us}});
  };
  row("ours: whole pipeline, YUYV in (classify .. spotting)", t.full_yuyv);
  row("ours: whole pipeline, YUV444 in (scalar classification)", t.full_444);
  row("ours: whole pipeline, YUYV in, AVX2 off (SSE2 only)", t.full_portable);
  row(t.avx2 ? "ours: classify (YUYV, AVX2 nibble tables)" : "ours: classify (YUYV, LUT)",
      t.classify);
  row("ours: + 3x3 opening, 8 planes at once", t.open);
  row("ours: + bit planes", t.planes);
  row("ours: + run-based CCL, filter, merge (no identification)", t.label);
  row("OpenCV chain: inRange + MORPH_OPEN + CCL-with-stats x 8 (YUV444 in)", t.cv_full);
  row("OpenCV: inRange x 8", t.cv_inrange);
  row("OpenCV: inRange + MORPH_OPEN x 8", t.cv_open);
  row("OpenCV: one cv::LUT pass over the YUYV frame (floor)", t.cv_lut);
  row("memcpy of the YUYV frame (memory floor)", t.memcpy);
  std::printf("\nOpenCV chain / ours: %.1fx; ours / LUT floor: %.1fx\n",
              t.cv_full.median_us / t.full_yuyv.median_us,
              t.full_yuyv.median_us / t.cv_lut.median_us);
  std::printf("component counts equal to OpenCV's chain (area filter off): %d of %zu frames\n",
              agree, nf);
  return {{"benchmark", "vision"},
          {"frames", nf},
          {"width_px", b.width},
          {"height_px", b.height},
          {"objects_per_frame", objects},
          {"components_per_frame", components},
          {"iterations", b.iterations},
          {"avx2", t.avx2},
          {"rows", rows},
          {"opencv_chain_vs_pipeline", t.cv_full.median_us / t.full_yuyv.median_us},
          {"pipeline_vs_lut_floor", t.full_yuyv.median_us / t.cv_lut.median_us},
          {"frames_agreeing_with_opencv", agree}};
}

int do_main(int argc, char** argv) {
  int n_frames = 16;
  Bench b;
  b.iterations = 20000;
  b.width = 176;
  b.height = 144;
  CLI::App app{"vision_bench: per-frame time of the vision pipeline against OpenCV"};
  app.add_option("--frames", n_frames, "distinct synthetic frames")->check(CLI::Range(1, 1000));
  app.add_option("--iterations", b.iterations, "timed runs per method")
      ->check(CLI::Range(10, 10000000));
  app.add_option("--width", b.width, "px (even)")->check(CLI::Range(16, 4096));
  app.add_option("--height", b.height, "px")->check(CLI::Range(16, 4096));
  bool json = false;
  app.add_flag("--json", json, qs::util::kJsonFlagHelp);
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "vision_bench")) return *rc;
  const qs::util::JsonStdout out(json);
  if (b.width % 2) b.width += 1;
  cv::setNumThreads(1);  // one core, as onboard

  b.frames = make_frames(n_frames, b.width, b.height);
  const VisionCalibration cal = default_calibration();
  const CameraGeometry camera = example_scene(1).camera;
  VisionPipeline pipeline(cal);
  // what the frames hold, for the record
  double objects = 0, components = 0;
  for (const Frame& f : b.frames) {
    const auto& p = pipeline.process(view_yuyv(f.yuyv, b.width, b.height), camera);
    objects += static_cast<double>(p.objects.size());
    components += p.components;
  }
  Timings t;
  time_pipeline(b, pipeline, camera, t);
  time_stages(b, cal, t);
  OpenCvChain cv_chain(cal);
  time_floors(b, cv_chain, t);
  const int agree = count_agreement(b, cal, camera, cv_chain);
  const double nf = static_cast<double>(b.nf());
  if (!out.print(print_table(b, objects / nf, components / nf, t, agree))) return 1;
  return agree == static_cast<int>(b.nf()) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) { return do_main(argc, argv); }
