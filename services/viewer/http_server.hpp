// The viewer's HTTP server (cpp-httplib): the page's files, embedded in the binary at build
// time from services/viewer/web, and a JSON API over whichever source is viewed.
//
//   GET /                      the page (index.html, viewer.js, viewer.css)
//   GET /api/info              {mode: "recording"|"live", field, first_tick, last_tick,
//                              tick_s, events[] (a recording's every referee event)}
//   GET /api/state?tick=T&trail=S   the state at tick T (a recording; live: the latest)
//   GET /api/camera?robot=red/1&tick=T   the robot's latest camera image with its objects
//   GET /api/next?kind=goal&tick=T       {tick} of the next such referee event, or null
//   GET /api/stream?trail=S    live only: server-sent events, one state per message, at
//                              most 25 per second, whenever something new arrived
//
// Threads: httplib's pool answers requests; a stream holds one thread while it is open.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "services/viewer/view_json.hpp"

namespace httplib {
class Server;
}

namespace qs::viewer {

// What the server asks of the viewed source.
struct ViewerApi {
  bool live = false;
  std::function<json()> info;
  std::function<json(int64_t tick, double trail_s)> state;
  std::function<json(const std::string& robot, int64_t tick)> camera;
  std::function<std::optional<int64_t>(const std::string& kind, int64_t tick)> next;  // recording
  // live: waits a little for the version to differ from `seen`; returns the version
  std::function<uint64_t(uint64_t seen)> wait_news;
};

class ViewerServer {
 public:
  explicit ViewerServer(ViewerApi api);
  ~ViewerServer();
  // Binds; "" on success, else one line saying why (a bad address, a busy port).
  std::string bind(const std::string& address, int port);
  // Serves on a thread of its own until stop().
  void start();
  void stop();
  uint64_t requests() const { return requests_.load(); }

 private:
  void routes();
  ViewerApi api_;
  std::unique_ptr<httplib::Server> server_;
  std::atomic<bool> stopping_{false};
  std::atomic<uint64_t> requests_{0};
  std::unique_ptr<std::thread> thread_;
};

// Why `address`:`port` cannot be listened on (not an IP address, a port out of range, busy,
// not permitted), "" if it can now: a bind of a socket of its own, released at once.
std::string listen_problem(const std::string& address, int port);

// The embedded page files: path ("/viewer.js") -> (content type, bytes); nullptr if none.
struct WebAsset {
  const char* path;
  const char* type;
  const unsigned char* data;
  size_t size;
};
const WebAsset* find_web_asset(const std::string& path);

}  // namespace qs::viewer
