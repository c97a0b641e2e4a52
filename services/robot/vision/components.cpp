#include "services/robot/vision/components.hpp"

#include <algorithm>
#include <bit>
#include <utility>

#include "common/util/check.hpp"
#include "services/robot/vision/simd.hpp"

#if QS_VISION_X86
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace qs::vision {

void BitPlanes::ensure(int width, int height) {
  const int words = (width + 63) / 64;
  if (width == width_ && height == height_ && !bits_.empty()) return;
  width_ = width;
  height_ = height;
  words_ = words;
  bits_.assign(
      static_cast<size_t>(kColours) * static_cast<size_t>(height) * static_cast<size_t>(words), 0);
  occupied_.assign(static_cast<size_t>(kColours) * occupied_words(), 0);
}

void BitPlanes::clear() {
  std::fill(bits_.begin(), bits_.end(), 0);
  std::fill(occupied_.begin(), occupied_.end(), 0);
}

namespace {

// Stores one 64-pixel word of every plane and notes which planes the row touches.
[[gnu::always_inline]] inline void store_word(const uint64_t (&acc)[kColours], int n, uint64_t* dst,
                                              size_t plane_stride, uint64_t (&any)[kColours]) {
  const uint64_t mask = n == 64 ? ~uint64_t{0} : (uint64_t{1} << n) - 1;
  for (int b = 0; b < kColours; ++b) {
    const uint64_t v = acc[b] & mask;
    dst[static_cast<size_t>(b) * plane_stride] = v;
    any[b] |= v;
  }
}

[[gnu::always_inline]] inline void note_row(const uint64_t (&any)[kColours], int y,
                                            BitPlanes& out) {
  uint64_t* occ = out.occupied(0);
  const size_t n = out.occupied_words();
  for (int b = 0; b < kColours; ++b)
    occ[static_cast<size_t>(b) * n + static_cast<size_t>(y >> 6)] |=
        static_cast<uint64_t>(any[b] != 0) << (y & 63);
}

// Plane bits of one row: bit 7 of each byte is what movemask collects, and doubling the
// bytes brings the next lower bit up. A read may pass the row's end (ClassImage allows
// that); those bits are masked off.
void planes_row(const uint8_t* p, int w, int y, BitPlanes& out) {
  uint64_t any[kColours] = {};
  uint64_t* dst = out.row(0, y);
  const size_t ps = out.plane_stride();
  for (int wi = 0; wi < out.words_per_row(); ++wi) {
    const int x0 = wi * 64;
    const int n = std::min(64, w - x0);  // pixels in this word
    uint64_t acc[kColours] = {};
#if defined(__SSE2__)
    for (int c = 0; c < n; c += 16) {
      __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + x0 + c));
      if (_mm_movemask_epi8(_mm_cmpeq_epi8(v, _mm_setzero_si128())) == 0xFFFF)
        continue;  // no colour (carpet, room)
      for (int b = kColours - 1; b >= 0; --b) {
        acc[b] |= static_cast<uint64_t>(static_cast<uint16_t>(_mm_movemask_epi8(v))) << c;
        v = _mm_add_epi8(v, v);
      }
    }
#else
    for (int c = 0; c < n; ++c) {
      const unsigned byte = p[x0 + c];
      for (int b = 0; b < kColours; ++b) acc[b] |= static_cast<uint64_t>((byte >> b) & 1u) << c;
    }
#endif
    store_word(acc, n, dst + wi, ps, any);
  }
  note_row(any, y, out);
}

#if QS_VISION_X86
QS_TARGET_AVX2 void planes_row_avx2(const uint8_t* p, int w, int y, BitPlanes& out) {
  uint64_t any[kColours] = {};
  uint64_t* dst = out.row(0, y);
  const size_t ps = out.plane_stride();
  for (int wi = 0; wi < out.words_per_row(); ++wi) {
    const int x0 = wi * 64;
    const int n = std::min(64, w - x0);
    const uint64_t mask = n == 64 ? ~uint64_t{0} : (uint64_t{1} << n) - 1;
    // the second half may lie past the row's end: read it only if some pixel is there
    __m256i v0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + x0));
    __m256i v1 = n > 32 ? _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + x0 + 32))
                        : _mm256_setzero_si256();
    const __m256i v01 = _mm256_or_si256(v0, v1);
    if (_mm256_testz_si256(v01, v01)) {  // no colour (carpet, room)
      for (int b = 0; b < kColours; ++b)
        dst[static_cast<size_t>(b) * ps + static_cast<size_t>(wi)] = 0;
      continue;
    }
    for (int b = kColours - 1; b >= 0; --b) {
      const uint64_t m =
          (static_cast<uint64_t>(static_cast<uint32_t>(_mm256_movemask_epi8(v0))) |
           static_cast<uint64_t>(static_cast<uint32_t>(_mm256_movemask_epi8(v1))) << 32) &
          mask;
      dst[static_cast<size_t>(b) * ps + static_cast<size_t>(wi)] = m;
      any[b] |= m;
      v0 = _mm256_add_epi8(v0, v0);
      v1 = _mm256_add_epi8(v1, v1);
    }
  }
  note_row(any, y, out);
}
#endif

}  // namespace

void to_bit_planes(const ClassImage& classes, BitPlanes& out) {
  const int w = classes.width();
  out.ensure(w, classes.height());
  for (int b = 0; b < kColours; ++b) std::fill_n(out.occupied(b), out.occupied_words(), 0);
#if QS_VISION_X86
  if (avx2_enabled()) {
    for (int y = 0; y < classes.height(); ++y) planes_row_avx2(classes.row(y), w, y, out);
    return;
  }
#endif
  for (int y = 0; y < classes.height(); ++y) planes_row(classes.row(y), w, y, out);
}

