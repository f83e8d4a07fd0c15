#include "server/api/ws_session.h"

#include <algorithm>
#include <cmath>

#include "server/api/json_codec.h"

namespace safefall {
namespace {

namespace websocket = boost::beast::websocket;
namespace http = boost::beast::http;
using nlohmann::json;

std::int64_t Ns(WsSession::Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

json IdJson(const std::optional<std::int64_t>& id) { return id ? json(*id) : json(nullptr); }

std::shared_ptr<const std::string> ReplyFrame(const std::optional<std::int64_t>& id,
                                              const ApiResult& r) {
  json j{{"type", "reply"}, {"id", IdJson(id)}, {"ok", r.ok()}};
  if (r.ok()) {
    j["result"] = r.body;
  } else {
    j["error"] = ErrorJson(r.error);
  }
  return std::make_shared<const std::string>(DumpJson(j));
}

std::chrono::steady_clock::duration Seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}

}  // namespace

WsSession::WsSession(tcp::socket&& socket, ApiServer::Impl& server, std::string session_id,
                     ConnectionLimiter::Slot slot)
    : ws_(std::move(socket)),
      server_(server),
      session_id_(std::move(session_id)),
      slot_(std::move(slot)) {}

WsSession::~WsSession() { server_.Unregister(this); }

void WsSession::Run(http::request<http::string_body> request) {
  const ApiServerOptions& o = server_.options;
  websocket::stream_base::timeout timeout;
  timeout.handshake_timeout = Seconds(o.ws_handshake_timeout_s);
  timeout.idle_timeout = Seconds(o.ws_idle_timeout_s);
  timeout.keep_alive_pings = true;  // Beast 1.74: pings keep idle clients alive
  ws_.set_option(timeout);
  ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
    res.set(http::field::server, "safefall/" SAFEFALL_VERSION);
  }));
  ws_.read_message_max(o.ws_message_max_bytes);
  ws_.auto_fragment(false);
  ws_.async_accept(request, beast::bind_front_handler(&WsSession::OnAccept, shared_from_this()));
}

void WsSession::OnAccept(beast::error_code ec) {
  if (ec) return;  // handshake failed or timed out: the session ends here
  server_.Register(this, weak_from_this());
  open_ = true;
  SetRate(server_.options.default_stream_rate_hz);
  const json hello{{"type", "hello"},
                   {"session_id", session_id_},
                   {"server_id", server_.instance_id},
                   {"model_url", "/api/v1/model"},
                   {"version", SAFEFALL_VERSION},
                   {"backend", server_.service->live().Capabilities().backend},
                   {"capabilities", ToJson(server_.service->live().Capabilities())},
                   {"rate_hz", server_.options.default_stream_rate_hz},
                   {"max_message_bytes", server_.options.ws_message_max_bytes}};
  QueueReliable(std::make_shared<const std::string>(DumpJson(hello)));
  if (server_.shutting_down) {
    Close(websocket::close_code::going_away, "server shutting down");
  }
  DoRead();
}

void WsSession::DoRead() {
  ws_.async_read(buffer_, beast::bind_front_handler(&WsSession::OnRead, shared_from_this()));
}

void WsSession::OnRead(beast::error_code ec, std::size_t /*bytes*/) {
  if (ec) {
    // closed (normal close), message_too_big (Beast has sent 1009), timeout, reset, aborted:
    // in every case the connection is over. Return without reading again.
    open_ = false;
    return;
  }
  if (!ws_.got_text()) {
    buffer_.consume(buffer_.size());
    QueueReliable(ReplyFrame(
        std::nullopt,
        ApiResult::Fail({"bad_request", "binary messages are not supported; send JSON text", ""})));
  } else {
    const std::string text = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    HandleMessageGuarded(text);
  }
  DoRead();
}

void WsSession::HandleMessageGuarded(const std::string& text) {
  try {
    if (server_.options.fault_hook) server_.options.fault_hook("ws", text);
    HandleMessage(text);
    return;
  } catch (const std::exception& e) {
    server_.NoteException("ws", e.what());
  } catch (...) {
    server_.NoteException("ws", "unknown exception");
  }
  QueueReliable(
      ReplyFrame(std::nullopt, ApiResult::Fail({"internal_error", "internal error", ""})));
}

void WsSession::HandleMessage(const std::string& text) {
  WsRequest request;
  ApiError error;
  if (!ParseWsMessage(text, &request, &error)) {
    QueueReliable(ReplyFrame(request.id, ApiResult::Fail(std::move(error))));
    return;
  }
  if (request.op == "subscribe") {
    double rate_hz = 0;
    if (!ParseSubscribe(request.body, &rate_hz, &error)) {
      QueueReliable(ReplyFrame(request.id, ApiResult::Fail(std::move(error))));
      return;
    }
    SetRate(rate_hz);
    QueueReliable(ReplyFrame(request.id, ApiResult::Ok(json{{"rate_hz", rate_hz}})));
    return;
  }
  auto self = shared_from_this();
  const std::optional<std::int64_t> id = request.id;
  server_.service->Dispatch(request.op, request.body, [self, id](ApiResult result) {
    // Runs on the calling thread (validation error) or the loop / trial thread: encode here,
    // then hop onto the strand.
    auto frame = ReplyFrame(id, result);
    self->server_.PostTo(self->ws_.get_executor(), [self, frame = std::move(frame)]() mutable {
      self->QueueReliable(std::move(frame));
    });
  });
}

