#include "common/recording/log_diff.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <future>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <tuple>

#include "common/dds/cdr.hpp"
#include "common/dds/convert.hpp"
#include "common/util/hash.hpp"
#include "common/util/robot_id.hpp"

namespace qs::recording {

namespace {

// ---- where the members the diff peeks at sit in the encoding ------------------------

// The first byte at which a T encoded with `set` applied differs from a zeroed T: the
// offset of the member `set` writes (a value whose lowest byte is not zero), in the
// little-endian XCDR1 encoding cdr_encode writes and our writers send.
template <class T>
size_t offset_in_encoding(const std::function<void(T&)>& set) {
  T zero, probe;
  std::memset(&zero, 0, sizeof zero);
  std::memset(&probe, 0, sizeof probe);
  set(probe);
  const std::vector<uint8_t> a = dds::cdr_encode(zero), b = dds::cdr_encode(probe);
  size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  return i;
}

constexpr uint32_t kU32Probe = 0x01010101u;
constexpr uint64_t kU64Probe = 0x0101010101010101ull;

struct Layout {
  size_t command_team, command_number, command_tick;
  size_t truth_tick, truth_hash;
  size_t game_tick, game_rtf;
  size_t event_seq, event_tick;
  Layout() {
    using Cmd = qs_msg_JointCommand;
    command_team = offset_in_encoding<Cmd>([](Cmd& c) { c.robot.team = qs_msg_TEAM_BLUE; });
    command_number = offset_in_encoding<Cmd>([](Cmd& c) { c.robot.number = 1; });
    command_tick = offset_in_encoding<Cmd>([](Cmd& c) { c.tick = kU32Probe; });
    using Truth = qs_msg_GroundTruth;
    truth_tick = offset_in_encoding<Truth>([](Truth& t) { t.tick = kU32Probe; });
    truth_hash = offset_in_encoding<Truth>([](Truth& t) { t.world_hash = kU64Probe; });
    using Game = qs_msg_GameState;
    game_tick = offset_in_encoding<Game>([](Game& g) { g.tick = kU32Probe; });
    game_rtf =
        offset_in_encoding<Game>([](Game& g) { std::memcpy(&g.real_time_factor, &kU64Probe, 8); });
    using Event = qs_msg_RefereeEvent;
    event_seq = offset_in_encoding<Event>([](Event& e) { e.seq = kU64Probe; });
    event_tick = offset_in_encoding<Event>([](Event& e) { e.tick = kU32Probe; });
  }
};

const Layout& layout() {
  static const Layout l;
  return l;
}

uint64_t le_at(const uint8_t* p, size_t bytes) {
  uint64_t v = 0;
  for (size_t i = 0; i < bytes; ++i) v |= uint64_t{p[i]} << (8 * i);
  return v;
}

// ---- the compared samples of one recording ------------------------------------------

struct Entry {
  uint32_t tick = 0;
  int64_t rowid = 0;
  uint64_t print = 0;  // fingerprint of the compared bytes
  uint64_t value = 0;  // ground truth: world_hash; referee event: seq
};

struct Index {
  std::map<RobotKey, std::vector<Entry>> commands;
  std::vector<Entry> truth, game;
  std::vector<Entry> events;       // one per event, by tick then seq
  std::vector<Entry> event_ticks;  // one per tick with events: the fingerprint of all of them
  uint64_t undecodable = 0;
  bool empty() const { return commands.empty() && truth.empty() && game.empty() && events.empty(); }
  std::pair<uint32_t, uint32_t> span() const {
    uint32_t lo = UINT32_MAX, hi = 0;
    auto cover = [&](const std::vector<Entry>& v) {
      if (v.empty()) return;
      lo = std::min(lo, v.front().tick);
      hi = std::max(hi, v.back().tick);
    };
    for (const auto& [name, v] : commands) cover(v);
    cover(truth);
    cover(game);
    cover(events);
    return {lo, hi};
  }
};

// The bytes of a sample in the encoding the layout holds for: as recorded when they are
// little-endian XCDR1, else decoded and encoded again (another vendor or byte order).
// Null if the sample is no valid T.
template <class T>
const uint8_t* canonical(const LoggedSample& s, std::vector<uint8_t>& buf, size_t& size) {
  if (s.size >= 4 && s.cdr[0] == 0 && s.cdr[1] == 1) {
    size = s.size;
    return s.cdr;
  }
  dds::Decoded<T> d;
  if (!d.decode(s.cdr, s.size)) return nullptr;
  buf = dds::cdr_encode(*d);
  size = buf.size();
  return buf.data();
}

// Fingerprint of the bytes with [skip, skip + 8) left out.
uint64_t print_without(const uint8_t* p, size_t size, size_t skip) {
  const uint64_t h = fnv_bytes(p, skip);
  return fnv_bytes(p + skip + 8, size - skip - 8, h);
}

// Sorted by tick, then recording order; the last sample of each tick kept.
void last_per_tick(std::vector<Entry>& v) {
  std::stable_sort(v.begin(), v.end(),
                   [](const Entry& x, const Entry& y) { return x.tick < y.tick; });
  std::vector<Entry> out;
  for (const Entry& e : v) {
    if (!out.empty() && out.back().tick == e.tick)
      out.back() = e;
    else
      out.push_back(e);
  }
  v = std::move(out);
}

Index read_index(const LogReader& log, bool everything) {
  const Layout& L = layout();
  Index ix;
  std::map<int64_t, int> kind_of;  // stream -> 0 command, 1 truth, 2 game, 3 event
  const std::vector<std::string> topics =
      everything ? std::vector<std::string>{topics::kJointCommand, topics::kGroundTruth,
                                            topics::kGameState, topics::kRefereeEvent}
                 : std::vector<std::string>{topics::kGroundTruth, topics::kGameState};
  for (const auto& s : log.streams())
    for (size_t k = 0; k < topics.size(); ++k)
      if (s.topic == topics[k])
        kind_of[s.id] = everything ? static_cast<int>(k) : static_cast<int>(k) + 1;
  std::vector<uint8_t> buf;
  try {
    log.for_each_of(topics, [&](const LoggedSample& s) {
      const auto kind = kind_of.find(s.stream);
      if (kind == kind_of.end()) return true;
      size_t n = 0;
      const uint8_t* p = nullptr;
      Entry e;
      e.rowid = s.rowid;
      switch (kind->second) {
        case 0:
          p = canonical<qs_msg_JointCommand>(s, buf, n);
          if (!p || n < L.command_tick + 4) break;
          e.tick = static_cast<uint32_t>(le_at(p + L.command_tick, 4));
          e.print = fnv_bytes(p, n);
          ix.commands[RobotKey{
                          dds::from_msg(static_cast<qs_msg_Team>(le_at(p + L.command_team, 4))),
                          p[L.command_number]}]
              .push_back(e);
          return true;
        case 1:
          p = canonical<qs_msg_GroundTruth>(s, buf, n);
          if (!p || n < L.truth_hash + 8) break;
          e.tick = static_cast<uint32_t>(le_at(p + L.truth_tick, 4));
          e.value = le_at(p + L.truth_hash, 8);
          e.print = print_without(p, n, L.truth_hash);
          ix.truth.push_back(e);
          return true;
        case 2:
          p = canonical<qs_msg_GameState>(s, buf, n);
          if (!p || n < L.game_rtf + 8) break;
          e.tick = static_cast<uint32_t>(le_at(p + L.game_tick, 4));
          e.print = print_without(p, n, L.game_rtf);
          ix.game.push_back(e);
          return true;
        case 3:
          p = canonical<qs_msg_RefereeEvent>(s, buf, n);
          if (!p || n < L.event_tick + 4) break;
          e.tick = static_cast<uint32_t>(le_at(p + L.event_tick, 4));
          e.value = le_at(p + L.event_seq, 8);
          e.print = fnv_bytes(p, n);
          ix.events.push_back(e);
          return true;
      }
      ++ix.undecodable;
      return true;
    });
  } catch (const sql::Error& e) {
    throw LogError("'" + log.path() + "' cannot be read: " + e.what());
  }
  for (auto& [name, v] : ix.commands) last_per_tick(v);
  last_per_tick(ix.truth);
  last_per_tick(ix.game);
  // an event recorded twice (a transient-local resend) counts once
  std::sort(ix.events.begin(), ix.events.end(), [](const Entry& x, const Entry& y) {
    return std::tie(x.tick, x.value, x.rowid) < std::tie(y.tick, y.value, y.rowid);
  });
  ix.events.erase(std::unique(ix.events.begin(), ix.events.end(),
                              [](const Entry& x, const Entry& y) {
                                return x.value == y.value && x.print == y.print;
                              }),
                  ix.events.end());
  for (const Entry& e : ix.events) {
    if (ix.event_ticks.empty() || ix.event_ticks.back().tick != e.tick)
      ix.event_ticks.push_back({e.tick, e.rowid, kFnvOffsetBasis, 0});
    ix.event_ticks.back().print = fnv_mix(ix.event_ticks.back().print, e.print);
  }
  return ix;
}

// ---- walking two series ---------------------------------------------------------------

// Ticks one recording holds and the other lacks, merged into runs of consecutive ticks.
class GapRuns {
 public:
  GapRuns(std::vector<DiffGap>* out, std::string topic, std::string series)
      : out_(out), topic_(std::move(topic)), series_(std::move(series)) {}
  void add(char only_in, uint32_t tick) {
    if (!out_) return;
    auto& run = only_in == 'a' ? a_ : b_;
    if (run && (*out_)[*run].last + 1 == tick) {
      (*out_)[*run].last = tick;
      ++(*out_)[*run].count;
      return;
    }
    run = out_->size();
    out_->push_back({topic_, series_, only_in, tick, tick, 1});
  }