void ComponentLabeller::reserve(int width, int height) {
  if (width <= width_ && height <= height_ && !parent_.empty()) return;
  width_ = std::max(width, width_);
  height_ = std::max(height, height_);
  const size_t runs_per_row = static_cast<size_t>(width_ + 1) / 2;  // alternating pixels
  for (auto& r : runs_) r.resize(runs_per_row + 1);
  parent_.resize(runs_per_row * static_cast<size_t>(height_));
  sums_.resize(parent_.size());
}

int ComponentLabeller::extract_runs(const uint64_t* words, int n_words, Run* runs) const {
  // a run starts at a set bit whose left neighbour is clear and ends at a set bit whose right
  // neighbour is clear; starts and ends come out in order, so the k-th of each pair up
  int n_starts = 0;
  int n_ends = 0;
  uint64_t carry = 0;  // the last bit of the previous word
  for (int i = 0; i < n_words; ++i) {
    const uint64_t w = words[i];
    if (w == 0) {
      carry = 0;
      continue;
    }
    const uint64_t next = i + 1 < n_words ? (words[i + 1] & 1u) : 0;
    uint64_t starts = w & ~((w << 1) | carry);
    uint64_t ends = w & ~((w >> 1) | (next << 63));
    carry = w >> 63;
    const int base = i * 64;
    for (; starts; starts &= starts - 1)
      runs[n_starts++].start = static_cast<uint16_t>(base + std::countr_zero(starts));
    for (; ends; ends &= ends - 1)
      runs[n_ends++].end = static_cast<uint16_t>(base + std::countr_zero(ends));
  }
  return n_starts;
}

uint32_t ComponentLabeller::find(uint32_t l) {
  while (parent_[l] != l) {
    parent_[l] = parent_[parent_[l]];  // path halving
    l = parent_[l];
  }
  return l;
}

uint32_t ComponentLabeller::label(const BitPlanes& planes, int plane, uint32_t min_area,
                                  std::vector<Component>& out) {
  QS_CHECK(plane >= 0 && plane < kColours);
  constexpr uint32_t kNone = ~uint32_t{0};
  reserve(planes.width(), planes.height());
  Run* prev = runs_[0].data();
  Run* cur = runs_[1].data();
  int n_prev = 0;
  uint32_t n_labels = 0;
  // only the rows that hold pixels; a row after an empty one has nothing above it
  const uint64_t* occupied = planes.occupied(plane);
  int last_y = -2;
  for (size_t oi = 0; oi < planes.occupied_words(); ++oi) {
    for (uint64_t rows = occupied[oi]; rows; rows &= rows - 1) {
      const int y = static_cast<int>(oi * 64) + std::countr_zero(rows);
      if (y != last_y + 1) n_prev = 0;
      last_y = y;
      const int n_cur = extract_runs(planes.row(plane, y), planes.words_per_row(), cur);
      int j = 0;  // first run above that may touch the current run
      for (int i = 0; i < n_cur; ++i) {
        Run& r = cur[i];
        const int s = r.start;
        const int e = r.end;
        while (j < n_prev && prev[j].end + 1 < s) ++j;
        // join every run above that touches [s - 1, e + 1]; the oldest label is the root
        uint32_t root = kNone;
        for (int k = j; k < n_prev && prev[k].start <= e + 1; ++k) {
          uint32_t q = find(prev[k].label);
          if (root == kNone) {
            root = q;
          } else if (q != root) {
            if (q < root) std::swap(q, root);
            parent_[q] = root;
            Sums& a = sums_[root];
            const Sums& b = sums_[q];
            a.sx += b.sx;
            a.sy += b.sy;
            a.area += b.area;
            a.x0 = std::min(a.x0, b.x0);
            a.y0 = std::min(a.y0, b.y0);
            a.x1 = std::max(a.x1, b.x1);
            a.y1 = std::max(a.y1, b.y1);
          }
        }
        // add the run; (s + e) * len is even, so the x sum stays exact in integers
        const auto len = static_cast<uint32_t>(e - s + 1);
        const uint64_t sx = static_cast<uint64_t>(s + e) * len / 2;
        const uint64_t sy = static_cast<uint64_t>(y) * len;
        if (root == kNone) {
          root = n_labels++;
          parent_[root] = root;
          sums_[root] = Sums{sx,
                             sy,
                             len,
                             static_cast<uint16_t>(s),
                             static_cast<uint16_t>(y),
                             static_cast<uint16_t>(e),
                             static_cast<uint16_t>(y)};
        } else {
          Sums& a = sums_[root];
          a.sx += sx;
          a.sy += sy;
          a.area += len;
          a.x0 = std::min(a.x0, static_cast<uint16_t>(s));
          a.x1 = std::max(a.x1, static_cast<uint16_t>(e));
          a.y1 = static_cast<uint16_t>(y);
        }
        r.label = root;
      }
      std::swap(prev, cur);
      n_prev = n_cur;
    }
  }
  // the roots, oldest first, are the components in raster order of their first pixel
  uint32_t found = 0;
  for (uint32_t l = 0; l < n_labels; ++l) {
    if (parent_[l] != l) continue;
    ++found;
    const Sums& a = sums_[l];
    if (a.area < min_area) continue;
    Component c;
    c.colour = static_cast<Colour>(plane);
    c.area = a.area;
    c.cx = static_cast<double>(a.sx) / a.area;
    c.cy = static_cast<double>(a.sy) / a.area;
    c.bbox = {a.x0, a.y0, a.x1, a.y1};
    out.push_back(c);
  }
  return found;
}

}  // namespace qs::vision
