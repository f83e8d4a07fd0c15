// Every HTTP route of docs/api.md over a real loopback socket: results, error codes (400, 401, 403,
// 404, 405, 409, 413, 431), static files (types, caching, traversal), security (token, Origin),
// limits and timeouts.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "api_test_util.h"
#include "server/api/security.h"

namespace safefall::testing {
namespace {

using namespace std::chrono_literals;

class HttpRoutes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    web_root_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                          ("safefall_web_" + std::to_string(::getpid())));
    const auto& root = *web_root_;
    std::filesystem::create_directories(root / "src");
    std::filesystem::create_directories(root / "sub");
    std::ofstream(root / "index.html") << "<!doctype html><title>safefall</title>";
    std::ofstream(root / "src" / "app.js") << "export const x = 1;\n";
    std::ofstream(root / "style.css") << "body{}";
    std::ofstream(root / "sub" / "index.html") << "sub";
    std::ofstream(root / "a b.txt") << "spaced";
    std::ofstream(root / ".secret") << "hidden";
    std::ofstream(root.parent_path() / ("safefall_outside_" + std::to_string(::getpid()))) << "x";
    std::error_code ec;
    std::filesystem::create_symlink(
        root.parent_path() / ("safefall_outside_" + std::to_string(::getpid())),
        root / "escape.txt", ec);
    ApiServerOptions options;
    options.web_root = root.string();
    server_ = new TestServer(options);
  }
  static void TearDownTestSuite() {
    delete server_;
    std::error_code ec;
    std::filesystem::remove_all(*web_root_, ec);
    std::filesystem::remove(
        web_root_->parent_path() / ("safefall_outside_" + std::to_string(::getpid())), ec);
    delete web_root_;
  }
  std::uint16_t port() const { return server_->port(); }
  static TestServer* server_;
  static std::filesystem::path* web_root_;
};
TestServer* HttpRoutes::server_ = nullptr;
std::filesystem::path* HttpRoutes::web_root_ = nullptr;

TEST_F(HttpRoutes, Health) {
  const HttpResult r = Get(port(), "/api/v1/health");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.headers[http::field::content_type], "application/json");
  const json j = r.Json();
  EXPECT_EQ(j["ok"], true);
  EXPECT_EQ(j["backend"], "sim");
  EXPECT_TRUE(j["profile"].is_string());
  EXPECT_EQ(j["version"], SAFEFALL_VERSION);
}

TEST_F(HttpRoutes, Model) {
  const json j = Get(port(), "/api/v1/model").Json();
  ASSERT_TRUE(j["bodies"].is_array());
  EXPECT_GT(j["bodies"].size(), 10u);
  EXPECT_TRUE(j["bodies"][0].contains("parent"));
  ASSERT_GT(j["geoms"].size(), 10u);
  for (const auto& g : j["geoms"]) {
    const std::string type = g["type"];
    EXPECT_TRUE(type == "box" || type == "sphere" || type == "capsule" || type == "cylinder" ||
                type == "plane" || type == "ellipsoid")
        << type;
    EXPECT_EQ(g["pos"].size(), 3u);
    EXPECT_EQ(g["quat"].size(), 4u);
    EXPECT_EQ(g["rgba"].size(), 4u);
  }
  ASSERT_EQ(j["joints"].size(), static_cast<std::size_t>(kNumJoints));
  EXPECT_EQ(j["joints"][0]["range_rad"].size(), 2u);
  ASSERT_EQ(j["objects"].size(), 1u);
  EXPECT_EQ(j["objects"][0]["name"], "object0");
}

TEST_F(HttpRoutes, State) {
  const json s = Get(port(), "/api/v1/state").Json();
  for (const char* k :
       {"time_s", "paused", "speed", "backend", "profile", "bodies", "joints", "com", "cop",
        "capture_point", "support_polygon", "lean_deg", "fsr_N", "controller", "push"}) {
    EXPECT_TRUE(s.contains(k)) << k;
  }
  EXPECT_EQ(s["joints"].size(), static_cast<std::size_t>(kNumJoints));
  EXPECT_TRUE(s["joints"].contains("LHipYawPitch"));
  EXPECT_EQ(s["fsr_N"].size(), static_cast<std::size_t>(kNumFsrs));
  EXPECT_TRUE(s["fsr_N"].contains("RFsrRR"));
  EXPECT_EQ(s["com"].size(), 3u);
  EXPECT_EQ(s["capture_point"].size(), 2u);
  for (const char* k : {"phase", "support_action", "inertia_shaping", "predicted_heading_deg",
                        "target_heading_deg", "time_to_fall_s"}) {
    EXPECT_TRUE(s["controller"].contains(k)) << k;
  }
  EXPECT_GT(s["com"][2].get<double>(), 0.15);  // standing NAO: CoM ≈ 0.3 m high
}

