// Internal to server/api: the state shared by the listener and every connection (options,
// service, connection registry, counters, the io_context) and the one safe way for other
// threads (live loop, trial workers) to post work onto a connection's strand.
#pragma once

#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "server/api/api_server.h"
#include "server/api/connection_limiter.h"

namespace safefall {

class HttpSession;
class WsSession;

namespace net = boost::asio;
namespace beast = boost::beast;
using tcp = net::ip::tcp;

struct ApiServer::Impl {
  Impl(ApiServerOptions o, ApiService* s);

  // Posts `f` to `executor` unless the server has been torn down (then drops it). Any thread.
  template <typename Executor, typename F>
  void PostTo(const Executor& executor, F&& f) {
    std::lock_guard<std::mutex> lock(post_mutex);
    if (accepting_posts) net::post(executor, std::forward<F>(f));
  }

  // Registry (any thread).
  void Register(WsSession* s, std::weak_ptr<WsSession> w);
  void Unregister(WsSession* s);
  void Register(HttpSession* s, std::weak_ptr<HttpSession> w);
  void Unregister(HttpSession* s);
  std::size_t ConnectionCount() const;
  std::vector<std::shared_ptr<WsSession>> LiveWsSessions() const;
  std::vector<std::shared_ptr<HttpSession>> LiveHttpSessions() const;

  // On the I/O thread.
  void StartAccept();
  void OnAccept(beast::error_code ec, tcp::socket socket);
  void Admit(tcp::socket socket);
  void Refuse(tcp::socket socket, const std::string& message);  // 503 + Retry-After, close
  // Records an exception caught while serving a connection (stderr + counter).
  void NoteException(const char* where, const char* what);
  void OnSnapshot();  // a new snapshot was published: offer it to the due sessions
  void BroadcastEvent(std::shared_ptr<const std::string> frame);
  void BeginShutdown();
  void PollShutdown();
  void ForceCloseAll();
  void ArmStallCheck();
  std::string NextSessionId();

  const ApiServerOptions options;
  ApiService* const service;
  const std::string instance_id;  // random per server run (lets a client tell restarts apart)
  std::atomic<std::uint16_t> bound_port{0};
  std::atomic<bool> shutting_down{false};
  std::atomic<bool> snapshot_pending{false};
  std::atomic<std::uint64_t> next_session{1};

  // Counters.
  std::atomic<std::uint64_t> state_frames_sent{0};
  std::atomic<std::uint64_t> state_frames_replaced{0};
  std::atomic<std::uint64_t> ws_closed_slow{0};
  std::atomic<std::uint64_t> connections_refused{0};
  std::atomic<std::uint64_t> exceptions_caught{0};
  std::atomic<std::size_t> rejections_in_flight{0};

  ConnectionLimiter limiter;

  mutable std::mutex registry_mutex;
  std::unordered_map<WsSession*, std::weak_ptr<WsSession>> ws_sessions;
  std::unordered_map<HttpSession*, std::weak_ptr<HttpSession>> http_sessions;

  std::mutex post_mutex;
  bool accepting_posts = true;

  // Declared last: destroyed first, while the registry above still exists (sessions
  // unregister in their destructors, which run when the io_context drops their handlers).
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  net::signal_set signals{ioc};
  net::steady_timer grace_timer{ioc};
  net::steady_timer poll_timer{ioc};
  net::steady_timer stall_timer{ioc};
  int signals_seen = 0;
};

}  // namespace safefall
