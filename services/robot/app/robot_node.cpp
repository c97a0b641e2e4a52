#include "services/robot/app/robot_node.hpp"

#include <cstring>

#include "common/dds/convert.hpp"
#include "common/dds/discovery.hpp"
#include "common/util/clock.hpp"

namespace qs::robot {

using namespace std::chrono_literals;

namespace {
enum Tag : intptr_t { kShutdown = 0, kSensors = 1, kCamera = 2 };
constexpr size_t kPendingFrames = 4;  // lockstep: frames held for the tick that names them
constexpr uint32_t kFramesInFlight = 2;
constexpr size_t kAnnouncedHeads = 8;  // head angles kept for the newest announced frames
constexpr uint32_t kRepeatWindow =
    64;  // ticks: sensors this close below the newest are repeats  // real time: a frame may arrive
         // before the sensors naming it

CameraImage to_image(const qs_msg_CameraFrame& f) {
  CameraImage im;
  im.frame = f.frame;
  im.tick = f.tick;
  im.capture_ns = f.capture_ns;
  im.captured_wall_ns = f.wall_ns;
  im.received_wall_ns = wall_ns();
  im.layout = f.layout;
  im.width = f.width;
  im.height = f.height;
  im.data.assign(f.data._buffer, f.data._buffer + f.data._length);
  return im;
}
}  // namespace

RobotNode::RobotNode(const dds::DomainConfig& domain, RobotKey key)
    : key_(key),
      domain_id_(domain.domain_id),
      participant_(domain, key.partition()),
      game_topic_(participant_, topics::kGameState),
      event_topic_(participant_, topics::kRefereeEvent),
      sensors_topic_(participant_, topics::kBodySensors),
      camera_topic_(participant_, topics::kCameraFrame),
      command_topic_(participant_, topics::kJointCommand),
      vision_topic_(participant_, topics::kVisionReport),
      status_topic_(participant_, topics::kRobotStatus),
      belief_topic_(participant_, topics::kRobotBelief),
      game_sub_(participant_, {topics::kGamePartition}),
      own_sub_(participant_, {key.partition()}),
      own_pub_(participant_, {key.partition()}),
      game_reader_(game_sub_, game_topic_, dds::Qos::state(1)),
      event_reader_(game_sub_, event_topic_, dds::Qos::events(64)),
      shutdown_guard_(participant_),
      waitset_(participant_),
      camera_waitset_(participant_),
      game_waitset_(participant_) {
  dds::Shutdown::watch(shutdown_guard_);
  waitset_.attach(shutdown_guard_, kShutdown);
  camera_waitset_.attach(shutdown_guard_, kShutdown);
  game_ready_ = std::make_unique<dds::ReadCondition>(game_reader_.handle());
  event_ready_ = std::make_unique<dds::ReadCondition>(event_reader_.handle());
  game_waitset_.attach(shutdown_guard_, kShutdown);
  game_waitset_.attach(*game_ready_, 1);
  game_waitset_.attach(*event_ready_, 2);
  // status and belief are state: a monitor joining late sees every robot's latest
  status_writer_ = std::make_unique<dds::Writer<qs_msg_RobotStatus>>(own_pub_, status_topic_,
                                                                     dds::Qos::state(1));
  belief_writer_ = std::make_unique<dds::Writer<qs_msg_RobotBelief>>(own_pub_, belief_topic_,
                                                                     dds::Qos::state(1));
  vision_writer_ = std::make_unique<dds::Writer<qs_msg_VisionReport>>(
      own_pub_, vision_topic_, dds::Qos::sensor_stream(4, true));
}

RobotNode::~RobotNode() { dds::Shutdown::unwatch(shutdown_guard_); }

std::optional<qs_msg_GameState> RobotNode::wait_for_game() {
  dds::ReadCondition ready(game_reader_.handle());
  dds::WaitSet ws(participant_);
  ws.attach(shutdown_guard_, kShutdown);
  ws.attach(ready, 1);
  for (;;) {
    bool got = false;
    game_reader_.take_each([&](const qs_msg_GameState& g, const dds_sample_info_t&) {
      game_ = g;
      got = true;
    });
    if (got) {
      // events before this robot joined are history (a restarted robot does not replay
      // the goals and kick-offs of its previous life); the first start sees seq 0 here
      delivered_seq_ = game_.event_seq;
      return game_;
    }
    if (dds::Shutdown::requested()) return std::nullopt;
    ws.wait(1s);
  }
}

void RobotNode::open_streams(bool lockstep) {
  lockstep_ = lockstep;
  sensors_reader_ = std::make_unique<dds::Reader<qs_msg_BodySensors>>(
      own_sub_, sensors_topic_, dds::Qos::sensor_stream(lockstep ? 64 : 1, lockstep));
  camera_reader_ = std::make_unique<dds::Reader<qs_msg_CameraFrame>>(
      own_sub_, camera_topic_, dds::Qos::sensor_stream(2, lockstep));
  command_writer_ = std::make_unique<dds::Writer<qs_msg_JointCommand>>(own_pub_, command_topic_,
                                                                       dds::Qos::command(16));
  sensors_ready_ = std::make_unique<dds::ReadCondition>(sensors_reader_->handle());
  camera_ready_ = std::make_unique<dds::ReadCondition>(camera_reader_->handle());
  waitset_.attach(*sensors_ready_, kSensors);
  // in lockstep one thread waits for both; in real time the vision thread waits for frames
  if (lockstep)
    waitset_.attach(*camera_ready_, kCamera);
  else
    camera_waitset_.attach(*camera_ready_, kCamera);
}

bool RobotNode::next_sensors(qs_msg_BodySensors& out, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    sensors_reader_->take_each([&](const qs_msg_BodySensors& s, const dds_sample_info_t& info) {
      if (!dds::names(s.robot, key_)) {
        ++foreign_samples_;  // never expected: partitions keep other robots' data away
        return;
      }
      // a tick is answered once: the simulator writes a tick's sensors again when a new
      // reader matches while it waits (a restarted robot), and this robot may be matched
      // (a repeat is a tick just answered: a sample far from the stream is not taken for
      // the stream's new position, so one rogue tick number cannot make it drop the rest)
      auto repeats = [&](uint32_t newest) {
        return s.tick <= newest && newest - s.tick < kRepeatWindow;
      };
      if ((have_sensors_tick_ && repeats(last_sensors_tick_)) ||
          (!pending_sensors_.empty() && repeats(pending_sensors_.back().first.tick))) {
        ++repeated_sensors_;
        return;
      }
      pending_sensors_.emplace_back(s, info.source_timestamp);
      if (s.camera_frame > announced_frame_) announced_frame_ = s.camera_frame;
      if (s.camera_frame != 0) {
        std::lock_guard lock(heads_mutex_);
        announced_heads_[s.camera_frame] = {s.head_pan, s.head_tilt};
        if (announced_heads_.size() > kAnnouncedHeads)
          announced_heads_.erase(announced_heads_.begin());
      }
    });
    if (!pending_sensors_.empty()) {
      out = pending_sensors_.front().first;
      last_sensors_tick_ = out.tick;
      have_sensors_tick_ = true;
      last_sensors_source_ns_ = pending_sensors_.front().second;
      pending_sensors_.erase(pending_sensors_.begin());
      ++sensor_samples_;
      return true;
    }
    const auto now = std::chrono::steady_clock::now();
    if (dds::Shutdown::requested() || now >= deadline) return false;
    waitset_.wait(deadline - now);
  }
}

