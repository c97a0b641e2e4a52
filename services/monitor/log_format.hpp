// The recording's SQLite schema (docs/recording.md), shared by the monitor that writes it
// and the replay tool that reads it.
//
//   match(key, value)      what was recorded: config, seed, start_time, version, idl,
//                          schema_version, ... (keys below)
//   streams(id, topic, type_name, partition, writer, robot_team, robot_number)
//                          one row per (topic, partition, writing participant)
//   sample_data(stream, source_ns, reception_ns, cdr)
//                          one row per recorded sample, in the order the monitor took
//                          them (rowid); cdr is the serialized sample with its 4-byte
//                          encapsulation header
//   samples                view joining both: one row per sample with every column
#pragma once

#include <string>

namespace qs::monitor::log_format {

// Bumped on any change a reader of old logs must know about.
inline constexpr int kSchemaVersion = 1;

// The statements that create an empty recording.
const std::string& schema_sql();

// Keys of the match table.
inline constexpr const char* kKeySchemaVersion = "schema_version";
inline constexpr const char* kKeyVersion = "version";          // quadsoccer version
inline constexpr const char* kKeyIdl = "idl";                  // IDL text of every topic type
inline constexpr const char* kKeyConfig = "config";            // --match-info text, "" if none
inline constexpr const char* kKeySeed = "seed";                // from the config or the game state
inline constexpr const char* kKeyStartTime = "start_time";     // UTC, ISO 8601
inline constexpr const char* kKeyStartNs = "start_ns";         // ns since the epoch
inline constexpr const char* kKeyEndTime = "end_time";         // written at a clean stop
inline constexpr const char* kKeyEndNs = "end_ns";
inline constexpr const char* kKeyDomain = "domain";            // DDS domain id recorded
inline constexpr const char* kKeyCameraEvery = "camera_every"; // camera decimation N
inline constexpr const char* kKeySamples = "samples";          // rows written, at a clean stop
inline constexpr const char* kKeyDropped = "dropped";          // samples lost to a full queue

// ns since the epoch as "2026-12-13T06:21:08.123Z".
std::string iso_time(int64_t ns);

}  // namespace qs::monitor::log_format