TEST_F(HttpRoutes, ResetReturnsSnapshot) {
  const HttpResult r = Post(port(), "/api/v1/reset", R"({"pose":"stand","seed":3})");
  ASSERT_EQ(r.status, 200) << r.body;
  const json j = r.Json();
  EXPECT_TRUE(j.contains("bodies"));
  EXPECT_LT(j["time_s"].get<double>(), 0.1);
}

TEST_F(HttpRoutes, PushStartsAPush) {
  ASSERT_EQ(Post(port(), "/api/v1/reset", R"({"pose":"stand"})").status, 200);
  const HttpResult r =
      Post(port(), "/api/v1/push", R"({"heading_deg":90,"force_N":5,"duration_s":1.0})");
  ASSERT_EQ(r.status, 200) << r.body;
  const json j = r.Json();
  EXPECT_GT(j["push_id"].get<int>(), 0);
  EXPECT_TRUE(j["applied_at_s"].is_number());
  const json s = Get(port(), "/api/v1/state").Json();
  ASSERT_TRUE(s["push"].is_object()) << s["push"];
  EXPECT_EQ(s["push"]["active"], true);
  EXPECT_DOUBLE_EQ(s["push"]["force_N"].get<double>(), 5.0);
  ASSERT_EQ(Post(port(), "/api/v1/reset", R"({"pose":"stand"})").status, 200);
}

TEST_F(HttpRoutes, ControllerPartialUpdatesMerge) {
  HttpResult r = Put(port(), "/api/v1/controller", R"({"support_action":"lift_right"})");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.Json()["support_action"], "lift_right");
  r = Put(port(), "/api/v1/controller", R"({"target_heading_deg":45,"inertia_shaping":true})");
  ASSERT_EQ(r.status, 200) << r.body;
  const json c = Get(port(), "/api/v1/controller").Json();
  EXPECT_EQ(c["support_action"], "lift_right");
  EXPECT_EQ(c["inertia_shaping"], true);
  EXPECT_EQ(c["target_heading_deg"], 45.0);
  for (const char* k : {"enabled", "trigger_lean_deg"}) EXPECT_TRUE(c.contains(k)) << k;
  EXPECT_EQ(Get(port(), "/api/v1/state").Json()["controller"]["support_action"], "lift_right");
  r = Put(port(), "/api/v1/controller",
          R"({"support_action":"none","inertia_shaping":false,"target_heading_deg":null})");
  ASSERT_EQ(r.status, 200);
  EXPECT_TRUE(r.Json()["target_heading_deg"].is_null());
}

TEST_F(HttpRoutes, ObjectsReplaceTheScene) {
  const std::string two =
      R"({"objects":[{"name":"vase","x_m":0.4,"y_m":0.1,"radius_m":0.05,"height_m":0.3},
                     {"name":"wall","x_m":-0.5,"y_m":0,"radius_m":0.2}]})";
  HttpResult r = Put(port(), "/api/v1/objects", two);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.Json()["objects"].size(), 2u);
  json objects = Get(port(), "/api/v1/objects").Json()["objects"];
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0]["name"], "vase");
  EXPECT_DOUBLE_EQ(objects[1]["radius_m"].get<double>(), 0.2);
  EXPECT_EQ(Get(port(), "/api/v1/model").Json()["objects"].size(), 2u);
  EXPECT_EQ(Get(port(), "/api/v1/state").Json()["objects"].size(), 2u);
  r = Put(port(), "/api/v1/objects",
          R"({"objects":[{"name":"object0","x_m":0.35,"y_m":0,"radius_m":0.06,"height_m":0.3}]})");
  ASSERT_EQ(r.status, 200) << r.body;
}

