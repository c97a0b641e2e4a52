#include "tests/viewer/cdp_client.hpp"

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>
#include <random>
#include <regex>
#include <stdexcept>
#include <thread>

namespace qs::test_support {

namespace {

std::string base64_encode(const std::string& in) {
  static const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < in.size(); i += 3) {
    uint32_t n = static_cast<uint8_t>(in[i]) << 16;
    if (i + 1 < in.size()) n |= static_cast<uint8_t>(in[i + 1]) << 8;
    if (i + 2 < in.size()) n |= static_cast<uint8_t>(in[i + 2]);
    out += a[(n >> 18) & 63];
    out += a[(n >> 12) & 63];
    out += i + 1 < in.size() ? a[(n >> 6) & 63] : '=';
    out += i + 2 < in.size() ? a[n & 63] : '=';
  }
  return out;
}

int connect_to(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    close(fd);
    throw std::runtime_error("cannot connect to the browser's port " + std::to_string(port));
  }
  return fd;
}

// The page target's WebSocket path from the browser's /json list, "" while there is none.
std::string page_target(int port) {
  httplib::Client http("127.0.0.1", port);
  const auto res = http.Get("/json");
  if (!res || res->status != 200) return "";
  for (const auto& t : nlohmann::json::parse(res->body))
    if (t.value("type", "") == "page") {
      const std::string url = t.value("webSocketDebuggerUrl", "");
      return url.substr(url.find('/', std::string("ws://").size()));
    }
  return "";
}

}  // namespace

int free_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  close(fd);
  return ntohs(a.sin_port);
}

std::string base64_decode(const std::string& text) {
  std::string out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : text) {
    int v;
    if (c >= 'A' && c <= 'Z')
      v = c - 'A';
    else if (c >= 'a' && c <= 'z')
      v = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      v = c - '0' + 52;
    else if (c == '+')
      v = 62;
    else if (c == '/')
      v = 63;
    else
      continue;
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((acc >> bits) & 0xff);
    }
  }
  return out;
}

Browser::Browser(int width, int height) {
  const int port = free_port();
  chromium_ = std::make_unique<ChildProcess>(
      "chromium",
      std::vector<std::string>{
          "/usr/bin/chromium", "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
          "--hide-scrollbars", "--remote-debugging-port=" + std::to_string(port),
          "--user-data-dir=" + profile_.path().string(),
          "--window-size=" + std::to_string(width) + "," + std::to_string(height), "about:blank"});
  std::string path;
  const bool up = eventually(
      [&] {
        try {
          path = page_target(port);
        } catch (const std::exception&) {
          path.clear();
        }
        return !path.empty();
      },
      std::chrono::seconds(20), std::chrono::milliseconds(100));
  if (!up) throw std::runtime_error("chromium offered no page target:\n" + chromium_->output());
  fd_ = connect_to(port);
  // the opening handshake
  std::string key(16, '\0');
  std::mt19937 rng(std::random_device{}());
  for (auto& c : key) c = static_cast<char>(rng());
  const std::string req =
      "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
      "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: " + base64_encode(key) +
      "\r\nSec-WebSocket-Version: 13\r\n\r\n";
  if (write(fd_, req.data(), req.size()) != static_cast<ssize_t>(req.size()))
    throw std::runtime_error("cannot write the WebSocket handshake");
  std::string head;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (head.find("\r\n\r\n") == std::string::npos) {
    char c;
    read_exact(&c, 1, deadline);
    head += c;
  }
  if (head.find(" 101 ") == std::string::npos)
    throw std::runtime_error("the browser refused the WebSocket: " + head);
}

Browser::~Browser() {
  if (fd_ >= 0) close(fd_);
}

void Browser::read_exact(char* out, size_t n, std::chrono::steady_clock::time_point deadline) {
  while (n > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) throw std::runtime_error("no answer from the browser in time");
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    const ssize_t got = read(fd_, out, n);
    if (got <= 0) throw std::runtime_error("the browser closed the connection");
    out += got;
    n -= static_cast<size_t>(got);
  }
}

