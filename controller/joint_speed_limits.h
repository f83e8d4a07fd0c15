// NAO H25 V4/V5 no-load joint speeds (rad/s), the one table both the controller (reachable
// step zone, IK rate limits) and every backend (command clamping) use. Derived
// (models/nao/SOURCES.md *Actuators*) from the motor no-load speeds and gear ratios (rUNSWift
// bodyV5.cpp motor map): type 1 A (ratio 201.3, 8300 rpm) 4.32; type 1 B (130.85) 6.64; type 3 A
// (150.27, 10700 rpm) 7.46; type 3 B (173.22) 6.47; type 2 A (50.61, 8400 rpm) 17.38.
#pragma once

#include "controller/robot_interface.h"

namespace safefall {

inline constexpr JointVector kJointMaxSpeed_rad_s = {
    7.46,   // HeadYaw          type 3 A
    6.47,   // HeadPitch        type 3 B
    7.46,   // LShoulderPitch   type 3 A
    6.47,   // LShoulderRoll    type 3 B
    7.46,   // LElbowYaw        type 3 A
    6.47,   // LElbowRoll       type 3 B
    17.38,  // LWristYaw        type 2 A
    4.32,   // LHipYawPitch     type 1 A
    4.32,   // LHipRoll         type 1 A
    6.64,   // LHipPitch        type 1 B
    6.64,   // LKneePitch       type 1 B
    6.64,   // LAnklePitch      type 1 B
    4.32,   // LAnkleRoll       type 1 A
    4.32,   // RHipYawPitch     (coupled to LHipYawPitch)
    4.32,   // RHipRoll         type 1 A
    6.64,   // RHipPitch        type 1 B
    6.64,   // RKneePitch       type 1 B
    6.64,   // RAnklePitch      type 1 B
    4.32,   // RAnkleRoll       type 1 A
    7.46,   // RShoulderPitch   type 3 A
    6.47,   // RShoulderRoll    type 3 B
    7.46,   // RElbowYaw        type 3 A
    6.47,   // RElbowRoll       type 3 B
    17.38,  // RWristYaw        type 2 A
};

}  // namespace safefall
