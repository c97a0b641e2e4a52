// A live match seen through DDS: a read-only participant named "viewer" that joins every
// partition (the robots', "game" and "truth") and writes nothing.
//
// Reads:  qs_ground_truth, qs_game_state, qs_referee_event, qs_robot_status and
//         qs_robot_belief on every partition (best-effort volatile readers for ground truth,
//         statuses and beliefs, so a slow viewer never holds a writer back and costs it no
//         acknowledgements; the game state and referee events reliable, with their
//         history), and qs_camera_frame and qs_vision_report only in the partition of the
//         robot the page selected (readers replaced when the selection changes: the other
//         robots' images never reach this process).
// Keeps:  the latest of each, the last referee events, 10 s of trails (one point per 0.1 s
//         of play), the objects of each robot's last vision reports by frame.
// Cost:   one thread polling the readers every 30 ms; JSON is built when the page asks.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/dds.hpp"
#include "services/viewer/match_context.hpp"
#include "services/viewer/view_json.hpp"

namespace qs::viewer {

class LiveSource {
 public:
  // Joins `domain`; throws dds::Error when DDS cannot be set up.
  LiveSource(const dds::DomainConfig& domain, const MatchContext& context);
  ~LiveSource();
  LiveSource(const LiveSource&) = delete;
  LiveSource& operator=(const LiveSource&) = delete;

  // Counts every update taken; the page's stream sends a state when it moved.
  uint64_t version() const { return version_.load(); }
  // Waits until the version differs from `seen` (or `timeout` passed); returns it.
  uint64_t wait_news(uint64_t seen, std::chrono::milliseconds timeout) const;
  // The latest state, in the shape of RecordingSource::state_at, with 5 s of trail when
  // `trail_s` > 0 (up to 10 s).
  json state(double trail_s) const;
  // Selects `robot` ("red/1") for its camera (subscribing to its frames only) and returns
  // its latest frame with the vision objects of that frame; null while none arrived.
  json camera(const std::string& robot);
  // What this process received so far, per topic (for the summary and the tests).
  json counts() const;

 private:
  struct Readers;
  struct Frame {
    std::string robot;
    uint32_t frame = 0, tick = 0;
    uint16_t width = 0, height = 0;
    qs_msg_PixelLayout layout = qs_msg_PIXEL_YUYV;
    std::vector<uint8_t> data;
  };
  void poll_loop();
  void take_all();
  void add_trail(const qs_msg_GroundTruth& truth);
  json objects_of(uint32_t frame) const;  // the selected robot's vision objects of a frame

  MatchContext context_;
  std::unique_ptr<Readers> dds_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> version_{0};
  mutable std::mutex mutex_;  // guards everything below and the selected robot's readers
  mutable std::condition_variable news_;
  json truth_ = nullptr, game_ = nullptr;
  std::map<std::string, json> status_;
  std::map<std::string, json> belief_;  // per robot the latest belief's "ball" and "players"
  std::deque<json> events_;
  std::deque<std::pair<uint32_t, json>> vision_;  // the selected robot's (frame, objects)
  std::deque<std::pair<uint32_t, json>> trail_;   // (tick, {ball, robots})
  std::string selected_;
  Frame frame_;
  json answer_ = nullptr;  // the camera answer for frame_
  std::map<std::string, uint64_t> counts_;
  std::thread thread_;
};

}  // namespace qs::viewer
