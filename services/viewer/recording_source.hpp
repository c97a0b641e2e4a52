// A recording opened for viewing: an index built once at open, then the state of any tick
// answered from it by reading and decoding only the rows that tick needs.
//
// Reads:  a recording (common/recording/log_format.hpp), read-only.
// Index:  per tick the rowid of its ground truth; the game states, each robot's statuses and
//         recorded camera frames as (tick, rowid) sorted by tick; each robot's vision reports
//         by frame number; every referee event decoded (they are few). Built in one pass over
//         the rows of those topics at open (body sensors and commands, most of a recording,
//         are never read); a 10-minute match opens in about a second (docs/viewer.md).
// Answers: state_at(tick) decodes one ground truth, one game state and one status per
//         robot (about 1 ms); camera_at decodes one frame and encodes it as PNG.
// Thread safety: const methods may run concurrently (each opens its own statements on a
//         connection of its own per call site; SQLite's serialized mode).
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "common/dds/cdr.hpp"
#include "common/recording/log_reader.hpp"
#include "services/viewer/match_context.hpp"
#include "services/viewer/view_json.hpp"

namespace qs::viewer {

struct TickRow {
  int64_t tick = 0;
  int64_t rowid = 0;
  bool operator<(const TickRow& o) const { return tick < o.tick; }
};

class RecordingSource {
 public:
  // Throws recording::LogError (or std::runtime_error) naming the file when it cannot be
  // read or holds no ground truth.
  explicit RecordingSource(const std::string& path);
  // The match's rule and role names and tick (from config_text(), see match_context.hpp;
  // role names the recording holds replace those of the context).
  void set_context(const MatchContext& context);

  int64_t first_tick() const { return first_tick_; }
  int64_t last_tick() const { return last_tick_; }
  double open_seconds() const { return open_s_; }
  // The match description recorded with it ("" if none).
  const std::string& config_text() const { return config_; }
  // {first_tick, last_tick, ticks, seed, events[] (every referee event)}.
  json info() const;
  // The state at `tick` (clamped to the recording): truth, game, robots' statuses, the
  // latest referee events, and with `trail_s` > 0 the last trail_s seconds of every robot's
  // and the ball's path (one point per 0.1 s).
  json state_at(int64_t tick, double trail_s) const;
  // The latest recorded camera frame of `robot` ("red/1") taken at or before `tick`, with
  // the vision report of that frame: {robot, frame, tick, width, height, png (base64),
  // objects[]}; null if the robot has none.
  json camera_at(const std::string& robot, int64_t tick) const;
  // The first tick after `tick` with a referee event of `kind` ("goal", "ball_touched",
  // "robot_fallen"); nothing if there is none.
  std::optional<int64_t> next_event(const std::string& kind, int64_t tick) const;

 private:
  void index_sample(const recording::LoggedSample& s, const std::string& topic);
  template <class T>
  bool decode_row(int64_t rowid, dds::Decoded<T>& out) const;
  json trail(int64_t tick, double seconds) const;
  // The robot's latest belief at or before the tick into its status JSON (none: unchanged).
  void add_belief_at(json& status, const std::string& robot, int64_t tick) const;

  recording::LogReader log_;
  MatchContext context_;  // the rule and role names
  std::map<int64_t, std::string> stream_topic_;
  std::string config_;
  double tick_s_ = 0.01;
  double open_s_ = 0;
  int64_t first_tick_ = 0, last_tick_ = -1;
  std::vector<int64_t> truth_rows_;  // by tick - first_tick_; 0 where none was recorded
  std::vector<TickRow> games_;
  std::map<std::string, std::vector<TickRow>> statuses_, beliefs_, cameras_;
  std::map<std::string, std::map<uint32_t, int64_t>> vision_by_frame_;
  std::vector<json> events_;                                // by seq order
  std::vector<std::pair<int64_t, int64_t>> truth_pending_;  // (tick, rowid) while indexing
  mutable std::mutex db_mutex_;                             // one connection, one reader at a time
};

}  // namespace qs::viewer