 private:
  std::vector<DiffGap>* out_;
  std::string topic_, series_;
  std::optional<size_t> a_, b_;
};

struct Walk {
  std::optional<uint32_t> first;  // the first tick whose samples differ
  const Entry* a = nullptr;
  const Entry* b = nullptr;
  uint64_t pairs = 0;
};

// Both series sorted by tick with one entry per tick; ticks in [lo, hi] only. With
// `absent_is_empty`, a tick one series lacks compares as an empty entry (referee events:
// no event is a value); else it is a gap.
Walk walk(const std::vector<Entry>& a, const std::vector<Entry>& b, uint32_t lo, uint32_t hi,
          const std::function<bool(const Entry&, const Entry&)>& same, GapRuns gaps,
          bool absent_is_empty = false) {
  Walk w;
  static const Entry kEmpty{0, 0, kFnvOffsetBasis, 0};
  auto i = std::lower_bound(a.begin(), a.end(), lo,
                            [](const Entry& e, uint32_t t) { return e.tick < t; });
  auto j = std::lower_bound(b.begin(), b.end(), lo,
                            [](const Entry& e, uint32_t t) { return e.tick < t; });
  auto differ = [&](uint32_t tick, const Entry& x, const Entry& y) {
    if (!w.first && !same(x, y)) {
      w.first = tick;
      w.a = &x;
      w.b = &y;
    }
  };
  while ((i != a.end() && i->tick <= hi) || (j != b.end() && j->tick <= hi)) {
    const bool has_a = i != a.end() && i->tick <= hi;
    const bool has_b = j != b.end() && j->tick <= hi;
    if (has_a && has_b && i->tick == j->tick) {
      ++w.pairs;
      differ(i->tick, *i, *j);
      ++i;
      ++j;
    } else if (has_a && (!has_b || i->tick < j->tick)) {
      if (absent_is_empty)
        differ(i->tick, *i, kEmpty);
      else
        gaps.add('a', i->tick);
      ++i;
    } else {
      if (absent_is_empty)
        differ(j->tick, kEmpty, *j);
      else
        gaps.add('b', j->tick);
      ++j;
    }
  }
  return w;
}

bool same_print(const Entry& x, const Entry& y) { return x.print == y.print; }
bool same_value(const Entry& x, const Entry& y) { return x.value == y.value; }

// Holes in a recording's referee event numbers (the simulator numbers them 1, 2, ...
// without a hole, so a hole is a recorder gap): one gap per run of missing numbers, its
// ticks those of the events around it, if they meet [lo, hi].
void event_number_gaps(const Index& ix, char only_in_other, uint32_t lo, uint32_t hi,
                       std::vector<DiffGap>& gaps) {
  std::map<uint64_t, uint32_t> seqs;  // seq -> tick
  for (const Entry& e : ix.events) seqs.emplace(e.value, e.tick);
  uint64_t expected = 1;
  uint32_t tick_before = ix.span().first;
  for (const auto& [seq, tick] : seqs) {
    if (seq > expected && tick >= lo && tick_before <= hi)
      gaps.push_back({topics::kRefereeEvent, "", only_in_other, tick_before, tick, seq - expected});
    expected = seq + 1;
    tick_before = tick;
  }
}

// ---- naming what differs ---------------------------------------------------------------

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::string hex(uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "0x%016llx", static_cast<unsigned long long>(v));
  return b;
}

std::string vec3(const qs_msg_Vector3& v) { return num(v.x) + " " + num(v.y) + " " + num(v.z); }

template <class V>
bool bits_differ(const V& x, const V& y) {
  return std::memcmp(&x, &y, sizeof x) != 0;
}

const char* phase_name(qs_msg_GamePhase p) {
  static const char* names[] = {"initial", "kick-off", "playing", "half-time", "finished"};
  return p <= qs_msg_PHASE_FINISHED ? names[p] : "?";
}

const char* event_name(qs_msg_RefereeEventKind k) {
  static const char* names[] = {"goal",       "ball touched", "robot fallen",    "robot reset",
                                "robot lost", "robot joined", "ball reset",      "kick-off",
                                "half-time",  "match end",    "command rejected"};
  return k <= qs_msg_EVENT_COMMAND_REJECTED ? names[k] : "?";
}

// Fetches and decodes the sample of a row; false (with *why) if it is gone or invalid.
template <class T>
bool load(const LogReader& log, int64_t rowid, dds::Decoded<T>& out, std::string* why) {
  std::vector<uint8_t> cdr;
  if (!log.cdr_of(rowid, cdr)) {
    *why = "row " + std::to_string(rowid) + " is gone";
    return false;
  }
  return out.decode(cdr.data(), cdr.size(), why);
}

DiffFinding finding(const char* kind, uint32_t tick, std::string subject, std::string field,
                    std::string a, std::string b) {
  DiffFinding f;
  f.kind = kind;
  f.tick = tick;
  f.subject = std::move(subject);
  f.field = std::move(field);
  f.a = std::move(a);
  f.b = std::move(b);
  return f;
}

template <class T>
bool load_pair(const LogReader& la, const LogReader& lb, const Walk& w, dds::Decoded<T>& a,
               dds::Decoded<T>& b, const char* kind, const std::string& subject,
               std::vector<DiffFinding>& out) {
  std::string why_a, why_b;
  const bool ok_a = load(la, w.a->rowid, a, &why_a), ok_b = load(lb, w.b->rowid, b, &why_b);
  if (ok_a && ok_b) return true;
  out.push_back(finding(kind, *w.first, subject, "encoding",
                        ok_a ? "valid" : "undecodable: " + why_a,
                        ok_b ? "valid" : "undecodable: " + why_b));
  return false;
}

void command_finding(const LogReader& la, const LogReader& lb, const std::string& robot,
                     const Walk& w, std::vector<DiffFinding>& out) {
  dds::Decoded<qs_msg_JointCommand> a, b;
  if (!load_pair(la, lb, w, a, b, "command", robot, out)) return;
  std::vector<DiffFinding> fields;
  auto field = [&](const std::string& name, const std::string& x, const std::string& y,
                   bool differ) {
    if (differ) fields.push_back(finding("command", *w.first, robot, name, x, y));
  };
  field("robot", dds::from_msg(a->robot).name(), dds::from_msg(b->robot).name(),
        bits_differ(a->robot, b->robot));
  field("tick", std::to_string(a->tick), std::to_string(b->tick), a->tick != b->tick);
  for (int i = 0; i < 12; ++i)
    field("leg_target[" + std::to_string(i) + "]", num(a->leg_target[i]), num(b->leg_target[i]),
          bits_differ(a->leg_target[i], b->leg_target[i]));
  field("head_pan", num(a->head_pan), num(b->head_pan), bits_differ(a->head_pan, b->head_pan));
  field("head_tilt", num(a->head_tilt), num(b->head_tilt), bits_differ(a->head_tilt, b->head_tilt));
  if (fields.empty()) {
    out.push_back(
        finding("command", *w.first, robot, "bytes", "equal values", "differently encoded"));
    return;
  }
  fields.front().fields_differing = static_cast<int>(fields.size());
  out.push_back(fields.front());
}

// The first differing member of one body, or nothing.
std::optional<DiffFinding> body_finding(uint32_t tick, const std::string& name,
                                        const qs_msg_BodyTruth& a, const qs_msg_BodyTruth& b) {
  std::optional<DiffFinding> f;
  if (bits_differ(a.position, b.position))
    f = finding("body", tick, name, "position", vec3(a.position), vec3(b.position));
  else if (bits_differ(a.orientation, b.orientation))
    f = finding("body", tick, name, "orientation",
                num(a.orientation.w) + " " + num(a.orientation.x) + " " + num(a.orientation.y) +
                    " " + num(a.orientation.z),
                num(b.orientation.w) + " " + num(b.orientation.x) + " " + num(b.orientation.y) +
                    " " + num(b.orientation.z));
  else if (bits_differ(a.linear_velocity, b.linear_velocity))
    f = finding("body", tick, name, "linear_velocity", vec3(a.linear_velocity),
                vec3(b.linear_velocity));
  else if (bits_differ(a.angular_velocity, b.angular_velocity))
    f = finding("body", tick, name, "angular_velocity", vec3(a.angular_velocity),
                vec3(b.angular_velocity));
  if (f)
    f->distance_m = std::hypot(a.position.x - b.position.x, a.position.y - b.position.y,
                               a.position.z - b.position.z);
  return f;
}

void truth_findings(const LogReader& la, const LogReader& lb, const Walk& w,
                    std::vector<DiffFinding>& out) {
  dds::Decoded<qs_msg_GroundTruth> a, b;
  if (!load_pair(la, lb, w, a, b, "body", "", out)) return;
  const size_t before = out.size();
  const uint32_t tick = *w.first;
  if (auto f = body_finding(tick, "ball", a->ball, b->ball)) out.push_back(*f);
  auto find = [](const qs_msg_GroundTruth& t,
                 const qs_msg_RobotId& id) -> const qs_msg_RobotTruth* {
    for (uint32_t i = 0; i < t.robots._length; ++i)
      if (t.robots._buffer[i].robot.team == id.team &&
          t.robots._buffer[i].robot.number == id.number)
        return &t.robots._buffer[i];
    return nullptr;
  };
  for (uint32_t i = 0; i < a->robots._length; ++i) {
    const qs_msg_RobotTruth& ra = a->robots._buffer[i];
    const std::string name = dds::from_msg(ra.robot).name();
    const qs_msg_RobotTruth* rb = find(*b, ra.robot);
    if (!rb) {
      out.push_back(finding("body", tick, name, "presence", "present", "absent"));
    } else if (auto f = body_finding(tick, name, ra.trunk, rb->trunk)) {
      out.push_back(*f);
    } else if (ra.fallen != rb->fallen || ra.lost != rb->lost) {
      out.push_back(
          finding("body", tick, name, ra.fallen != rb->fallen ? "fallen" : "lost",
                  ra.fallen != rb->fallen ? std::to_string(ra.fallen) : std::to_string(ra.lost),
                  ra.fallen != rb->fallen ? std::to_string(rb->fallen) : std::to_string(rb->lost)));
    }
  }
  for (uint32_t i = 0; i < b->robots._length; ++i)
    if (!find(*a, b->robots._buffer[i].robot))
      out.push_back(finding("body", tick, dds::from_msg(b->robots._buffer[i].robot).name(),
                            "presence", "absent", "present"));
  if (out.size() == before) {
    if (bits_differ(a->match_time, b->match_time))
      out.push_back(
          finding("body", tick, "", "match_time", num(a->match_time), num(b->match_time)));
    else
      out.push_back(finding("body", tick, "", "bytes", "equal values", "differently encoded"));
  }
}

void game_findings(const LogReader& la, const LogReader& lb, const Walk& w,
                   std::vector<DiffFinding>& out) {
  dds::Decoded<qs_msg_GameState> a, b;
  if (!load_pair(la, lb, w, a, b, "game_state", "", out)) return;
  const size_t before = out.size();
  auto field = [&](const char* name, const std::string& x, const std::string& y) {
    if (x != y) out.push_back(finding("game_state", *w.first, "", name, x, y));
  };
  auto score = [](const qs_msg_GameState& g) {
    return std::to_string(g.score_red) + ":" + std::to_string(g.score_blue);
  };
  field("phase", phase_name(a->phase), phase_name(b->phase));
  field("score", score(*a), score(*b));
  field("half", std::to_string(a->half), std::to_string(b->half));
  field("kickoff", team_name(dds::from_msg(a->kickoff)), team_name(dds::from_msg(b->kickoff)));
  field("match_time", num(a->match_time), num(b->match_time));
  field("robots_alive", std::to_string(a->robots_alive), std::to_string(b->robots_alive));
  field("robots_total", std::to_string(a->robots_total), std::to_string(b->robots_total));
  field("event_seq", std::to_string(a->event_seq), std::to_string(b->event_seq));
  field("world_hash", hex(a->world_hash), hex(b->world_hash));
  field("seed", std::to_string(a->seed), std::to_string(b->seed));
  field("duration", num(a->duration), num(b->duration));
  field("clock", a->clock == qs_msg_CLOCK_MODE_LOCKSTEP ? "lockstep" : "realtime",
        b->clock == qs_msg_CLOCK_MODE_LOCKSTEP ? "lockstep" : "realtime");
  field("tick", std::to_string(a->tick), std::to_string(b->tick));
  if (out.size() == before)
    out.push_back(
        finding("game_state", *w.first, "", "bytes", "equal values", "differently encoded"));
}

// The referee events of one tick as text: "kick-off red #3; ball touched blue/1 #4".
std::string events_text(const LogReader& log, const Index& ix, uint32_t tick) {
  std::string text;
  dds::Decoded<qs_msg_RefereeEvent> e;
  for (const Entry& x : ix.events) {
    if (x.tick != tick) continue;
    if (!text.empty()) text += "; ";
    std::string why;
    if (!load(log, x.rowid, e, &why)) {
      text += "undecodable (" + why + ")";
      continue;
    }
    text += event_name(e->kind);
    text += " ";
    text += e->has_robot ? dds::from_msg(e->robot).name() : team_name(dds::from_msg(e->team));
    if (e->detail[0]) text += std::string(" (") + e->detail + ")";
    text += " #" + std::to_string(e->seq);
  }
  return text.empty() ? "none" : text;
}

const char* result_name(LogDiff::Result r) {
  switch (r) {
    case LogDiff::Result::kIdentical:
      return "identical";
    case LogDiff::Result::kDifferent:
      return "different";
    case LogDiff::Result::kIncomplete:
      return "incomplete";
  }
  return "?";
}

std::string range(uint32_t first, uint32_t last) {
  return first == last ? std::to_string(first)
                       : std::to_string(first) + ".." + std::to_string(last);
}

}  // namespace

