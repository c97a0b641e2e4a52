#include "services/robot/vision/pipeline.hpp"

#include <cstring>

#include "common/util/check.hpp"

namespace qs::vision {

VisionPipeline::VisionPipeline(const VisionCalibration& calibration, BeaconTable beacons)
    : beacons_(std::move(beacons)) {
  set_calibration(calibration);
  components_.reserve(kColours * 256);
  objects_.reserve(kColours * ObjectMerger::kMaxParts);
  percept_.objects.reserve(kMaxPercepts);
}

void VisionPipeline::set_calibration(const VisionCalibration& calibration) {
  calibration.validate();
  calibration_ = calibration;
  table_ = make_colour_table(calibration_.templates());
}

std::span<const Component> VisionPipeline::components(Colour c) const {
  const auto i = static_cast<size_t>(colour_index(c));
  return {components_.data() + component_begin_[i], component_begin_[i + 1] - component_begin_[i]};
}

std::span<const ImageObject> VisionPipeline::objects(Colour c) const {
  const auto i = static_cast<size_t>(colour_index(c));
  return {objects_.data() + object_begin_[i], object_begin_[i + 1] - object_begin_[i]};
}

const VisionPercept& VisionPipeline::process(const ImageView& image, const CameraGeometry& camera) {
  percept_.objects.clear();
  percept_.components = percept_.kept_components = percept_.image_objects = percept_.dropped_parts =
      0;
  percept_.error = image_problem(image);
  if (percept_.error != nullptr) {
    components_.clear();
    objects_.clear();
    component_begin_.fill(0);
    object_begin_.fill(0);
    return percept_;
  }
  classes_.ensure(image.width, image.height, kErodeBorder);
  classify(image, table_, classes_);
  detect_and_identify(camera);
  return percept_;
}

const VisionPercept& VisionPipeline::process_classes(const uint8_t* classes, int width, int height,
                                                     size_t stride, const CameraGeometry& camera) {
  QS_CHECK(classes != nullptr && width > 0 && height > 0 && width <= kMaxImageSide &&
           height <= kMaxImageSide);
  QS_CHECK(stride >= static_cast<size_t>(width));
  percept_.objects.clear();
  percept_.components = percept_.kept_components = percept_.image_objects = percept_.dropped_parts =
      0;
  percept_.error = nullptr;
  classes_.ensure(width, height, kErodeBorder);
  for (int y = 0; y < height; ++y)
    std::memcpy(classes_.row(y), classes + stride * static_cast<size_t>(y),
                static_cast<size_t>(width));
  detect_and_identify(camera);
  return percept_;
}

void VisionPipeline::detect_and_identify(const CameraGeometry& camera) {
  // steps 2-4: opening, bit planes, components per colour above the area threshold
  opening_.apply(classes_, opened_);
  to_bit_planes(opened_, planes_);
  components_.clear();
  for (int c = 0; c < kColours; ++c) {
    component_begin_[static_cast<size_t>(c)] = components_.size();
    const auto min_area =
        static_cast<uint32_t>(calibration_.colours[static_cast<size_t>(c)].min_area_px);
    percept_.components += labeller_.label(planes_, c, min_area, components_);
  }
  component_begin_[kColours] = components_.size();
  percept_.kept_components = static_cast<uint32_t>(components_.size());

  // step 5: merging per colour
  objects_.clear();
  for (Colour k : kAllColours) {
    const auto c = static_cast<size_t>(colour_index(k));
    object_begin_[c] = objects_.size();
    const ColourCalibration& cc = calibration_.colours[c];
    percept_.dropped_parts += merger_.merge(components(k), static_cast<uint32_t>(cc.min_area_px),
                                            cc.merge_gap_px, objects_);
  }
  object_begin_[kColours] = objects_.size();
  percept_.image_objects = static_cast<uint32_t>(objects_.size());

  // the paper's identification and spotting
  ObjectsByColour by_colour;
  for (Colour k : kAllColours) by_colour[static_cast<size_t>(colour_index(k))] = objects(k);
  identify(by_colour, classes_.width(), classes_.height(), calibration_, beacons_, camera,
           percept_.objects);
}

}  // namespace qs::vision
