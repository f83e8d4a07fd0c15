// Shared helpers of the solver tests: a small inline NAO-topology model with rotated
// body frames and full inertia tensors (so frame mistakes show), random configurations, finite
// differences and the full NAO model path.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <random>
#include <string>

#include "controller/robot_interface.h"
#include "controller/solver/kinematics.h"
#include "controller/solver/robot_model.h"
#include "server/common/build_paths.h"

namespace safefall::testing {

// NAO topology (the 24 kJointNames hinges, torso/l_ankle/r_ankle, l_sole/r_sole boxes, FSR sites)
// but made-up geometry: tilted body frames, oblique axes, asymmetric masses and off-diagonal
// inertias. `with_coupling_equality` adds the MJCF equality RHipYawPitch = LHipYawPitch.
inline std::string MiniNaoXml(bool with_coupling_equality = true) {
  std::string xml = R"(
<mujoco model="mini_nao">
  <compiler angle="radian" autolimits="true"/>
  <default><joint type="hinge" limited="true" range="-1.5 1.5"/><geom contype="0" conaffinity="0"/></default>
  <worldbody>
    <body name="torso" pos="0 0 0.3">
      <freejoint name="root"/>
      <inertial pos="-0.004 0.001 0.043" mass="1.05" fullinertia="0.0031 0.0029 0.0016 1.4e-5 -3.3e-5 -2.7e-5"/>
      <body name="Neck" pos="0 0.002 0.126" quat="0.98 0.05 0.1 0.02">
        <joint name="HeadYaw" axis="0.1 0 1"/>
        <inertial pos="0 0.001 -0.027" mass="0.08" fullinertia="1.6e-5 1.7e-5 5.5e-6 1e-7 3e-8 -5e-8"/>
        <body name="Head" pos="0.003 0 0.01">
          <joint name="HeadPitch" axis="0 1 0.2" range="-0.6 0.5"/>
          <inertial pos="-0.001 0.002 0.052" mass="0.6" fullinertia="0.00096 0.00082 0.00098 8.8e-6 5.3e-6 -3e-5"/>
        </body>
      </body>
)";
  // Arms: sign s = +1 left, −1 right.
  for (int side = 0; side < 2; ++side) {
    const bool left = side == 0;
    const std::string P = left ? "L" : "R";
    const std::string s = left ? "" : "-";
    const std::string q = left ? "0.97 0.1 -0.05 0.2" : "0.96 -0.12 0.07 0.18";
    xml += "<body name=\"" + P + "Shoulder\" pos=\"0.01 " + s + "0.098 0.1\" quat=\"" + q + "\">";
    xml += "<joint name=\"" + P + "ShoulderPitch\" axis=\"0 1 0\" range=\"-2 2\"/>";
    xml += "<inertial pos=\"-0.002 " + s +
           "0.026 0.001\" mass=\"0.09\" fullinertia=\"1.8e-5 1.4e-5 2e-5 2e-6 1e-8 -3.7e-7\"/>";
    xml += "<body name=\"" + P + "Bicep\" pos=\"0 0 0.004\">";
    xml += "<joint name=\"" + P + "ShoulderRoll\" axis=\"0.1 0 1\" range=\"-1.3 1.3\"/>";
    xml +=
        "<inertial pos=\"0.025 " + s +
        "0.006 0.003\" mass=\"0.16\" fullinertia=\"8.7e-5 2.7e-4 2.4e-4 -2.5e-5 -1.4e-5 4.7e-7\"/>";
    xml += "<body name=\"" + P + "Elbow\" pos=\"0.105 " + s + "0.015 0\" quat=\"0.99 0 0.1 0.05\">";
    xml += "<joint name=\"" + P + "ElbowYaw\" axis=\"1 0.1 0\" range=\"-2 2\"/>";
    xml +=
        "<inertial pos=\"-0.027 0.001 0\" mass=\"0.065\" fullinertia=\"5.6e-6 2.7e-5 2.8e-5 4e-8 "
        "2.9e-7 -2e-8\"/>";
    xml += "<body name=\"" + P + "ForeArm\">";
    xml += "<joint name=\"" + P + "ElbowRoll\" axis=\"0 0 1\" range=\"-1.5 1.5\"/>";
    xml +=
        "<inertial pos=\"0.026 " + s +
        "0.003 0.001\" mass=\"0.078\" fullinertia=\"2.5e-5 3.8e-5 3.6e-5 3.2e-6 1.6e-6 1.4e-7\"/>";
    xml += "<body name=\"" + P + "_wrist\" pos=\"0.056 0 0\">";
    xml += "<joint name=\"" + P + "WristYaw\" axis=\"1 0 0.1\" range=\"-1.8 1.8\"/>";
    xml +=
        "<inertial pos=\"0.034 -0.001 0.003\" mass=\"0.185\" fullinertia=\"6.9e-5 1.36e-4 1.33e-4 "
        "1.2e-7 -2.9e-6 2.7e-6\"/>";
    xml += "</body></body></body></body></body>\n";
  }
  // Legs.
  for (int side = 0; side < 2; ++side) {
    const bool left = side == 0;
    const std::string P = left ? "L" : "R";
    const std::string p = left ? "l" : "r";
    const std::string s = left ? "" : "-";
    xml += "<body name=\"" + P + "Pelvis\" pos=\"0 " + s + "0.05 -0.085\">";
    xml += std::string("<joint name=\"") + P + "HipYawPitch\" axis=\"0 0.707106781 " +
           (left ? "-" : "") + "0.707106781\" range=\"-1.1 0.7\"/>";
    xml += "<inertial pos=\"-0.008 " + s +
           "0.011 0.027\" mass=\"0.07\" fullinertia=\"2.3e-5 4.8e-5 5e-5 1.1e-6 -1.8e-6 2.8e-6\"/>";
    xml += "<body name=\"" + P + "Hip\" quat=\"0.995 0.03 0.05 " + s + "0.07\">";
    xml += "<joint name=\"" + P + "HipRoll\" axis=\"1 0 0\" range=\"-0.8 0.8\"/>";
    xml +=
        "<inertial pos=\"-0.015 0 -0.005\" mass=\"0.14\" fullinertia=\"2.4e-5 6.1e-5 5.4e-5 "
        "-6.5e-7 7.1e-6 -2.1e-7\"/>";
    xml += "<body name=\"" + P + "Thigh\" pos=\"0.002 0 -0.001\">";
    xml += "<joint name=\"" + P + "HipPitch\" axis=\"0 1 0\" range=\"-1.5 0.5\"/>";
    xml +=
        "<inertial pos=\"0.001 " + s +
        "0.002 -0.054\" mass=\"0.39\" fullinertia=\"5.1e-4 4.7e-4 3e-4 2.1e-6 5.6e-5 -7.9e-6\"/>";
    xml += "<body name=\"" + P + "Tibia\" pos=\"0 0 -0.1\" quat=\"0.998 0 0.06 0\">";
    xml += "<joint name=\"" + P + "KneePitch\" axis=\"0 1 0\" range=\"-0.09 2.1\"/>";
    xml += "<inertial pos=\"0.005 " + s +
           "0.002 -0.049\" mass=\"0.3\" fullinertia=\"4.5e-4 3.9e-4 1.9e-4 3.7e-6 -3.1e-5 6e-6\"/>";
    xml += "<body name=\"" + P + "AnklePitch\" pos=\"0 0 -0.103\">";
    xml += "<joint name=\"" + P + "AnklePitch\" axis=\"0 1 0.05\" range=\"-1.2 0.9\"/>";
    xml +=
        "<inertial pos=\"0 0 0.007\" mass=\"0.134\" fullinertia=\"3.2e-5 6.8e-5 5.5e-5 -9e-9 "
        "4.3e-6 2.8e-7\"/>";
    xml += "<body name=\"" + p + "_ankle\" quat=\"0.999 0.02 -0.03 0.01\">";
    xml += "<joint name=\"" + P + "AnkleRoll\" axis=\"1 0 0\" range=\"-0.8 0.8\"/>";
    xml +=
        "<inertial pos=\"0.025 " + s +
        "0.003 -0.032\" mass=\"0.17\" fullinertia=\"8.7e-5 3.5e-4 4.1e-4 8.7e-6 -2.1e-6 3.7e-7\"/>";
    xml += "<geom name=\"" + p + "_sole\" type=\"box\" size=\"0.08 0.045 0.01\" pos=\"0.02 " + s +
           "0.005 -0.035\"/>";
    xml += "<site name=\"" + P + "FsrFL\" pos=\"0.07 " + (left ? "0.03" : "0.023") + " -0.045\"/>";
    xml +=
        "<site name=\"" + P + "FsrFR\" pos=\"0.07 " + (left ? "-0.023" : "-0.03") + " -0.045\"/>";
    xml += "<site name=\"" + P + "FsrRL\" pos=\"-0.03 " + (left ? "0.03" : "0.019") + " -0.045\"/>";
    xml +=
        "<site name=\"" + P + "FsrRR\" pos=\"-0.03 " + (left ? "-0.019" : "-0.03") + " -0.045\"/>";
    xml += "</body></body></body></body></body></body>\n";
  }
  xml += "</body></worldbody>\n";
  if (with_coupling_equality) {
    xml +=
        R"(<equality><joint joint1="RHipYawPitch" joint2="LHipYawPitch" polycoef="0 1 0 0 0"/></equality>)";
  }
  xml +=
      R"(<actuator><position name="LHipYawPitch" joint="LHipYawPitch" kp="10" forcerange="-13.08 13.08"/>
    <position name="LKneePitch" joint="LKneePitch" kp="10" forcerange="-8.51 8.51"/></actuator>
</mujoco>)";
  return xml;
}

