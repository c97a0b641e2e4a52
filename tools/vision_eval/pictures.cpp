#include "tools/vision_eval/pictures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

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

bool write_png(const std::string& path, const cv::Mat& image) {
  try {
    return cv::imwrite(path, image);
  } catch (const cv::Exception&) {
    return false;
  }
}

namespace {
std::string hex_rgb(const cv::Vec3b& bgr) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", bgr[2], bgr[1], bgr[0]);
  return text;
}
}  // namespace

std::string write_frame_figure_data(const std::string& dir, const std::string& stem,
                                    const model::FieldModel& field, const LabelledFrame& f,
                                    VisionPipeline& pipeline) {
  constexpr int k = 3;  // the pipeline's boxes and labels need the magnification
  const cv::Mat bgr = yuyv_to_bgr(f.pixels.data(), f.width, f.height);
  pipeline.process(f.view(), f.truth.camera);
  // the pipeline's panel shows its segmentation alone (drawn over itself, the blend is the
  // segmentation), so that it compares pixel for pixel with the wanted one
  const cv::Mat segmentation = class_image_to_bgr(pipeline.opened());
  const std::pair<std::string, cv::Mat> images[] = {
      {"camera", bgr},
      {"wanted", class_image_to_bgr(ideal_classes(field, f))},
      {"pipeline", draw_percepts(segmentation, pipeline, k)}};
  nlohmann::json panels = nlohmann::json::array();
  const char* titles[] = {"camera image", "wanted segmentation (label image)",
                          "pipeline: opened segmentation, objects"};
  for (size_t i = 0; i < std::size(images); ++i) {
    const std::string name = stem + "_" + images[i].first + ".png";
    if (!write_png(dir + "/" + name, images[i].second))
      throw std::runtime_error(dir + "/" + name + ": cannot be written");
    panels.push_back({{"title", titles[i]}, {"image", name}});
  }
  nlohmann::json classes = nlohmann::json::array();
  for (Colour c : kAllColours)
    classes.push_back({{"name", colour_name(c)}, {"colour", hex_rgb(display_bgr(c))}});
  classes.push_back({{"name", "no class"}, {"colour", "#000000"}});
  char title[160];
  std::snprintf(title, sizeof title, "frame %d: camera %.2f m high, tilt %.0f deg", f.index,
                f.truth.camera.height, f.truth.camera.tilt * 180 / 3.14159265358979);
  const std::string path = dir + "/" + stem + ".json";
  std::ofstream out(path);
  out << nlohmann::json{{"title", title},
                        {"width_px", f.width},
                        {"height_px", f.height},
                        {"panels", panels},
                        {"classes", classes}}
             .dump(1)
      << "\n";
  if (!out) throw std::runtime_error(path + ": cannot be written");
  return path;
}

void write_tables_csv(const std::string& path, const std::vector<TableFigure>& tables) {
  std::ofstream out(path);
  out << "table,feature_name,kind,feature,distance_m\n";
  char line[160];
  for (const TableFigure& t : tables) {
    for (const TableSample& s : *t.samples) {
      std::snprintf(line, sizeof line, "%s,%s,sample,%.6g,%.6g\n", t.name.c_str(),
                    t.feature.c_str(), s.feature, s.distance);
      out << line;
    }
    for (const DistanceTable::Point& p : t.table->points) {
      std::snprintf(line, sizeof line, "%s,%s,fitted,%.6g,%.6g\n", t.name.c_str(),
                    t.feature.c_str(), p.feature, p.distance);
      out << line;
    }
  }
  if (!out) throw std::runtime_error(path + ": cannot be written");
}

}  // namespace qs::vision::eval
