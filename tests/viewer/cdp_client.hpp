// Test support: headless Chromium driven through the DevTools protocol, for the viewer's
// browser tests. Starts `chromium --headless --no-sandbox --disable-gpu` with a remote
// debugging port and a profile in a temporary directory, opens a WebSocket to its page
// target (a minimal RFC 6455 client: text frames, masked, no extensions) and sends
// commands, waiting for the answer of each. Everything is bounded by a timeout; the browser
// is stopped by PID when the object goes.
#pragma once

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "common/testing/child_process.hpp"

namespace qs::test_support {

class Browser {
 public:
  // Starts the browser with a window of `width` x `height`; throws std::runtime_error with
  // the browser's output when it does not offer a page target within 20 s.
  Browser(int width, int height);
  ~Browser();
  Browser(const Browser&) = delete;
  Browser& operator=(const Browser&) = delete;

  // One DevTools command; its `result`. Throws std::runtime_error on an error answer, a
  // closed connection or no answer within `timeout`.
  nlohmann::json call(const std::string& method, const nlohmann::json& params = {},
                      std::chrono::milliseconds timeout = std::chrono::seconds(10));
  // Evaluates a JavaScript expression in the page (a promise is awaited); its value.
  nlohmann::json eval(const std::string& expression,
                      std::chrono::milliseconds timeout = std::chrono::seconds(10));
  // Polls `expression` until it is true or `timeout` passes; false then.
  bool wait_for(const std::string& expression, std::chrono::milliseconds timeout);
  void navigate(const std::string& url);
  // A left click at page coordinates (CSS pixels).
  void click(double x, double y);
  // Writes a PNG of the page to `path`.
  void screenshot(const std::string& path);

 private:
  void send_text(const std::string& text);
  std::string receive_text(std::chrono::steady_clock::time_point deadline);
  void read_exact(char* out, size_t n, std::chrono::steady_clock::time_point deadline);

  TempDir profile_;
  std::unique_ptr<ChildProcess> chromium_;
  int fd_ = -1;
  int next_id_ = 1;
};

// A TCP port on 127.0.0.1 that was free a moment ago (bound to port 0 and released).
int free_port();
// Base64 decoding (the screenshots' PNG bytes).
std::string base64_decode(const std::string& text);

}  // namespace qs::test_support
