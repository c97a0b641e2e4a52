#include "services/viewer/http_server.hpp"

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace qs::viewer {

namespace {

constexpr auto kStreamPeriod = std::chrono::milliseconds(40);  // 25 states per second at most

int64_t tick_param(const httplib::Request& req) {
  if (!req.has_param("tick")) return INT64_MAX;
  try {
    return std::stoll(req.get_param_value("tick"));
  } catch (const std::exception&) {
    return INT64_MAX;
  }
}

double trail_param(const httplib::Request& req) {
  if (!req.has_param("trail")) return 0;
  try {
    return std::clamp(std::stod(req.get_param_value("trail")), 0.0, 10.0);
  } catch (const std::exception&) {
    return 0;
  }
}

void send_json(httplib::Response& res, const json& body) {
  res.set_header("Cache-Control", "no-store");
  res.set_content(body.dump(), "application/json");
}

}  // namespace

std::string listen_problem(const std::string& address, int port) {
  sockaddr_in v4{};
  sockaddr_in6 v6{};
  const bool is4 = inet_pton(AF_INET, address.c_str(), &v4.sin_addr) == 1;
  const bool is6 = !is4 && inet_pton(AF_INET6, address.c_str(), &v6.sin6_addr) == 1;
  if (!is4 && !is6) return "--bind '" + address + "': not an IPv4 or IPv6 address";
  if (port < 1 || port > 65535) return "--port " + std::to_string(port) + ": not in 1..65535";
  const int fd = socket(is4 ? AF_INET : AF_INET6, SOCK_STREAM, 0);
  if (fd < 0) return std::string("cannot open a socket: ") + std::strerror(errno);
  const int yes = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  int rc;
  if (is4) {
    v4.sin_family = AF_INET;
    v4.sin_port = htons(static_cast<uint16_t>(port));
    rc = ::bind(fd, reinterpret_cast<sockaddr*>(&v4), sizeof v4);
  } else {
    v6.sin6_family = AF_INET6;
    v6.sin6_port = htons(static_cast<uint16_t>(port));
    rc = ::bind(fd, reinterpret_cast<sockaddr*>(&v6), sizeof v6);
  }
  const int err = errno;
  close(fd);
  if (rc == 0) return "";
  return "cannot listen on " + address + ":" + std::to_string(port) + ": " +
         (err == EADDRINUSE ? std::string("the port is busy") : std::strerror(err));
}

ViewerServer::ViewerServer(ViewerApi api)
    : api_(std::move(api)), server_(std::make_unique<httplib::Server>()) {
  routes();
}

ViewerServer::~ViewerServer() { stop(); }

std::string ViewerServer::bind(const std::string& address, int port) {
  if (std::string why = listen_problem(address, port); !why.empty()) return why;
  if (!server_->bind_to_port(address, port))
    return "cannot listen on " + address + ":" + std::to_string(port);
  return "";
}

void ViewerServer::start() {
  thread_ = std::make_unique<std::thread>([this] { server_->listen_after_bind(); });
}

void ViewerServer::stop() {
  stopping_ = true;
  if (!thread_) return;
  server_->stop();
  thread_->join();
  thread_.reset();
}

void ViewerServer::routes() {
  // SO_REUSEADDR and not httplib's SO_REUSEPORT: a second viewer on a port in use is refused,
  // and a restarted one binds at once although the last one's connections linger
  server_->set_socket_options([](int sock) {
    const int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  server_->set_pre_routing_handler([this](const httplib::Request&, httplib::Response&) {
    ++requests_;
    return httplib::Server::HandlerResponse::Unhandled;
  });
  server_->Get(R"(/|/[a-z_]+\.(js|css|html))",
               [](const httplib::Request& req, httplib::Response& res) {
                 const WebAsset* a = find_web_asset(req.path == "/" ? "/index.html" : req.path);
                 if (!a) {
                   res.status = 404;
                   return;
                 }
                 res.set_content(reinterpret_cast<const char*>(a->data), a->size, a->type);
               });
  server_->Get("/api/info", [this](const httplib::Request&, httplib::Response& res) {
    send_json(res, api_.info());
  });
  server_->Get("/api/state", [this](const httplib::Request& req, httplib::Response& res) {
    send_json(res, api_.state(tick_param(req), trail_param(req)));
  });
  server_->Get("/api/camera", [this](const httplib::Request& req, httplib::Response& res) {
    send_json(res, api_.camera(req.get_param_value("robot"), tick_param(req)));
  });
  server_->Get("/api/next", [this](const httplib::Request& req, httplib::Response& res) {
    const auto t = api_.next ? api_.next(req.get_param_value("kind"), tick_param(req))
                             : std::optional<int64_t>{};
    send_json(res, {{"tick", t ? json(*t) : json(nullptr)}});
  });
  server_->Get("/api/stream", [this](const httplib::Request& req, httplib::Response& res) {
    if (!api_.live) {
      res.status = 404;
      return;
    }
    const double trail = trail_param(req);
    res.set_header("Cache-Control", "no-store");
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, trail, sent = uint64_t{0}](size_t, httplib::DataSink& sink) mutable {
          // at most one state per period, as soon as something new arrived
          const auto not_before = std::chrono::steady_clock::now() + kStreamPeriod;
          uint64_t now = sent;
          while (!stopping_ && now == sent) now = api_.wait_news(sent);
          if (stopping_ || !sink.is_writable()) return false;
          sent = now;
          const std::string msg = "data: " + api_.state(INT64_MAX, trail).dump() + "\n\n";
          if (!sink.write(msg.data(), msg.size())) return false;
          std::this_thread::sleep_until(not_before);
          return true;
        });
  });
}

}  // namespace qs::viewer
