// The link codec: round trips, refusal of malformed / oversized / out-of-order / stale frames,
// the framer's handling of split and joined frames, the LoLA <-> controller joint mapping.
#include "server/nao/link_protocol.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "server/nao/msgpack_scan.h"

namespace safefall::link {
namespace {

SensorMsg SampleSensor(std::uint64_t seq, double t_s) {
  SensorMsg s;
  s.seq = seq;
  s.t_robot_s = t_s;
  for (int i = 0; i < kNumLinkJoints; ++i) {
    s.q_rad[i] = 0.01 * i;
    s.stiffness[i] = 0.5;
    s.current_A[i] = 0.1;
    s.temperature_C[i] = 40.0;
  }
  s.status[3] = 2;
  s.gyro_T_rad_s = {0.1, -0.2, 0.3};
  s.accel_T_m_s2 = {0.0, 0.1, 9.81};
  s.roll_rad = 0.02;
  s.pitch_rad = -0.03;
  s.fsr_N = {1, 2, 3, 4, 5, 6, 7, 8};
  s.battery_charge = 0.8;
  s.safety = SafetyState::kHold;
  s.last_command_seq = 17;
  return s;
}

Message DecodeFrameBytes(const std::vector<std::uint8_t>& frame, bool* ok, std::string* reason) {
  FrameReader reader;
  reader.Append(frame.data(), frame.size());
  std::vector<std::uint8_t> payload;
  EXPECT_TRUE(reader.Next(&payload));
  Message m;
  *ok = DecodePayload(payload.data(), payload.size(), &m, reason);
  return m;
}

TEST(LinkProtocol, SensorRoundTrip) {
  const SensorMsg s = SampleSensor(42, 1.5);
  bool ok = false;
  std::string reason;
  const Message m = DecodeFrameBytes(EncodeSensor(s), &ok, &reason);
  ASSERT_TRUE(ok) << reason;
  ASSERT_EQ(m.type, MsgType::kSensor);
  EXPECT_EQ(m.sensor.seq, 42u);
  EXPECT_DOUBLE_EQ(m.sensor.t_robot_s, 1.5);
  EXPECT_EQ(m.sensor.q_rad, s.q_rad);
  EXPECT_EQ(m.sensor.status[3], 2);
  EXPECT_EQ(m.sensor.gyro_T_rad_s, s.gyro_T_rad_s);
  EXPECT_EQ(m.sensor.fsr_N, s.fsr_N);
  EXPECT_EQ(m.sensor.safety, SafetyState::kHold);
  EXPECT_EQ(m.sensor.last_command_seq, 17u);
}

TEST(LinkProtocol, CommandAndHelloRoundTrip) {
  CommandMsg c;
  c.seq = 5;
  c.answers = 41;
  c.q_rad.fill(0.25);
  c.stiffness.fill(0.75);
  c.estop = true;
  bool ok = false;
  std::string reason;
  Message m = DecodeFrameBytes(EncodeCommand(c), &ok, &reason);
  ASSERT_TRUE(ok) << reason;
  EXPECT_EQ(m.type, MsgType::kCommand);
  EXPECT_EQ(m.command.answers, 41u);
  EXPECT_TRUE(m.command.estop);
  EXPECT_FALSE(m.command.rearm);
  EXPECT_EQ(m.command.stiffness, c.stiffness);

  Hello h;
  h.robot = RobotKind::kV5;
  h.body_id = "B1";
  h.joints.assign(kLinkJointNames.begin(), kLinkJointNames.end());
  h.cycle_period_s = 0.01;
  h.capabilities = {"dcm"};
  m = DecodeFrameBytes(EncodeHello(h), &ok, &reason);
  ASSERT_TRUE(ok) << reason;
  EXPECT_EQ(m.hello.robot, RobotKind::kV5);
  EXPECT_EQ(m.hello.body_id, "B1");
  EXPECT_DOUBLE_EQ(m.hello.cycle_period_s, 0.01);
  // A bridge hello with the joints in another order is refused, naming the index.
  std::swap(h.joints[0], h.joints[1]);
  m = DecodeFrameBytes(EncodeHello(h), &ok, &reason);
  EXPECT_FALSE(ok);
  EXPECT_NE(reason.find("'joints'[0]"), std::string::npos) << reason;
}

TEST(LinkProtocol, MalformedPayloadsAreRefusedWithTheField) {
  using nlohmann::json;
  auto decode = [](const json& j, std::string* reason) {
    const auto bytes = json::to_msgpack(j);
    Message m;
    return DecodePayload(bytes.data(), bytes.size(), &m, reason);
  };
  std::string reason;
  EXPECT_FALSE(decode(json::array({1, 2}), &reason));
  EXPECT_NE(reason.find("not a map"), std::string::npos);
  EXPECT_FALSE(decode(json{{"t", "sensor"}, {"seq", 1}}, &reason));
  EXPECT_NE(reason.find("t_robot_s"), std::string::npos) << reason;
  json c = {{"t", "command"},
            {"seq", 1},
            {"answers", 1},
            {"q_rad", json::array()},
            {"stiffness", json::array()}};
  EXPECT_FALSE(decode(c, &reason));
  EXPECT_NE(reason.find("q_rad"), std::string::npos) << reason;
  EXPECT_FALSE(decode(json{{"t", "warp"}}, &reason));
  EXPECT_NE(reason.find("unknown message type"), std::string::npos);
  const std::uint8_t garbage[] = {0xc1, 0x00, 0x12};
  Message m;
  EXPECT_FALSE(DecodePayload(garbage, sizeof(garbage), &m, &reason));
  EXPECT_EQ(reason.rfind("malformed", 0), 0u) << reason;
  // NaN is not a valid command value.
  CommandMsg bad;
  bad.q_rad[3] = std::nan("");
  const auto frame = EncodeCommand(bad);
  EXPECT_FALSE(DecodePayload(frame.data() + 4, frame.size() - 4, &m, &reason));
}

TEST(LinkProtocol, FramerJoinsSplitsAndRefusesOversizedLengths) {
  const auto a = EncodeHeartbeat({1.0});
  const auto b = EncodeHeartbeat({2.0});
  std::vector<std::uint8_t> stream(a);
  stream.insert(stream.end(), b.begin(), b.end());
  FrameReader reader;
  std::vector<std::uint8_t> payload;
  for (std::size_t i = 0; i < stream.size(); ++i) {  // one byte at a time
    reader.Append(&stream[i], 1);
  }
  int frames = 0;
  while (reader.Next(&payload)) ++frames;
  EXPECT_EQ(frames, 2);
  const std::uint8_t huge[] = {0x7f, 0xff, 0xff, 0xff, 0x80};
  reader.Append(huge, sizeof(huge));
  EXPECT_FALSE(reader.Next(&payload));
  EXPECT_TRUE(reader.Broken());
  EXPECT_EQ(reader.broken_reason().rfind("oversized", 0), 0u);
}

TEST(LinkProtocol, SensorGateRefusesReplaysOutOfOrderAndStaleFrames) {
  SensorGate gate(0.05);
  std::string reason;
  EXPECT_TRUE(gate.Accept(SampleSensor(1, 0.000), 100.000, &reason));
  EXPECT_TRUE(gate.Accept(SampleSensor(2, 0.012), 100.013, &reason));
  EXPECT_FALSE(gate.Accept(SampleSensor(2, 0.012), 100.014, &reason));  // replay
  EXPECT_EQ(reason.rfind("out_of_order", 0), 0u);
  EXPECT_FALSE(gate.Accept(SampleSensor(1, 0.000), 100.015, &reason));  // older
  EXPECT_TRUE(gate.Accept(SampleSensor(3, 0.024), 100.025, &reason));
  EXPECT_FALSE(gate.Accept(SampleSensor(4, 0.036), 100.200, &reason));  // 164 ms in transit
  EXPECT_EQ(reason.rfind("stale", 0), 0u);
  EXPECT_TRUE(gate.Accept(SampleSensor(5, 0.048), 100.049, &reason));
  EXPECT_EQ(gate.refusals().out_of_order, 2u);
  EXPECT_EQ(gate.refusals().stale, 1u);
}

TEST(LinkProtocol, LolaJointOrderMapsToControllerJoints) {
  EXPECT_EQ(JointOfLinkIndex(7), kLHipYawPitch);
  EXPECT_EQ(JointOfLinkIndex(13), kRHipRoll);
  EXPECT_EQ(JointOfLinkIndex(18), kRShoulderPitch);
  EXPECT_EQ(JointOfLinkIndex(23), -1);  // LHand
  EXPECT_EQ(LinkIndexOfJoint(kRHipYawPitch), 7);
  for (int i = 0; i < kNumLinkJoints; ++i) {
    const int j = JointOfLinkIndex(i);
    if (j >= 0) {
      EXPECT_EQ(kJointNames[j], kLinkJointNames[i]);
    }
  }
  LinkJoints link{};
  for (int i = 0; i < kNumLinkJoints; ++i) link[i] = i;
  JointVector q{};
  LinkToJointVector(link, &q);
  EXPECT_EQ(q[kRHipYawPitch], 7.0);  // copied from LHipYawPitch
  EXPECT_EQ(q[kRWristYaw], 22.0);
  LinkJoints back{};
  JointVectorToLink(q, -1.0, &back);
  EXPECT_EQ(back[22], 22.0);
  EXPECT_EQ(back[24], -1.0);
}

TEST(MsgpackScan, FindsTheEndOfEachValue) {
  const auto bytes = nlohmann::json::to_msgpack(
      nlohmann::json{{"Position", std::vector<double>(25, 0.5)}, {"Touch", {1, 2}}, {"s", "abc"}});
  EXPECT_EQ(MsgpackValueSize(bytes.data(), bytes.size()), bytes.size());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    EXPECT_EQ(MsgpackValueSize(bytes.data(), n), kMsgpackIncomplete) << n;
  }
  const std::uint8_t invalid[] = {0xc1};
  EXPECT_EQ(MsgpackValueSize(invalid, 1), kMsgpackInvalid);
}

}  // namespace
}  // namespace safefall::link
