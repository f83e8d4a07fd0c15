// Unit tests of the strict request parsers and the encoders (server/api/json_codec.h).
#include "server/api/json_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/api/json_body.h"

namespace safefall {
namespace {

using nlohmann::json;

using testing::Body;

TEST(JsonCodec, BodyMustBeWellFormedObject) {
  json j;
  ApiError e;
  EXPECT_FALSE(ParseJsonBody("{", &j, &e));
  EXPECT_EQ(e.code, "bad_request");
  EXPECT_FALSE(ParseJsonBody("[1]", &j, &e));
  EXPECT_FALSE(ParseJsonBody("", &j, &e));
  EXPECT_FALSE(ParseJsonBody("{\"a\":NaN}", &j, &e));
  EXPECT_FALSE(ParseJsonBody("{\"a\":1,\"a\":2}", &j, &e));
  EXPECT_EQ(e.field, "a");
  EXPECT_FALSE(ParseJsonBody(std::string(40, '[') + std::string(40, ']'), &j, &e));
  EXPECT_FALSE(ParseJsonBody("{} {}", &j, &e));
  EXPECT_TRUE(ParseJsonBody(" {\"a\": \"[[[\"} ", &j, &e));
}

TEST(JsonCodec, PushMatchesContractMessage) {
  PushSpec p;
  ApiError e;
  ASSERT_FALSE(ParsePush(Body(R"({"heading_deg":0,"force_N":501,"duration_s":0.1})"), &p, &e));
  EXPECT_EQ(e.code, "bad_request");
  EXPECT_EQ(e.field, "force_N");
  EXPECT_EQ(e.message, "push.force_N must be a finite number in [0, 250]");
  // The impulse a NAO can meet (docs/api.md Physical limits): 100 N·s.
  ASSERT_FALSE(ParsePush(Body(R"({"heading_deg":0,"force_N":250,"duration_s":0.5})"), &p, &e));
  EXPECT_EQ(e.field, "duration_s");
  EXPECT_NE(e.message.find("100 N·s"), std::string::npos) << e.message;
  EXPECT_TRUE(ParsePush(Body(R"({"heading_deg":0,"force_N":40,"duration_s":2.0})"), &p, &e))
      << e.message;
  ASSERT_TRUE(ParsePush(Body(R"({"heading_deg":90,"force_N":20,"duration_s":0.1,
                                 "body":"torso","height_m":0.3,"release_on_trigger":true})"),
                        &p, &e))
      << e.message;
  EXPECT_DOUBLE_EQ(p.heading_deg, 90);
  EXPECT_DOUBLE_EQ(p.force_N, 20);
  ASSERT_TRUE(p.height_m.has_value());
  EXPECT_TRUE(p.release_on_trigger);
}

TEST(JsonCodec, LivePushTakesResetFirst) {
  PushSpec p;
  bool reset_first = true;
  ApiError e;
  ASSERT_TRUE(ParseLivePush(Body(R"({"heading_deg":0,"force_N":20,"duration_s":0.1})"), &p,
                            &reset_first, &e))
      << e.message;
  EXPECT_FALSE(reset_first);
  ASSERT_TRUE(ParseLivePush(Body(R"({"heading_deg":0,"force_N":20,"duration_s":0.1,
                                     "reset_first":true})"),
                            &p, &reset_first, &e))
      << e.message;
  EXPECT_TRUE(reset_first);
  EXPECT_FALSE(ParseLivePush(Body(R"({"heading_deg":0,"force_N":20,"duration_s":0.1,
                                      "reset_first":1})"),
                             &p, &reset_first, &e));
  EXPECT_EQ(e.field, "reset_first");
  EXPECT_EQ(e.message, "push.reset_first must be a boolean");
  // Not a field of a trial's push.
  EXPECT_FALSE(ParsePush(Body(R"({"heading_deg":0,"force_N":20,"duration_s":0.1,
                                  "reset_first":true})"),
                         &p, &e));
  EXPECT_EQ(e.field, "reset_first");
}

