#include "services/robot/vision/objects.hpp"

#include <algorithm>

namespace qs::vision {

int box_gap(const BoundingBox& a, const BoundingBox& b) {
  const int gx = std::max(a.x0 - b.x1, b.x0 - a.x1) - 1;
  const int gy = std::max(a.y0 - b.y1, b.y0 - a.y1) - 1;
  return std::max(gx, gy);
}

uint32_t ObjectMerger::merge(std::span<const Component> parts, uint32_t min_area, int merge_gap,
                             std::vector<ImageObject>& out) {
  // filter; past kMaxParts keep the largest, in their original order
  kept_.clear();
  for (size_t i = 0; i < parts.size(); ++i)
    if (parts[i].area >= min_area) kept_.push_back(static_cast<uint32_t>(i));
  uint32_t dropped = 0;
  if (kept_.size() > kMaxParts) {
    dropped = static_cast<uint32_t>(kept_.size() - kMaxParts);
    std::nth_element(kept_.begin(), kept_.begin() + kMaxParts, kept_.end(),
                     [&](uint32_t a, uint32_t b) { return parts[a].area > parts[b].area; });
    kept_.resize(kMaxParts);
    std::sort(kept_.begin(), kept_.end());
  }
  const size_t n = kept_.size();
  if (n == 0) return dropped;

  // single linkage: union-find over the kept parts, the earlier part as root
  parent_.resize(n);
  for (size_t i = 0; i < n; ++i) parent_[i] = static_cast<uint16_t>(i);
  auto find = [&](size_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  };
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      if (box_gap(parts[kept_[i]].bbox, parts[kept_[j]].bbox) > merge_gap) continue;
      const size_t ri = find(i);
      const size_t rj = find(j);
      if (ri != rj) parent_[std::max(ri, rj)] = static_cast<uint16_t>(std::min(ri, rj));
    }
  }

  // accumulate each set at its root (roots come before their members)
  objects_.clear();
  slot_.resize(n);  // kept part -> its object
  std::vector<uint16_t>& slot = slot_;
  for (size_t i = 0; i < n; ++i) {
    const Component& c = parts[kept_[i]];
    const size_t r = find(i);
    if (r == i) {
      slot[i] = static_cast<uint16_t>(objects_.size());
      objects_.push_back(ImageObject{c.colour, c.area, c.cx * c.area, c.cy * c.area, c.bbox, 1});
    } else {
      ImageObject& o = objects_[slot[r]];
      o.area += c.area;
      o.cx += c.cx * c.area;
      o.cy += c.cy * c.area;
      o.bbox = box_union(o.bbox, c.bbox);
      ++o.parts;
      slot[i] = slot[r];
    }
  }
  for (ImageObject& o : objects_) {
    o.cx /= o.area;
    o.cy /= o.area;
  }
  // largest first; insertion sort is stable and allocates nothing (n <= kMaxParts)
  for (size_t i = 1; i < objects_.size(); ++i) {
    const ImageObject o = objects_[i];
    size_t k = i;
    for (; k > 0 && objects_[k - 1].area < o.area; --k) objects_[k] = objects_[k - 1];
    objects_[k] = o;
  }
  out.insert(out.end(), objects_.begin(), objects_.end());
  return dropped;
}

}  // namespace qs::vision
