// Pictures of what the vision made of a frame, for people checking it (quadsoccer-vision
// --overlay, quadsoccer-calibrate --overlays). OpenCV; not on the robot's hot path.
#pragma once

#include <opencv2/core.hpp>

#include "services/robot/vision/pipeline.hpp"

namespace qs::vision {

// `bgr` (the frame the pipeline processed last, CV_8UC3) with the pipeline's opened
// segmentation blended in, magnified `scale` times (nearest neighbour), and per percept its
// box, its centre of gravity and its name (with the distance, if estimated).
cv::Mat draw_percepts(const cv::Mat& bgr, const VisionPipeline& pipeline, int scale);

}  // namespace qs::vision
