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
  std::vector<double> us;
  us.reserve(static_cast<size_t>(iterations));
  for (int i = 0; i < iterations; ++i) {
    const auto t0 = Clock::now();
    f(static_cast<size_t>(i) % n_frames);
    const auto t1 = Clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  std::sort(us.begin(), us.end());
  return {us[us.size() / 2], us[us.size() * 9 / 10]};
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

int do_main(int argc, char** argv) {
  int n_frames = 16;
  int iterations = 20000;
  int width = 176;
  int height = 144;
  CLI::App app{"vision_bench: per-frame time of the vision pipeline against OpenCV"};
  app.add_option("--frames", n_frames, "distinct synthetic frames")->check(CLI::Range(1, 1000));
  app.add_option("--iterations", iterations, "timed runs per method")
      ->check(CLI::Range(10, 10000000));
  app.add_option("--width", width, "px (even)")->check(CLI::Range(16, 4096));
  app.add_option("--height", height, "px")->check(CLI::Range(16, 4096));
  CLI11_PARSE(app, argc, argv);
  if (width % 2) width += 1;
  cv::setNumThreads(1);  // one core, as onboard

  std::vector<Frame> frames;
  for (int i = 0; i < n_frames; ++i) {
    Frame f;
    f.bgr = render_scene_bgr(example_scene(static_cast<uint64_t>(i + 1), width, height));
    f.yuv444 = bgr_to_yuv444(f.bgr);
    f.yuyv = yuv444_to_yuyv(f.yuv444);
    frames.push_back(std::move(f));
  }
  const size_t nf = frames.size();
  const VisionCalibration cal = default_calibration();
  const CameraGeometry camera = example_scene(1).camera;
  VisionPipeline pipeline(cal);
  volatile size_t sink = 0;

  // what the frames hold, for the record
  double objects = 0, components = 0;
  for (const Frame& f : frames) {
    const auto& p = pipeline.process(view_yuyv(f.yuyv, width, height), camera);
    objects += static_cast<double>(p.objects.size());
    components += p.components;
  }

  // whole pipeline
  const Stat full_yuyv = time_it(nf, iterations, [&](size_t i) {
    sink = sink + pipeline.process(view_yuyv(frames[i].yuyv, width, height), camera).objects.size();
  });
  const Stat full_444 = time_it(nf, iterations, [&](size_t i) {
    sink = sink + pipeline.process(view_yuv444(frames[i].yuv444), camera).objects.size();
  });
  const bool avx2 = set_avx2_enabled(false);
  const Stat full_portable = time_it(nf, iterations, [&](size_t i) {
    sink = sink + pipeline.process(view_yuyv(frames[i].yuyv, width, height), camera).objects.size();
  });
  set_avx2_enabled(avx2);

  // stage by stage, with the library's stage API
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
  const Stat t_classify = time_it(nf, iterations, [&](size_t i) {
    classify(view_yuyv(frames[i].yuyv, width, height), table, classes);
  });
  const Stat t_open = time_it(nf, iterations, [&](size_t i) {
    classify(view_yuyv(frames[i].yuyv, width, height), table, classes);  // subtracted below
    opening.apply(classes, opened);
  });
  const Stat t_planes = time_it(nf, iterations, [&](size_t i) {
    classify(view_yuyv(frames[i].yuyv, width, height), table, classes);
    opening.apply(classes, opened);
    to_bit_planes(opened, planes);
  });
  const Stat t_label = time_it(nf, iterations, [&](size_t i) {
    classify(view_yuyv(frames[i].yuyv, width, height), table, classes);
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

  // OpenCV
  OpenCvChain cv_chain(cal);
  const Stat cv_full = time_it(nf, iterations, [&](size_t i) {
    sink = sink + static_cast<size_t>(cv_chain.run(frames[i].yuv444));
  });
  const Stat cv_inrange =
      time_it(nf, iterations, [&](size_t i) { cv_chain.run(frames[i].yuv444, 1); });
  const Stat cv_open =
      time_it(nf, iterations, [&](size_t i) { cv_chain.run(frames[i].yuv444, 2); });
  cv::Mat lut(1, 256, CV_8U), lut_out;
  for (int i = 0; i < 256; ++i) lut.at<uint8_t>(i) = static_cast<uint8_t>(255 - i);
  const Stat cv_lut = time_it(nf, iterations, [&](size_t i) {
    const cv::Mat src(height, width * 2, CV_8UC1, frames[i].yuyv.data());
    cv::LUT(src, lut, lut_out);
  });

  std::vector<uint8_t> copy(frames[0].yuyv.size());
  const Stat t_memcpy = time_it(nf, iterations, [&](size_t i) {
    std::memcpy(copy.data(), frames[i].yuyv.data(), copy.size());
    sink = sink + copy[i];
  });

  // agreement on component counts (our area filter off) with OpenCV's chain on YUV444
  VisionCalibration no_filter = cal;
  for (auto& c : no_filter.colours) c.min_area_px = 0;
  VisionPipeline unfiltered(no_filter);
  int agree = 0;
  for (size_t i = 0; i < nf; ++i) {
    const uint32_t ours = unfiltered.process(view_yuv444(frames[i].yuv444), camera).components;
    agree += static_cast<int>(ours) == cv_chain.run(frames[i].yuv444) ? 1 : 0;
  }

  std::printf(
      "frames: %zu synthetic %dx%d (carpet, wall band, ball, beacon, goal, player, noise sigma 2), "
      "%.1f objects and %.1f components per frame; %d timed runs per row; one thread; AVX2 paths "
      "%s\n\n",
      nf, width, height, objects / static_cast<double>(nf), components / static_cast<double>(nf),
      iterations, avx2 ? "on" : "off (CPU lacks AVX2)");
  std::printf("| what | median us | p90 us | vs our pipeline |\n|---|---:|---:|---:|\n");
  auto row = [&](const char* what, const Stat& s) {
    std::printf("| %s | %.2f | %.2f | %.2fx |\n", what, s.median_us, s.p90_us,
                s.median_us / full_yuyv.median_us);
  };
  row("ours: whole pipeline, YUYV in (classify .. spotting)", full_yuyv);
  row("ours: whole pipeline, YUV444 in (scalar classification)", full_444);
  row("ours: whole pipeline, YUYV in, AVX2 off (SSE2 only)", full_portable);
  row(avx2 ? "ours: classify (YUYV, AVX2 nibble tables)" : "ours: classify (YUYV, LUT)",
      t_classify);
  row("ours: + 3x3 opening, 8 planes at once", t_open);
  row("ours: + bit planes", t_planes);
  row("ours: + run-based CCL, filter, merge (no identification)", t_label);
  row("OpenCV chain: inRange + MORPH_OPEN + CCL-with-stats x 8 (YUV444 in)", cv_full);
  row("OpenCV: inRange x 8", cv_inrange);
  row("OpenCV: inRange + MORPH_OPEN x 8", cv_open);
  row("OpenCV: one cv::LUT pass over the YUYV frame (floor)", cv_lut);
  row("memcpy of the YUYV frame (memory floor)", t_memcpy);
  std::printf("\nOpenCV chain / ours: %.1fx; ours / LUT floor: %.1fx\n",
              cv_full.median_us / full_yuyv.median_us, full_yuyv.median_us / cv_lut.median_us);
  std::printf("component counts equal to OpenCV's chain (area filter off): %d of %zu frames\n",
              agree, nf);
  return agree == static_cast<int>(nf) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) { return do_main(argc, argv); }