TEST_F(HttpRoutes, SimPauseStepSpeedResume) {
  HttpResult r = Post(port(), "/api/v1/sim", R"({"action":"pause"})");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.Json()["paused"], true);
  const double t0 = Get(port(), "/api/v1/state").Json()["time_s"];
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(Get(port(), "/api/v1/state").Json()["time_s"].get<double>(), t0);
  r = Post(port(), "/api/v1/sim", R"({"action":"step","steps":10})");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_NEAR(r.Json()["time_s"].get<double>() - t0, 0.010, 1e-6);
  r = Post(port(), "/api/v1/sim", R"({"action":"set_speed","speed":2})");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.Json()["speed"], 2.0);
  r = Post(port(), "/api/v1/sim", R"({"action":"resume"})");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.Json()["paused"], false);
  r = Post(port(), "/api/v1/sim", R"({"action":"step"})");
  EXPECT_EQ(r.status, 409);
  EXPECT_EQ(r.ErrorCode(), "conflict");
  ASSERT_EQ(Post(port(), "/api/v1/sim", R"({"action":"set_speed","speed":1})").status, 200);
}

TEST_F(HttpRoutes, ProfileSwitch) {
  // control_period_s: the default 1/30 s is not a multiple of the 1 ms physics step, which the
  // simulation refuses on a switch (reported to server/sim); 30 ms is.
  HttpResult r =
      Put(port(), "/api/v1/profile", R"({"profile":"nao_hardware","control_period_s":0.03})");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.Json()["profile"], "nao_hardware");
  EXPECT_EQ(r.Json()["joint_velocities"], false);
  EXPECT_EQ(Get(port(), "/api/v1/health").Json()["profile"], "nao_hardware");
  EXPECT_EQ(Get(port(), "/api/v1/profile").Json()["profile"], "nao_hardware");
  r = Put(port(), "/api/v1/profile", R"({"profile":"ideal","command_latency_s":0.01})");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_DOUBLE_EQ(r.Json()["command_latency_s"].get<double>(), 0.01);
  ASSERT_EQ(Put(port(), "/api/v1/profile", R"({"profile":"ideal"})").status, 200);
}

TEST_F(HttpRoutes, TrialsRunHeadlessAndAreListed) {
  const double live_t0 = Get(port(), "/api/v1/state").Json()["time_s"];
  const HttpResult r =
      Post(port(), "/api/v1/trials",
           R"({"pose":"stand","push":{"heading_deg":0,"force_N":40,"duration_s":0.2},
          "controller":{"support_action":"none"},"max_time_s":1.5,"seed":1})");
  ASSERT_EQ(r.status, 200) << r.body;
  const json t = r.Json();
  EXPECT_GT(t["id"].get<int>(), 0);
  EXPECT_EQ(t["source"], "api");
  for (const char* k : {"fell", "fall_heading_deg", "predicted_heading_deg", "default_heading_deg",
                        "time_to_fall_s", "support_action_used", "inertia_shaping", "objects_hit",
                        "trigger_time_s", "com_track", "events", "track"}) {
    EXPECT_TRUE(t.contains(k)) << k;
  }
  ASSERT_FALSE(t["com_track"].empty());
  EXPECT_EQ(t["com_track"][0].size(), 4u);
  EXPECT_EQ(t["track"].size(), t["com_track"].size());
  const json list = Get(port(), "/api/v1/trials").Json();
  ASSERT_FALSE(list["trials"].empty());
  EXPECT_EQ(list["trials"][0]["id"], t["id"]);
  EXPECT_FALSE(list["trials"][0].contains("com_track"));
  EXPECT_TRUE(Get(port(), "/api/v1/trials?full=1").Json()["trials"][0].contains("com_track"));
  const HttpResult one = Get(port(), "/api/v1/trials/" + std::to_string(t["id"].get<int>()));
  ASSERT_EQ(one.status, 200);
  EXPECT_EQ(one.Json()["com_track"], t["com_track"]);
  // The live simulation kept running meanwhile.
  EXPECT_GT(Get(port(), "/api/v1/state").Json()["time_s"].get<double>(), live_t0);
}

