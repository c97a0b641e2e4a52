// Two recordings compared tick by tick (replay --diff), and a recording's hash trail
// (replay --trail): does a rerun of a seed give the same game, and where does it part?
//
// Reads:   each recording's qs_joint_command, qs_ground_truth, qs_game_state and
//          qs_referee_event rows (nothing else), through LogReader, both files at once on
//          two threads.
// Compares per tick: every robot's joint command (the last one recorded for that robot
//          and tick), the ground truth (the ball and every robot trunk), its world_hash
//          (the hash trail), the game state whose tick it is (real_time_factor left out:
//          it is measured on the wall clock) and the referee events of that tick. The
//          tick and key of a sample are read at their place in the encoding, the samples
//          compared by a 64-bit FNV-1a fingerprint of their bytes, and only the first
//          differing sample of each kind is read again and decoded to name what differs.
// Gaps:    a sample one recording holds and the other lacks in the ticks both span (a
//          recorder gap, or a sample never sent), and referee event numbers missing in
//          one recording (the simulator numbers them without a hole), are reported as gaps, never
//          as a difference or as equality. Ticks only one recording spans (one is longer) are
//          named, not compared.
// Cost:    memory about 32 bytes per compared sample (16 MB for a 10-minute 3 v 3
//          recording); time bounded by reading the rows (see docs/recording.md).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "common/recording/log_reader.hpp"

namespace qs::recording {

// One thing that differs at one tick.
struct DiffFinding {
  std::string kind;  // "command", "body", "hash", "game_state", "events"
  uint32_t tick = 0;
  std::string subject;       // "red/1" (command), "ball" / "blue/2" (body), "" otherwise
  std::string field;         // "leg_target[3]", "position", "phase", ...; "" for hash and events
  std::string a, b;          // the values in each recording, as text
  double distance_m = -1;    // body: how far apart the two positions are (m), else -1
  int fields_differing = 0;  // command: how many of its fields differ
};

// Samples one recording holds and the other lacks, for consecutive ticks.
struct DiffGap {
  std::string topic;             // "qs_joint_command"
  std::string series;            // "red/1" for commands, "" for the simulator's topics
  char only_in = 'a';            // 'a' or 'b': which recording holds them
  uint32_t first = 0, last = 0;  // tick range (events: the ticks of the events around the hole)
  uint64_t count = 0;            // samples (ticks; events: missing event numbers)
};

struct LogDiff {
  enum class Result { kIdentical, kDifferent, kIncomplete };
  Result result = Result::kIdentical;
  uint32_t a_first = 0, a_last = 0, b_first = 0, b_last = 0;  // ticks each recording spans
  uint32_t first = 0, last = 0;                               // the common range, compared
  uint64_t ticks = 0;                                         // ticks in the common range (0: none)
  uint64_t commands = 0, truths = 0, game_states = 0, events = 0;  // samples compared (pairs)
  std::optional<uint32_t> first_difference;  // the earliest tick of any finding
  std::vector<DiffFinding> findings;         // the first difference of each kind, by tick
  std::vector<DiffGap> gaps;
  uint64_t gap_samples = 0;  // samples in all gaps
  uint64_t undecodable = 0;  // samples that were no valid instance of their type
};

// Throws LogError naming the file when a recording holds none of the compared topics.
LogDiff diff_logs(const LogReader& a, const LogReader& b);

// A line per finding for people; `a_name`/`b_name` name the files.
std::string format_diff(const LogDiff& d, const std::string& a_name, const std::string& b_name);
// The same as one JSON object.
std::string diff_json(const LogDiff& d, const std::string& a_name, const std::string& b_name);
// 0 identical, 1 different, 3 no difference in what both hold but incomplete.
int diff_exit_code(const LogDiff& d);

// The world_hash of every recorded ground truth, by tick (the last one of a tick). Reads
// the recording's ground truth and game states.
struct HashTrail {
  struct Link {
    uint32_t tick;
    uint64_t hash;
  };
  std::vector<Link> links;
  // The ticks the simulator walked: from 0 to the tick before the last recorded game state
  // (or the last link); `missing` of them have no link (recorder gaps, at the ends too).
  uint32_t first = 0, last = 0;
  uint64_t missing = 0;
  uint64_t undecodable = 0;
  // FNV-1a of the hashes in tick order, as the simulator prints it at the end of a
  // match ("hash trail digest"): equal digests of complete trails, equal trails.
  uint64_t digest() const;
};

HashTrail hash_trail(const LogReader& log);

// replay --diff A B [--json]: prints the diff, returns diff_exit_code. replay --trail FILE
// [--digest]: prints "tick hash" lines or the digest, returns 0 for a trail without
// missing ticks, else 1 (and says so on `err`). Both throw LogError naming the file that
// is missing, no recording, unreadable or without the compared topics (exit code 2).
int run_diff(const std::string& a, const std::string& b, bool json, std::ostream& out);
int run_trail(const std::string& file, bool digest, std::ostream& out, std::ostream& err);

}  // namespace qs::recording
