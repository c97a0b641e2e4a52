#include "services/viewer/recording_source.hpp"

#include <algorithm>
#include <chrono>

#include "common/dds/convert.hpp"
#include "common/recording/log_format.hpp"
#include "common/recording/match_summary.hpp"

namespace qs::viewer {

namespace {

constexpr size_t kTickerEvents = 12;  // the latest referee events a state carries

const std::vector<std::string>& viewed_topics() {
  static const std::vector<std::string> t = {
      topics::kGroundTruth,  topics::kGameState,   topics::kRobotStatus, topics::kRefereeEvent,
      topics::kVisionReport, topics::kCameraFrame, topics::kRobotBelief};
  return t;
}

// The last row at or before `tick`, or nullptr.
const TickRow* at_or_before(const std::vector<TickRow>& rows, int64_t tick) {
  auto it = std::upper_bound(rows.begin(), rows.end(), TickRow{tick, 0});
  return it == rows.begin() ? nullptr : &*std::prev(it);
}

void sort_rows(std::vector<TickRow>& rows) { std::stable_sort(rows.begin(), rows.end()); }

}  // namespace

RecordingSource::RecordingSource(const std::string& path) : log_(path) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto match = log_.match();
  if (auto c = match.find(recording::log_format::kKeyConfig); c != match.end()) config_ = c->second;
  for (const auto& s : log_.streams()) stream_topic_[s.id] = s.topic;
  log_.for_each_of(viewed_topics(), [&](const recording::LoggedSample& s) {
    index_sample(s, stream_topic_[s.stream]);
    return true;
  });
  if (truth_pending_.empty()) throw recording::LogError(path + ": no ground truth recorded");
  first_tick_ = last_tick_ = truth_pending_.front().first;
  for (const auto& [tick, row] : truth_pending_) {
    first_tick_ = std::min(first_tick_, tick);
    last_tick_ = std::max(last_tick_, tick);
  }
  truth_rows_.assign(static_cast<size_t>(last_tick_ - first_tick_ + 1), 0);
  for (const auto& [tick, row] : truth_pending_)
    truth_rows_[static_cast<size_t>(tick - first_tick_)] = row;
  truth_pending_.clear();
  sort_rows(games_);
  for (auto& [robot, rows] : statuses_) sort_rows(rows);
  for (auto& [robot, rows] : beliefs_) sort_rows(rows);
  for (auto& [robot, rows] : cameras_) sort_rows(rows);
  // by seq, each once (a state reader may take an event again from the durability history)
  std::stable_sort(events_.begin(), events_.end(),
                   [](const json& a, const json& b) { return a["seq"] < b["seq"]; });
  events_.erase(std::unique(events_.begin(), events_.end(),
                            [](const json& a, const json& b) { return a["seq"] == b["seq"]; }),
                events_.end());
  open_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void RecordingSource::set_context(const MatchContext& context) {
  context_ = context;
  tick_s_ = context.tick_s;
  // the role names the recording holds win: its team library need not be here
  for (const auto& [team, names] : recording::recorded_role_names(log_))
    context_.roles[team_name(team)] = names;
}

void RecordingSource::index_sample(const recording::LoggedSample& s, const std::string& topic) {
  // the numbers the index needs come from decoding the sample (the layout is the IDL's)
  if (topic == topics::kGroundTruth) {
    dds::Decoded<qs_msg_GroundTruth> d;
    if (d.decode(s.cdr, s.size)) truth_pending_.emplace_back(d->tick, s.rowid);
  } else if (topic == topics::kGameState) {
    dds::Decoded<qs_msg_GameState> d;
    if (d.decode(s.cdr, s.size)) games_.push_back({static_cast<int64_t>(d->tick), s.rowid});
  } else if (topic == topics::kRobotStatus) {
    dds::Decoded<qs_msg_RobotStatus> d;
    if (d.decode(s.cdr, s.size))
      statuses_[robot_name(d->robot)].push_back({static_cast<int64_t>(d->tick), s.rowid});
  } else if (topic == topics::kRobotBelief) {
    dds::Decoded<qs_msg_RobotBelief> d;
    if (d.decode(s.cdr, s.size))
      beliefs_[robot_name(d->robot)].push_back({static_cast<int64_t>(d->tick), s.rowid});
  } else if (topic == topics::kRefereeEvent) {
    dds::Decoded<qs_msg_RefereeEvent> d;
    if (d.decode(s.cdr, s.size)) events_.push_back(event_json(*d));
  } else if (topic == topics::kVisionReport) {
    dds::Decoded<qs_msg_VisionReport> d;
    if (d.decode(s.cdr, s.size)) vision_by_frame_[robot_name(d->robot)][d->frame] = s.rowid;
  } else if (topic == topics::kCameraFrame) {
    dds::Decoded<qs_msg_CameraFrame> d;
    if (d.decode(s.cdr, s.size))
      cameras_[robot_name(d->robot)].push_back({static_cast<int64_t>(d->tick), s.rowid});
  }
}

template <class T>
bool RecordingSource::decode_row(int64_t rowid, dds::Decoded<T>& out) const {
  std::vector<uint8_t> cdr;
  {
    std::lock_guard lock(db_mutex_);
    if (!log_.cdr_of(rowid, cdr)) return false;
  }
  return out.decode(cdr.data(), cdr.size());
}

json RecordingSource::info() const {
  const auto match = log_.match();
  const auto seed = match.find(recording::log_format::kKeySeed);
  return {{"first_tick", first_tick_}, {"last_tick", last_tick_},
          {"tick_s", tick_s_},         {"seed", seed == match.end() ? "" : seed->second},
          {"open_s", open_s_},         {"events", events_}};
}

json RecordingSource::state_at(int64_t tick, double trail_s) const {
  tick = std::clamp(tick, first_tick_, last_tick_);
  json state = {{"tick", tick}, {"truth", nullptr}, {"game", nullptr}};
  // the nearest recorded ground truth at or before the tick (a gap shows the one before)
  for (int64_t t = tick; t >= first_tick_; --t)
    if (const int64_t row = truth_rows_[static_cast<size_t>(t - first_tick_)]) {
      dds::Decoded<qs_msg_GroundTruth> d;
      if (decode_row(row, d)) state["truth"] = truth_json(*d);
      break;
    }
  // the game state after this tick carries tick + 1
  if (const TickRow* g = at_or_before(games_, tick + 1)) {
    dds::Decoded<qs_msg_GameState> d;
    if (decode_row(g->rowid, d)) state["game"] = game_json(*d);
  }
  json robots = json::object();
  for (const auto& [robot, rows] : statuses_)
    if (const TickRow* r = at_or_before(rows, tick)) {
      dds::Decoded<qs_msg_RobotStatus> d;
      if (!decode_row(r->rowid, d)) continue;
      robots[robot] = status_json(*d, context_);
      add_belief_at(robots[robot], robot, tick);
    }
  state["status"] = robots;
  json ticker = json::array();
  for (const json& e : events_)
    if (e["tick"].get<int64_t>() <= tick) ticker.push_back(e);
  if (ticker.size() > kTickerEvents)
    ticker.erase(ticker.begin(), ticker.end() - static_cast<ptrdiff_t>(kTickerEvents));
  state["events"] = ticker;
  if (trail_s > 0) state["trail"] = trail(tick, trail_s);
  return state;
}

void RecordingSource::add_belief_at(json& status, const std::string& robot, int64_t tick) const {
  const auto rows = beliefs_.find(robot);
  if (rows == beliefs_.end()) return;  // a log made before robots published beliefs
  if (const TickRow* r = at_or_before(rows->second, tick)) {
    dds::Decoded<qs_msg_RobotBelief> d;
    if (decode_row(r->rowid, d)) add_belief(status, *d);
  }
}

json RecordingSource::trail(int64_t tick, double seconds) const {
  // one point per 0.1 s of play, oldest first
  const int64_t step = std::max<int64_t>(1, static_cast<int64_t>(0.1 / tick_s_ + 0.5));
  const int64_t from = std::max(first_tick_, tick - static_cast<int64_t>(seconds / tick_s_));
  json ball = json::array(), robots = json::object();
  for (int64_t t = tick - (tick - from) / step * step; t <= tick; t += step) {
    const int64_t row = truth_rows_[static_cast<size_t>(t - first_tick_)];
    dds::Decoded<qs_msg_GroundTruth> d;
    if (!row || !decode_row(row, d)) continue;
    ball.push_back({d->ball.position.x, d->ball.position.y});
    for (uint32_t i = 0; i < d->robots._length; ++i) {
      const auto& r = d->robots._buffer[i];
      robots[robot_name(r.robot)].push_back({r.trunk.position.x, r.trunk.position.y});
    }
  }
  return {{"ball", ball}, {"robots", robots}};
}

json RecordingSource::camera_at(const std::string& robot, int64_t tick) const {
  const auto rows = cameras_.find(robot);
  if (rows == cameras_.end()) return nullptr;
  const TickRow* r = at_or_before(rows->second, tick);
  if (!r) return nullptr;
  dds::Decoded<qs_msg_CameraFrame> frame;
  if (!decode_row(r->rowid, frame)) return nullptr;
  json out = {{"robot", robot},          {"frame", frame->frame},
              {"tick", frame->tick},     {"width", frame->width},
              {"height", frame->height}, {"bmp", base64(camera_bmp(*frame))},
              {"objects", nullptr}};
  // the objects the robot's vision found in this very frame
  const auto reports = vision_by_frame_.find(robot);
  if (reports != vision_by_frame_.end())
    if (auto v = reports->second.find(frame->frame); v != reports->second.end()) {
      dds::Decoded<qs_msg_VisionReport> report;
      if (decode_row(v->second, report)) out["objects"] = vision_objects_json(*report);
    }
  return out;
}

std::optional<int64_t> RecordingSource::next_event(const std::string& kind, int64_t tick) const {
  std::optional<int64_t> best;
  for (const json& e : events_) {
    const int64_t t = e["tick"].get<int64_t>();
    if (e["kind"] == kind && t > tick && (!best || t < *best)) best = t;
  }
  return best;
}

}  // namespace qs::viewer
