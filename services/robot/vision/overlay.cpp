#include "services/robot/vision/overlay.hpp"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>

#include "services/robot/vision/cv_image.hpp"

namespace qs::vision {

cv::Mat draw_percepts(const cv::Mat& bgr, const VisionPipeline& pipeline, int scale) {
  // the segmentation blended over the pixels it covers, then scaled up
  const cv::Mat seg = class_image_to_bgr(pipeline.opened());
  cv::Mat mask;
  cv::compare(class_image_to_mat(pipeline.opened()), 0, mask, cv::CMP_GT);
  cv::Mat blend = bgr.clone();
  cv::Mat mixed;
  cv::addWeighted(bgr, 0.35, seg, 0.65, 0, mixed);
  mixed.copyTo(blend, mask);
  const int k = std::max(1, scale);
  cv::Mat big;
  cv::resize(blend, big, cv::Size(), k, k, cv::INTER_NEAREST);
  // boxes, centres and names on top
  for (const ObjectPercept& p : pipeline.percept().objects) {
    const cv::Vec3b c = display_bgr(static_cast<Colour>(__builtin_ctz(p.colours ? p.colours : 1)));
    const cv::Scalar colour(c[0], c[1], c[2]);
    const cv::Rect r(p.bbox.x0 * k, p.bbox.y0 * k, p.bbox.width() * k, p.bbox.height() * k);
    cv::rectangle(big, r, cv::Scalar(0, 0, 0), 3);
    cv::rectangle(big, r, colour, 1);
    cv::drawMarker(
        big, cv::Point(static_cast<int>((p.cx + 0.5) * k), static_cast<int>((p.cy + 0.5) * k)),
        colour, cv::MARKER_CROSS, 2 * k, 1);
    std::string text = percept_name(p, pipeline.beacons());
    if (p.distance >= 0) {
      char d[32];
      std::snprintf(d, sizeof d, " %.2fm", p.distance);
      text += d;
    }
    const cv::Point at(r.x, std::max(12, r.y - 4));
    cv::putText(big, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::putText(big, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.4, colour, 1, cv::LINE_AA);
  }
  return big;
}

}  // namespace qs::vision
