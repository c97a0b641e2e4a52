// Pictures of labelled frames and fitted tables for people checking a calibration or the
// accuracy figures (quadsoccer-calibrate --overlays, vision_accuracy --failures). OpenCV.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "services/robot/vision/pipeline.hpp"
#include "tools/vision_eval/dataset.hpp"
#include "tools/vision_eval/fit.hpp"

namespace qs::vision::eval {

// Runs `pipeline` on the frame and returns one row, magnified 3 times: the camera image, the
// segmentation its labels ask for (ideal_classes), and the pipeline's opened segmentation
// with its objects (draw_percepts), each under a caption; `note` is added to the first one.
cv::Mat frame_panel(const model::FieldModel& field, const LabelledFrame& frame,
                    VisionPipeline& pipeline, const std::string& note = "");

// Log-log plot of table samples (dots) and the fitted table (line), titled.
cv::Mat table_plot(const std::string& title, const std::vector<TableSample>& samples,
                   const DistanceTable& table, const std::string& feature_name);

// Writes a PNG; false if OpenCV cannot.
bool write_png(const std::string& path, const cv::Mat& image);

}  // namespace qs::vision::eval