inline std::string NaoModelPath() { return std::string(DefaultModelDir()) + "/nao.xml"; }

// Loads a model or fails the test (ASSERT in the caller: check the pointer).
inline std::shared_ptr<const RobotModel> LoadOrFail(const RobotModelLoad& load) {
  EXPECT_TRUE(load.model != nullptr) << load.error;
  return load.model;
}

// A random configuration: every joint uniform in [lower + margin, upper − margin] (coupled).
inline JointVector RandomJoints(const RobotModel& model, std::mt19937& rng,
                                double margin_rad = 0.05) {
  JointVector q{};
  for (int j = 0; j < kNumJoints; ++j) {
    const JointLimit& lim = model.Limit(static_cast<JointId>(j));
    std::uniform_real_distribution<double> u(lim.lower_rad + margin_rad,
                                             lim.upper_rad - margin_rad);
    q[j] = u(rng);
  }
  ApplyCoupling(model, q);
  return q;
}

inline Eigen::Vector3d RotationVectorOf(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

inline BasePose RandomBase(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BasePose base;
  base.p_W_torso = Eigen::Vector3d(u(rng), u(rng), 0.3 + 0.1 * u(rng));
  base.R_W_torso = Eigen::Quaterniond(1.0 + u(rng), 0.4 * u(rng), 0.4 * u(rng), u(rng))
                       .normalized()
                       .toRotationMatrix();
  return base;
}

// q with coordinate k moved by h (the coupled slave follows).
inline JointVector Perturbed(const RobotModel& model, JointVector q, int coord, double h) {
  q[model.CoordJoints()[coord]] += h;
  ApplyCoupling(model, q);
  return q;
}

}  // namespace safefall::testing
