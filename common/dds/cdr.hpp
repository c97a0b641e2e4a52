// Typed decoding and encoding of serialized samples without a DDS participant, for tools
// that analyse recordings (services/monitor) and for tests that build them.
//
// Reads:  the bytes a RawReader recorded: the 4-byte encapsulation header (CDR or CDR2,
//         either byte order), then the sample of an @final type.
// Writes: the C struct idlc generated for the type, filled by Cyclone's own op-code
//         interpreter for that type (the code a DataReader runs), after the bytes were
//         checked and byte-swapped by dds_stream_normalize_data, so that truncated or
//         corrupt bytes are refused with a reason and never read out of bounds.
// Memory: a Decoded<T> owns what decoding allocated (sequences, strings) and frees it.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "common/dds/types.hpp"

namespace qs::dds {

// Decodes `size` bytes into `sample` (zeroed by the caller) of the type `desc` describes.
// Returns false and sets *why when the bytes are no valid sample of that type; `sample`
// then holds nothing to free.
bool cdr_decode(const dds_topic_descriptor_t* desc, const uint8_t* cdr, size_t size, void* sample,
                std::string* why);
// Frees what cdr_decode allocated inside `sample` (not the sample itself).
void cdr_free(const dds_topic_descriptor_t* desc, void* sample);
// The little-endian XCDR1 encoding of `sample` with its encapsulation header, as a
// writer of our @final types sends it.
std::vector<uint8_t> cdr_encode(const dds_topic_descriptor_t* desc, const void* sample);

template <class T>
class Decoded {
 public:
  Decoded() { std::memset(&value_, 0, sizeof value_); }
  ~Decoded() { reset(); }
  Decoded(const Decoded&) = delete;
  Decoded& operator=(const Decoded&) = delete;

  // Replaces the held sample by the decoding of the bytes; false (and *why) if invalid.
  bool decode(const uint8_t* cdr, size_t size, std::string* why = nullptr) {
    reset();
    std::string reason;
    full_ = cdr_decode(TypeTraits<T>::descriptor(), cdr, size, &value_, &reason);
    if (!full_ && why) *why = reason;
    return full_;
  }
  const T& operator*() const { return value_; }
  const T* operator->() const { return &value_; }

 private:
  void reset() {
    if (full_) cdr_free(TypeTraits<T>::descriptor(), &value_);
    std::memset(&value_, 0, sizeof value_);
    full_ = false;
  }
  T value_;
  bool full_ = false;
};

template <class T>
std::vector<uint8_t> cdr_encode(const T& sample) {
  return cdr_encode(TypeTraits<T>::descriptor(), &sample);
}

}  // namespace qs::dds