LogDiff diff_logs(const LogReader& la, const LogReader& lb) {
  auto other = std::async(std::launch::async, [&] { return read_index(lb, true); });
  const Index a = read_index(la, true);
  const Index b = other.get();
  for (const auto& [ix, log] : {std::pair{&a, &la}, std::pair{&b, &lb}})
    if (ix->empty())
      throw LogError(
          "'" + log->path() +
          "' holds no joint command, ground truth, game state or referee event to compare");
  LogDiff d;
  std::tie(d.a_first, d.a_last) = a.span();
  std::tie(d.b_first, d.b_last) = b.span();
  d.undecodable = a.undecodable + b.undecodable;
  d.first = std::max(d.a_first, d.b_first);
  d.last = std::min(d.a_last, d.b_last);
  d.ticks = d.first <= d.last ? uint64_t{d.last} - d.first + 1 : 0;

  std::vector<DiffFinding> findings;
  if (d.ticks) {
    // joint commands, per robot: the robots whose first difference is the earliest one
    std::map<RobotKey, std::pair<const std::vector<Entry>*, const std::vector<Entry>*>> robots;
    static const std::vector<Entry> kNone;
    for (const auto& [key, v] : a.commands) robots[key] = {&v, &kNone};
    for (const auto& [key, v] : b.commands) {
      if (!robots.count(key)) robots[key].first = &kNone;
      robots[key].second = &v;
    }
    std::vector<std::pair<std::string, Walk>> first_commands;
    for (const auto& [key, ab] : robots) {
      const std::string name = key.name();
      const Walk w = walk(*ab.first, *ab.second, d.first, d.last, same_print,
                          {&d.gaps, topics::kJointCommand, name});
      d.commands += w.pairs;
      if (!w.first) continue;
      if (!first_commands.empty() && *w.first < *first_commands.front().second.first)
        first_commands.clear();
      if (first_commands.empty() || *w.first == *first_commands.front().second.first)
        first_commands.emplace_back(name, w);
    }
    for (const auto& [name, w] : first_commands) command_finding(la, lb, name, w, findings);

    // ground truth: the bodies (and match time), then the hash trail
    const Walk bodies =
        walk(a.truth, b.truth, d.first, d.last, same_print, {&d.gaps, topics::kGroundTruth, ""});
    d.truths = bodies.pairs;
    if (bodies.first) truth_findings(la, lb, bodies, findings);
    const Walk trail = walk(a.truth, b.truth, d.first, d.last, same_value, {nullptr, "", ""});
    if (trail.first)
      findings.push_back(finding("hash", *trail.first, "", "world_hash", hex(trail.a->value),
                                 hex(trail.b->value)));

    const Walk game =
        walk(a.game, b.game, d.first, d.last, same_print, {&d.gaps, topics::kGameState, ""});
    d.game_states = game.pairs;
    if (game.first) game_findings(la, lb, game, findings);

    // referee events: a tick without events is a value, a missing event number a gap
    const size_t gaps_before = d.gaps.size();
    event_number_gaps(a, 'b', d.first, d.last, d.gaps);
    event_number_gaps(b, 'a', d.first, d.last, d.gaps);
    // events in the tick range of a missing number are not compared
    std::vector<Entry> ea, eb;
    auto in_gap = [&](uint32_t tick) {
      for (size_t g = gaps_before; g < d.gaps.size(); ++g)
        if (tick >= d.gaps[g].first && tick <= d.gaps[g].last) return true;
      return false;
    };
    for (const Entry& e : a.event_ticks)
      if (!in_gap(e.tick)) ea.push_back(e);
    for (const Entry& e : b.event_ticks)
      if (!in_gap(e.tick)) eb.push_back(e);
    const Walk events =
        walk(ea, eb, d.first, d.last, same_print, {nullptr, "", ""}, /*absent_is_empty=*/true);
    for (const Entry& e : a.events) d.events += e.tick >= d.first && e.tick <= d.last;
    if (events.first)
      findings.push_back(finding("events", *events.first, "", "", events_text(la, a, *events.first),
                                 events_text(lb, b, *events.first)));
  }
  std::stable_sort(findings.begin(), findings.end(),
                   [](const DiffFinding& x, const DiffFinding& y) { return x.tick < y.tick; });
  d.findings = std::move(findings);
  for (const DiffGap& g : d.gaps) d.gap_samples += g.count;
  if (!d.findings.empty()) {
    d.first_difference = d.findings.front().tick;
    d.result = LogDiff::Result::kDifferent;
  } else if (!d.gaps.empty() || d.ticks == 0 || d.a_first != d.b_first || d.a_last != d.b_last) {
    d.result = LogDiff::Result::kIncomplete;
  }
  return d;
}

