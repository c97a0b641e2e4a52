// Blocks of consecutive samples of one stream, compressed together (schema 4 recordings,
// docs/recording.md): the row format of `sample_blocks.data` and `sample_blocks.seqs`.
//
// Reads and writes memory only. A block holds its samples' sizes and timestamps (deltas,
// as varints) and their CDR bytes, laid out by the codec, all compressed in one zstd frame
// with a checksum. Codecs: kRows (the CDR bytes one sample after the other), kColumns
// (samples of one size: each 32-bit word minus the same word of the sample before, then
// the bytes transposed: byte j of every sample, then byte j + 1; counters become constants
// and fields that change slowly long runs), kPixels (each byte minus the one 2 or 4
// before it in its sample: the left neighbour of the same channel of a YUYV image, so
// camera frames keep only their noise and edges), kFrames (camera frames: the bytes
// before the pixels as they are, the pixels minus the noise their noise_key regenerates
// (common/util/camera_noise.hpp), each byte then minus its LOCO-I median-edge prediction
// from its left, upper and upper-left neighbours of the same channel; the block holds the
// noise tables; a sample that is no frame with a key: kPixels after the frame's header), kPredicted
// (samples of one size: per 32-bit word of the sample the predictor of order 0, 1 or 2 whose
// residuals are smallest in this block, the residuals zigzagged and transposed into byte planes).
// choose_codec() picks one by the sizes and the topic; decode() reads every codec.
// Cost: zstd level 3 compresses about 100-300 MB/s and decompresses 500+ MB/s on one core;
// kPredicted adds three passes over the words, kFrames one noise regeneration per frame
// (about 30 us).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace qs::recording::block {

enum Codec : int { kRows = 1, kColumns = 2, kPixels = 3, kFrames = 4, kPredicted = 5 };

inline constexpr const char* kCameraTopic = "qs_camera_frame";  // the topic kFrames codes

// A block that cannot be decoded: a damaged file, or one written by another program.
class CorruptBlock : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The samples of a block, in the order they were recorded.
struct Samples {
  std::vector<int64_t> seq;           // the recording order over all streams (LoggedSample::rowid)
  std::vector<int64_t> source_ns;     // writer's source timestamps
  std::vector<int64_t> reception_ns;  // when the monitor took them
  std::vector<size_t> offset;         // sample i is bytes[offset[i] .. offset[i + 1])
  std::vector<uint8_t> bytes;         // the CDR of every sample, one after the other

  Samples() { offset.push_back(0); }
  size_t size() const { return seq.size(); }
  void add(int64_t s, int64_t source, int64_t reception, const uint8_t* cdr, size_t n);
  const uint8_t* cdr(size_t i) const { return bytes.data() + offset[i]; }
  size_t cdr_size(size_t i) const { return offset[i + 1] - offset[i]; }
  void clear();
};

// kPredicted for samples of one size up to 4 KB; for samples of 16 KB or more kFrames on
// the camera topic, else kPixels; else kRows.
Codec choose_codec(const Samples& s, const std::string& topic = "");

struct Encoded {
  Codec codec = kRows;
  std::vector<uint8_t> data;  // the zstd frame (sample_blocks.data)
  std::vector<uint8_t> seqs;  // the sequence numbers, varint deltas (sample_blocks.seqs)
};
Encoded encode(const Samples& s, Codec codec, int level = 3);
// The codec choose_codec() names, but for samples of one size the smaller of kPredicted
// and kColumns (each wins on some data: kColumns when every byte carries its own noise).
Encoded encode_smallest(const Samples& s, const std::string& topic, int level = 3);

// Decodes a block of `count` samples; throws CorruptBlock saying what is wrong.
Samples decode(int codec, const uint8_t* data, size_t size, const uint8_t* seqs, size_t seqs_size,
               size_t count);
// The sequence numbers alone (no decompression).
std::vector<int64_t> decode_seqs(const uint8_t* seqs, size_t size, size_t count);

}  // namespace qs::recording::block
