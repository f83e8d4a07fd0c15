// Internal to server/api: one WebSocket connection at /api/v1/ws (docs/api.md *WebSocket*).
//
// Reads client ops (≤ ws_message_max_bytes, else Beast closes with 1009) and answers each with
// an id'd reply; streams state frames at the subscribed rate through a latest-only slot (a slow
// client gets fewer frames, never a queue); replies and events go through a bounded reliable
// FIFO, and the session is closed with 1008 when it overflows or a write stalls. An exception
// thrown while a message is handled is answered with an internal_error reply. All state is
// on the connection's strand; other threads only post.
#pragma once

#include <atomic>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <memory>
#include <string>

#include "server/api/server_context.h"

namespace safefall {

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  using Clock = std::chrono::steady_clock;

  WsSession(tcp::socket&& socket, ApiServer::Impl& server, std::string session_id,
            ConnectionLimiter::Slot slot);
  ~WsSession();

  // Accepts the upgrade request (already checked for path, Origin and token).
  void Run(boost::beast::http::request<boost::beast::http::string_body> request);

  // Any thread (post onto the strand).
  void SendReliable(std::shared_ptr<const std::string> message);
  void OfferState(std::shared_ptr<const std::string> frame);
  void Close(boost::beast::websocket::close_code code, std::string reason);
  void ForceClose();
  void CheckStall(Clock::time_point now);

  // Rate gate for the state stream, called by the broadcaster (any thread): true if a frame is
  // due at `now` (and books the next one).
  bool ClaimFrame(Clock::time_point now, Clock::duration publish_period);
  std::size_t BufferedBytes() const { return buffered_bytes_.load(); }

 private:
  void OnAccept(beast::error_code ec);
  void DoRead();
  void OnRead(beast::error_code ec, std::size_t bytes);
  void HandleMessage(const std::string& text);
  void HandleMessageGuarded(const std::string& text);
  void QueueReliable(std::shared_ptr<const std::string> message);  // on the strand
  void SetRate(double rate_hz);
  void DoWrite();
  void OnWrite(beast::error_code ec, std::size_t bytes);
  void UpdateBuffered();

  boost::beast::websocket::stream<beast::tcp_stream> ws_;
  ApiServer::Impl& server_;
  const std::string session_id_;
  ConnectionLimiter::Slot slot_;
  beast::flat_buffer buffer_;

  bool open_ = false;  // handshake done, not closing
  bool close_started_ = false;
  bool writing_ = false;
  bool in_flight_is_state_ = false;
  Clock::time_point write_started_;
  std::shared_ptr<const std::string> in_flight_;
  std::shared_ptr<const std::string> pending_state_;
  std::deque<std::shared_ptr<const std::string>> reliable_;
  std::size_t reliable_bytes_ = 0;

  std::atomic<std::int64_t> period_ns_{0};    // 0: not streaming
  std::atomic<std::int64_t> next_due_ns_{0};  // steady_clock ns of the next due frame
  std::atomic<std::size_t> buffered_bytes_{0};
};

}  // namespace safefall
