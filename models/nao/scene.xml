<!--
  Default NAO scene: the robot (nao.xml), a floor and lights. No objects by default: the
  simulation adds obstacles at runtime by editing this MJCF before compiling (server/sim).
-->
<mujoco model="nao_scene">
  <option timestep="0.001" gravity="0 0 -9.81" integrator="Euler"/>
  <!-- Contact/constraint buffers (MuJoCo 2.2.2 has no arena). Hard falls among six objects, the
       robot then lying on them, peak at 9 contacts and 41 constraint rows
       (tests/sim/contact_load_test.cc keeps them under half of these). MuJoCo sizes the mjData
       stack ~ njmax², and mj_resetData clears it for every trial: njmax 1500 cost 0.44 ms per
       reset (94 MB stack), 300 costs 0.013 ms (docs/performance.md). -->
  <size njmax="300" nconmax="75"/>
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5"/>
    <global offwidth="1280" offheight="720"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.1 0.15 0.25"
             width="256" height="256"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.3 0.33 0.36" rgb2="0.22 0.25 0.28"
             width="256" height="256" mark="edge" markrgb="0.5 0.5 0.5"/>
    <material name="floor" texture="grid" texrepeat="8 8" reflectance="0.1"/>
  </asset>

  <!-- The actuator push's rod (server/sim/mujoco_world.h): a kinematic (mocap) body moved by the
       simulation, a capsule whose rounded end is the tip. contype 0 / conaffinity 2: it touches
       the robot's geoms (contype 2) only, never the floor or objects. Parked under the floor
       until a push uses it. Declared before the robot so that the robot's bodies stay the last
       ones (the simulation treats bodies [torso, nbody) as the robot). Size = kRodRadius_m,
       kRodHalfLength_m; a negligible mass (a mocap body is not simulated, but totals sum it). -->
  <worldbody>
    <body name="push_rod" mocap="true" pos="0 0 -1">
      <geom name="push_rod" type="capsule" size="0.012 0.15" mass="1e-6" contype="0" conaffinity="2"
            condim="3" priority="1" friction="0.3 0.005 0.0001" rgba="0.85 0.45 0.1 1"/>
    </body>
  </worldbody>

  <include file="nao.xml"/>

  <worldbody>
    <light name="sun" pos="0 0 4" dir="0 0 -1" directional="true" diffuse="0.6 0.6 0.6"/>
    <light name="spot" pos="1.5 -1.5 2.5" dir="-1 1 -1.5" diffuse="0.4 0.4 0.4"/>
    <!-- Floor: friction 1.0 (MuJoCo combines by max, so the robot/floor pair uses 1.0). -->
    <geom name="floor" type="plane" size="0 0 0.05" material="floor" friction="1 0.005 0.0001"
          contype="1" conaffinity="1"/>
    <!-- Runtime objects go here (added by the sim code). -->
  </worldbody>
</mujoco>