void RobotNode::drain_frames() {
  camera_reader_->take_each([&](const qs_msg_CameraFrame& f, const dds_sample_info_t&) {
    if (!dds::names(f.robot, key_)) {
      ++foreign_samples_;
      return;
    }
    if (lockstep_) {
      // held by number until its tick asks for it; a frame numbered beyond what fits is
      // the one to refuse (the genuine ones come in order, one per due tick)
      if (f.frame <= latest_frame_.frame) return;  // its tick is past
      pending_frames_[f.frame] = to_image(f);
      if (pending_frames_.size() > kPendingFrames) {
        pending_frames_.erase(std::prev(pending_frames_.end()));
        ++refused_frames_;
      }
      return;
    }
    if (f.frame <= latest_frame_.frame) return;
    if (f.frame > announced_frame_ + kFramesInFlight) {
      ++refused_frames_;  // never announced by the sensors: not the simulator's camera
      return;
    }
    latest_frame_ = to_image(f);
    frame_fresh_ = true;
  });
}

bool RobotNode::wait_frame(uint32_t number, CameraImage& out, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    drain_frames();
    // frames older than the one asked for were never asked for: their ticks are past
    while (!pending_frames_.empty() && pending_frames_.begin()->first < number) {
      pending_frames_.erase(pending_frames_.begin());
      ++refused_frames_;
    }
    const auto it = pending_frames_.find(number);
    if (it != pending_frames_.end()) {
      out = std::move(it->second);
      pending_frames_.erase(it);
      latest_frame_.frame = number;
      attach_head(out);
      return true;
    }
    const auto now = std::chrono::steady_clock::now();
    if (dds::Shutdown::requested() || now >= deadline) return false;
    waitset_.wait(std::min<std::chrono::nanoseconds>(deadline - now, 5ms));
  }
}

