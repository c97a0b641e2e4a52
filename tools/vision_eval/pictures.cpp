#include "tools/vision_eval/pictures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "services/robot/vision/cv_image.hpp"
#include "services/robot/vision/overlay.hpp"

namespace qs::vision::eval {

namespace {

cv::Mat scaled(const cv::Mat& m, int k) {
  cv::Mat out;
  cv::resize(m, out, cv::Size(), k, k, cv::INTER_NEAREST);
  return out;
}

// The image under a black strip holding the caption.
cv::Mat captioned(const cv::Mat& m, const std::string& text) {
  cv::Mat out(m.rows + 22, m.cols, CV_8UC3, cv::Scalar(0, 0, 0));
  m.copyTo(out(cv::Rect(0, 22, m.cols, m.rows)));
  cv::putText(out, text, {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
  return out;
}

}  // namespace

cv::Mat frame_panel(const model::FieldModel& field, const LabelledFrame& f,
                    VisionPipeline& pipeline, const std::string& note) {
  constexpr int k = 3;
  const cv::Mat bgr = yuyv_to_bgr(f.pixels.data(), f.width, f.height);
  pipeline.process(f.view(), f.truth.camera);
  char text[160];
  std::snprintf(text, sizeof text, "frame %d: camera %.2f m high, tilt %.0f deg %s", f.index,
                f.truth.camera.height, f.truth.camera.tilt * 180 / 3.14159265358979, note.c_str());
  std::vector<cv::Mat> row = {
      captioned(scaled(bgr, k), text),
      captioned(scaled(class_image_to_bgr(ideal_classes(field, f)), k),
                "wanted segmentation (label image)"),
      captioned(draw_percepts(bgr, pipeline, k), "pipeline: opened segmentation, objects")};
  cv::Mat out;
  cv::hconcat(row, out);
  return out;
}

cv::Mat table_plot(const std::string& title, const std::vector<TableSample>& samples,
                   const DistanceTable& table, const std::string& feature_name) {
  const int w = 420, h = 320, l = 50, r = 10, t = 28, b = 40;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  double f0 = 1e9, f1 = 0, d0 = 1e9, d1 = 0;
  auto extend = [&](double f, double d) {
    f0 = std::min(f0, f), f1 = std::max(f1, f), d0 = std::min(d0, d), d1 = std::max(d1, d);
  };
  for (const TableSample& s : samples) extend(s.feature, s.distance);
  for (const DistanceTable::Point& p : table.points) extend(p.feature, p.distance);
  if (!(f1 > f0) || !(d1 > d0)) return img;
  auto px = [&](double f, double d) {
    const double x = std::log(f / f0) / std::log(f1 / f0), y = std::log(d / d0) / std::log(d1 / d0);
    return cv::Point(l + static_cast<int>(x * (w - l - r)),
                     h - b - static_cast<int>(y * (h - t - b)));
  };
  cv::rectangle(img, {l, t}, {w - r, h - b}, cv::Scalar(0, 0, 0), 1);
  for (const TableSample& s : samples)
    cv::circle(img, px(s.feature, s.distance), 1, cv::Scalar(200, 120, 0), -1);
  for (size_t i = 1; i < table.points.size(); ++i)
    cv::line(img, px(table.points[i - 1].feature, table.points[i - 1].distance),
             px(table.points[i].feature, table.points[i].distance), cv::Scalar(0, 0, 220), 2,
             cv::LINE_AA);
  for (const DistanceTable::Point& p : table.points)
    cv::circle(img, px(p.feature, p.distance), 3, cv::Scalar(0, 0, 220), -1);
  char text[200];
  std::snprintf(text, sizeof text, "%s %.3g..%.3g (log)", feature_name.c_str(), f0, f1);
  cv::putText(img, text, {l, h - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  std::snprintf(text, sizeof text, "%s: %zu samples, distance %.2f..%.2f m (log)", title.c_str(),
                samples.size(), d0, d1);
  cv::putText(img, text, {8, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  return img;
}

bool write_png(const std::string& path, const cv::Mat& image) {
  try {
    return cv::imwrite(path, image);
  } catch (const cv::Exception&) {
    return false;
  }
}

}  // namespace qs::vision::eval
