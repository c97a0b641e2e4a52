// The recording decoded into plain tables: every sample of sample_data becomes rows with one
// column per field, units in the column names (x_m, yaw_rad, age_s, latency_us), enums by
// name (role "kicker", kind "ball_touched"), and the tick and the robot (team, number) on
// every row that has them, so a plain SQL query, pandas or a CSV reader needs no CDR
// decoder (schema: docs/recording.md). Raw sample_data stays the ground truth; the tables
// are derived from it and can be made again at any time.
//
// Reads: a recording (LogReader), every sample once, in recording order.
// Writes: rows to a RowSink: the tables inside the recording file (write_decoded_tables,
// what the monitor does at a clean end and `replay --decode LOG` for older logs) or CSV
// files (log_export.hpp).
// Cost: one decode per sample, about 1 s for the default 20 s match (docs/recording.md).
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "common/recording/log_reader.hpp"

namespace qs::recording {

// One value of a row: NULL, an integer, a real (float fields kept as float, so that their
// text is the shortest that reads back the same float) or a text.
using Cell = std::variant<std::monostate, int64_t, double, float, std::string>;

enum class ColumnType { kInteger, kReal, kText };
const char* sql_type(ColumnType t);  // "INTEGER", "REAL", "TEXT"

struct Column {
  std::string name;  // "x_m"
  ColumnType type;
};

struct DecodedTable {
  std::string name;   // "ground_truth"
  std::string topic;  // the topic its rows come from
  std::string doc;    // one line: what a row is
  std::vector<Column> columns;
  // written into the recording (write_decoded_tables); false: CSV export only (the 100 Hz
  // per-robot streams and the camera frames' numbers, which would double the tables' size)
  bool in_log = true;
  // written by the monitor at its clean end too; false: only by `replay --decode` (the
  // tables of the 100 Hz and per-frame streams, which would take most of the file)
  bool at_end = true;
};

// Which tables: every one (CSV), those kept in the log (`replay --decode`), or those the
// monitor writes at its clean end.
enum class TableSet { kAll, kInLog, kAtEnd };
bool in_set(const DecodedTable& t, TableSet set);

// Every decoded table, in a fixed order (a RowSink's table index is an index into this).
const std::vector<DecodedTable>& decoded_tables();

class RowSink {
 public:
  virtual ~RowSink() = default;
  // One row of decoded_tables()[table], cells in column order.
  virtual void row(size_t table, const std::vector<Cell>& cells) = 0;
};

struct DecodeCounts {
  std::vector<uint64_t> rows;  // per table, as decoded_tables()
  uint64_t samples = 0;        // samples visited
  uint64_t undecodable = 0;    // samples of a known topic whose CDR did not decode
};

// Decodes the samples of `log`, in recording order, into rows of `sink`: of the tables of
// `set` (the topics of no such table are not read at all).
DecodeCounts decode_samples(const LogReader& log, RowSink& sink, TableSet set = TableSet::kAll);

// Writes the decoded tables of `set` (kInLog or kAtEnd) into the recording at `path` (an
// earlier set is replaced; the other tables are dropped), in one transaction, and sets the
// match key "decoded" to the schema of the tables and "decoded_tables" to their names.
// Throws LogError naming the path (no such recording, read-only file, disk full).
DecodeCounts write_decoded_tables(const std::string& path, TableSet set = TableSet::kInLog);

// The text of a cell as CSV and the CLI show it: "" for NULL, integers in decimal, reals in
// the shortest form that reads back exactly.
std::string cell_text(const Cell& c);

}  // namespace qs::recording
