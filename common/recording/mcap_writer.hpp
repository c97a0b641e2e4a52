// A writer of MCAP files (the container format Foxglove, PlotJuggler and the mcap CLI read),
// written from the published format specification: magic, header, schema and channel
// records in the data section, messages in uncompressed chunks each followed by its message
// indexes, data end with the data section's CRC32, then the summary (schemas, channels,
// statistics, chunk indexes), summary offsets, footer with the summary's CRC32 and the
// closing magic. Every CRC is computed, so a reader that checks them checks this writer.
//
// Reads: nothing. Writes: the file at `path`, sequentially (no seeking back).
// Cost: one copy of each message into the open chunk (1 MiB by default), then one write.
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace qs::recording {

class McapWriter {
 public:
  // Creates (replaces) the file and writes the magic and the header. Throws
  // std::runtime_error naming the path when it cannot be written.
  McapWriter(const std::string& path, const std::string& profile, const std::string& library,
             size_t chunk_bytes = size_t{1} << 20);
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids from 1, in call order.
  uint16_t add_schema(const std::string& name, const std::string& encoding,
                      const std::string& data);
  uint16_t add_channel(uint16_t schema_id, const std::string& topic,
                       const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata);
  // log_time and publish_time in ns; the channel's sequence counts from 1.
  void add_message(uint16_t channel_id, uint64_t log_time, uint64_t publish_time,
                   const uint8_t* data, size_t size);
  // Writes the last chunk, the summary and the footer; throws std::runtime_error when the
  // file could not be written completely.
  void finish();

  uint64_t messages() const { return message_count_; }
  uint64_t chunks() const { return chunk_indexes_.size(); }

 private:
  struct ChunkIndex {
    uint64_t start_time, end_time, offset, length, index_length, records_size;
    std::map<uint16_t, uint64_t> index_offsets;
  };
  struct Channel {
    uint16_t schema_id;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
    uint32_t sequence = 0;
    uint64_t count = 0;
  };
  std::string schema_record(uint16_t id) const;
  std::string channel_record(uint16_t id) const;
  void write(const std::string& bytes, bool data_section = true);
  void flush_chunk();

  std::string path_;
  std::ofstream out_;
  size_t chunk_bytes_;
  uint64_t position_ = 0;
  uint32_t data_crc_ = 0xFFFFFFFFu;   // running CRC32 of the data section
  std::vector<std::string> schemas_;  // the records, by id - 1
  std::vector<Channel> channels_;
  // the open chunk: its records, its time range and per channel (log time, offset) entries
  std::string chunk_;
  uint64_t chunk_start_ = UINT64_MAX, chunk_end_ = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;
  std::vector<ChunkIndex> chunk_indexes_;
  uint64_t message_count_ = 0, start_time_ = UINT64_MAX, end_time_ = 0;
  bool finished_ = false;
};

// CRC32 (IEEE 802.3, as zlib and the MCAP format use): crc32_update(0xFFFFFFFF, ...) over
// the bytes, then xor 0xFFFFFFFF.
uint32_t crc32_update(uint32_t crc, const void* data, size_t size);

}  // namespace qs::recording
