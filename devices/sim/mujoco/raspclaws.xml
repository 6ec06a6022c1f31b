<!-- ganglion: a RaspClaws-sized hexapod for MuJoCo 2.2.2. docs/mujoco.md gives the source of every number.
     Frames: x forward, y left, z up. Legs are named as Adeept names them (devices/raspclaws.h); each has a
     swing hinge (servo on the even PCA9685 channel) and a lift hinge (odd channel). Joint axes are chosen so
     that a pulse above the servo's centre turns its joint positively, and the default calibration
     (direction +1 left, -1 right) makes a positive logical command swing forward / lift up. -->
<mujoco model="raspclaws">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" gravity="0 0 -9.81" integrator="Euler"/>
  <size nconmax="64" njmax="256"/>

  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="1024"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>

  <default>
    <default class="robot">
      <geom contype="2" conaffinity="1" friction="0.8 0.005 0.0001" density="0"/>
      <joint damping="0.02" armature="0.0005"/>
      <default class="swing">
        <joint axis="0 0 -1" range="-1.57 1.57"/>
      </default>
      <default class="lift">
        <joint axis="1 0 0" range="-1.57 1.57"/>
      </default>
      <!-- SG90: stall torque 1.8 kg·cm = 0.177 N·m. kp gives full torque at about 3.4 degrees of error. -->
      <position kp="3" forcelimited="true" forcerange="-0.177 0.177" ctrllimited="true" ctrlrange="-1.57 1.57"/>
    </default>
  </default>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.1 0.15 0.25" width="256" height="256"/>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.85 0.85 0.8" rgb2="0.25 0.3 0.35" width="256" height="256" mark="cross" markrgb="0.9 0.3 0.2"/>
    <material name="floor" texture="floor" texrepeat="120 120" reflectance="0.05"/>
    <texture name="wall" type="2d" builtin="checker" rgb1="0.7 0.55 0.35" rgb2="0.3 0.5 0.3" width="128" height="128" mark="random" random="0.05" markrgb="1 1 1"/>
    <material name="wall" texture="wall" texrepeat="8 2"/>
    <texture name="crate" type="cube" builtin="checker" rgb1="0.8 0.2 0.2" rgb2="0.95 0.9 0.2" width="64" height="64"/>
    <material name="crate" texture="crate"/>
    <material name="acrylic" rgba="0.15 0.15 0.18 1"/>
    <material name="servo" rgba="0.1 0.3 0.8 1"/>
    <material name="foot" rgba="0.9 0.9 0.9 1"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true" diffuse="0.5 0.5 0.5"/>
    <!-- A 120 m floor: a 1000-tick run walks about 32 m. The walls and crates are for the rendered camera; the
         mujoco-fast body, which does not render, turns their collisions off so that it can walk on (mujoco_body.h). -->
    <geom name="floor" type="plane" size="60 60 0.1" material="floor" friction="0.8 0.005 0.0001"/>
    <!-- Surroundings for the camera: walls 2 m ahead and beside, and crates in the field of view. -->
    <geom name="wall_front" type="box" pos="2.5 0 0.3" size="0.05 3 0.3" material="wall"/>
    <geom name="wall_left" type="box" pos="0 2.0 0.3" size="3 0.05 0.3" material="wall"/>
    <geom name="wall_right" type="box" pos="0 -2.0 0.3" size="3 0.05 0.3" material="wall"/>
    <geom name="crate_1" type="box" pos="1.2 0.35 0.08" size="0.08 0.08 0.08" material="crate"/>
    <geom name="crate_2" type="box" pos="1.6 -0.4 0.12" size="0.12 0.1 0.12" material="crate" euler="0 0 0.5"/>
    <geom name="crate_3" type="box" pos="0.8 -0.25 0.04" size="0.04 0.04 0.04" material="crate"/>
    <geom name="crate_4" type="cylinder" pos="2.0 0.6 0.15" size="0.1 0.15" rgba="0.2 0.6 0.9 1"/>

    <body name="torso" pos="0 0 0.075" childclass="robot">
      <freejoint name="root"/>
      <!-- Body plates, Raspberry Pi, servo board, camera and battery pack: 0.35 kg, estimated (docs/mujoco.md). -->
      <geom name="chassis" type="box" size="0.09 0.055 0.022" mass="0.35" material="acrylic"/>
      <site name="imu" pos="0 0 0.01" size="0.005"/>
      <!-- Pi camera at the front, tilted 15 degrees down; OV5647: 41.4 degrees vertical field of view. -->
      <camera name="front" pos="0.095 0 0.02" xyaxes="0 -1 0 0.259 0 0.966" fovy="41.4"/>
      <camera name="chase" mode="trackcom" pos="-0.45 -0.45 0.35" xyaxes="0.7071 -0.7071 0 0.3408 0.3408 0.8762" fovy="45"/>

      <body name="right_I_coxa" pos="0.08 -0.055 0">
        <joint name="right_I_swing" class="swing"/>
        <geom type="box" size="0.012 0.01 0.012" mass="0.012" material="servo"/>
        <body name="right_I_leg">
          <joint name="right_I_lift" class="lift"/>
          <geom type="capsule" fromto="0 0 0 0 -0.06 -0.058" size="0.006" mass="0.02" material="acrylic"/>
          <geom name="right_I_foot" type="sphere" pos="0 -0.06 -0.058" size="0.008" mass="0.002" material="foot"/>
        </body>
      </body>
      <body name="right_II_coxa" pos="0 -0.055 0">
        <joint name="right_II_swing" class="swing"/>
        <geom type="box" size="0.012 0.01 0.012" mass="0.012" material="servo"/>
        <body name="right_II_leg">
          <joint name="right_II_lift" class="lift"/>
          <geom type="capsule" fromto="0 0 0 0 -0.06 -0.058" size="0.006" mass="0.02" material="acrylic"/>
          <geom name="right_II_foot" type="sphere" pos="0 -0.06 -0.058" size="0.008" mass="0.002" material="foot"/>
        </body>
      </body>
      <body name="right_III_coxa" pos="-0.08 -0.055 0">
        <joint name="right_III_swing" class="swing"/>
        <geom type="box" size="0.012 0.01 0.012" mass="0.012" material="servo"/>
        <body name="right_III_leg">
          <joint name="right_III_lift" class="lift"/>
          <geom type="capsule" fromto="0 0 0 0 -0.06 -0.058" size="0.006" mass="0.02" material="acrylic"/>
          <geom name="right_III_foot" type="sphere" pos="0 -0.06 -0.058" size="0.008" mass="0.002" material="foot"/>
        </body>
      </body>
      <body name="left_I_coxa" pos="0.08 0.055 0">
        <joint name="left_I_swing" class="swing"/>
        <geom type="box" size="0.012 0.01 0.012" mass="0.012" material="servo"/>
        <body name="left_I_leg">
          <joint name="left_I_lift" class="lift"/>
          <geom type="capsule" fromto="0 0 0 0 0.06 -0.058" size="0.006" mass="0.02" material="acrylic"/>
          <geom name="left_I_foot" type="sphere" pos="0 0.06 -0.058" size="0.008" mass="0.002" material="foot"/>
        </body>
      </body>
      <body name="left_II_coxa" pos="0 0.055 0">
        <joint name="left_II_swing" class="swing"/>
        <geom type="box" size="0.012 0.01 0.012" mass="0.012" material="servo"/>
        <body name="left_II_leg">
          <joint name="left_II_lift" class="lift"/>
          <geom type="capsule" fromto="0 0 0 0 0.06 -0.058" size="0.006" mass="0.02" material="acrylic"/>
          <geom name="left_II_foot" type="sphere" pos="0 0.06 -0.058" size="0.008" mass="0.002" material="foot"/>
        </body>
      </body>
      <body name="left_III_coxa" pos="-0.08 0.055 0">
        <joint name="left_III_swing" class="swing"/>
        <geom type="box" size="0.012 0.01 0.012" mass="0.012" material="servo"/>
        <body name="left_III_leg">
          <joint name="left_III_lift" class="lift"/>
          <geom type="capsule" fromto="0 0 0 0 0.06 -0.058" size="0.006" mass="0.02" material="acrylic"/>
          <geom name="left_III_foot" type="sphere" pos="0 0.06 -0.058" size="0.008" mass="0.002" material="foot"/>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- One position actuator per leg servo, named as the servo (devices/raspclaws.h kServoNames). The servo's
       speed limit (SG90: 0.1 s per 60 degrees) is applied to the target in C++ (raspclaws_plant.h). -->
  <actuator>
    <position name="left_I_swing" joint="left_I_swing" class="robot"/>
    <position name="left_I_lift" joint="left_I_lift" class="robot"/>
    <position name="left_II_swing" joint="left_II_swing" class="robot"/>
    <position name="left_II_lift" joint="left_II_lift" class="robot"/>
    <position name="left_III_swing" joint="left_III_swing" class="robot"/>
    <position name="left_III_lift" joint="left_III_lift" class="robot"/>
    <position name="right_I_swing" joint="right_I_swing" class="robot"/>
    <position name="right_I_lift" joint="right_I_lift" class="robot"/>
    <position name="right_II_swing" joint="right_II_swing" class="robot"/>
    <position name="right_II_lift" joint="right_II_lift" class="robot"/>
    <position name="right_III_swing" joint="right_III_swing" class="robot"/>
    <position name="right_III_lift" joint="right_III_lift" class="robot"/>
  </actuator>

  <sensor>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_accel" site="imu"/>
  </sensor>
</mujoco>
