#include "services/robot/vision/classify.hpp"

#include "common/util/check.hpp"
#include "services/robot/vision/simd.hpp"

#if QS_VISION_X86
#include <immintrin.h>
#endif

namespace qs::vision {

namespace {

void add_nibble_tests(const ChannelRange& r, uint8_t bit, NibbleTables& n) {
  // a range that matches nothing keeps no bit anywhere
  if (r.min > r.max || r.max < 0 || r.min > 255) return;
  const int lo = r.min < 0 ? 0 : r.min;
  const int hi = r.max > 255 ? 255 : r.max;
  for (int i = 0; i < 16; ++i) {
    const auto k = static_cast<size_t>(i);
    if (i > lo >> 4) n.above_min_hi[k] |= bit;
    if (i == lo >> 4) n.at_min_hi[k] |= bit;
    if (i >= (lo & 15)) n.min_lo[k] |= bit;
    if (i < hi >> 4) n.below_max_hi[k] |= bit;
    if (i == hi >> 4) n.at_max_hi[k] |= bit;
    if (i <= (hi & 15)) n.max_lo[k] |= bit;
  }
}

}  // namespace

ColourTable make_colour_table(const ColourTemplates& templates) {
  ColourTable t;
  for (int c = 0; c < kColours; ++c) {
    const ColourTemplate& k = templates[static_cast<size_t>(c)];
    const uint8_t bit = static_cast<uint8_t>(1u << c);
    for (int i = 0; i < 256; ++i) {
      const auto n = static_cast<size_t>(i);
      if (k.y.contains(i)) t.y[n] |= bit;
      if (k.u.contains(i)) t.u[n] |= bit;
      if (k.v.contains(i)) t.v[n] |= bit;
    }
    add_nibble_tests(k.y, bit, t.ny);
    add_nibble_tests(k.u, bit, t.nu);
    add_nibble_tests(k.v, bit, t.nv);
  }
  return t;
}

namespace {

// GCC's vectoriser turns the table look-ups into slow lane inserts; plain scalar code is
// twice as fast here
#if defined(__GNUC__) && !defined(__clang__)
#define QS_NO_VECTORIZE __attribute__((optimize("no-tree-vectorize")))
#else
#define QS_NO_VECTORIZE
#endif

QS_NO_VECTORIZE void classify_yuyv_row(const uint8_t* __restrict in, int width,
                                       const ColourTable& t, uint8_t* __restrict out) {
  const uint8_t* ty = t.y.data();
  const uint8_t* tu = t.u.data();
  const uint8_t* tv = t.v.data();
  for (int x = 0; x < width; x += 2, in += 4) {
    const uint8_t uv = tu[in[1]] & tv[in[3]];
    out[x] = ty[in[0]] & uv;
    out[x + 1] = ty[in[2]] & uv;
  }
}

QS_NO_VECTORIZE void classify_yuv444_row(const uint8_t* __restrict in, int width,
                                         const ColourTable& t, uint8_t* __restrict out) {
  const uint8_t* ty = t.y.data();
  const uint8_t* tu = t.u.data();
  const uint8_t* tv = t.v.data();
  for (int x = 0; x < width; ++x, in += 3) out[x] = ty[in[0]] & tu[in[1]] & tv[in[2]];
}

#if QS_VISION_X86

struct Nibbles256 {
  __m256i g, e, lge, s, f, lle;
};

QS_TARGET_AVX2 inline __m256i both_lanes(const std::array<uint8_t, 16>& a) {
  return _mm256_broadcastsi128_si256(_mm_load_si128(reinterpret_cast<const __m128i*>(a.data())));
}

QS_TARGET_AVX2 inline Nibbles256 load_nibbles(const NibbleTables& n) {
  return {both_lanes(n.above_min_hi), both_lanes(n.at_min_hi), both_lanes(n.min_lo),
          both_lanes(n.below_max_hi), both_lanes(n.at_max_hi), both_lanes(n.max_lo)};
}

QS_TARGET_AVX2 inline __m256i nibble_mask(const Nibbles256& t, __m256i hi, __m256i lo) {
  const __m256i ge = _mm256_or_si256(
      _mm256_shuffle_epi8(t.g, hi),
      _mm256_and_si256(_mm256_shuffle_epi8(t.e, hi), _mm256_shuffle_epi8(t.lge, lo)));
  const __m256i le = _mm256_or_si256(
      _mm256_shuffle_epi8(t.s, hi),
      _mm256_and_si256(_mm256_shuffle_epi8(t.f, hi), _mm256_shuffle_epi8(t.lle, lo)));
  return _mm256_and_si256(ge, le);
}

// 32 pixels (64 bytes) per step; the rest of the row goes the scalar way.
QS_TARGET_AVX2 void classify_yuyv_row_avx2(const uint8_t* in, int width, const ColourTable& t,
                                           uint8_t* out) {
  const Nibbles256 ny = load_nibbles(t.ny), nu = load_nibbles(t.nu), nv = load_nibbles(t.nv);
  const __m256i low4 = _mm256_set1_epi8(0x0F);
  // per 16-byte lane (8 pixels): Y0..Y7 to bytes 0-7, the 4 U to 8-11, the 4 V to 12-15
  const __m256i split = _mm256_setr_epi8(0, 2, 4, 6, 8, 10, 12, 14, 1, 5, 9, 13, 3, 7, 11, 15,  //
                                         0, 2, 4, 6, 8, 10, 12, 14, 1, 5, 9, 13, 3, 7, 11, 15);
  // a pair's U & V mask to both of its pixels
  const __m256i pairs = _mm256_setr_epi8(0, 0, 1, 1, 2, 2, 3, 3, 8, 8, 9, 9, 10, 10, 11, 11,  //
                                         0, 0, 1, 1, 2, 2, 3, 3, 8, 8, 9, 9, 10, 10, 11, 11);
  int x = 0;
  for (; x + 32 <= width; x += 32) {
    const __m256i a = _mm256_shuffle_epi8(
        _mm256_loadu_si256(reinterpret_cast<const __m256i*>(in + 2 * x)), split);
    const __m256i b = _mm256_shuffle_epi8(
        _mm256_loadu_si256(reinterpret_cast<const __m256i*>(in + 2 * x + 32)), split);
    // lanes: y = [px 0-7, 16-23 | 8-15, 24-31]; uv = [U V of pairs 0-3, U V 8-11 | 4-7, 12-15]
    const __m256i y = _mm256_unpacklo_epi64(a, b);
    const __m256i uv = _mm256_unpackhi_epi64(a, b);
    const __m256i my =
        nibble_mask(ny, _mm256_and_si256(_mm256_srli_epi16(y, 4), low4), _mm256_and_si256(y, low4));
    const __m256i uv_hi = _mm256_and_si256(_mm256_srli_epi16(uv, 4), low4);
    const __m256i uv_lo = _mm256_and_si256(uv, low4);
    const __m256i mu = nibble_mask(nu, uv_hi, uv_lo);
    const __m256i mv = nibble_mask(nv, uv_hi, uv_lo);
    // V sits four bytes after its U in each 8-byte group
    const __m256i muv = _mm256_and_si256(mu, _mm256_srli_epi64(mv, 32));
    const __m256i cls = _mm256_and_si256(my, _mm256_shuffle_epi8(muv, pairs));
    // back to pixel order 0-7, 8-15, 16-23, 24-31
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + x), _mm256_permute4x64_epi64(cls, 0xD8));
  }
  if (x < width) classify_yuyv_row(in + 2 * x, width - x, t, out + x);
}

#endif

}  // namespace

void classify(const ImageView& image, const ColourTable& table, ClassImage& out) {
  QS_CHECK(image_problem(image) == nullptr);
  QS_CHECK(out.width() == image.width && out.height() == image.height);
  const size_t stride = image.row_stride();
  [[maybe_unused]] const bool avx2 = avx2_enabled();
  for (int y = 0; y < image.height; ++y) {
    const uint8_t* in = image.data + stride * static_cast<size_t>(y);
    if (image.layout == PixelLayout::kYuyv) {
#if QS_VISION_X86
      if (avx2) {
        classify_yuyv_row_avx2(in, image.width, table, out.row(y));
        continue;
      }
#endif
      classify_yuyv_row(in, image.width, table, out.row(y));
    } else {
      classify_yuv444_row(in, image.width, table, out.row(y));
    }
  }
}

}  // namespace qs::vision