TEST(JsonCodec, PushRejectsEachBadField) {
  const char* cases[] = {
      R"({"force_N":1,"duration_s":0.1})",
      R"({"heading_deg":181,"force_N":1,"duration_s":0.1})",
      R"({"heading_deg":"0","force_N":1,"duration_s":0.1})",
      R"({"heading_deg":0,"force_N":-1,"duration_s":0.1})",
      R"({"heading_deg":0,"force_N":1,"duration_s":5.1})",
      R"({"heading_deg":0,"force_N":1,"duration_s":0.1,"body":""})",
      R"({"heading_deg":0,"force_N":1,"duration_s":0.1,"body":"a b"})",
      R"({"heading_deg":0,"force_N":1,"duration_s":0.1,"height_m":0})",
      R"({"heading_deg":0,"force_N":1,"duration_s":0.1,"release_on_trigger":1})",
      R"({"heading_deg":0,"force_N":1,"duration_s":0.1,"extra":1})",
      R"({"heading_deg":0,"force_N":1e999,"duration_s":0.1})",
  };
  for (const char* c : cases) {
    PushSpec p;
    p.force_N = 123;
    ApiError e;
    json j;
    if (!ParseJsonBody(c, &j, &e)) continue;  // 1e999 may already fail here
    EXPECT_FALSE(ParsePush(j, &p, &e)) << c;
    EXPECT_EQ(e.code, "bad_request") << c;
    EXPECT_FALSE(e.field.empty()) << c;
    EXPECT_EQ(p.force_N, 123) << "output touched on failure: " << c;
  }
}

TEST(JsonCodec, ControllerPatchMergesOntoCurrent) {
  FallControllerConfig base;
  base.support_action = SupportAction::kLiftRight;
  base.target_heading_deg = 45;
  FallControllerConfig out;
  ApiError e;
  ASSERT_TRUE(ParseControllerConfig(Body(R"({"inertia_shaping":true})"), base, &out, &e));
  EXPECT_EQ(out.support_action, SupportAction::kLiftRight);
  EXPECT_TRUE(out.inertia_shaping);
  EXPECT_EQ(out.target_heading_deg, 45);
  ASSERT_TRUE(ParseControllerConfig(Body(R"({"target_heading_deg":null})"), base, &out, &e));
  EXPECT_FALSE(out.target_heading_deg.has_value());
  EXPECT_FALSE(ParseControllerConfig(Body(R"({"support_action":"jump"})"), base, &out, &e));
  EXPECT_EQ(e.field, "support_action");
  EXPECT_FALSE(ParseControllerConfig(Body(R"({"trigger_lean_deg":0})"), base, &out, &e));
  EXPECT_FALSE(ParseControllerConfig(Body(R"({"enabled":"yes"})"), base, &out, &e));
}

TEST(JsonCodec, ObjectsValidated) {
  std::vector<ObjectSpec> objects;
  ApiError e;
  ASSERT_TRUE(ParseObjects(
      Body(R"({"objects":[{"name":"vase","x_m":0.4,"y_m":0,"radius_m":0.05,"height_m":0.3}]})"),
      &objects, &e))
      << e.message;
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_EQ(objects[0].name, "vase");
  EXPECT_FALSE(ParseObjects(Body(R"({"objects":[{"name":"a","x_m":0,"y_m":0,"radius_m":0.05},
                          {"name":"a","x_m":1,"y_m":0,"radius_m":0.05}]})"),
                            &objects, &e));
  EXPECT_EQ(e.field, "objects[1].name");
  EXPECT_FALSE(ParseObjects(Body(R"({"objects":[{"name":"a","x_m":0,"y_m":0,"radius_m":2}]})"),
                            &objects, &e));
  EXPECT_EQ(e.field, "objects[0].radius_m");
  EXPECT_FALSE(ParseObjects(Body(R"({"objects":{}})"), &objects, &e));
  EXPECT_FALSE(ParseObjects(Body(R"({})"), &objects, &e));
  EXPECT_EQ(e.field, "objects");
}

TEST(JsonCodec, SimCommand) {
  SimCommand c;
  ApiError e;
  ASSERT_TRUE(ParseSimCommand(Body(R"({"action":"set_speed","speed":2})"), &c, &e));
  EXPECT_EQ(c.action, SimCommand::Action::kSetSpeed);
  EXPECT_DOUBLE_EQ(c.speed, 2);
  ASSERT_TRUE(ParseSimCommand(Body(R"({"action":"step","steps":10})"), &c, &e));
  EXPECT_EQ(c.steps, 10);
  EXPECT_FALSE(ParseSimCommand(Body(R"({"action":"step","steps":1.5})"), &c, &e));
  EXPECT_FALSE(ParseSimCommand(Body(R"({"action":"set_speed"})"), &c, &e));
  EXPECT_FALSE(ParseSimCommand(Body(R"({"action":"set_speed","speed":0.01})"), &c, &e));
  EXPECT_FALSE(ParseSimCommand(Body(R"({"action":"pause","speed":1})"), &c, &e));
  EXPECT_FALSE(ParseSimCommand(Body(R"({"action":"Pause"})"), &c, &e));
}

