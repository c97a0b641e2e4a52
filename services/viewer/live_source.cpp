#include "services/viewer/live_source.hpp"

#include <chrono>

#include "common/dds/convert.hpp"
#include "common/dds/types.hpp"

namespace qs::viewer {

namespace {
constexpr size_t kTickerEvents = 12;
constexpr size_t kVisionKept = 32;  // reports per robot: 2 s of frames
constexpr double kTrailKeptS = 10.0, kTrailStepS = 0.1;
// the stream sends at most one state per 40 ms: a poll inside every such period keeps it at
// 25 states/s, and a third fewer polls than at 20 ms
constexpr auto kPollPeriod = std::chrono::milliseconds(30);
}  // namespace

struct LiveSource::Readers {
  explicit Readers(const dds::DomainConfig& domain)
      : participant(domain, "viewer"),
        truth_topic(participant, topics::kGroundTruth),
        game_topic(participant, topics::kGameState),
        event_topic(participant, topics::kRefereeEvent),
        status_topic(participant, topics::kRobotStatus),
        belief_topic(participant, topics::kRobotBelief),
        vision_topic(participant, topics::kVisionReport),
        camera_topic(participant, topics::kCameraFrame),
        all(participant, {"*"}),
        // only the latest of each stream is shown: a depth of 1 converts one sample per poll,
        // and best-effort volatile readers cost their writers (the simulator and the robots)
        // no acknowledgements; these streams come again within 0.2 s. The game state and the
        // ticker's events stay reliable, with their history (a paused game sends no more).
        truth(all, truth_topic, dds::Qos::sensor_stream(1, false)),
        game(all, game_topic, dds::Qos::state(1)),
        events(all, event_topic, dds::Qos::events(64)),
        status(all, status_topic, dds::Qos::sensor_stream(1, false)),
        belief(all, belief_topic, dds::Qos::sensor_stream(1, false)) {}
  dds::Participant participant;
  dds::Topic<qs_msg_GroundTruth> truth_topic;
  dds::Topic<qs_msg_GameState> game_topic;
  dds::Topic<qs_msg_RefereeEvent> event_topic;
  dds::Topic<qs_msg_RobotStatus> status_topic;
  dds::Topic<qs_msg_RobotBelief> belief_topic;
  dds::Topic<qs_msg_VisionReport> vision_topic;
  dds::Topic<qs_msg_CameraFrame> camera_topic;
  dds::Subscriber all;  // every partition
  dds::Reader<qs_msg_GroundTruth> truth;
  dds::Reader<qs_msg_GameState> game;
  dds::Reader<qs_msg_RefereeEvent> events;
  dds::Reader<qs_msg_RobotStatus> status;
  dds::Reader<qs_msg_RobotBelief> belief;
  // the selected robot's partition only: its camera frames and the vision reports that go
  // with them (the other robots' never reach this process)
  std::unique_ptr<dds::Subscriber> selected_sub;
  std::unique_ptr<dds::Reader<qs_msg_CameraFrame>> camera;
  std::unique_ptr<dds::Reader<qs_msg_VisionReport>> vision;
};

LiveSource::LiveSource(const dds::DomainConfig& domain, const MatchContext& context)
    : context_(context), dds_(std::make_unique<Readers>(domain)) {
  thread_ = std::thread([this] { poll_loop(); });
}

LiveSource::~LiveSource() {
  stop_ = true;
  thread_.join();
}

void LiveSource::poll_loop() {
  while (!stop_) {
    take_all();
    std::this_thread::sleep_for(kPollPeriod);
  }
}

void LiveSource::take_all() {
  std::lock_guard lock(mutex_);
  size_t n = 0;
  n += dds_->truth.take_each([&](const qs_msg_GroundTruth& t, const dds_sample_info_t&) {
    truth_ = truth_json(t);
    add_trail(t);
    ++counts_[topics::kGroundTruth];
  });
  n += dds_->game.take_each([&](const qs_msg_GameState& g, const dds_sample_info_t&) {
    game_ = game_json(g);
    ++counts_[topics::kGameState];
  });
  n += dds_->events.take_each([&](const qs_msg_RefereeEvent& e, const dds_sample_info_t&) {
    for (const json& seen : events_)
      if (seen["seq"] == e.seq) return;  // history delivered again
    events_.push_back(event_json(e));
    if (events_.size() > kTickerEvents) events_.pop_front();
    ++counts_[topics::kRefereeEvent];
  });
  n += dds_->status.take_each([&](const qs_msg_RobotStatus& s, const dds_sample_info_t&) {
    status_[robot_name(s.robot)] = status_json(s, context_);
    ++counts_[topics::kRobotStatus];
  });
  n += dds_->belief.take_each([&](const qs_msg_RobotBelief& b, const dds_sample_info_t&) {
    json patch = json::object();
    add_belief(patch, b);
    belief_[robot_name(b.robot)] = std::move(patch);
    ++counts_[topics::kRobotBelief];
  });
  if (dds_->vision)
    n += dds_->vision->take_each([&](const qs_msg_VisionReport& r, const dds_sample_info_t&) {
      vision_.emplace_back(r.frame, vision_objects_json(r));
      if (vision_.size() > kVisionKept) vision_.pop_front();
      ++counts_[topics::kVisionReport];
    });
  if (dds_->camera)
    n += dds_->camera->take_each([&](const qs_msg_CameraFrame& f, const dds_sample_info_t&) {
      frame_ = {robot_name(f.robot),
                f.frame,
                f.tick,
                f.width,
                f.height,
                f.layout,
                std::vector<uint8_t>(f.data._buffer, f.data._buffer + f.data._length)};
      ++counts_[topics::kCameraFrame];
    });
  if (n) {
    ++version_;
    news_.notify_all();
  }
}

uint64_t LiveSource::wait_news(uint64_t seen, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  news_.wait_for(lock, timeout, [&] { return version_.load() != seen; });
  return version_.load();
}

void LiveSource::add_trail(const qs_msg_GroundTruth& t) {
  const auto step = static_cast<uint32_t>(kTrailStepS / context_.tick_s + 0.5);
  if (!trail_.empty() && t.tick < trail_.back().first + step && t.tick >= trail_.back().first)
    return;
  json robots = json::object();
  for (uint32_t i = 0; i < t.robots._length; ++i)
    robots[robot_name(t.robots._buffer[i].robot)] = {t.robots._buffer[i].trunk.position.x,
                                                     t.robots._buffer[i].trunk.position.y};
  trail_.emplace_back(t.tick,
                      json{{"ball", {t.ball.position.x, t.ball.position.y}}, {"robots", robots}});
  while (trail_.size() > static_cast<size_t>(kTrailKeptS / kTrailStepS)) trail_.pop_front();
}

json LiveSource::state(double trail_s) const {
  std::lock_guard lock(mutex_);
  json status = json::object();
  for (const auto& [robot, s] : status_) {
    status[robot] = s;
    if (auto b = belief_.find(robot); b != belief_.end()) status[robot].update(b->second);
  }
  json state = {{"tick", truth_.is_null() ? json(nullptr) : truth_["tick"]},
                {"truth", truth_},
                {"game", game_},
                {"status", status},
                {"events", json(events_)}};
  if (trail_s > 0) {
    // the points of the last trail_s seconds, in the shape of RecordingSource::trail
    json ball = json::array(), robots = json::object();
    const size_t keep = static_cast<size_t>(trail_s / kTrailStepS);
    for (size_t i = trail_.size() > keep ? trail_.size() - keep : 0; i < trail_.size(); ++i) {
      ball.push_back(trail_[i].second["ball"]);
      for (const auto& [robot, p] : trail_[i].second["robots"].items()) robots[robot].push_back(p);
    }
    state["trail"] = {{"ball", ball}, {"robots", robots}};
  }
  return state;
}

json LiveSource::camera(const std::string& robot) {
  std::lock_guard lock(mutex_);
  RobotKey key;
  if (!parse_robot_partition("robot/" + robot, key)) return nullptr;
  if (robot != selected_) {
    // readers in the selected robot's partition only; the old ones go first
    dds_->camera.reset();
    dds_->vision.reset();
    dds_->selected_sub = std::make_unique<dds::Subscriber>(
        dds_->participant, std::vector<std::string>{key.partition()});
    dds_->camera = std::make_unique<dds::Reader<qs_msg_CameraFrame>>(
        *dds_->selected_sub, dds_->camera_topic, dds::Qos::sensor_stream(2, false));
    dds_->vision = std::make_unique<dds::Reader<qs_msg_VisionReport>>(
        *dds_->selected_sub, dds_->vision_topic, dds::Qos::sensor_stream(8, false));
    selected_ = robot;
    frame_ = {};
    vision_.clear();
    answer_ = nullptr;
  }
  if (frame_.robot != robot || frame_.data.empty()) return nullptr;
  // the page asks more often than frames arrive: encode each frame once
  if (!answer_.is_null() && answer_["frame"] == frame_.frame) {
    if (answer_["objects"].is_null()) answer_["objects"] = objects_of(frame_.frame);
    return answer_;
  }
  qs_msg_CameraFrame f{};
  f.robot = dds::to_msg(key);
  f.frame = frame_.frame;
  f.tick = frame_.tick;
  f.width = frame_.width;
  f.height = frame_.height;
  f.layout = frame_.layout;
  qs_borrow(f.data, frame_.data.data(), static_cast<uint32_t>(frame_.data.size()));
  json out = {{"robot", robot},
              {"frame", f.frame},
              {"tick", f.tick},
              {"width", f.width},
              {"height", f.height},
              {"bmp", base64(camera_bmp(f))},
              {"objects", objects_of(f.frame)}};
  answer_ = out;
  return out;
}

json LiveSource::objects_of(uint32_t frame) const {
  for (const auto& [f, objects] : vision_)
    if (f == frame) return objects;
  return nullptr;
}

json LiveSource::counts() const {
  std::lock_guard lock(mutex_);
  return counts_;
}

}  // namespace qs::viewer