TEST_F(HttpRoutes, OpenApiDocument) {
  const HttpResult r = Get(port(), "/api/v1/openapi.json");
  ASSERT_EQ(r.status, 200);
  const json j = r.Json();
  EXPECT_EQ(j["openapi"], "3.0.3");
  for (const char* p : {"/api/v1/health", "/api/v1/model", "/api/v1/state", "/api/v1/reset",
                        "/api/v1/push", "/api/v1/controller", "/api/v1/objects", "/api/v1/sim",
                        "/api/v1/profile", "/api/v1/trials", "/api/v1/trials/{id}", "/api/v1/ws"}) {
    EXPECT_TRUE(j["paths"].contains(p)) << p;
  }
}

TEST_F(HttpRoutes, ErrorCodes) {
  EXPECT_EQ(Get(port(), "/api/v1/nope").status, 404);
  EXPECT_EQ(Get(port(), "/api/v1/nope").ErrorCode(), "not_found");
  const HttpResult m = Request(port(), http::verb::delete_, "/api/v1/controller");
  EXPECT_EQ(m.status, 405);
  EXPECT_EQ(m.ErrorCode(), "method_not_allowed");
  EXPECT_EQ(m.headers[http::field::allow], "GET, PUT");
  const HttpResult bad =
      Post(port(), "/api/v1/push", R"({"heading_deg":0,"force_N":900,"duration_s":1})");
  EXPECT_EQ(bad.status, 400);
  EXPECT_EQ(bad.Json()["error"]["field"], "force_N");
  EXPECT_EQ(bad.Json()["error"]["message"], "push.force_N must be a finite number in [0, 250]");
  EXPECT_EQ(Get(port(), "/api/v1/trials/424242").ErrorCode(), "not_found");
}

TEST_F(HttpRoutes, OversizedBodyIs413AndHeadersAre431) {
  const std::string big = R"({"pose":")" + std::string(70 * 1024, 'x') + R"("})";
  const HttpResult r = Post(port(), "/api/v1/reset", big);
  EXPECT_EQ(r.status, 413);
  EXPECT_EQ(r.ErrorCode(), "payload_too_large");
  const HttpResult h =
      Request(port(), http::verb::get, "/api/v1/health", "", {{"X-Big", std::string(10000, 'y')}});
  EXPECT_EQ(h.status, 431);
  EXPECT_EQ(Get(port(), "/api/v1/health").status, 200);  // the server is fine
}

TEST_F(HttpRoutes, KeepAliveServesSeveralRequestsOnOneConnection) {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port()));
  for (int i = 0; i < 5; ++i) {
    http::request<http::string_body> req{http::verb::get, "/api/v1/health", 11};
    req.set(http::field::host, "127.0.0.1");
    http::write(stream, req);
    beast::flat_buffer buffer;
    http::response<http::string_body> res;
    http::read(stream, buffer, res);
    EXPECT_EQ(res.result_int(), 200u);
    EXPECT_TRUE(res.keep_alive());
  }
}

TEST_F(HttpRoutes, StaticFiles) {
  HttpResult r = Get(port(), "/");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.headers[http::field::content_type], "text/html; charset=utf-8");
  EXPECT_NE(r.body.find("safefall"), std::string::npos);
  EXPECT_EQ(r.headers[http::field::cache_control], "no-cache");
  const std::string etag(r.headers[http::field::etag]);
  ASSERT_FALSE(etag.empty());
  const HttpResult cached =
      Request(port(), http::verb::get, "/index.html", "", {{"If-None-Match", etag}});
  EXPECT_EQ(cached.status, 304);
  r = Get(port(), "/src/app.js");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.headers[http::field::content_type], "text/javascript; charset=utf-8");
  EXPECT_EQ(Get(port(), "/style.css").headers[http::field::content_type],
            "text/css; charset=utf-8");
  EXPECT_EQ(Get(port(), "/sub/").body, "sub");
  EXPECT_EQ(Get(port(), "/sub").body, "sub");
  EXPECT_EQ(Get(port(), "/a%20b.txt").body, "spaced");
  const HttpResult head = Request(port(), http::verb::head, "/src/app.js");
  EXPECT_EQ(head.status, 200);
  EXPECT_TRUE(head.body.empty());
  EXPECT_EQ(head.headers[http::field::content_length], "20");
  EXPECT_EQ(Get(port(), "/missing.js").status, 404);
}

