#include "server/api/api_server.h"

#include <array>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <random>
#include <sstream>
#include <vector>

#include "server/api/http_session.h"
#include "server/api/json_codec.h"
#include "server/api/security.h"
#include "server/api/server_context.h"
#include "server/api/ws_session.h"

namespace safefall {
namespace {

using nlohmann::json;

constexpr auto kShutdownPollPeriod = std::chrono::milliseconds(20);
constexpr auto kStallCheckPeriod = std::chrono::seconds(1);

std::string RandomHex(int bytes) {
  std::random_device rd;
  std::ostringstream s;
  for (int i = 0; i < bytes; ++i) {
    s << std::hex << ((rd() >> 4) & 0xf) << (rd() & 0xf);
  }
  return s.str();
}

std::chrono::steady_clock::duration Seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}

std::string EventFrame(const SessionEvent& e) {
  json j{{"type", "event"}, {"event", e.event}, {"t", e.t_s}};
  if (!e.detail.empty()) j["detail"] = e.detail;
  if (e.trial_id > 0) j["trial_id"] = e.trial_id;
  if (e.push_id > 0) j["push_id"] = e.push_id;
  if (!e.cause.empty()) j["cause"] = e.cause;
  return DumpJson(j);
}

// A refused connection: writes the canned 503, shuts down its side and reads (drops) what the
// client still sends for at most kRejectLinger, so that the 503 is not lost to a reset.
constexpr auto kRejectLinger = std::chrono::seconds(1);

class Rejection : public std::enable_shared_from_this<Rejection> {
 public:
  Rejection(tcp::socket socket, std::string response, std::atomic<std::size_t>* in_flight)
      : socket_(std::move(socket)),
        timer_(socket_.get_executor()),
        response_(std::move(response)),
        in_flight_(in_flight) {
    ++*in_flight_;
  }
  ~Rejection() { --*in_flight_; }

  void Start() {
    timer_.expires_after(kRejectLinger);
    timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
      if (!ec) self->Finish();
    });
    net::async_write(socket_, net::buffer(response_),
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       if (ec) return self->Finish();
                       self->socket_.shutdown(tcp::socket::shutdown_send, ec);
                       self->Drain();
                     });
  }

 private:
  void Drain() {
    socket_.async_read_some(net::buffer(sink_),
                            [self = shared_from_this()](beast::error_code ec, std::size_t) {
                              if (ec) return self->Finish();
                              self->Drain();
                            });
  }
  void Finish() {
    beast::error_code ignored;
    timer_.cancel();
    socket_.close(ignored);
  }

  tcp::socket socket_;
  net::steady_timer timer_;
  std::string response_;
  std::array<char, 1024> sink_{};
  std::atomic<std::size_t>* in_flight_;
};

}  // namespace

// ---- Impl ----------------------------------------------------------------------------------

ApiServer::Impl::Impl(ApiServerOptions o, ApiService* s)
    : options(std::move(o)),
      service(s),
      instance_id(RandomHex(8)),
      limiter(options.max_connections, options.max_connections_per_client) {}

void ApiServer::Impl::Register(WsSession* s, std::weak_ptr<WsSession> w) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  ws_sessions[s] = std::move(w);
}
void ApiServer::Impl::Unregister(WsSession* s) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  ws_sessions.erase(s);
}
void ApiServer::Impl::Register(HttpSession* s, std::weak_ptr<HttpSession> w) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  http_sessions[s] = std::move(w);
}
void ApiServer::Impl::Unregister(HttpSession* s) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  http_sessions.erase(s);
}
std::size_t ApiServer::Impl::ConnectionCount() const {
  std::lock_guard<std::mutex> lock(registry_mutex);
  return ws_sessions.size() + http_sessions.size();
}

std::vector<std::shared_ptr<WsSession>> ApiServer::Impl::LiveWsSessions() const {
  std::vector<std::shared_ptr<WsSession>> out;
  std::lock_guard<std::mutex> lock(registry_mutex);
  for (auto& [raw, weak] : ws_sessions) {
    if (auto s = weak.lock()) out.push_back(std::move(s));
  }
  return out;  // released by the caller, outside the lock (a destructor unregisters)
}

std::vector<std::shared_ptr<HttpSession>> ApiServer::Impl::LiveHttpSessions() const {
  std::vector<std::shared_ptr<HttpSession>> out;
  std::lock_guard<std::mutex> lock(registry_mutex);
  for (auto& [raw, weak] : http_sessions) {
    if (auto s = weak.lock()) out.push_back(std::move(s));
  }
  return out;
}

std::string ApiServer::Impl::NextSessionId() {
  return instance_id + "-" + std::to_string(next_session++);
}

void ApiServer::Impl::StartAccept() {
  acceptor.async_accept(net::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
    OnAccept(ec, std::move(socket));
  });
}