void WsSession::SetRate(double rate_hz) {
  if (rate_hz <= 0) {
    period_ns_ = 0;
    pending_state_.reset();
    UpdateBuffered();
    return;
  }
  period_ns_ = static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
  next_due_ns_ = 0;  // the next published frame is due
}

bool WsSession::ClaimFrame(Clock::time_point now, Clock::duration publish_period) {
  const std::int64_t period = period_ns_.load();
  if (period <= 0) return false;
  const std::int64_t t = Ns(now);
  const std::int64_t tolerance =
      std::chrono::duration_cast<std::chrono::nanoseconds>(publish_period).count() / 2;
  const std::int64_t due = next_due_ns_.load();
  if (t + tolerance < due) return false;
  std::int64_t next = (due == 0 ? t : due) + period;
  if (next < t) next = t + period;  // fell behind (e.g. stalled publisher): no burst
  next_due_ns_ = next;
  return true;
}

void WsSession::SendReliable(std::shared_ptr<const std::string> message) {
  net::post(ws_.get_executor(), [self = shared_from_this(), m = std::move(message)]() mutable {
    self->QueueReliable(std::move(m));
  });
}

void WsSession::OfferState(std::shared_ptr<const std::string> frame) {
  net::post(ws_.get_executor(), [self = shared_from_this(), f = std::move(frame)]() mutable {
    if (!self->open_ || self->period_ns_.load() <= 0) return;
    if (self->pending_state_) ++self->server_.state_frames_replaced;
    self->pending_state_ = std::move(f);  // latest only
    self->UpdateBuffered();
    self->DoWrite();
  });
}

void WsSession::QueueReliable(std::shared_ptr<const std::string> message) {
  if (!open_) return;
  const ApiServerOptions& o = server_.options;
  if (reliable_bytes_ + message->size() > o.ws_reliable_max_bytes ||
      reliable_.size() + 1 > o.ws_reliable_max_messages) {
    ++server_.ws_closed_slow;
    Close(websocket::close_code::policy_error, "slow consumer: reply/event queue overflow");
    return;
  }
  reliable_bytes_ += message->size();
  reliable_.push_back(std::move(message));
  UpdateBuffered();
  DoWrite();
}

void WsSession::DoWrite() {
  if (writing_ || !open_) return;
  if (!reliable_.empty()) {
    in_flight_ = std::move(reliable_.front());
    reliable_.pop_front();
    reliable_bytes_ -= in_flight_->size();
    in_flight_is_state_ = false;
  } else if (pending_state_) {
    in_flight_ = std::move(pending_state_);
    pending_state_.reset();
    in_flight_is_state_ = true;
  } else {
    return;
  }
  writing_ = true;
  write_started_ = Clock::now();
  UpdateBuffered();
  ws_.text(true);
  ws_.async_write(net::buffer(*in_flight_),
                  beast::bind_front_handler(&WsSession::OnWrite, shared_from_this()));
}

void WsSession::OnWrite(beast::error_code ec, std::size_t /*bytes*/) {
  writing_ = false;
  if (in_flight_is_state_ && !ec) ++server_.state_frames_sent;
  in_flight_.reset();
  UpdateBuffered();
  if (ec) {
    open_ = false;
    return;
  }
  DoWrite();
}

void WsSession::Close(websocket::close_code code, std::string reason) {
  net::dispatch(
      ws_.get_executor(), [self = shared_from_this(), code, reason = std::move(reason)]() {
        if (self->close_started_) return;
        self->close_started_ = true;
        self->open_ = false;
        self->reliable_.clear();
        self->reliable_bytes_ = 0;
        self->pending_state_.reset();
        self->UpdateBuffered();
        // The read loop keeps running and completes with error::closed (stream.hpp async_close).
        self->ws_.async_close(websocket::close_reason(code, reason), [self](beast::error_code) {});
      });
}

void WsSession::ForceClose() {
  net::dispatch(ws_.get_executor(), [self = shared_from_this()]() {
    self->open_ = false;
    beast::error_code ec;
    beast::get_lowest_layer(self->ws_).socket().close(ec);
  });
}

void WsSession::CheckStall(Clock::time_point now) {
  net::post(ws_.get_executor(), [self = shared_from_this(), now]() {
    if (!self->writing_) return;
    if (now - self->write_started_ > Seconds(self->server_.options.ws_write_stall_timeout_s)) {
      ++self->server_.ws_closed_slow;
      self->ForceClose();
    }
  });
}

void WsSession::UpdateBuffered() {
  buffered_bytes_ = reliable_bytes_ + (pending_state_ ? pending_state_->size() : 0) +
                    (in_flight_ ? in_flight_->size() : 0);
}

}  // namespace safefall