uint64_t RobotNode::refused_frames() const {
  uint64_t held = 0;  // lockstep: frames still held whose number no sensors ever named
  for (const auto& [number, image] : pending_frames_) held += number > announced_frame_;
  return refused_frames_ + held;
}

bool RobotNode::wait_new_frame(CameraImage& out, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    drain_frames();
    if (frame_fresh_) {
      out = latest_frame_;
      frame_fresh_ = false;
      attach_head(out);
      return true;
    }
    const auto now = std::chrono::steady_clock::now();
    if (dds::Shutdown::requested() || now >= deadline) return false;
    camera_waitset_.wait(deadline - now);
  }
}

void RobotNode::attach_head(CameraImage& image) const {
  std::lock_guard lock(heads_mutex_);
  const auto it = announced_heads_.find(image.frame);
  image.head_known = it != announced_heads_.end();
  if (image.head_known) std::tie(image.head_pan, image.head_tilt) = it->second;
}

bool RobotNode::flush(std::chrono::milliseconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  bool all = true;
  for (const dds::Entity* w :
       std::initializer_list<const dds::Entity*>{command_writer_.get(), vision_writer_.get(),
                                                 status_writer_.get(), belief_writer_.get()}) {
    if (!w) continue;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        end - std::chrono::steady_clock::now());
    all =
        dds::writer_wait_for_acks(w->handle(), std::max(left, std::chrono::milliseconds(0))) && all;
  }
  return all;
}

void RobotNode::send(const qs_msg_JointCommand& c) const { command_writer_->write(c); }
void RobotNode::send(const qs_msg_VisionReport& v) const { vision_writer_->write(v); }
void RobotNode::send(const qs_msg_RobotStatus& s) const { status_writer_->write(s); }
void RobotNode::send(const qs_msg_RobotBelief& b) const { belief_writer_->write(b); }

void RobotNode::take_game() {
  game_reader_.take_each([&](const qs_msg_GameState& g, const dds_sample_info_t&) {
    if (g.tick >= game_.tick || g.phase == qs_msg_PHASE_FINISHED) game_ = g;
  });
  event_reader_.take_each([&](const qs_msg_RefereeEvent& e, const dds_sample_info_t&) {
    if (e.seq > delivered_seq_) events_.emplace(e.seq, e);
  });
}

void RobotNode::deliver_events(uint64_t up_to,
                               const std::function<void(const qs_msg_RefereeEvent&)>& on_event) {
  while (!events_.empty() && events_.begin()->first <= up_to) {
    const qs_msg_RefereeEvent e = events_.begin()->second;
    events_.erase(events_.begin());
    delivered_seq_ = std::max(delivered_seq_, e.seq);
    on_event(e);
  }
}

void RobotNode::poll_game(const std::function<void(const qs_msg_RefereeEvent&)>& on_event) {
  take_game();
  // real time has no "state of tick k": deliver everything that came, in order
  deliver_events(events_.empty() ? 0 : events_.rbegin()->first, on_event);
}

bool RobotNode::sync_game(uint32_t tick, std::chrono::nanoseconds timeout,
                          const std::function<void(const qs_msg_RefereeEvent&)>& on_event) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    take_game();
    // every event the state counts has arrived: contiguous seqs from the last delivered
    auto complete = [&] {
      uint64_t next = delivered_seq_ + 1;
      for (auto it = events_.begin(); it != events_.end() && it->first == next; ++it) ++next;
      return next > game_.event_seq;
    };
    if (game_.tick >= tick && complete()) {
      deliver_events(game_.event_seq, on_event);
      return true;
    }
    const auto now = std::chrono::steady_clock::now();
    if (dds::Shutdown::requested() || now >= deadline) {
      ++late_game_states_;
      deliver_events(game_.event_seq, on_event);
      return false;
    }
    game_waitset_.wait(deadline - now);
  }
}

std::vector<std::string> RobotNode::matched_writer_participants() const {
  dds::Discovery d(participant_);
  std::vector<std::string> out;
  auto add = [&](const dds::Entity& r) {
    for (auto& n : d.matched_writer_participants(r)) out.push_back(n);
  };
  add(game_reader_);
  add(event_reader_);
  if (sensors_reader_) add(*sensors_reader_);
  if (camera_reader_) add(*camera_reader_);
  return out;
}

}  // namespace qs::robot