void ApiServer::Impl::OnAccept(beast::error_code ec, tcp::socket socket) {
  if (shutting_down || !acceptor.is_open()) return;
  if (!ec) {
    try {
      Admit(std::move(socket));
    } catch (const std::exception& e) {
      NoteException("accept", e.what());
    } catch (...) {
      NoteException("accept", "unknown exception");
    }
  }
  StartAccept();  // always re-armed: nothing a connection does stops the accept loop
}

void ApiServer::Impl::Admit(tcp::socket socket) {
  beast::error_code ec;
  const tcp::endpoint peer = socket.remote_endpoint(ec);
  if (ec) return;  // already gone
  ConnectionLimiter::Verdict verdict;
  ConnectionLimiter::Slot slot = limiter.TryAcquire(peer.address(), &verdict);
  if (!slot) {
    ++connections_refused;
    return Refuse(std::move(socket), verdict == ConnectionLimiter::Verdict::kServerFull
                                         ? "too many connections"
                                         : "too many connections from this client");
  }
  socket.set_option(tcp::no_delay(true), ec);  // small frames leave at once (no Nagle delay)
  if (options.socket_send_buffer_bytes > 0) {
    socket.set_option(net::socket_base::send_buffer_size(options.socket_send_buffer_bytes), ec);
  }
  std::make_shared<HttpSession>(std::move(socket), *this, std::move(slot))->Run();
}

void ApiServer::Impl::Refuse(tcp::socket socket, const std::string& message) {
  if (rejections_in_flight >= options.max_rejections_in_flight) {
    beast::error_code ignored;
    socket.close(ignored);  // a flood: no answer, but no cost either
    return;
  }
  const long retry_after = std::max(1L, std::lround(options.retry_after_s));
  const std::string body = ErrorBody({"backend_unavailable", message, ""});
  std::string response = "HTTP/1.1 503 Service Unavailable\r\nServer: safefall/" SAFEFALL_VERSION
                         "\r\nContent-Type: application/json\r\nCache-Control: no-store\r\n"
                         "Retry-After: " +
                         std::to_string(retry_after) +
                         "\r\nConnection: close\r\nContent-Length: " + std::to_string(body.size()) +
                         "\r\n\r\n" + body;
  std::make_shared<Rejection>(std::move(socket), std::move(response), &rejections_in_flight)
      ->Start();
}

void ApiServer::Impl::NoteException(const char* where, const char* what) {
  ++exceptions_caught;
  std::fprintf(stderr, "safefall: exception while serving a connection (%s): %s\n", where, what);
}

void ApiServer::Impl::OnSnapshot() {
  snapshot_pending = false;
  if (shutting_down) return;
  std::vector<std::shared_ptr<WsSession>> due = LiveWsSessions();
  const auto now = std::chrono::steady_clock::now();
  const auto publish_period =
      Seconds(1.0 / std::max(1.0, service->live().options().publish_rate_hz));
  std::erase_if(due, [&](const auto& s) { return !s->ClaimFrame(now, publish_period); });
  if (due.empty()) return;
  // Encoded once per published snapshot, shared by every session.
  json j = ToJson(*service->live().LatestSnapshot());
  j["type"] = "state";
  auto frame = std::make_shared<const std::string>(DumpJson(j));
  for (auto& s : due) s->OfferState(frame);
}

void ApiServer::Impl::BroadcastEvent(std::shared_ptr<const std::string> frame) {
  for (auto& s : LiveWsSessions()) s->SendReliable(frame);
}

void ApiServer::Impl::ArmStallCheck() {
  stall_timer.expires_after(kStallCheckPeriod);
  stall_timer.async_wait([this](beast::error_code ec) {
    if (ec || shutting_down) return;
    const auto now = std::chrono::steady_clock::now();
    for (auto& s : LiveWsSessions()) s->CheckStall(now);
    ArmStallCheck();
  });
}

void ApiServer::Impl::BeginShutdown() {
  if (shutting_down.exchange(true)) return;
  beast::error_code ec;
  acceptor.close(ec);
  stall_timer.cancel();
  const auto ws = LiveWsSessions();
  const auto http = LiveHttpSessions();
  for (auto& s : ws) {
    s->Close(boost::beast::websocket::close_code::going_away, "server shutting down");
  }
  for (auto& s : http) s->Shutdown();
  grace_timer.expires_after(Seconds(options.shutdown_grace_s));
  grace_timer.async_wait([this](beast::error_code e) {
    if (!e) ForceCloseAll();
  });
  PollShutdown();
}

