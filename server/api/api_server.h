// The HTTP + WebSocket server (docs/api.md) on Boost.Beast 1.74: one port, one I/O thread (the one
// that calls Run()), a strand per connection. HTTP routes and static files in HttpSession,
// the state/event stream and ops in WsSession; both call ApiService.
//
// Reads: the LiveSession's published snapshots and events, client requests. Writes: responses,
// WebSocket frames. Never blocks: commands travel through the LiveSession mailbox and their
// replies are posted back to the connection's strand. Params: ApiServerOptions.
//
// Lifetime: construct after the LiveSession/TrialStore/TrialRunner and destroy before them;
// stop the LiveSession and TrialRunner only after Run() has returned.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "server/api/api_service.h"
#include "server/common/build_paths.h"

namespace safefall {

struct ApiServerOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8080;  // 0: any free port (read it back with port())
  std::string token;          // empty: no token; required for a non-loopback host
  std::string web_root = DefaultWebDir();
  bool handle_signals = false;  // SIGINT/SIGTERM start the graceful shutdown (second: force)

  // Limits.
  std::size_t body_limit_bytes = 64 * 1024;         // HTTP body → 413 beyond
  std::size_t header_limit_bytes = 8 * 1024;        // HTTP header block → 431 beyond
  std::size_t ws_message_max_bytes = 64 * 1024;     // → close 1009 beyond
  std::size_t ws_reliable_max_bytes = 1024 * 1024;  // queued replies/events → close 1008 beyond
  std::size_t ws_reliable_max_messages = 1024;
  std::size_t max_connections = 256;            // → 503 + Retry-After beyond
  std::size_t max_connections_per_client = 64;  // per IPv4 address / IPv6 /64 → 503 beyond
  std::size_t max_rejections_in_flight = 64;    // 503s being written; beyond: closed at once
  double retry_after_s = 2.0;                   // Retry-After of those 503s
  int socket_send_buffer_bytes = 128 * 1024;    // SO_SNDBUF of accepted sockets (0: OS default)

  // Timeouts.
  double http_header_timeout_s = 5.0;  // request line + headers within this of their start
  double http_idle_timeout_s = 30.0;   // keep-alive idle between requests; body after header
  double ws_handshake_timeout_s = 10.0;
  double ws_idle_timeout_s = 60.0;         // ping after half of it, close after all of it
  double ws_write_stall_timeout_s = 30.0;  // no write progress for this long → close
  double shutdown_grace_s = 3.0;           // then every connection is closed hard

  double default_stream_rate_hz = 30.0;  // state frames before the client subscribes

  // Tests only: called with ("http", target) before each HTTP request is routed and with
  // ("ws", message) before each WebSocket message is handled; it may throw (fault injection).
  std::function<void(std::string_view where, std::string_view what)> fault_hook;
};

// Counters for tests and the benchmark (thread-safe).
struct ServerStats {
  std::size_t http_sessions = 0;
  std::size_t ws_sessions = 0;
  std::size_t max_ws_buffered_bytes = 0;  // worst session: queued + pending + in-flight bytes
  std::uint64_t state_frames_sent = 0;
  std::uint64_t state_frames_replaced = 0;  // latest-only slot overwritten before it was sent
  std::uint64_t ws_closed_slow = 0;         // sessions closed for reliable-queue overflow/stall
  std::uint64_t connections_refused = 0;    // over max_connections(_per_client): 503 or closed
  std::uint64_t exceptions_caught = 0;      // thrown while serving a connection, answered 500
};

class ApiServer {
 public:
  ApiServer(ApiServerOptions options, ApiService* service);
  ~ApiServer();
  ApiServer(const ApiServer&) = delete;
  ApiServer& operator=(const ApiServer&) = delete;

  // Checks the bind rule (security.h), binds and listens. False and *error on failure.
  [[nodiscard]] bool Listen(std::string* error);
  std::uint16_t port() const;
  // Runs the I/O loop on the calling thread until the shutdown has completed.
  void Run();
  // Thread-safe: starts the graceful shutdown (stop accepting, close WebSockets with
  // going_away, finish in-flight responses, hard-close what is left after the grace period).
  void Shutdown();
  ServerStats Stats() const;

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace safefall
