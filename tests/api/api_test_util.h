// Test helpers for tests/api: a whole server (LiveSession + TrialRunner + ApiServer on an
// ephemeral loopback port, I/O on its own thread) and real Beast clients (HTTP and WebSocket)
// talking to it over loopback sockets.
#pragma once

#include <gtest/gtest.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "server/api/api_server.h"
#include "server/api/api_service.h"
#include "server/session/live_session.h"
#include "server/session/trial_runner.h"
#include "server/session/trial_store.h"
#include "server/sim/sim_backend.h"

namespace safefall::testing {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;
using nlohmann::json;

inline std::vector<ObjectSpec> DefaultTestObjects() {
  ObjectSpec o;
  o.name = "object0";
  o.x_m = 0.35;
  o.y_m = 0.0;
  o.radius_m = 0.06;
  o.height_m = 0.3;
  return {o};
}

// The simulator backend of the test servers (with the default test objects unless given).
inline std::unique_ptr<LiveBackend> MakeSimBackend(SimBackendOptions options) {
  if (options.sim.objects.empty()) options.sim.objects = DefaultTestObjects();
  std::string error;
  auto backend = SimBackend::Create(options, &error);
  if (!backend) ADD_FAILURE() << "SimBackend::Create: " << error;
  return backend;
}

// The whole server, as `safefall serve` assembles it.
class TestServer {
 public:
  explicit TestServer(ApiServerOptions options = {}, SimBackendOptions backend_options = {},
                      std::size_t max_trials = 100)
      : TestServer(options, MakeSimBackend(backend_options), max_trials) {}
  // The same over any live backend.
  TestServer(ApiServerOptions options, std::unique_ptr<LiveBackend> backend,
             std::size_t max_trials = 100)
      : store_(max_trials) {
    options.port = 0;
    std::string error;
    if (!backend) {
      ADD_FAILURE() << "no backend";
      return;
    }
    live_ = LiveSession::Create(LiveSessionOptions{}, std::move(backend), &store_);
    runner_ = std::make_unique<TrialRunner>(TrialRunnerOptions{}, &store_);
    service_ =
        std::make_unique<ApiService>(ApiServiceOptions{}, live_.get(), &store_, runner_.get());
    server_ = std::make_unique<ApiServer>(options, service_.get());
    if (!server_->Listen(&error)) {
      ADD_FAILURE() << "Listen: " << error;
      server_.reset();
      return;
    }
    live_->Start();
    io_ = std::thread([this] { server_->Run(); });
  }
  ~TestServer() { Stop(); }

  // Graceful shutdown; returns the wall time it took (s).
  double Stop() {
    if (!server_) return 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    server_->Shutdown();
    if (io_.joinable()) io_.join();
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    runner_->Stop();
    live_->Stop();
    server_.reset();
    return took;
  }

  bool ok() const { return server_ != nullptr; }
  std::uint16_t port() const { return server_->port(); }
  ApiServer& server() { return *server_; }
  LiveSession& live() { return *live_; }
  TrialStore& store() { return store_; }

 private:
  TrialStore store_;
  std::unique_ptr<LiveSession> live_;
  std::unique_ptr<TrialRunner> runner_;
  std::unique_ptr<ApiService> service_;
  std::unique_ptr<ApiServer> server_;
  std::thread io_;
};

struct HttpResult {
  int status = 0;
  std::string body;
  http::fields headers;
  json Json() const { return json::parse(body, nullptr, /*allow_exceptions=*/false); }
  std::string ErrorCode() const {
    const json j = Json();
    if (j.is_object() && j.contains("error") && j["error"].contains("code")) {
      return j["error"]["code"].get<std::string>();
    }
    return {};
  }
};

// One request on a fresh connection (Connection: close). status 0 on transport failure.
inline HttpResult Request(std::uint16_t port, http::verb method, const std::string& target,
                          const std::string& body = {},
                          const std::vector<std::pair<std::string, std::string>>& headers = {}) {
  HttpResult out;
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  beast::error_code ec;
  stream.expires_after(std::chrono::seconds(30));
  stream.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port), ec);
  if (ec) return out;
  http::request<http::string_body> req{method, target, 11};
  req.set(http::field::host, "127.0.0.1:" + std::to_string(port));
  bool has_type = false;
  for (const auto& [k, v] : headers) {
    req.set(k, v);
    if (beast::iequals(k, "content-type")) has_type = true;
  }
  if (!body.empty() || method == http::verb::post || method == http::verb::put) {
    if (!has_type) req.set(http::field::content_type, "application/json");
    req.body() = body;
    req.prepare_payload();
  }
  req.keep_alive(false);
  http::write(stream, req, ec);
  if (ec) return out;
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(64 * 1024 * 1024);
  if (method == http::verb::head) parser.skip(true);  // a HEAD response has no body
  http::read(stream, buffer, parser, ec);
  if (ec) return out;
  auto res = parser.release();
  out.status = static_cast<int>(res.result_int());
  out.body = res.body();
  out.headers = res.base();
  return out;
}

inline HttpResult Get(std::uint16_t port, const std::string& target) {
  return Request(port, http::verb::get, target);
}
inline HttpResult Post(std::uint16_t port, const std::string& target, const std::string& body) {
  return Request(port, http::verb::post, target, body);
}
inline HttpResult Put(std::uint16_t port, const std::string& target, const std::string& body) {
  return Request(port, http::verb::put, target, body);
}