void ApiServer::Impl::PollShutdown() {
  if (ConnectionCount() == 0) {
    // Nothing left: release the last sources of work so that ioc.run() returns.
    grace_timer.cancel();
    beast::error_code ec;
    signals.cancel(ec);
    std::lock_guard<std::mutex> lock(post_mutex);
    accepting_posts = false;
    return;
  }
  poll_timer.expires_after(kShutdownPollPeriod);
  poll_timer.async_wait([this](beast::error_code ec) {
    if (!ec) PollShutdown();
  });
}

void ApiServer::Impl::ForceCloseAll() {
  const auto ws = LiveWsSessions();
  const auto http = LiveHttpSessions();
  for (auto& s : ws) s->ForceClose();
  for (auto& s : http) s->ForceClose();
}

// ---- ApiServer -----------------------------------------------------------------------------

ApiServer::ApiServer(ApiServerOptions options, ApiService* service)
    : impl_(std::make_shared<Impl>(std::move(options), service)) {
  Impl* impl = impl_.get();
  LiveSession& live = service->live();
  live.SetSnapshotSink([impl] {
    if (impl->snapshot_pending.exchange(true)) return;  // one notification in flight at most
    impl->PostTo(impl->ioc.get_executor(), [impl] { impl->OnSnapshot(); });
  });
  live.SetEventSink([impl](const SessionEvent& e) {
    auto frame = std::make_shared<const std::string>(EventFrame(e));
    impl->PostTo(impl->ioc.get_executor(), [impl, frame] { impl->BroadcastEvent(frame); });
  });
}

ApiServer::~ApiServer() {
  LiveSession& live = impl_->service->live();
  live.SetSnapshotSink(nullptr);
  live.SetEventSink(nullptr);
  {
    std::lock_guard<std::mutex> lock(impl_->post_mutex);
    impl_->accepting_posts = false;
  }
}

bool ApiServer::Listen(std::string* error) {
  Impl& s = *impl_;
  if (!CheckBindSecurity(s.options.host, s.options.token, error)) return false;
  beast::error_code ec;
  std::string host = s.options.host;
  if (host == "localhost") host = "127.0.0.1";
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  const net::ip::address address = net::ip::make_address(host, ec);
  if (ec) {
    *error = "--host " + s.options.host + " is not an IP address: " + ec.message();
    return false;
  }
  const tcp::endpoint endpoint{address, s.options.port};
  s.acceptor.open(endpoint.protocol(), ec);
  if (!ec) s.acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) s.acceptor.bind(endpoint, ec);
  if (!ec) s.acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) {
    *error = "cannot listen on " + s.options.host + ":" + std::to_string(s.options.port) + ": " +
             ec.message();
    beast::error_code ignored;
    s.acceptor.close(ignored);
    return false;
  }
  s.bound_port = s.acceptor.local_endpoint().port();
  s.StartAccept();
  s.ArmStallCheck();
  if (s.options.handle_signals) {
    s.signals.add(SIGINT);
    s.signals.add(SIGTERM);
    Impl* impl = impl_.get();
    struct Waiter {
      Impl* impl;
      void operator()(beast::error_code e, int /*signal*/) const {
        if (e) return;
        if (++impl->signals_seen == 1) {
          std::fputs("safefall: shutting down (again to force)\n", stderr);
          impl->signals.async_wait(Waiter{impl});  // before BeginShutdown, which may cancel it
          impl->BeginShutdown();
        } else {
          impl->ForceCloseAll();
          impl->ioc.stop();
        }
      }
    };
    s.signals.async_wait(Waiter{impl});
  }
  return true;
}

std::uint16_t ApiServer::port() const { return impl_->bound_port; }

void ApiServer::Run() {
  // The sessions catch what their own code throws; this is the last line: an exception out of
  // a handler (e.g. from inside Beast) ends that handler's connection, not the server. run()
  // may be called again after a handler threw.
  for (;;) {
    try {
      impl_->ioc.run();
      break;
    } catch (const std::exception& e) {
      impl_->NoteException("io", e.what());
    } catch (...) {
      impl_->NoteException("io", "unknown exception");
    }
  }
  impl_->ioc.restart();
}

void ApiServer::Shutdown() {
  Impl* impl = impl_.get();
  net::post(impl->ioc, [impl] { impl->BeginShutdown(); });
}

ServerStats ApiServer::Stats() const {
  ServerStats st;
  const auto ws = impl_->LiveWsSessions();
  st.ws_sessions = ws.size();
  st.http_sessions = impl_->LiveHttpSessions().size();
  for (const auto& s : ws) {
    st.max_ws_buffered_bytes = std::max(st.max_ws_buffered_bytes, s->BufferedBytes());
  }
  st.state_frames_sent = impl_->state_frames_sent;
  st.state_frames_replaced = impl_->state_frames_replaced;
  st.ws_closed_slow = impl_->ws_closed_slow;
  st.connections_refused = impl_->connections_refused;
  st.exceptions_caught = impl_->exceptions_caught;
  return st;
}

}  // namespace safefall
