// The malformed-input corpus (tests/data/malformed_requests.jsonl, written by
// tests/data/gen_malformed.py): every request gets the expected error status and error shape,
// over HTTP and as a WebSocket op, and none of them changes anything observable.
#include <fstream>
#include <map>

#include "api_test_util.h"
#include "server/api/json_codec.h"
#include "support/test_paths.h"

namespace safefall::testing {
namespace {

struct Case {
  std::string name, method, path, body;
  int status = 0;
  bool binary = false;  // body_b64: not valid UTF-8
};

std::string Base64Decode(const std::string& in) {
  static const std::string kChars =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  int val = 0, bits = -8;
  for (char c : in) {
    const auto pos = kChars.find(c);
    if (pos == std::string::npos) break;
    val = (val << 6) + static_cast<int>(pos);
    bits += 6;
    if (bits >= 0) {
      out.push_back(static_cast<char>((val >> bits) & 0xff));
      bits -= 8;
    }
  }
  return out;
}

std::vector<Case> LoadCorpus() {
  std::vector<Case> cases;
  std::ifstream in(std::string(safefall::testing::TestDataDir()) + "/malformed_requests.jsonl");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const json j = json::parse(line);
    Case c;
    c.name = j["name"];
    c.method = j["method"];
    c.path = j["path"];
    c.status = j["status"];
    c.binary = j.contains("body_b64");
    c.body = c.binary ? Base64Decode(j["body_b64"]) : j["body"].get<std::string>();
    cases.push_back(std::move(c));
  }
  return cases;
}

class MalformedCorpus : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { server_ = new TestServer(); }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  static TestServer* server_;
};
TestServer* MalformedCorpus::server_ = nullptr;

TEST_F(MalformedCorpus, HasAtLeast200Cases) { EXPECT_GE(LoadCorpus().size(), 200u); }

TEST_F(MalformedCorpus, EveryHttpRequestIsRefusedAndChangesNothing) {
  ASSERT_TRUE(server_->ok());
  const std::uint16_t port = server_->port();
  const json before = ObservableConfig(port, &server_->store());
  ASSERT_TRUE(before["controller"].is_object());
  int checked = 0;
  for (const Case& c : LoadCorpus()) {
    const HttpResult r = Request(port, http::string_to_verb(c.method), c.path, c.body,
                                 {{"Content-Type", "application/json"}});
    EXPECT_EQ(r.status, c.status) << c.name << ": " << r.body;
    const json body = r.Json();
    ASSERT_TRUE(body.is_object() && body.contains("error")) << c.name << ": " << r.body;
    const json& e = body["error"];
    EXPECT_TRUE(e["code"].is_string() && e["message"].is_string()) << c.name;
    EXPECT_EQ(HttpStatusForError(e["code"].get<std::string>()), c.status) << c.name;
    EXPECT_FALSE(e["message"].get<std::string>().empty()) << c.name;
    EXPECT_EQ(ObservableConfig(port, &server_->store()), before) << "state changed by " << c.name;
    ++checked;
  }
  EXPECT_GE(checked, 200);
}

TEST_F(MalformedCorpus, EveryWebSocketOpIsRefusedAndChangesNothing) {
  ASSERT_TRUE(server_->ok());
  const std::uint16_t port = server_->port();
  const std::map<std::string, std::string> op_of = {{"/api/v1/reset", "reset"},
                                                    {"/api/v1/push", "push"},
                                                    {"/api/v1/controller", "controller"},
                                                    {"/api/v1/objects", "objects"},
                                                    {"/api/v1/sim", "sim"},
                                                    {"/api/v1/profile", "profile"},
                                                    {"/api/v1/trials", "trial"}};
  WsClient ws;
  ASSERT_EQ(ws.Connect(port), 101);
  ASSERT_TRUE(ws.Call(0, "subscribe", {{"rate_hz", 0}}));  // replies only
  const json before = ObservableConfig(port, &server_->store());
  std::int64_t id = 1;
  int checked = 0;
  for (const Case& c : LoadCorpus()) {
    auto op = op_of.find(c.path);
    // Invalid UTF-8 in a text frame is a protocol error: Beast closes with 1007 (tested in
    // websocket_test.cc), so those cases are HTTP-only here.
    if (op == op_of.end() || c.method == "GET" || c.binary) continue;
    // Insert id and op textually, so that duplicate keys and other oddities survive.
    std::string text = c.body;
    std::size_t first = text.find_first_not_of(" \t\r\n");
    const std::string head = "{\"id\":" + std::to_string(id) + ",\"op\":\"" + op->second + "\"";
    bool has_id = false;
    if (first != std::string::npos && text[first] == '{') {
      const std::size_t next = text.find_first_not_of(" \t\r\n", first + 1);
      const bool empty_object = next != std::string::npos && text[next] == '}';
      text = head + (empty_object ? "" : ",") + text.substr(first + 1);
      has_id = true;
    }
    if (text.empty()) text = " ";  // an empty message is malformed too
    ASSERT_TRUE(ws.Send(text)) << c.name;
    auto reply = ws.ReadUntil([](const json& j) { return j.value("type", "") == "reply"; },
                              std::chrono::seconds(10));
    ASSERT_TRUE(reply) << c.name << ": no reply";
    EXPECT_FALSE((*reply)["ok"].get<bool>()) << c.name;
    EXPECT_TRUE((*reply)["error"]["code"].is_string()) << c.name;
    if (has_id && (*reply)["id"].is_number()) {
      EXPECT_EQ((*reply)["id"], id) << c.name;
    }
    EXPECT_EQ((*reply)["error"]["code"] == "conflict", c.status == 409) << c.name;
    ++id;
    ++checked;
  }
  EXPECT_GE(checked, 150);
  EXPECT_EQ(ObservableConfig(port, &server_->store()), before);
  // The connection survived all of it.
  auto pong = ws.Call(id, "subscribe", {{"rate_hz", 10}});
  ASSERT_TRUE(pong);
  EXPECT_TRUE((*pong)["ok"].get<bool>());
}

}  // namespace
}  // namespace safefall::testing