void Browser::send_text(const std::string& text) {
  std::string frame;
  frame += static_cast<char>(0x81);  // FIN, text
  const size_t n = text.size();
  if (n < 126) {
    frame += static_cast<char>(0x80 | n);
  } else if (n < 65536) {
    frame += static_cast<char>(0x80 | 126);
    frame += static_cast<char>(n >> 8);
    frame += static_cast<char>(n & 0xff);
  } else {
    frame += static_cast<char>(0x80 | 127);
    for (int i = 7; i >= 0; --i) frame += static_cast<char>((n >> (8 * i)) & 0xff);
  }
  const char mask[4] = {0x12, 0x34, 0x56, 0x78};  // a client masks every frame
  frame.append(mask, 4);
  for (size_t i = 0; i < n; ++i) frame += static_cast<char>(text[i] ^ mask[i % 4]);
  if (write(fd_, frame.data(), frame.size()) != static_cast<ssize_t>(frame.size()))
    throw std::runtime_error("cannot write to the browser");
}

std::string Browser::receive_text(std::chrono::steady_clock::time_point deadline) {
  std::string message;
  for (;;) {
    unsigned char h[2];
    read_exact(reinterpret_cast<char*>(h), 2, deadline);
    uint64_t n = h[1] & 0x7f;
    if (n >= 126) {
      unsigned char ext[8];
      const int k = n == 126 ? 2 : 8;
      read_exact(reinterpret_cast<char*>(ext), static_cast<size_t>(k), deadline);
      n = 0;
      for (int i = 0; i < k; ++i) n = (n << 8) | ext[i];
    }
    std::string payload(n, '\0');
    read_exact(payload.data(), n, deadline);
    const int opcode = h[0] & 0x0f;
    if (opcode == 8) throw std::runtime_error("the browser closed the WebSocket");
    if (opcode == 9 || opcode == 10) continue;  // ping, pong: Chromium sends none unasked
    message += payload;
    if (h[0] & 0x80) return message;
  }
}

nlohmann::json Browser::call(const std::string& method, const nlohmann::json& params,
                             std::chrono::milliseconds timeout) {
  const int id = next_id_++;
  nlohmann::json msg = {{"id", id}, {"method", method}};
  if (!params.is_null()) msg["params"] = params;
  send_text(msg.dump());
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto answer = nlohmann::json::parse(receive_text(deadline));
    if (answer.value("id", -1) != id) continue;  // an event, or an answer given up on
    if (answer.contains("error")) throw std::runtime_error(method + ": " + answer["error"].dump());
    return answer["result"];
  }
}

nlohmann::json Browser::eval(const std::string& expression, std::chrono::milliseconds timeout) {
  const auto r =
      call("Runtime.evaluate",
           {{"expression", expression}, {"returnByValue", true}, {"awaitPromise", true}}, timeout);
  if (r.contains("exceptionDetails"))
    throw std::runtime_error("in the page: " + r["exceptionDetails"].dump() + "\n" + expression);
  return r["result"].value("value", nlohmann::json());
}

bool Browser::wait_for(const std::string& expression, std::chrono::milliseconds timeout) {
  return eventually([&] { return eval("!!(" + expression + ")") == true; }, timeout,
                    std::chrono::milliseconds(20));
}

void Browser::navigate(const std::string& url) { call("Page.navigate", {{"url", url}}); }

void Browser::click(double x, double y) {
  for (const char* type : {"mousePressed", "mouseReleased"})
    call("Input.dispatchMouseEvent",
         {{"type", type}, {"x", x}, {"y", y}, {"button", "left"}, {"clickCount", 1}});
}

void Browser::screenshot(const std::string& path) {
  const auto r = call("Page.captureScreenshot", {{"format", "png"}});
  std::ofstream(path, std::ios::binary) << base64_decode(r["data"].get<std::string>());
}

}  // namespace qs::test_support
