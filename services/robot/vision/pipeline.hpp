// The onboard vision of one robot (the paper's, docs/paper.md): camera image in, labelled and
// spotted objects out. Plain C++, no DDS; the robot program's adapter turns a CameraFrame into an
// ImageView and the VisionPercept into a VisionReport (services/robot/app/robot_msg.hpp).
//
// Reads:  per frame an ImageView (YUYV or YUV444) and the CameraGeometry at capture time.
// Writes: a VisionPercept: the objects in identification order (identification.hpp) and
//         counters; the intermediate results of the last frame stay readable (class image,
//         opened image, components, image objects) for tools, overlays and for comparing
//         with a renderer's label image.
// Params: a VisionCalibration (per field and lighting) and the field's BeaconTable.
// Stages: classify (classify.hpp) -> 3x3 opening (morphology.hpp) -> bit planes and
//         run-based connected components per colour with the area filter (components.hpp)
//         -> merging into image objects (objects.hpp) -> identification and spotting.
// Cost:   about 13 us for a 176 x 144 YUYV frame on one core with AVX2, 20 us without
//         (docs/vision.md); allocates only when the image size changes or a frame holds
//         more components than any before.
// Errors: a malformed image yields an empty percept with `error` set (counted by the caller,
//         never a crash); a bad calibration throws config::ConfigError at construction.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "services/robot/vision/calibration.hpp"
#include "services/robot/vision/classify.hpp"
#include "services/robot/vision/components.hpp"
#include "services/robot/vision/identification.hpp"
#include "services/robot/vision/image.hpp"
#include "services/robot/vision/morphology.hpp"
#include "services/robot/vision/objects.hpp"

namespace qs::vision {

struct VisionPercept {
  std::vector<ObjectPercept> objects;  // at most kMaxPercepts, in identification order
  uint32_t components = 0;             // connected components in all planes, before the area filter
  uint32_t kept_components = 0;        // after the area filter
  uint32_t image_objects = 0;          // after merging
  uint32_t dropped_parts = 0;          // components left out of merging (ObjectMerger::kMaxParts)
  const char* error = nullptr;         // why the image was refused, or nullptr
};

class VisionPipeline {
 public:
  // Throws config::ConfigError if the calibration is invalid.
  explicit VisionPipeline(const VisionCalibration& calibration = default_calibration(),
                          BeaconTable beacons = default_beacon_table());

  void set_calibration(const VisionCalibration& calibration);  // throws as the constructor
  const VisionCalibration& calibration() const { return calibration_; }
  const BeaconTable& beacons() const { return beacons_; }

  // Runs every stage on one image. The reference stays valid until the next call.
  const VisionPercept& process(const ImageView& image, const CameraGeometry& camera);
  // Runs every stage after classification on class bytes the caller made (one bit per
  // colour as in image.hpp, row-major, `stride` bytes per row), e.g. a renderer's ideal
  // segmentation. width, height in [1, kMaxImageSide].
  const VisionPercept& process_classes(const uint8_t* classes, int width, int height, size_t stride,
                                       const CameraGeometry& camera);

  // The last frame's intermediate results.
  const VisionPercept& percept() const { return percept_; }
  const ClassImage& classes() const { return classes_; }  // after step 1
  const ClassImage& opened() const { return opened_; }    // after step 2
  const BitPlanes& planes() const { return planes_; }     // step 2 result, one bit per pixel
  std::span<const Component> components(Colour c) const;  // after step 4, raster order
  std::span<const ImageObject> objects(Colour c) const;   // after step 5, largest first

 private:
  void detect_and_identify(const CameraGeometry& camera);

  VisionCalibration calibration_;
  BeaconTable beacons_;
  ColourTable table_;
  ClassImage classes_;  // border kErodeBorder
  ClassImage opened_;
  Opening3x3 opening_;
  BitPlanes planes_;
  ComponentLabeller labeller_;
  ObjectMerger merger_;
  std::vector<Component> components_;
  std::array<size_t, kColours + 1> component_begin_{};
  std::vector<ImageObject> objects_;
  std::array<size_t, kColours + 1> object_begin_{};
  VisionPercept percept_;
};

}  // namespace qs::vision