int diff_exit_code(const LogDiff& d) {
  switch (d.result) {
    case LogDiff::Result::kIdentical:
      return 0;
    case LogDiff::Result::kDifferent:
      return 1;
    case LogDiff::Result::kIncomplete:
      return 3;
  }
  return 1;
}

std::string format_diff(const LogDiff& d, const std::string& a_name, const std::string& b_name) {
  std::string out;
  char line[512];
  std::snprintf(
      line, sizeof line,
      "compared %llu ticks (%s): %llu joint commands, %llu ground truths, %llu game states, %llu "
      "referee "
      "events",
      static_cast<unsigned long long>(d.ticks),
      d.ticks ? range(d.first, d.last).c_str() : "none in common",
      static_cast<unsigned long long>(d.commands), static_cast<unsigned long long>(d.truths),
      static_cast<unsigned long long>(d.game_states), static_cast<unsigned long long>(d.events));
  const std::string compared = line;
  switch (d.result) {
    case LogDiff::Result::kIdentical:
      out += "identical: " + compared + "\n";
      break;
    case LogDiff::Result::kDifferent:
      out += "different: first difference at tick " + std::to_string(*d.first_difference) + "; " +
             compared + "\n";
      break;
    case LogDiff::Result::kIncomplete:
      out += "no difference in what both hold, but not identical: " + compared + "\n";
      break;
  }
  for (const DiffFinding& f : d.findings) {
    std::string what;
    if (f.kind == "command") {
      what = "command " + f.subject + ": " + f.field + " " + f.a + " vs " + f.b;
      if (f.fields_differing > 1)
        what += " (" + std::to_string(f.fields_differing) + " fields differ)";
    } else if (f.kind == "body") {
      what = "body " + (f.subject.empty() ? std::string("-") : f.subject) + ": " + f.field + " " +
             f.a + " vs " + f.b;
      if (f.field == "position") {
        std::snprintf(line, sizeof line, " (%.3g m apart)", f.distance_m);
        what += line;
      }
    } else if (f.kind == "hash") {
      what = "hash trail: world_hash " + f.a + " vs " + f.b;
    } else if (f.kind == "game_state") {
      what = "game state: " + f.field + " " + f.a + " vs " + f.b;
    } else {
      what = "referee events: " + f.a + " vs " + f.b;
    }
    out += "  tick " + std::to_string(f.tick) + "  " + what + "\n";
  }
  // the world after tick t holds the commands of ticks <= t: parting earlier than any
  // recorded command means the simulator's input or computation differed otherwise
  std::optional<uint32_t> world, command;
  for (const DiffFinding& f : d.findings) {
    if ((f.kind == "body" || f.kind == "hash") && !world) world = f.tick;
    if (f.kind == "command" && !command) command = f.tick;
  }
  if (world && (!command || *world < *command))
    out += "  the world parts at tick " + std::to_string(*world) +
           " while every recorded joint command up to tick " +
           std::to_string(command ? *command - 1 : d.last) +
           " is equal: a command applied at another tick than recorded (e.g. after a lockstep tick "
           "deadline) or "
           "another input of the simulator\n";
  auto longer = [&](const std::string& name, uint32_t first, uint32_t last, bool head) {
    out += "  " + name + " also holds ticks " + range(first, last) + " (" +
           std::to_string(uint64_t{last} - first + 1) + ", " + (head ? "before" : "after") +
           " the other one's), not compared\n";
  };
  if (d.ticks) {
    if (d.a_first < d.first) longer(a_name, d.a_first, d.first - 1, true);
    if (d.b_first < d.first) longer(b_name, d.b_first, d.first - 1, true);
    if (d.a_last > d.last) longer(a_name, d.last + 1, d.a_last, false);
    if (d.b_last > d.last) longer(b_name, d.last + 1, d.b_last, false);
  } else {
    out += "  " + a_name + " spans ticks " + range(d.a_first, d.a_last) + ", " + b_name +
           " ticks " + range(d.b_first, d.b_last) + "\n";
  }
  const size_t shown = 20;
  for (size_t i = 0; i < d.gaps.size() && i < shown; ++i) {
    const DiffGap& g = d.gaps[i];
    out += "  gap: " + std::to_string(g.count) + " " + g.topic +
           (g.series.empty() ? "" : " " + g.series) +
           (g.topic == topics::kRefereeEvent ? " event numbers around ticks " : " at ticks ") +
           range(g.first, g.last) + " only in " + (g.only_in == 'a' ? a_name : b_name) +
           " (recorder gap or never sent), not compared\n";
  }
  if (d.gaps.size() > shown)
    out += "  ... " + std::to_string(d.gaps.size() - shown) + " more gaps; " +
           std::to_string(d.gap_samples) + " samples in all gaps\n";
  if (d.undecodable) out += "  " + std::to_string(d.undecodable) + " undecodable samples skipped\n";
  return out;
}

