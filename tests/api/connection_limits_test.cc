// Connection exhaustion over real loopback sockets: hundreds of idle and half-open connections
// (from other loopback addresses, 127.0.0.0/8 is all local) must not lock a fresh client out;
// over the limits the server answers 503 with Retry-After; the header deadline frees the slots
// of connections that never complete a request.
#include <sys/resource.h>

#include "api_test_util.h"
#include "server/api/connection_limiter.h"

namespace safefall::testing {
namespace {

using namespace std::chrono_literals;

// Opens `n` connections from `source` and optionally writes `prefix` on each (a half-open
// request). The sockets stay open until the object dies.
class Crowd {
 public:
  Crowd(std::uint16_t port, const std::string& source, int n, const std::string& prefix = {}) {
    for (int i = 0; i < n; ++i) {
      auto s = std::make_unique<tcp::socket>(ioc_);
      beast::error_code ec;
      s->open(tcp::v4(), ec);
      if (!ec) s->bind(tcp::endpoint(net::ip::make_address(source), 0), ec);
      if (!ec) s->connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port), ec);
      if (!ec && !prefix.empty()) net::write(*s, net::buffer(prefix), ec);
      if (!ec) ++connected_;
      sockets_.push_back(std::move(s));
    }
  }
  int connected() const { return connected_; }
  // How many of the sockets the server has closed (EOF or reset on a non-blocking read).
  int ClosedByServer() {
    int closed = 0;
    for (auto& s : sockets_) {
      if (!s->is_open()) continue;
      s->non_blocking(true);
      char buf[512];
      beast::error_code ec;
      for (;;) {
        s->read_some(net::buffer(buf), ec);
        if (ec) break;
      }
      if (ec != net::error::would_block) ++closed;
    }
    return closed;
  }

 private:
  net::io_context ioc_;
  std::vector<std::unique_ptr<tcp::socket>> sockets_;
  int connected_ = 0;
};

// A fresh client's request from 127.0.0.1, timed.
struct Timed {
  HttpResult result;
  double seconds = 0;
};
Timed TimedHealth(std::uint16_t port) {
  const auto t0 = std::chrono::steady_clock::now();
  Timed t;
  t.result = Get(port, "/api/v1/health");
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return t;
}

void RaiseFdLimit() {
  rlimit r{};
  if (getrlimit(RLIMIT_NOFILE, &r) == 0 && r.rlim_cur < r.rlim_max) {
    r.rlim_cur = std::min<rlim_t>(r.rlim_max, 8192);
    setrlimit(RLIMIT_NOFILE, &r);
  }
}

TEST(ConnectionLimiter, CountsPerClientAndInTotal) {
  ConnectionLimiter limiter(3, 2);
  ConnectionLimiter::Verdict v;
  const auto a = net::ip::make_address("10.0.0.1");
  const auto b = net::ip::make_address("10.0.0.2");
  auto s1 = limiter.TryAcquire(a, &v);
  auto s2 = limiter.TryAcquire(a, &v);
  EXPECT_TRUE(s1 && s2);
  EXPECT_FALSE(limiter.TryAcquire(a, &v));
  EXPECT_EQ(v, ConnectionLimiter::Verdict::kClientFull);
  auto s3 = limiter.TryAcquire(b, &v);
  EXPECT_TRUE(s3);
  EXPECT_FALSE(limiter.TryAcquire(net::ip::make_address("10.0.0.3"), &v));
  EXPECT_EQ(v, ConnectionLimiter::Verdict::kServerFull);
  { auto moved = std::move(s1); }  // released by its last owner
  EXPECT_EQ(limiter.total(), 2u);
  EXPECT_EQ(limiter.for_client(a), 1u);
  // IPv6: one /64 is one client; IPv4-mapped addresses are the IPv4 client.
  EXPECT_EQ(ConnectionLimiter::ClientKey(net::ip::make_address("2001:db8::1")),
            ConnectionLimiter::ClientKey(net::ip::make_address("2001:db8::ffff:2")));
  EXPECT_NE(ConnectionLimiter::ClientKey(net::ip::make_address("2001:db8:0:1::1")),
            ConnectionLimiter::ClientKey(net::ip::make_address("2001:db8::1")));
  EXPECT_EQ(ConnectionLimiter::ClientKey(net::ip::make_address("::ffff:10.0.0.1")), "10.0.0.1");
}