TEST(JsonCodec, ProfileWithOverrides) {
  Profile p;
  ApiError e;
  ASSERT_TRUE(ParseProfile(Body(R"({"profile":"nao_hardware","control_period_s":0.02})"), &p, &e));
  EXPECT_EQ(p.name, "nao_hardware");
  EXPECT_DOUBLE_EQ(p.control_period_s, 0.02);
  EXPECT_FALSE(p.joint_velocities);
  EXPECT_FALSE(ParseProfile(Body(R"({"profile":"real"})"), &p, &e));
  EXPECT_FALSE(ParseProfile(Body(R"({"profile":"ideal","torque_scale":2})"), &p, &e));
}

// Table I's foot shape: nao_hardware stands on the curved sole, ideal on the box; either can be
// overridden, and a shape that is not one of the two is refused with the field named.
TEST(JsonCodec, ProfileFootShape) {
  Profile p;
  ApiError e;
  ASSERT_TRUE(ParseProfile(Body(R"({"profile":"nao_hardware"})"), &p, &e));
  EXPECT_EQ(p.foot_shape, FootShape::kCurved);
  EXPECT_EQ(ToJson(p)["foot_shape"], "curved");
  ASSERT_TRUE(ParseProfile(Body(R"({"profile":"ideal"})"), &p, &e));
  EXPECT_EQ(p.foot_shape, FootShape::kRectangular);
  EXPECT_EQ(ToJson(p)["foot_shape"], "rectangular");
  ASSERT_TRUE(ParseProfile(Body(R"({"profile":"ideal","foot_shape":"curved"})"), &p, &e));
  EXPECT_EQ(p.foot_shape, FootShape::kCurved);
  ASSERT_TRUE(
      ParseProfile(Body(R"({"profile":"nao_hardware","foot_shape":"rectangular"})"), &p, &e));
  EXPECT_EQ(p.foot_shape, FootShape::kRectangular);
  EXPECT_FALSE(ParseProfile(Body(R"({"profile":"ideal","foot_shape":"round"})"), &p, &e));
  EXPECT_EQ(e.field, "foot_shape");
  EXPECT_FALSE(ParseProfile(Body(R"({"profile":"ideal","foot_shape":true})"), &p, &e));
  EXPECT_EQ(e.field, "foot_shape");
}

TEST(JsonCodec, TrialRequestRoundTrips) {
  TrialRequest defaults;
  TrialRequest r;
  ApiError e;
  ASSERT_TRUE(ParseTrialRequest(
      Body(R"({"pose":"single_support_left","push":{"heading_deg":-90,"force_N":30,
               "duration_s":0.2},"controller":{"support_action":"auto"},
               "objects":[{"name":"o","x_m":0.5,"y_m":0.1,"radius_m":0.1}],
               "profile":"nao_hardware","seed":7,"max_time_s":4})"),
      defaults, &r, &e))
      << e.message;
  EXPECT_EQ(r.pose, "single_support_left");
  EXPECT_EQ(r.controller.support_action, SupportAction::kAuto);
  EXPECT_EQ(r.profile.name, "nao_hardware");
  EXPECT_EQ(r.seed, 7u);
  TrialRequest back;
  ASSERT_TRUE(ParseTrialRequest(ToJson(r), defaults, &back, &e)) << e.message;
  EXPECT_EQ(ToJson(back), ToJson(r));
  EXPECT_FALSE(ParseTrialRequest(Body(R"({"pose":"stand"})"), defaults, &r, &e));
  EXPECT_EQ(e.field, "push");
  EXPECT_FALSE(ParseTrialRequest(
      Body(R"({"push":{"heading_deg":0,"force_N":10,"duration_s":0.1},"seed":-1})"), defaults, &r,
      &e));
  EXPECT_EQ(e.field, "seed");
  EXPECT_FALSE(ParseTrialRequest(
      Body(R"({"push":{"heading_deg":0,"force_N":10,"duration_s":0.1,"x":1}})"), defaults, &r, &e));
  EXPECT_EQ(e.field, "push.x");
}

