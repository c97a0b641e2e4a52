// The pipeline allocates nothing per frame once it has seen a frame of the size.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "services/robot/vision/cv_image.hpp"
#include "services/robot/vision/pipeline.hpp"
#include "services/robot/vision/tools/synthetic_scene.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace qs::vision {
namespace {

TEST(VisionPipelineRun, NoAllocationsPerFrame) {
  std::vector<std::vector<uint8_t>> frames;
  for (uint64_t seed = 1; seed <= 16; ++seed)
    frames.push_back(yuv444_to_yuyv(bgr_to_yuv444(render_scene_bgr(example_scene(seed)))));
  VisionPipeline pipeline;
  const CameraGeometry camera;
  for (const auto& f : frames)
    pipeline.process(view_yuyv(f, 176, 144), camera);  // first sight of the size
  const long before = g_allocations.load();
  size_t objects = 0;
  for (int round = 0; round < 10; ++round)
    for (const auto& f : frames)
      objects += pipeline.process(view_yuyv(f, 176, 144), camera).objects.size();
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(objects, 0u);
}

}  // namespace
}  // namespace qs::vision