std::string diff_json(const LogDiff& d, const std::string& a_name, const std::string& b_name) {
  using Json = nlohmann::ordered_json;  // keys in the order written
  Json findings = Json::array(), gaps = Json::array();
  for (const DiffFinding& f : d.findings) {
    Json j = {{"kind", f.kind},   {"tick", f.tick}, {"subject", f.subject},
              {"field", f.field}, {"a", f.a},       {"b", f.b}};
    if (f.distance_m >= 0) j["distance_m"] = f.distance_m;
    if (f.fields_differing) j["fields_differing"] = f.fields_differing;
    findings.push_back(j);
  }
  for (const DiffGap& g : d.gaps)
    gaps.push_back({{"topic", g.topic},
                    {"series", g.series},
                    {"only_in", std::string(1, g.only_in)},
                    {"first_tick", g.first},
                    {"last_tick", g.last},
                    {"count", g.count}});
  const Json o = {
      {"result", result_name(d.result)},
      {"exit_code", diff_exit_code(d)},
      {"a", {{"file", a_name}, {"first_tick", d.a_first}, {"last_tick", d.a_last}}},
      {"b", {{"file", b_name}, {"first_tick", d.b_first}, {"last_tick", d.b_last}}},
      {"compared",
       {{"first_tick", d.first},
        {"last_tick", d.last},
        {"ticks", d.ticks},
        {"joint_commands", d.commands},
        {"ground_truths", d.truths},
        {"game_states", d.game_states},
        {"referee_events", d.events}}},
      {"first_difference", d.first_difference ? Json(*d.first_difference) : Json(nullptr)},
      {"findings", findings},
      {"gaps", gaps},
      {"gap_samples", d.gap_samples},
      {"undecodable", d.undecodable}};
  return o.dump() + "\n";
}