// 300 idle sockets and 100 half-open requests from two other hosts: a fresh client is served
// at once, because no client holds more than its per-client share.
TEST(ConnectionLimits, HundredsOfIdleAndHalfOpenSocketsDoNotLockOutAFreshClient) {
  RaiseFdLimit();
  ApiServerOptions options;  // the defaults: 256 in total, 64 per client, 5 s header deadline
  TestServer server(options);
  ASSERT_TRUE(server.ok());
  Crowd idle(server.port(), "127.0.0.2", 300);
  Crowd half_open(server.port(), "127.0.0.3", 100, "GET /api/v1/health HTTP/1.1\r\nHost: x");
  EXPECT_GE(idle.connected() + half_open.connected(), 350);  // the kernel accepts them all
  std::this_thread::sleep_for(300ms);                        // the server has seen them
  for (int i = 0; i < 5; ++i) {
    const Timed t = TimedHealth(server.port());
    EXPECT_EQ(t.result.status, 200);
    EXPECT_LT(t.seconds, 2.0);  // bound, not a speed claim: locked out would mean 5-30 s
  }
  const ServerStats stats = server.server().Stats();
  EXPECT_LE(stats.http_sessions, 2u * options.max_connections_per_client + 1);
  EXPECT_GE(stats.connections_refused, 300u + 100u - 2u * options.max_connections_per_client);
}

// Over the per-client cap a client gets 503 with Retry-After (not a silent close).
TEST(ConnectionLimits, OverThePerClientCapIs503WithRetryAfter) {
  ApiServerOptions options;
  options.max_connections_per_client = 8;
  TestServer server(options);
  ASSERT_TRUE(server.ok());
  Crowd mine(server.port(), "127.0.0.1", 8);
  std::this_thread::sleep_for(200ms);
  const HttpResult r = Get(server.port(), "/api/v1/health");
  EXPECT_EQ(r.status, 503);
  EXPECT_EQ(r.ErrorCode(), "backend_unavailable");
  EXPECT_NE(r.body.find("too many connections"), std::string::npos) << r.body;
  EXPECT_EQ(std::string(r.headers["Retry-After"]), "2");
}

// The whole server full (from many hosts): a fresh client gets 503 + Retry-After, and once the
// header deadline has closed the connections that never sent a request it is served again.
TEST(ConnectionLimits, FullServerAnswers503AndRecoversAfterTheHeaderDeadline) {
  RaiseFdLimit();
  ApiServerOptions options;
  options.max_connections = 64;
  options.max_connections_per_client = 16;
  options.http_header_timeout_s = 1.0;
  TestServer server(options);
  ASSERT_TRUE(server.ok());
  std::vector<std::unique_ptr<Crowd>> crowds;
  for (int host = 2; host <= 5; ++host) {
    crowds.push_back(std::make_unique<Crowd>(server.port(), "127.0.0." + std::to_string(host), 16));
  }
  std::this_thread::sleep_for(200ms);
  const HttpResult full = Get(server.port(), "/api/v1/health");
  EXPECT_EQ(full.status, 503);
  EXPECT_FALSE(std::string(full.headers["Retry-After"]).empty());
  // Within the header deadline (+ slack for a loaded machine) the idle sockets are closed.
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  while (std::chrono::steady_clock::now() - t0 < 10s) {
    status = Get(server.port(), "/api/v1/health").status;
    if (status == 200) break;
    std::this_thread::sleep_for(100ms);
  }
  EXPECT_EQ(status, 200);
  // Every one of the idle sockets is closed by its header deadline (they expire together;
  // the first freed slot already served the request above).
  int closed = 0;
  while (std::chrono::steady_clock::now() - t0 < 15s) {
    closed = 0;
    for (auto& c : crowds) closed += c->ClosedByServer();
    if (closed == 64) break;
    std::this_thread::sleep_for(200ms);
  }
  EXPECT_EQ(closed, 64);
}

// The header deadline is short; the idle timeout between keep-alive requests is longer.
TEST(ConnectionLimits, HeaderDeadlineAppliesToTheRequestNotToKeepAliveIdling) {
  ApiServerOptions options;
  options.http_header_timeout_s = 0.5;
  options.http_idle_timeout_s = 3.0;
  TestServer server(options);
  ASSERT_TRUE(server.ok());
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), server.port()));
  http::request<http::empty_body> req{http::verb::get, "/api/v1/health", 11};
  req.set(http::field::host, "127.0.0.1");
  beast::flat_buffer buffer;
  for (int i = 0; i < 2; ++i) {
    http::write(stream, req);
    http::response<http::string_body> res;
    http::read(stream, buffer, res);
    EXPECT_EQ(res.result_int(), 200u);
    std::this_thread::sleep_for(1s);  // idle longer than the header deadline: still open
  }
  // A request line that never ends: closed after the header deadline.
  stream.socket().write_some(net::buffer(std::string("GET /api/v1/health HTTP/1.1\r\n")));
  const auto t0 = std::chrono::steady_clock::now();
  char buf[64];
  beast::error_code ec;
  stream.socket().read_some(net::buffer(buf), ec);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(ec == net::error::eof || ec == net::error::connection_reset) << ec.message();
  EXPECT_LT(took, 2.5);  // 0.5 s deadline; the 3 s idle timeout would be later
}

}  // namespace
}  // namespace safefall::testing
