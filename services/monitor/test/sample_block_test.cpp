// The block codecs of common/recording/sample_block.hpp, each on its own: every codec gives
// back every sample bit for bit (camera frames with and without a noise key, and bytes that
// are no frame at all), the noise-free frame codec is several times smaller than the pixel
// codec, and a damaged block is one CorruptBlock saying what is wrong, never a crash.
#include "common/recording/sample_block.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/dds/cdr.hpp"
#include "common/util/camera_noise.hpp"
#include "services/monitor/test/samples.hpp"

using namespace qs;
using namespace qs::recording;
using qs::monitor::test::zeroed;

namespace {

block::Samples decoded(const block::Encoded& e, size_t count) {
  return block::decode(e.codec, e.data.data(), e.data.size(), e.seqs.data(), e.seqs.size(), count);
}

void expect_same(const block::Samples& a, const block::Samples& b) {
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.source_ns, b.source_ns);
  EXPECT_EQ(a.reception_ns, b.reception_ns);
  EXPECT_EQ(a.offset, b.offset);
  EXPECT_TRUE(a.bytes == b.bytes) << "the samples' bytes differ";
}

// Samples of one size, `len` bytes (not a multiple of 4 when len % 4): a counter, smooth
// floats, noisy floats, smooth doubles, constant bytes and random bytes.
block::Samples fixed_size(size_t n, size_t len, uint64_t seed, bool random_bytes = true) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> noise(0, 0.01f);
  block::Samples s;
  std::vector<uint8_t> cdr(len);
  for (size_t i = 0; i < n; ++i) {
    std::fill(cdr.begin(), cdr.end(), 0);
    const auto put = [&](size_t at, const void* v, size_t size) {
      if (at + size <= len) std::memcpy(&cdr[at], v, size);
    };
    cdr[1] = 1;
    const auto tick = static_cast<uint32_t>(1000 + i);
    put(4, &tick, 4);
    const double x = std::sin(0.01 * static_cast<double>(i)) * 3;
    put(8, &x, 8);
    for (size_t k = 0; k < 8; ++k) {
      const float f = static_cast<float>(std::cos(0.02 * static_cast<double>(i + 5 * k)));
      const float g = f + noise(rng);
      put(16 + 8 * k, &f, 4);
      put(20 + 8 * k, &g, 4);
    }
    for (size_t j = 80; j < len; ++j)
      cdr[j] = j % 3 == 0 && random_bytes ? static_cast<uint8_t>(rng()) : 7;
    s.add(
        static_cast<int64_t>(3 * i + 1), 1'000'000'000 + static_cast<int64_t>(i) * 10'000'000,
        1'000'000'000 + static_cast<int64_t>(i) * 10'000'000 + static_cast<int64_t>(rng() % 50000),
        cdr.data(), cdr.size());
  }
  return s;
}

// A 176 x 144 YUYV camera frame: flat regions and a gradient, plus the renderer's noise of
// `key` (0: none) and sigma 2, clipped; encoded as the simulator sends it.
std::vector<uint8_t> camera_frame(uint32_t frame, uint64_t key) {
  const int w = 176, h = 144;
  std::vector<uint8_t> pixels(static_cast<size_t>(w) * h * 2);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w * 2; ++c) {
      const bool y = c % 2 == 0;
      const int v = r < 40 ? 250 : (y ? 60 + (c + static_cast<int>(frame)) / 8 : 128 - r / 10);
      pixels[static_cast<size_t>(r) * w * 2 + c] = static_cast<uint8_t>(v);
    }
  if (key != 0) {
    std::vector<int16_t> g(pixels.size());
    camera_noise::fill(key, camera_noise::noise_levels(2.0f), g.data(), g.size());
    for (size_t i = 0; i < pixels.size(); ++i)
      pixels[i] = static_cast<uint8_t>(std::clamp(pixels[i] + g[i], 0, 255));
  }
  auto f = zeroed<qs_msg_CameraFrame>();
  f.robot = dds::to_msg(RobotKey{Team::kRed, 2});
  f.frame = frame;
  f.tick = 3 * frame;
  f.layout = qs_msg_PIXEL_YUYV;
  f.width = w;
  f.height = h;
  f.noise_key = key;
  f.noise_sigma = key ? 2.0f : 0.0f;
  f.data._buffer = pixels.data();
  f.data._length = f.data._maximum = static_cast<uint32_t>(pixels.size());
  return dds::cdr_encode(f);
}

block::Samples frames(const std::vector<std::vector<uint8_t>>& cdrs) {
  block::Samples s;
  for (size_t i = 0; i < cdrs.size(); ++i)
    s.add(static_cast<int64_t>(i + 1), static_cast<int64_t>(i) * 66'000'000,
          static_cast<int64_t>(i) * 66'000'000 + 900'000, cdrs[i].data(), cdrs[i].size());
  return s;
}

}  // namespace