uint64_t HashTrail::digest() const {
  uint64_t h = kFnvOffsetBasis;
  for (const Link& l : links) h = fnv_mix(h, l.hash);
  return h;
}

HashTrail hash_trail(const LogReader& log) {
  const Index ix = read_index(log, false);
  HashTrail t;
  t.undecodable = ix.undecodable;
  for (const Entry& e : ix.truth) {
    if (!t.links.empty()) t.missing += e.tick - t.links.back().tick - 1;
    t.links.push_back({e.tick, e.value});
  }
  if (t.links.empty()) return t;
  // the simulator's trail starts at tick 0 and ends at the tick before its last game state
  t.first = 0;
  t.last = t.links.back().tick;
  if (!ix.game.empty() && ix.game.back().tick > t.last + 1) t.last = ix.game.back().tick - 1;
  t.missing += t.links.front().tick + (t.last - t.links.back().tick);
  return t;
}

int run_diff(const std::string& a, const std::string& b, bool json, std::ostream& out) {
  const LogReader la(a), lb(b);
  const LogDiff d = diff_logs(la, lb);
  out << (json ? diff_json(d, a, b) : format_diff(d, a, b));
  return diff_exit_code(d);
}

int run_trail(const std::string& file, bool digest, std::ostream& out, std::ostream& err) {
  const LogReader log(file);
  const HashTrail t = hash_trail(log);
  if (t.links.empty()) throw LogError("'" + file + "' holds no ground truth (no hash trail)");
  char line[160];
  if (digest) {
    std::snprintf(line, sizeof line, "hash trail digest 0x%016llx over %zu ticks (%s)\n",
                  static_cast<unsigned long long>(t.digest()), t.links.size(),
                  range(t.links.front().tick, t.links.back().tick).c_str());
    out << line;
  } else {
    for (const auto& l : t.links) {
      std::snprintf(line, sizeof line, "%u %s\n", l.tick, hex(l.hash).c_str());
      out << line;
    }
  }
  if (t.undecodable)
    err << "quadsoccer-replay: " << file << ": " << t.undecodable
        << " undecodable ground truths skipped\n";
  if (t.missing) {
    err << "quadsoccer-replay: " << file << ": the trail lacks " << t.missing << " of the ticks "
        << range(t.first, t.last) << " (recorder gaps)\n";
    return 1;
  }
  return t.undecodable ? 1 : 0;
}

}  // namespace qs::recording