TEST_F(HttpRoutes, NoPathTraversal) {
  for (const char* t : {"/../CMakeLists.txt", "/%2e%2e/%2e%2e/etc/passwd", "/src/../../etc/passwd",
                        "/src/%2E%2E/%2E%2E/etc/hostname", "/.secret", "/%2esecret", "/escape.txt",
                        "/src/%2e%2e%2f%2e%2e%2fetc/passwd", "//etc/passwd",
                        "/..%2F..%2Fetc%2Fpasswd", "/%252e%252e/etc/passwd"}) {
    const HttpResult r = Get(port(), t);
    EXPECT_TRUE(r.status == 404 || r.status == 400) << t << " -> " << r.status;
    EXPECT_EQ(r.body.find("root:"), std::string::npos) << t;
    EXPECT_EQ(r.body.find("hidden"), std::string::npos) << t;
  }
  EXPECT_EQ(Get(port(), "/%5c..%5c").status, 400);
  EXPECT_EQ(Get(port(), "/%00").status, 400);
}

TEST_F(HttpRoutes, CrossOriginMutationsAreRefused) {
  const std::string same = "http://127.0.0.1:" + std::to_string(port());
  HttpResult r = Request(port(), http::verb::put, "/api/v1/controller", R"({"enabled":true})",
                         {{"Origin", "http://evil.example"}});
  EXPECT_EQ(r.status, 403);
  EXPECT_EQ(r.ErrorCode(), "forbidden");
  r = Request(port(), http::verb::put, "/api/v1/controller", R"({"enabled":true})",
              {{"Origin", same}});
  EXPECT_EQ(r.status, 200) << r.body;
  // Reads are not mutations.
  EXPECT_EQ(Request(port(), http::verb::get, "/api/v1/state", "", {{"Origin", "http://x"}}).status,
            200);
}

TEST_F(HttpRoutes, WebSocketOriginCheck) {
  WsClient evil;
  EXPECT_EQ(evil.Connect(port(), "/api/v1/ws", "http://evil.example"), 403);
  WsClient rebinding;  // DNS rebinding: same Host and Origin, but not a served name
  EXPECT_EQ(
      rebinding.Connect(port(), "/api/v1/ws", "http://attacker.test:" + std::to_string(port())),
      403);
  WsClient same;
  EXPECT_EQ(same.Connect(port(), "/api/v1/ws", "http://127.0.0.1:" + std::to_string(port())), 101);
  WsClient local;
  EXPECT_EQ(local.Connect(port(), "/api/v1/ws", "http://localhost:" + std::to_string(port())), 101);
  WsClient script;  // no Origin: scripts and tools
  EXPECT_EQ(script.Connect(port()), 101);
  WsClient wrong_path;
  EXPECT_EQ(wrong_path.Connect(port(), "/ws"), 404);
}

TEST(HttpSecurity, TokenRequiredForMutations) {
  ApiServerOptions options;
  options.token = "s3cret-token";
  TestServer server(options);
  ASSERT_TRUE(server.ok());
  const std::uint16_t port = server.port();
  EXPECT_EQ(Get(port, "/api/v1/health").status, 200);  // reads stay open
  HttpResult r = Put(port, "/api/v1/controller", R"({"enabled":true})");
  EXPECT_EQ(r.status, 401);
  EXPECT_EQ(r.ErrorCode(), "unauthorized");
  EXPECT_EQ(r.headers[http::field::www_authenticate], "Bearer");
  r = Request(port, http::verb::put, "/api/v1/controller", R"({"enabled":true})",
              {{"Authorization", "Bearer wrong"}});
  EXPECT_EQ(r.status, 401);
  r = Request(port, http::verb::put, "/api/v1/controller", R"({"enabled":true})",
              {{"Authorization", "Bearer s3cret-token"}});
  EXPECT_EQ(r.status, 200) << r.body;
  r = Request(port, http::verb::post, "/api/v1/trials", R"({})", {{"Authorization", "Basic x"}});
  EXPECT_EQ(r.status, 401);
  WsClient no_token;
  EXPECT_EQ(no_token.Connect(port), 401);
  WsClient bad_token;
  EXPECT_EQ(bad_token.Connect(port, "/api/v1/ws?token=nope"), 401);
  WsClient good;
  EXPECT_EQ(good.Connect(port, "/api/v1/ws?token=s3cret-token"), 101);
}