TEST(JsonCodec, WsEnvelope) {
  WsRequest r;
  ApiError e;
  ASSERT_TRUE(ParseWsMessage(R"({"id":3,"op":"subscribe","rate_hz":60})", &r, &e));
  EXPECT_EQ(r.id, 3);
  EXPECT_EQ(r.op, "subscribe");
  double rate = 0;
  ASSERT_TRUE(ParseSubscribe(r.body, &rate, &e));
  EXPECT_DOUBLE_EQ(rate, 60);
  EXPECT_FALSE(ParseWsMessage(R"({"id":4,"op":"dance"})", &r, &e));
  EXPECT_EQ(r.id, 4);
  EXPECT_EQ(e.field, "op");
  EXPECT_FALSE(ParseWsMessage("not json", &r, &e));
  EXPECT_FALSE(r.id.has_value());
}

TEST(JsonCodec, SnapshotEncoding) {
  Snapshot s;
  s.time_s = 1.5;
  s.q_rad[kLHipYawPitch] = 0.25;
  s.fsr_N[kRFsrRR] = 3.0;
  s.p_W_cop.reset();
  PushStatus push;
  push.active = true;
  push.heading_deg = 90;
  push.force_N = 20;
  s.push = push;
  s.support_polygon_W = {{0, 0}, {0.1, 0}, {0.1, 0.05}};
  const json j = ToJson(s);
  EXPECT_EQ(j["joints"]["LHipYawPitch"], 0.25);
  EXPECT_EQ(j["fsr_N"]["RFsrRR"], 3.0);
  EXPECT_TRUE(j["cop"].is_null());
  EXPECT_EQ(j["support_polygon"].size(), 3u);
  EXPECT_EQ(j["controller"]["phase"], "balancing");
  EXPECT_TRUE(j["controller"]["predicted_heading_deg"].is_null());
  EXPECT_EQ(j["push"]["force_N"], 20.0);
  for (const char* k : {"time_s", "paused", "speed", "backend", "profile", "bodies", "com",
                        "capture_point", "lean_deg"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  s.lean_deg = std::numeric_limits<double>::quiet_NaN();
  // Never emits NaN. (A named result: GCC warns on a discarded [[nodiscard]] even cast to void.)
  EXPECT_NO_THROW({
    const json parsed = json::parse(DumpJson(ToJson(s)));
    EXPECT_FALSE(parsed.is_discarded());
  });
}

TEST(JsonCodec, TrialEncoding) {
  TrialResult r;
  r.id = 17;
  r.fell = true;
  r.fall_heading_deg = 92.5;
  TrackSample sample;
  sample.t_s = 0.01;
  sample.p_W_com = {0.1, 0.2, 0.3};
  r.com_track = {sample, sample};
  r.events = {{0.31, "fall_detected", "", {}}};
  const json j = ToJson(r);
  EXPECT_EQ(j["id"], 17);
  EXPECT_EQ(j["com_track"][0], json::array({0.01, 0.1, 0.2, 0.3}));
  EXPECT_EQ(j["track"].size(), 2u);
  EXPECT_TRUE(j["time_to_fall_s"].is_null());
  EXPECT_EQ(j["events"][0]["event"], "fall_detected");
  EXPECT_FALSE(TrialSummaryToJson(r).contains("com_track"));
  // A summary says what the trial was (the viewer's trial table shows push, pose, target).
  EXPECT_EQ(TrialSummaryToJson(r)["request"]["push"]["force_N"], r.request.push.force_N);
  EXPECT_EQ(TrialSummaryToJson(r)["request"]["pose"], r.request.pose);
}

TEST(JsonCodec, ErrorBodyShape) {
  const json j = json::parse(ErrorBody({"not_found", "no trial 5", "id"}));
  EXPECT_EQ(j["error"]["code"], "not_found");
  EXPECT_EQ(j["error"]["field"], "id");
  EXPECT_EQ(HttpStatusForError("payload_too_large"), 413);
  EXPECT_EQ(HttpStatusForError("method_not_allowed"), 405);
}

}  // namespace
}  // namespace safefall
