// Pictures of labelled frames and fitted tables for people checking a calibration or the
// accuracy figures (quadsoccer-calibrate --overlays, vision_accuracy --failures): OpenCV
// panels, and the data of the calibration figures that scripts/qs_plot.py draws.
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

// Writes a PNG; false if OpenCV cannot.
bool write_png(const std::string& path, const cv::Mat& image);

// The data of one frame's calibration figure (scripts/qs_plot.py calibration-frame): the
// camera image, the segmentation its labels ask for and the pipeline's opened segmentation
// with its objects, as PNGs <stem>_camera.png ..., and <stem>.json naming them with the
// colour classes' legend, all in `dir`. Runs `pipeline` on the frame; returns the JSON's
// path; throws std::runtime_error naming a file it cannot write.
std::string write_frame_figure_data(const std::string& dir, const std::string& stem,
                                    const model::FieldModel& field, const LabelledFrame& frame,
                                    VisionPipeline& pipeline);

// One fitted distance table and its samples, for write_tables_csv.
struct TableFigure {
  std::string name;     // "ball"
  std::string feature;  // "area px"
  const std::vector<TableSample>* samples;
  const DistanceTable* table;
};
// The CSV of scripts/qs_plot.py calibration-tables; throws std::runtime_error naming it.
void write_tables_csv(const std::string& path, const std::vector<TableFigure>& tables);

}  // namespace qs::vision::eval