TEST(HttpSecurity, NonLoopbackBindNeedsAToken) {
  std::string error;
  EXPECT_TRUE(CheckBindSecurity("127.0.0.1", "", &error));
  EXPECT_TRUE(CheckBindSecurity("127.3.4.5", "", &error));
  EXPECT_TRUE(CheckBindSecurity("::1", "", &error));
  EXPECT_TRUE(CheckBindSecurity("localhost", "", &error));
  EXPECT_FALSE(CheckBindSecurity("0.0.0.0", "", &error));
  EXPECT_NE(error.find("--token"), std::string::npos);
  EXPECT_FALSE(CheckBindSecurity("192.168.1.10", "", &error));
  EXPECT_FALSE(CheckBindSecurity("::", "", &error));
  EXPECT_TRUE(CheckBindSecurity("0.0.0.0", "t", &error));
  // The server itself refuses to listen.
  ApiServerOptions options;
  options.host = "0.0.0.0";
  TrialStore store;
  std::string e;
  auto backend = SimBackend::Create(SimBackendOptions{}, &e);
  ASSERT_NE(backend, nullptr) << e;
  auto live = LiveSession::Create(LiveSessionOptions{}, std::move(backend), &store);
  TrialRunner runner(TrialRunnerOptions{}, &store);
  ApiService service(ApiServiceOptions{}, live.get(), &store, &runner);
  ApiServer server(options, &service);
  EXPECT_FALSE(server.Listen(&e));
  EXPECT_NE(e.find("--token"), std::string::npos);
}

TEST(HttpSecurity, HelperFunctions) {
  EXPECT_TRUE(TokenEquals("abc", "abc"));
  EXPECT_FALSE(TokenEquals("abc", "abd"));
  EXPECT_FALSE(TokenEquals("abc", "ab"));
  EXPECT_FALSE(TokenEquals("", ""));
  EXPECT_EQ(BearerToken("Bearer xyz"), "xyz");
  EXPECT_EQ(BearerToken("bearer  xyz "), "xyz");
  EXPECT_EQ(BearerToken("Basic xyz"), "");
  EXPECT_EQ(QueryParam("/api/v1/ws?a=1&token=t%20x", "token"), "t x");
  EXPECT_EQ(QueryParam("/api/v1/ws", "token"), "");
  EXPECT_TRUE(OriginAllowed("", "", "127.0.0.1", 8080, false));
  EXPECT_TRUE(OriginAllowed("http://localhost:8080", "", "127.0.0.1", 8080, false));
  EXPECT_FALSE(OriginAllowed("http://localhost:8081", "", "127.0.0.1", 8080, false));
  EXPECT_FALSE(OriginAllowed("https://127.0.0.1:8080", "", "127.0.0.1", 8080, false));
  EXPECT_FALSE(OriginAllowed("http://robot.lan:8080", "robot.lan:8080", "0.0.0.0", 8080, false));
  EXPECT_TRUE(OriginAllowed("http://robot.lan:8080", "robot.lan:8080", "0.0.0.0", 8080, true));
  EXPECT_TRUE(OriginAllowed("http://10.0.0.5:8080", "", "10.0.0.5", 8080, true));
}

TEST(HttpTimeouts, IdleConnectionIsClosed) {
  ApiServerOptions options;
  options.http_header_timeout_s = 0.5;
  TestServer server(options);
  ASSERT_TRUE(server.ok());
  net::io_context ioc;
  tcp::socket socket(ioc);
  socket.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), server.port()));
  socket.write_some(net::buffer(std::string("GET /api/v1/health HTTP/1.1\r\n")));  // never ends
  const auto t0 = std::chrono::steady_clock::now();
  char buf[256];
  beast::error_code ec;
  socket.read_some(net::buffer(buf), ec);  // blocks until the server closes
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(ec == net::error::eof || ec == net::error::connection_reset) << ec.message();
  EXPECT_LT(took, 5.0);
}

}  // namespace
}  // namespace safefall::testing
