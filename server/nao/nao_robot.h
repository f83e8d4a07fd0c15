// NaoRobot: the RobotInterface of a real (or fake) NAO behind the bridge. Sensors are the newest
// accepted link frame (SI, REP-103, converted by the bridge); a command goes out at once,
// answering that frame. Joint velocities, yaw and ground truth do not exist on the robot.
// The caller paces itself with WaitForFrame (the robot's cycle: 12 ms on V6, 10 ms on V5).
//
// Reads: NaoLink frames. Writes: command frames (positions + stiffness; hands keep their
// measured position). Params: NaoLinkOptions.
#pragma once

#include <memory>

#include "controller/robot_interface.h"
#include "server/nao/nao_link.h"

namespace safefall {

class NaoRobot final : public RobotInterface {
 public:
  explicit NaoRobot(NaoLinkOptions options);

  // Connects to the bridge and waits for the first sensor frame, all within timeout_s (< 0: the
  // link's connect_timeout_s for the connect and hello, then 1 s for the frame).
  [[nodiscard]] bool Connect(std::string* error, double timeout_s = -1.0);
  // Waits for the next sensor frame (true), or times out / loses the link (false).
  bool WaitForFrame(double timeout_s);

  // The newest accepted frame; kLinkLost before the first one or once the link counts as lost.
  [[nodiscard]] SensorRead ReadSensors(SensorFrame& out) override;
  void WriteCommand(const JointCommand& command) override;
  Capabilities GetCapabilities() const override;

  // Cuts stiffness at once (e-stop frame, latched at the bridge until Rearm).
  bool EmergencyStop();
  // The next command also releases the bridge's latched safe state (an explicit reset).
  void RequestRearm() { rearm_next_ = true; }
  // Whether the push capability is offered (a fake NAO's control channel is configured).
  void SetCanPush(bool can_push) { can_push_ = can_push; }

  const link::SensorMsg& latest() const { return latest_; }
  bool has_frame() const { return has_frame_; }
  NaoLink& link() { return link_; }
  const NaoLink& link() const { return link_; }

 private:
  NaoLink link_;
  link::SensorMsg latest_;
  bool has_frame_ = false;
  bool rearm_next_ = false;
  bool can_push_ = false;
};

}  // namespace safefall
