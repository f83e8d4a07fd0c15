<!--
  Aldebaran NAO H25 V5, primitive-geom MJCF for MuJoCo 2.2.2 (robot only; include it from
  scene.xml). Every number and choice is documented in SOURCES.md next to this file.

  Layout: ros-naoqi V50 URDF link frames (identity orientation at zero pose, origin on the joint),
  bodies named like the URDF links, joints named like NAOqi. Angles in radians, SI units.
  Inertias are about the CoM (URDF values, not Aldebaran's I_o; SOURCES.md *Mass properties*).
  Sole plane: FootHeight 45.19 mm below the ankle-roll axis.
-->
<mujoco model="nao_h25_v5">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="nao">
      <joint type="hinge" limited="true"/>
      <!-- Robot geoms: contype 2 / conaffinity 1 = no robot-robot contact, but contact with the
           floor and objects (contype 1 / conaffinity 1). -->
      <geom contype="2" conaffinity="1" condim="3" friction="1 0.005 0.0001"
            rgba="0.92 0.92 0.92 1"/>
      <site group="3" rgba="1 0.3 0.3 0.3"/>
      <!-- Motor classes (SOURCES.md "Actuators"): forcerange = stall torque at the joint,
           kp = stall torque / 0.1 rad, damping = stall torque / no-load speed (back-EMF),
           armature = rotor inertia x gear ratio^2. -->
      <default class="m1a">  <!-- 22NT82213P, ratio 201.3: HipYawPitch, HipRoll, AnkleRoll -->
        <joint damping="3.03" armature="0.0162"/>
        <position kp="130.8" forcerange="-13.08 13.08"/>
      </default>
      <default class="m1b">  <!-- 22NT82213P, ratio 130.85: HipPitch, KneePitch, AnklePitch -->
        <joint damping="1.28" armature="0.00685"/>
        <position kp="85.1" forcerange="-8.51 8.51"/>
      </default>
      <default class="m3a">  <!-- 16GT83210E, ratio 150.27: HeadYaw, ShoulderPitch, ElbowYaw -->
        <joint damping="0.288" armature="0.00226"/>
        <position kp="21.5" forcerange="-2.15 2.15"/>
      </default>
      <default class="m3b">  <!-- 16GT83210E, ratio 173.22: HeadPitch, ShoulderRoll, ElbowRoll -->
        <joint damping="0.383" armature="0.0030"/>
        <position kp="24.8" forcerange="-2.48 2.48"/>
      </default>
      <default class="m2a">  <!-- 17N88208E, ratio 50.61: WristYaw -->
        <joint damping="0.0276" armature="0.000256"/>
        <position kp="4.8" forcerange="-0.48 0.48"/>
      </default>
      <default class="sole">
        <geom type="box" size="0.075 0.044 0.01" rgba="0.25 0.25 0.28 1"/>
      </default>
      <!-- The curved sole (Table I "curved perimeter", profile foot_shape "curved"): the sole
           box's outline with rounded corners, 4 vertical cylinders whose convex hull is the
           rounded rectangle (SOURCES.md "Curved sole"). Off here (contype 0, invisible); the
           scene loader swaps it for the box when a profile asks for it. -->
      <default class="sole_curved">
        <geom type="cylinder" contype="0" conaffinity="0" rgba="0.25 0.25 0.28 0"/>
      </default>
      <default class="fsr">
        <site type="box" size="0.039 0.0235 0.005" group="4" rgba="0.2 0.6 1 0.4"/>
      </default>
      <default class="joint_geom">
        <geom rgba="0.55 0.55 0.6 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="torso" childclass="nao" pos="0 0 0.33309">
      <freejoint name="root"/>
      <inertial pos="-0.00413 0 0.04342" mass="1.04956"
                fullinertia="0.00308361 0.0028835 0.0015924 1.43116e-05 -3.30211e-05 -2.70793e-05"/>
      <geom name="torso_up" type="sphere" size="0.0642" pos="0.0019 0 0.056"/>
      <geom name="torso_up_back" type="sphere" size="0.06" pos="-0.01 0 0"/>
      <geom name="torso_down" type="sphere" size="0.0453" pos="0.0006 0 -0.015"/>
      <geom name="torso_down_back" type="sphere" size="0.04" pos="-0.03 0 -0.06"/>
      <site name="imu" pos="-0.008 0.006 0.029" size="0.005"/>

      <!-- ============================== head ============================== -->
      <body name="Neck" pos="0 0 0.1265">
        <joint name="HeadYaw" class="m3a" axis="0 0 1" range="-2.08567 2.08567"/>
        <inertial pos="-1e-05 0 -0.02742" mass="0.07842"
                  fullinertia="1.60324e-05 1.70394e-05 5.53372e-06 1.57e-09 3.16276e-09 -5.295e-08"/>
        <geom name="neck" class="joint_geom" type="capsule" size="0.015" fromto="0 0 -0.03 0 0 0"/>
        <body name="Head">
          <joint name="HeadPitch" class="m3b" axis="0 1 0" range="-0.671952 0.514872"/>
          <inertial pos="-0.00112 0 0.05258" mass="0.60533"
                    fullinertia="0.000957766 0.000816836 0.000984976 8.78814e-06 5.33702e-06 -2.99579e-05"/>
          <geom name="head" type="sphere" size="0.065" pos="-0.001 0 0.05"/>
        </body>
      </body>

      <!-- ============================ left arm ============================ -->
      <body name="LShoulder" pos="0 0.098 0.1">
        <joint name="LShoulderPitch" class="m3a" axis="0 1 0" range="-2.08567 2.08567"/>
        <inertial pos="-0.00165 -0.02663 0.00014" mass="0.09304"
                  fullinertia="1.83025e-05 1.39005e-05 2.01862e-05 2.06011e-06 1.88776e-09 -3.66592e-07"/>
        <body name="LBicep">
          <joint name="LShoulderRoll" class="m3b" axis="0 0 1" range="-0.314159 1.32645"/>
          <inertial pos="0.02455 0.00563 0.0033" mass="0.15777"
                    fullinertia="8.7181e-05 0.000274712 0.000241812 -2.53381e-05 -1.4213e-05 4.71439e-07"/>
          <geom name="l_upper_arm" type="capsule" size="0.033" fromto="0.005 0.004 0 0.085 0.012 0"/>
          <body name="LElbow" pos="0.105 0.015 0">
            <joint name="LElbowYaw" class="m3a" axis="1 0 0" range="-2.08567 2.08567"/>
            <inertial pos="-0.02744 0 -0.00014" mass="0.06483"
                      fullinertia="5.59588e-06 2.66179e-05 2.76294e-05 4.21e-09 2.92241e-07 -1.84e-09"/>
            <body name="LForeArm">
              <joint name="LElbowRoll" class="m3b" axis="0 0 1" range="-1.54462 -0.0349066"/>
              <inertial pos="0.02556 0.00281 0.00076" mass="0.07761"
                        fullinertia="2.46746e-05 3.83837e-05 3.59708e-05 3.23152e-06 1.58221e-06 1.39194e-07"/>
              <geom name="l_forearm" class="joint_geom" type="capsule" size="0.03"
                    fromto="0 0 0 0.045 0 0"/>
              <body name="l_wrist" pos="0.05595 0 0">
                <joint name="LWristYaw" class="m2a" axis="1 0 0" range="-1.82387 1.82387"/>
                <inertial pos="0.03434 -0.00088 0.00308" mass="0.18533"
                          fullinertia="6.86477e-05 0.000135756 0.000133228 1.15465e-07 -2.87254e-06 2.67539e-06"/>
                <geom name="l_hand" type="capsule" size="0.03" fromto="0.012 0 0 0.06 0 -0.006"/>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- ============================ left leg ============================ -->
      <body name="LPelvis" pos="0 0.05 -0.085">
        <joint name="LHipYawPitch" class="m1a" axis="0 0.707106 -0.707106" range="-1.14529 0.740718"/>
        <inertial pos="-0.00781 -0.01114 0.02661" mass="0.06981"
                  fullinertia="2.3407e-05 4.76355e-05 4.97021e-05 1.07922e-06 -1.76003e-06 2.76058e-06"/>
        <geom name="l_pelvis" class="joint_geom" type="sphere" size="0.035" pos="-0.0225 -0.0025 0.008"/>
        <body name="LHip">
          <joint name="LHipRoll" class="m1a" axis="1 0 0" range="-0.379435 0.79046"/>
          <inertial pos="-0.01549 0.00029 -0.00515" mass="0.14053"
                    fullinertia="2.38445e-05 6.08246e-05 5.43691e-05 -6.53605e-07 7.12893e-06 -2.14072e-07"/>
          <body name="LThigh">
            <joint name="LHipPitch" class="m1b" axis="0 1 0" range="-1.53589 0.48398"/>
            <inertial pos="0.00138 0.00221 -0.05373" mass="0.38968"
                      fullinertia="0.000509844 0.000465358 0.000301098 2.11296e-06 5.64129e-05 -7.91029e-06"/>
            <geom name="l_thigh" type="capsule" size="0.043" fromto="0.003 0.004 -0.02 0.003 0.004 -0.08"/>
            <body name="LTibia" pos="0 0 -0.1">
              <joint name="LKneePitch" class="m1b" axis="0 1 0" range="-0.0923279 2.11255"/>
              <inertial pos="0.00453 0.00225 -0.04936" mass="0.30142"
                        fullinertia="0.000446171 0.000388084 0.000185516 3.70584e-06 -3.09008e-05 6.01953e-06"/>
              <geom name="l_tibia" type="capsule" size="0.04" fromto="0.004 0.005 -0.02 0.004 0.005 -0.078"/>
              <body name="LAnklePitch" pos="0 0 -0.1029">
                <joint name="LAnklePitch" class="m1b" axis="0 1 0" range="-1.18944 0.922581"/>
                <inertial pos="0.00045 0.00029 0.00685" mass="0.13416"
                          fullinertia="3.22034e-05 6.7943e-05 5.48269e-05 -8.83212e-09 4.27549e-06 2.84849e-07"/>
                <body name="l_ankle">
                  <joint name="LAnkleRoll" class="m1a" axis="1 0 0" range="-0.397761 0.768992"/>
                  <inertial pos="0.02542 0.0033 -0.03239" mass="0.17184"
                            fullinertia="8.72911e-05 0.000353024 0.000412846 8.71925e-06 -2.10563e-06 3.73459e-07"/>
                  <!-- Sole box: bottom face at z = -0.04519 (FootHeight). -->
                  <geom name="l_sole" class="sole" pos="0.025 0.006 -0.03519"/>
                  <!-- Curved sole: corners rounded 30 mm at the toe, 20 mm at the heel. -->
                  <geom name="l_sole_curved_fl" class="sole_curved" size="0.030 0.01" pos="0.070 0.020 -0.03519"/>
                  <geom name="l_sole_curved_fr" class="sole_curved" size="0.030 0.01" pos="0.070 -0.008 -0.03519"/>
                  <geom name="l_sole_curved_rl" class="sole_curved" size="0.020 0.01" pos="-0.030 0.030 -0.03519"/>
                  <geom name="l_sole_curved_rr" class="sole_curved" size="0.020 0.01" pos="-0.030 -0.018 -0.03519"/>
                  <!-- FSR quadrants: tile the sole (split at the box centre x 0.025, y 0.006),
                       3 mm larger than the sole on the outer edges, +-5 mm about the sole plane. -->
                  <site name="LFsrFL" class="fsr" pos="0.064 0.0295 -0.04519"/>
                  <site name="LFsrFR" class="fsr" pos="0.064 -0.0175 -0.04519"/>
                  <site name="LFsrRL" class="fsr" pos="-0.014 0.0295 -0.04519"/>
                  <site name="LFsrRR" class="fsr" pos="-0.014 -0.0175 -0.04519"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- ============================ right leg =========================== -->
      <body name="RPelvis" pos="0 -0.05 -0.085">
        <!-- Coupled to LHipYawPitch (one motor, equality below); no actuator. -->
        <joint name="RHipYawPitch" class="m1a" axis="0 0.707106 0.707106" range="-1.14529 0.740718"/>
        <inertial pos="-0.00781 0.01114 0.02661" mass="0.06981"
                  fullinertia="3.18766e-05 5.18361e-05 5.39657e-05 -1.07152e-06 -1.77295e-06 -7.00664e-06"/>
        <geom name="r_pelvis" class="joint_geom" type="sphere" size="0.035" pos="-0.0225 0.0025 0.008"/>
        <body name="RHip">
          <joint name="RHipRoll" class="m1a" axis="1 0 0" range="-0.79046 0.379435"/>
          <inertial pos="-0.01549 -0.00029 -0.00515" mass="0.14053"
                    fullinertia="2.38475e-05 6.0824e-05 5.43727e-05 6.12085e-07 7.10235e-06 2.12392e-07"/>
          <body name="RThigh">
            <joint name="RHipPitch" class="m1b" axis="0 1 0" range="-1.53589 0.48398"/>
            <inertial pos="0.00138 -0.00221 -0.05373" mass="0.38968"
                      fullinertia="0.000510607 0.0004665 0.000301333 -2.02799e-06 5.69893e-05 7.09563e-06"/>
            <geom name="r_thigh" type="capsule" size="0.043" fromto="0.003 -0.004 -0.02 0.003 -0.004 -0.08"/>
            <body name="RTibia" pos="0 0 -0.1">
              <joint name="RKneePitch" class="m1b" axis="0 1 0" range="-0.0923279 2.11255"/>
              <inertial pos="0.00453 -0.00225 -0.04936" mass="0.30142"
                        fullinertia="0.000446921 0.000387711 0.000183741 -3.96872e-06 -3.94009e-05 -5.00034e-06"/>
              <geom name="r_tibia" type="capsule" size="0.04" fromto="0.004 -0.005 -0.02 0.004 -0.005 -0.078"/>
              <body name="RAnklePitch" pos="0 0 -0.1029">
                <joint name="RAnklePitch" class="m1b" axis="0 1 0" range="-1.1863 0.932006"/>
                <inertial pos="0.00045 -0.00029 0.00685" mass="0.13416"
                          fullinertia="3.22017e-05 6.79885e-05 5.48747e-05 4.68321e-08 4.28821e-06 -2.71089e-07"/>
                <body name="r_ankle">
                  <joint name="RAnkleRoll" class="m1a" axis="1 0 0" range="-0.768992 0.397761"/>
                  <inertial pos="0.02542 -0.0033 -0.03239" mass="0.17184"
                            fullinertia="8.71513e-05 0.000352156 0.000412125 -8.53992e-06 -2.35184e-06 -4.81708e-07"/>
                  <geom name="r_sole" class="sole" pos="0.025 -0.006 -0.03519"/>
                  <geom name="r_sole_curved_fl" class="sole_curved" size="0.030 0.01" pos="0.070 0.008 -0.03519"/>
                  <geom name="r_sole_curved_fr" class="sole_curved" size="0.030 0.01" pos="0.070 -0.020 -0.03519"/>
                  <geom name="r_sole_curved_rl" class="sole_curved" size="0.020 0.01" pos="-0.030 0.018 -0.03519"/>
                  <geom name="r_sole_curved_rr" class="sole_curved" size="0.020 0.01" pos="-0.030 -0.030 -0.03519"/>
                  <site name="RFsrFL" class="fsr" pos="0.064 0.0175 -0.04519"/>
                  <site name="RFsrFR" class="fsr" pos="0.064 -0.0295 -0.04519"/>
                  <site name="RFsrRL" class="fsr" pos="-0.014 0.0175 -0.04519"/>
                  <site name="RFsrRR" class="fsr" pos="-0.014 -0.0295 -0.04519"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- ============================ right arm =========================== -->
      <body name="RShoulder" pos="0 -0.098 0.1">
        <joint name="RShoulderPitch" class="m3a" axis="0 1 0" range="-2.08567 2.08567"/>
        <inertial pos="-0.00165 0.02663 0.00014" mass="0.09304"
                  fullinertia="1.83025e-05 1.39005e-05 2.01862e-05 -2.06011e-06 1.88776e-09 3.66592e-07"/>
        <body name="RBicep">
          <joint name="RShoulderRoll" class="m3b" axis="0 0 1" range="-1.32645 0.314159"/>
          <inertial pos="0.02455 -0.00563 0.0033" mass="0.15777"
                    fullinertia="0.000103401 0.00027077 0.000254529 5.48849e-05 -1.32643e-05 9.16707e-06"/>
          <geom name="r_upper_arm" type="capsule" size="0.033" fromto="0.005 -0.004 0 0.085 -0.012 0"/>
          <body name="RElbow" pos="0.105 -0.015 0">
            <joint name="RElbowYaw" class="m3a" axis="1 0 0" range="-2.08567 2.08567"/>
            <inertial pos="-0.02744 0 -0.00014" mass="0.06483"
                      fullinertia="5.59588e-06 2.66179e-05 2.76294e-05 4.21e-09 2.92241e-07 -1.84e-09"/>
            <body name="RForeArm">
              <joint name="RElbowRoll" class="m3b" axis="0 0 1" range="0.0349066 1.54462"/>
              <inertial pos="0.02556 -0.00281 0.00076" mass="0.07761"
                        fullinertia="2.47331e-05 3.84719e-05 3.59319e-05 -3.2418e-06 9.06451e-07 -1.38804e-07"/>
              <geom name="r_forearm" class="joint_geom" type="capsule" size="0.03"
                    fromto="0 0 0 0.045 0 0"/>
              <body name="r_wrist" pos="0.05595 0 0">
                <joint name="RWristYaw" class="m2a" axis="1 0 0" range="-1.82387 1.82387"/>
                <inertial pos="0.03434 0.00088 0.00308" mass="0.18533"
                          fullinertia="6.86477e-05 0.000135756 0.000133228 1.13165e-05 -2.87254e-06 3.68003e-06"/>
                <geom name="r_hand" type="capsule" size="0.03" fromto="0.012 0 0 0.06 0 -0.006"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <equality>
    <!-- One motor drives both HipYawPitch joints: RHipYawPitch = LHipYawPitch (joint1 = f(joint2)). -->
    <joint name="hip_yaw_pitch_coupling" joint1="RHipYawPitch" joint2="LHipYawPitch"
           polycoef="0 1 0 0 0" solref="0.002 1" solimp="0.99 0.999 0.001"/>
  </equality>

  <actuator>
    <position name="HeadYaw" joint="HeadYaw" class="m3a" ctrlrange="-2.08567 2.08567"/>
    <position name="HeadPitch" joint="HeadPitch" class="m3b" ctrlrange="-0.671952 0.514872"/>
    <position name="LShoulderPitch" joint="LShoulderPitch" class="m3a" ctrlrange="-2.08567 2.08567"/>
    <position name="LShoulderRoll" joint="LShoulderRoll" class="m3b" ctrlrange="-0.314159 1.32645"/>
    <position name="LElbowYaw" joint="LElbowYaw" class="m3a" ctrlrange="-2.08567 2.08567"/>
    <position name="LElbowRoll" joint="LElbowRoll" class="m3b" ctrlrange="-1.54462 -0.0349066"/>
    <position name="LWristYaw" joint="LWristYaw" class="m2a" ctrlrange="-1.82387 1.82387"/>
    <position name="LHipYawPitch" joint="LHipYawPitch" class="m1a" ctrlrange="-1.14529 0.740718"/>
    <position name="LHipRoll" joint="LHipRoll" class="m1a" ctrlrange="-0.379435 0.79046"/>
    <position name="LHipPitch" joint="LHipPitch" class="m1b" ctrlrange="-1.53589 0.48398"/>
    <position name="LKneePitch" joint="LKneePitch" class="m1b" ctrlrange="-0.0923279 2.11255"/>
    <position name="LAnklePitch" joint="LAnklePitch" class="m1b" ctrlrange="-1.18944 0.922581"/>
    <position name="LAnkleRoll" joint="LAnkleRoll" class="m1a" ctrlrange="-0.397761 0.768992"/>
    <position name="RHipRoll" joint="RHipRoll" class="m1a" ctrlrange="-0.79046 0.379435"/>
    <position name="RHipPitch" joint="RHipPitch" class="m1b" ctrlrange="-1.53589 0.48398"/>
    <position name="RKneePitch" joint="RKneePitch" class="m1b" ctrlrange="-0.0923279 2.11255"/>
    <position name="RAnklePitch" joint="RAnklePitch" class="m1b" ctrlrange="-1.1863 0.932006"/>
    <position name="RAnkleRoll" joint="RAnkleRoll" class="m1a" ctrlrange="-0.768992 0.397761"/>
    <position name="RShoulderPitch" joint="RShoulderPitch" class="m3a" ctrlrange="-2.08567 2.08567"/>
    <position name="RShoulderRoll" joint="RShoulderRoll" class="m3b" ctrlrange="-1.32645 0.314159"/>
    <position name="RElbowYaw" joint="RElbowYaw" class="m3a" ctrlrange="-2.08567 2.08567"/>
    <position name="RElbowRoll" joint="RElbowRoll" class="m3b" ctrlrange="0.0349066 1.54462"/>
    <position name="RWristYaw" joint="RWristYaw" class="m2a" ctrlrange="-1.82387 1.82387"/>
  </actuator>

  <sensor>
    <accelerometer name="imu_accel" site="imu"/>
    <gyro name="imu_gyro" site="imu"/>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <touch name="LFsrFL" site="LFsrFL"/>
    <touch name="LFsrFR" site="LFsrFR"/>
    <touch name="LFsrRL" site="LFsrRL"/>
    <touch name="LFsrRR" site="LFsrRR"/>
    <touch name="RFsrFL" site="RFsrFL"/>
    <touch name="RFsrFR" site="RFsrFR"/>
    <touch name="RFsrRL" site="RFsrRL"/>
    <touch name="RFsrRR" site="RFsrRR"/>
    <jointpos name="HeadYaw_pos" joint="HeadYaw"/>
    <jointpos name="HeadPitch_pos" joint="HeadPitch"/>
    <jointpos name="LShoulderPitch_pos" joint="LShoulderPitch"/>
    <jointpos name="LShoulderRoll_pos" joint="LShoulderRoll"/>
    <jointpos name="LElbowYaw_pos" joint="LElbowYaw"/>
    <jointpos name="LElbowRoll_pos" joint="LElbowRoll"/>
    <jointpos name="LWristYaw_pos" joint="LWristYaw"/>
    <jointpos name="LHipYawPitch_pos" joint="LHipYawPitch"/>
    <jointpos name="LHipRoll_pos" joint="LHipRoll"/>
    <jointpos name="LHipPitch_pos" joint="LHipPitch"/>
    <jointpos name="LKneePitch_pos" joint="LKneePitch"/>
    <jointpos name="LAnklePitch_pos" joint="LAnklePitch"/>
    <jointpos name="LAnkleRoll_pos" joint="LAnkleRoll"/>
    <jointpos name="RHipYawPitch_pos" joint="RHipYawPitch"/>
    <jointpos name="RHipRoll_pos" joint="RHipRoll"/>
    <jointpos name="RHipPitch_pos" joint="RHipPitch"/>
    <jointpos name="RKneePitch_pos" joint="RKneePitch"/>
    <jointpos name="RAnklePitch_pos" joint="RAnklePitch"/>
    <jointpos name="RAnkleRoll_pos" joint="RAnkleRoll"/>
    <jointpos name="RShoulderPitch_pos" joint="RShoulderPitch"/>
    <jointpos name="RShoulderRoll_pos" joint="RShoulderRoll"/>
    <jointpos name="RElbowYaw_pos" joint="RElbowYaw"/>
    <jointpos name="RElbowRoll_pos" joint="RElbowRoll"/>
    <jointpos name="RWristYaw_pos" joint="RWristYaw"/>
  </sensor>

  <!-- Keyframes computed by forward kinematics (SOURCES.md "Keyframes"): torso upright, support
       sole(s) flat at z = 0, zero velocity. ctrl = the actuated joints' qpos plus a pre-compensation of
       the position servos' gravity sag (tau/kp, < 0.025 rad), so the robot settles on qpos. -->
  <keyframe>
    <key name="stand"
         qpos="0.00796539 0 0.320625 1 0 0 0 0 0 1.4 0.3 -1.39 -1 0 0 0 -0.313414 0.7 -0.386586 0 0 0 -0.313414 0.7 -0.386586 0 1.4 -0.3 1.39 1 0"
         ctrl="0 0.00027 1.38939 0.30671 -1.39224 -1.00632 0.00089 0.00219 -0.00084 -0.31134 0.6956 -0.381 -0.00096 0.00084 -0.31134 0.6956 -0.381 0.00096 1.38939 -0.30671 1.39224 1.00632 -0.00089"/>
    <key name="single_support_left"
         qpos="0.00303961 0.0640666 0.309676 1 0 0 0 0 0 1.4 0.3 -1.39 -1 0 0 -0.342849 -0.339269 0.7 -0.360731 0.342849 0 -0.342849 -0.81632 1.41638 -0.60006 0.342849 1.4 -0.3 1.39 1 0"
         ctrl="0 0.00027 1.38939 0.30673 -1.39225 -1.00631 0.00089 0.0022 -0.32022 -0.33135 0.69173 -0.34973 0.34297 -0.34556 -0.82033 1.41828 -0.60054 0.34281 1.38939 -0.3067 1.39224 1.00632 -0.00089"/>
    <key name="single_support_right"
         qpos="0.00303961 -0.0640666 0.309676 1 0 0 0 0 0 1.4 0.3 -1.39 -1 0 0 0.342849 -0.81632 1.41638 -0.60006 -0.342849 0 0.342849 -0.339269 0.7 -0.360731 -0.342849 1.4 -0.3 1.39 1 0"
         ctrl="0 0.00027 1.38939 0.3067 -1.39224 -1.00632 0.00089 0.0022 0.34556 -0.82033 1.41828 -0.60054 -0.34281 0.32022 -0.33135 0.69173 -0.34973 -0.34297 1.38939 -0.30673 1.39225 1.00631 -0.00089"/>
  </keyframe>
</mujoco>
