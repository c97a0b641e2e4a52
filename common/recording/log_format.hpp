// The recording's SQLite schema (docs/recording.md), shared by the monitor that writes it
// and the replay tool that reads it.
//
//   match(key, value)      what was recorded: config, seed, start_time, version, idl,
//                          schema_version, ... (keys below)
//   streams(id, topic, type_name, partition, writer, robot_team, robot_number)
//                          one row per (topic, partition, writing participant)
//   sample_blocks(id, stream, first_seq, last_seq, count, min_ns, max_ns, raw_bytes,
//                 codec, seqs, data)   (schema 4)
//                          up to kBlockSamples consecutive samples of one stream compressed
//                          together (sample_block.hpp); seq numbers every sample in the
//                          order the monitor took them, over all streams
//   sample_tail(seq, stream, source_ns, reception_ns, cdr)   (schema 4)
//                          the samples of the blocks not yet full, uncompressed: what a
//                          recording cut by kill -9 holds beyond its blocks; empty after a
//                          clean end
//   sample_data(stream, source_ns, reception_ns, cdr), view samples   (schema 1-3)
//                          one row per sample, cdr uncompressed; read, no longer written
//   losses(topic, partition, writer, cause, first, last, count)   (schema 2)
//                          what the recording lacks, by stream and cause (losses.hpp):
//                          first..last the missing ticks, frames or event seqs when known
//   ground_truth, ball_truth, robot_status, ..., camera_frame   (schema 3)
//                          the samples decoded, one column per field (decoded_tables.hpp),
//                          written at a clean end
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace qs::recording::log_format {

// Bumped on any change a reader of old logs must know about. 2: the losses table and the
// complete, first_tick, last_tick, error keys (a schema 1 log has none of them). 3: the
// decoded tables (decoded_tables.hpp), written at a clean end, and the decoded key; a
// schema 2 log gets them from `replay --decode`. 4: the samples compressed in blocks
// (sample_blocks, sample_tail) instead of one row each (sample_data, samples). 5: the same
// tables, blocks also coded by the codecs kFrames and kPredicted (sample_block.hpp).
inline constexpr int kSchemaVersion = 5;
inline constexpr int kFirstBlockSchema = 4;  // the first schema with sample_blocks
// The layout of the decoded tables (decoded_tables.hpp), the value of the `decoded` key:
// they came with schema 3 and schema 4 left them as they were.
inline constexpr int kDecodedTablesVersion = 3;

// A block closes at this many samples or bytes of CDR, whichever comes first.
inline constexpr size_t kBlockSamples = 256;
inline constexpr size_t kBlockBytes = size_t{256} << 10;  // a seek decodes one block

// The statements that create an empty recording.
const std::string& schema_sql();

// Keys of the match table.
inline constexpr const char* kKeySchemaVersion = "schema_version";
inline constexpr const char* kKeyVersion = "version";       // quadsoccer version
inline constexpr const char* kKeyIdl = "idl";               // IDL text of every topic type
inline constexpr const char* kKeyConfig = "config";         // --match-info text, "" if none
inline constexpr const char* kKeySeed = "seed";             // from the config or the game state
inline constexpr const char* kKeyStartTime = "start_time";  // UTC, ISO 8601
inline constexpr const char* kKeyStartNs = "start_ns";      // ns since the epoch
inline constexpr const char* kKeyEndTime = "end_time";      // written at a clean stop
inline constexpr const char* kKeyEndNs = "end_ns";
inline constexpr const char* kKeyDomain = "domain";             // DDS domain id recorded
inline constexpr const char* kKeyCameraEvery = "camera_every";  // camera decimation N
inline constexpr const char* kKeySamples = "samples";           // rows written, at a clean stop
inline constexpr const char* kKeyDropped =
    "dropped";  // samples lost, every cause (schema 1: queue only)
inline constexpr const char* kKeyComplete =
    "complete";  // "1" after a clean end, "0" while recording
inline constexpr const char* kKeyFirstTick = "first_tick";  // tick range of the recorded samples,
inline constexpr const char* kKeyLastTick = "last_tick";    //   updated with every commit
inline constexpr const char* kKeyError = "error";  // the write error that stopped the recording
// the role names of the teams that play a team library: {"red": [...], "blue": [...]}, every
// role value in order (built-in ones first); absent: no library, or an older recording
inline constexpr const char* kKeyRoleNames = "role_names";
inline constexpr const char* kKeyDecoded =
    "decoded";  // schema version of the decoded tables the log holds; absent: none
inline constexpr const char* kKeyDecodedTables =
    "decoded_tables";  // the decoded tables the log holds, comma separated

// ns since the epoch as "2026-12-13T06:21:08.123Z".
std::string iso_time(int64_t ns);

}  // namespace qs::recording::log_format