TEST(SampleBlock, EveryCodecGivesBackSamplesOfOneSizeBitForBit) {
  for (size_t len : {size_t{72}, size_t{164}, size_t{167}, size_t{848}}) {
    const block::Samples s = fixed_size(300, len, len);
    for (block::Codec c : {block::kRows, block::kColumns, block::kPredicted, block::kPixels}) {
      SCOPED_TRACE("codec " + std::to_string(c) + ", " + std::to_string(len) + " bytes");
      const block::Encoded e = block::encode(s, c);
      EXPECT_EQ(e.codec, c);
      expect_same(decoded(e, s.size()), s);
    }
    EXPECT_EQ(block::choose_codec(s, "qs_body_sensors"), block::kPredicted);
  }
  // a single sample and samples of varying size
  expect_same(decoded(block::encode(fixed_size(1, 40, 1), block::kPredicted), 1),
              fixed_size(1, 40, 1));
  block::Samples varying;
  for (int i = 0; i < 50; ++i) {
    const std::vector<uint8_t> b(static_cast<size_t>(20 + i * 7), static_cast<uint8_t>(i));
    varying.add(i + 1, i, i + 5, b.data(), b.size());
  }
  EXPECT_EQ(block::choose_codec(varying), block::kRows);
  expect_same(decoded(block::encode(varying, block::kRows), varying.size()), varying);
}

TEST(SampleBlock, PredictedCodecIsSmallerOnSmoothSeriesAndTheSmallerIsKept) {
  const block::Samples smooth = fixed_size(256, 164, 3, false);
  const size_t columns = block::encode(smooth, block::kColumns).data.size();
  const size_t predicted = block::encode(smooth, block::kPredicted).data.size();
  EXPECT_LT(predicted, columns);
  for (const block::Samples& s : {smooth, fixed_size(256, 164, 3, true)}) {
    const block::Encoded e = block::encode_smallest(s, "qs_body_sensors");
    EXPECT_EQ(e.data.size(), std::min(block::encode(s, block::kColumns).data.size(),
                                      block::encode(s, block::kPredicted).data.size()));
    expect_same(decoded(e, s.size()), s);
  }
}

TEST(SampleBlock, CameraFramesWithAndWithoutNoiseKeyComeBackBitForBit) {
  // keyed frames, a frame without a key, a keyed frame whose key is not its noise (an
  // external publisher's mistake) and bytes that are no camera frame at all
  std::vector<std::vector<uint8_t>> cdrs;
  for (uint32_t f = 1; f <= 4; ++f) cdrs.push_back(camera_frame(f, camera_noise::frame_key(9, f)));
  cdrs.push_back(camera_frame(5, 0));
  cdrs.push_back(camera_frame(6, 12345));
  std::vector<uint8_t> other(30000);
  std::mt19937 rng(5);
  for (auto& b : other) b = static_cast<uint8_t>(rng());
  cdrs.push_back(other);
  const block::Samples s = frames(cdrs);
  EXPECT_EQ(block::choose_codec(s, block::kCameraTopic), block::kFrames);
  EXPECT_EQ(block::choose_codec(s, "other_topic"), block::kPixels);
  for (block::Codec c : {block::kFrames, block::kPixels, block::kRows}) {
    SCOPED_TRACE("codec " + std::to_string(c));
    expect_same(decoded(block::encode(s, c), s.size()), s);
  }
}

TEST(SampleBlock, FramesMinusTheirNoiseTakeAFractionOfThePixelCodec) {
  std::vector<std::vector<uint8_t>> keyed, plain;
  for (uint32_t f = 1; f <= 5; ++f) keyed.push_back(camera_frame(f, camera_noise::frame_key(4, f)));
  const block::Samples s = frames(keyed);
  const size_t with_key = block::encode(s, block::kFrames).data.size();
  const size_t pixels = block::encode(s, block::kPixels).data.size();
  EXPECT_LT(with_key * 8, pixels) << with_key << " vs " << pixels;
}

TEST(SampleBlock, DamagedBlocksAreOneCorruptBlockError) {
  const block::Samples cams = frames({camera_frame(1, camera_noise::frame_key(2, 1))});
  const block::Samples fixed = fixed_size(100, 164, 8);
  for (const auto& [s, codec] :
       {std::pair{&cams, block::kFrames}, std::pair{&fixed, block::kPredicted}}) {
    const block::Encoded e = block::encode(*s, codec);
    const size_t n = s->size();
    auto fails = [&](std::vector<uint8_t> data, std::vector<uint8_t> seqs, int c, size_t count) {
      try {
        block::decode(c, data.data(), data.size(), seqs.data(), seqs.size(), count);
      } catch (const block::CorruptBlock& x) {
        return std::string(x.what());
      }
      return std::string();
    };
    std::vector<uint8_t> flipped = e.data;
    flipped[flipped.size() / 2] ^= 0x10;
    EXPECT_NE(fails(flipped, e.seqs, codec, n), "");
    EXPECT_NE(fails({e.data.begin(), e.data.begin() + static_cast<long>(e.data.size() / 2)}, e.seqs,
                    codec, n),
              "");
    EXPECT_NE(fails(e.data, e.seqs, codec, n + 1), "");
    EXPECT_NE(fails(e.data, e.seqs, 9, n), "");
    EXPECT_EQ(fails(e.data, e.seqs, 9, n).rfind("unknown codec 9", 0), 0u);
    EXPECT_NE(
        fails(e.data, e.seqs, codec == block::kFrames ? block::kPredicted : block::kFrames, n), "");
    EXPECT_NE(fails(std::vector<uint8_t>(40, 0xab), e.seqs, codec, n), "");
  }
}