// The HTTP status of a WebSocket upgrade request (101 when accepted).
inline int UpgradeStatus(std::uint16_t port, const std::string& target, const std::string& origin) {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  beast::error_code ec;
  stream.expires_after(std::chrono::seconds(10));
  stream.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port), ec);
  if (ec) return 0;
  http::request<http::empty_body> req{http::verb::get, target, 11};
  req.set(http::field::host, "127.0.0.1:" + std::to_string(port));
  req.set(http::field::upgrade, "websocket");
  req.set(http::field::connection, "Upgrade");
  req.set(http::field::sec_websocket_key, "dGhlIHNhbXBsZSBub25jZQ==");
  req.set(http::field::sec_websocket_version, "13");
  if (!origin.empty()) req.set(http::field::origin, origin);
  http::write(stream, req, ec);
  if (ec) return 0;
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.skip(false);
  http::read_header(stream, buffer, parser, ec);
  if (ec) return 0;
  return static_cast<int>(parser.get().result_int());
}

// A WebSocket client on its own io_context; every wait is bounded.
class WsClient {
 public:
  WsClient() : ws_(ioc_) {}

  // Connects and performs the handshake. Returns the HTTP status of a refused handshake (e.g.
  // 403), 101 on success, 0 on transport failure.
  int Connect(std::uint16_t port, const std::string& target = "/api/v1/ws",
              const std::string& origin = {}) {
    beast::error_code ec;
    beast::get_lowest_layer(ws_).connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port),
                                         ec);
    if (ec) return 0;
    beast::get_lowest_layer(ws_).socket().set_option(tcp::no_delay(true));
    ws_.set_option(websocket::stream_base::decorator([origin](websocket::request_type& req) {
      if (!origin.empty()) req.set(http::field::origin, origin);
    }));
    ws_.handshake("127.0.0.1:" + std::to_string(port), target, ec);
    // Beast does not hand out a declined response: ask again with a plain HTTP request.
    if (ec) return UpgradeStatus(port, target, origin);
    ws_.read_message_max(64 * 1024 * 1024);
    return 101;
  }

  bool Send(const std::string& text) {
    beast::error_code ec;
    ws_.text(true);
    ws_.write(net::buffer(text), ec);
    return !ec;
  }
  bool SendJson(const json& j) { return Send(j.dump()); }

  // Reads one message; nullopt on timeout or error (then error() tells which).
  std::optional<std::string> ReadText(std::chrono::milliseconds timeout) {
    if (!read_pending_) {
      read_pending_ = true;
      read_done_ = false;
      ws_.async_read(buffer_, [this](beast::error_code ec, std::size_t) {
        read_done_ = true;
        read_pending_ = false;
        last_error_ = ec;
      });
    }
    ioc_.restart();
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!read_done_ && std::chrono::steady_clock::now() < deadline) {
      ioc_.run_one_until(deadline);
    }
    if (!read_done_) return std::nullopt;
    read_done_ = false;
    if (last_error_) return std::nullopt;
    std::string text = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    ++messages_;
    bytes_ += text.size();
    return text;
  }

  std::optional<json> ReadJson(std::chrono::milliseconds timeout) {
    auto t = ReadText(timeout);
    if (!t) return std::nullopt;
    return json::parse(*t, nullptr, false);
  }

  // Reads until `pred` holds (other messages are passed to `other` if given).
  std::optional<json> ReadUntil(const std::function<bool(const json&)>& pred,
                                std::chrono::milliseconds timeout,
                                const std::function<void(const json&)>& other = {}) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      auto j = ReadJson(left);
      if (!j) return std::nullopt;
      if (pred(*j)) return j;
      if (other) other(*j);
    }
  }

  std::optional<json> ReplyTo(std::int64_t id, std::chrono::milliseconds timeout) {
    return ReadUntil(
        [id](const json& j) { return j.value("type", "") == "reply" && j["id"] == id; }, timeout);
  }

  // Sends {"id": id, "op": op, ...fields} and waits for its reply.
  std::optional<json> Call(std::int64_t id, const std::string& op, json fields = json::object(),
                           std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
    fields["id"] = id;
    fields["op"] = op;
    if (!SendJson(fields)) return std::nullopt;
    return ReplyTo(id, timeout);
  }

  void Close() {
    beast::error_code ec;
    ws_.close(websocket::close_code::normal, ec);
  }

  beast::error_code error() const { return last_error_; }
  websocket::close_reason reason() const { return ws_.reason(); }
  std::uint64_t messages() const { return messages_; }
  std::uint64_t bytes() const { return bytes_; }
  websocket::stream<beast::tcp_stream>& stream() { return ws_; }

 private:
  net::io_context ioc_;
  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  bool read_pending_ = false;
  bool read_done_ = false;
  beast::error_code last_error_;
  std::uint64_t messages_ = 0;
  std::uint64_t bytes_ = 0;
};

// The state a rejected request must not change: controller, objects, profile, pacing, pose,
// the trial count and the push status.
inline json ObservableConfig(std::uint16_t port, TrialStore* store = nullptr) {
  json c;
  c["controller"] = Get(port, "/api/v1/controller").Json();
  c["objects"] = Get(port, "/api/v1/objects").Json();
  c["profile"] = Get(port, "/api/v1/profile").Json();
  const json state = Get(port, "/api/v1/state").Json();
  c["paused"] = state.value("paused", false);
  c["speed"] = state.value("speed", 0.0);
  c["push"] = state.contains("push") ? state["push"] : json();
  c["state_controller"] =
      state.contains("controller") ? state["controller"]["support_action"] : json();
  c["state_objects"] = state.contains("objects") ? state["objects"] : json();
  if (store) c["trials"] = store->size();
  return c;
}

}  // namespace safefall::testing
